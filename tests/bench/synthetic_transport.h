// The synthetic transport the wavelet benchmarks share (penumbra-benchmark-wavelet,
// -wavelet-compute): a pool of shadowed-like rows ρ/π·max(n·ω,0)·ΔΩ (ρ = 1) with 0–4 random texel
// rectangles blacked out, Haar-transformed in float, small coefficients dropped so ~4% of a 6×64²
// row stays (Ng's Buddha: 3.8%), and a bright synthetic sky. Header-only: each benchmark is one
// file.
#pragma once

#include <penumbra/core/environment.h>
#include <penumbra/core/wavelet_cube.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace penumbra::bench {

inline constexpr std::size_t kPoolRows = 8192;  // distinct rows; vertex v uses pool row v·K/V

struct SparseRow {
  std::vector<std::uint32_t> index;
  std::vector<float> value;
};

// One shadowed-like row: ρ/π·max(n·ω,0)·ΔΩ (ρ = 1) with 0–4 random texel rectangles blacked out,
// Haar-transformed in float, |T̃| <= threshold dropped.
inline SparseRow makeRow(int n, std::size_t u, const std::vector<glm::vec3>& dir,
                         const std::vector<float>& omega, float threshold,
                         std::vector<float>& scratch) {
  const std::size_t face = std::size_t(n) * n, lights = 6 * face;
  // Normals along a slow spiral, so neighbouring vertices see similar transport (as on a mesh).
  const double z = 1.0 - 2.0 * (double(u) + 0.5) / double(kPoolRows);
  const double phi = 2.0 * M_PI * double(u) * 45.0 / double(kPoolRows);
  const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
  const glm::vec3 nrm(float(s * std::cos(phi)), float(z), float(s * std::sin(phi)));
  scratch.resize(lights);
  for (std::size_t x = 0; x < lights; ++x)
    scratch[x] = std::max(glm::dot(nrm, dir[x]), 0.0f) * omega[x] * float(1.0 / M_PI);
  std::mt19937 rng(std::uint32_t(u) * 2654435761u + std::uint32_t(n));
  std::uniform_int_distribution<int> pick(0, n - 1), pf(0, 5), count(0, 4);
  for (int o = count(rng); o > 0; --o) {
    const int f = pf(rng), i0 = pick(rng), j0 = pick(rng);
    const int i1 = std::min(n, i0 + 1 + pick(rng) / 2), j1 = std::min(n, j0 + 1 + pick(rng) / 2);
    for (int j = j0; j < j1; ++j)
      for (int i = i0; i < i1; ++i) scratch[f * face + std::size_t(j) * n + i] = 0.0f;
  }
  core::cubeHaarForward(scratch.data(), n);
  SparseRow r;
  for (std::size_t x = 0; x < lights; ++x)
    if (std::fabs(scratch[x]) > threshold) {
      r.index.push_back(std::uint32_t(x));
      r.value.push_back(scratch[x]);
    }
  return r;
}

inline void cubeTables(int n, std::vector<glm::vec3>& dir, std::vector<float>& omega) {
  const std::size_t face = std::size_t(n) * n, lights = 6 * face;
  dir.resize(lights);
  omega.resize(lights);
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        dir[f * face + std::size_t(j) * n + i] =
            glm::vec3(core::cubeTexelDirection(core::CubeFace(f), n, i, j));
        omega[f * face + std::size_t(j) * n + i] = float(core::cubeTexelSolidAngle(n, i, j));
      }
}

// The drop threshold (in T̃ units) that leaves ~4% of a 6×64² row non-zero, from 128 sample rows
// (Ng's Buddha: 3.8%). Fine details scale as 1/N², so 32² uses 4× the 64² threshold.
inline float dropThreshold(int n) {
  static float t64 = [] {
    std::vector<glm::vec3> dir;
    std::vector<float> omega;
    cubeTables(64, dir, omega);
    std::vector<float> mags, scratch;
    for (std::size_t u = 0; u < kPoolRows; u += kPoolRows / 128) {
      const SparseRow r = makeRow(64, u, dir, omega, 0.0f, scratch);
      for (float v : r.value) mags.push_back(std::fabs(v));
      mags.resize(mags.size() + (dir.size() - r.value.size()), 0.0f);
    }
    const std::size_t q = std::size_t(double(mags.size()) * 0.96);
    std::nth_element(mags.begin(), mags.begin() + std::ptrdiff_t(q), mags.end());
    return mags[q];
  }();
  return t64 * (64.0f * 64.0f) / float(n * n);
}

// A bright synthetic sky: a blue-ish upper face, a mild pattern and one very bright texel (a sun).
inline core::EnvironmentMap syntheticSky(int n) {
  core::EnvironmentMap m;
  m.kind = core::EnvironmentMap::Kind::kCube;
  for (int f = 0; f < 6; ++f) {
    m.faces[f] = core::ImageRgb(n, n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        m.faces[f].set(i, j,
                       glm::vec3(f == 2 ? 1.5f : 0.5f) * (1.0f + 0.3f * std::sin(0.3f * i * j)));
  }
  m.faces[2].set(n / 3, n / 4, glm::vec3(60000.0f));
  return m;
}

}  // namespace penumbra::bench
