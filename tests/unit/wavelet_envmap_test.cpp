// Term selection on a real map with a sun (Poly Haven pedestrian_overpass, 69,000:1): relit error
// against the dense texel-domain product for the three priorities; Ng 2003 found area-weighting
// best below ~1000 terms.
#include <penumbra/bake/env_loader.h>
#include <penumbra/core/environment.h>
#include <penumbra/core/wavelet_cube.h>
#include <penumbra/core/wavelet_sparse.h>
#include <penumbra/runtime/wavelet_relight.h>

#include <gtest/gtest.h>
#include <test_data.h>
#include <glm/geometric.hpp>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace {

using namespace penumbra;

TEST(WaveletEnvmap, AreaWeightedBeatsUnweightedAt100TermsWithASun) {
  PENUMBRA_REQUIRE_DATA(path, "envmaps/pedestrian_overpass_1k.hdr");
  auto eq = bake::loadEnvironment(path, {});
  ASSERT_TRUE(eq) << eq.status().message();
  const int n = 32;
  const core::EnvironmentMap cube = core::equirectToCube(*eq, n, 4);
  const std::size_t face = std::size_t(n) * n, lights = 6 * face;

  // Shadowed-like diffuse rows: ρ/π·max(n·ω,0)·ΔΩ with random texel rectangles blacked out.
  std::vector<glm::dvec3> dir(lights);
  std::vector<double> omega(lights);
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        dir[f * face + std::size_t(j) * n + i] =
            core::cubeTexelDirection(core::CubeFace(f), n, i, j);
        omega[f * face + std::size_t(j) * n + i] = core::cubeTexelSolidAngle(n, i, j);
      }
  const std::size_t rows = 1500;
  std::vector<float> t(rows * lights, 0.0f);
  std::mt19937 rng(21);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_int_distribution<int> pick(0, n - 1), pf(0, 5), count(0, 6);
  for (std::size_t r = 0; r < rows; ++r) {
    const glm::dvec3 nrm = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
    float* row = &t[r * lights];
    for (std::size_t x = 0; x < lights; ++x)
      row[x] = float(std::max(glm::dot(nrm, dir[x]), 0.0) * omega[x] / M_PI);
    for (int o = count(rng); o > 0; --o) {
      const int f = pf(rng), i0 = pick(rng), j0 = pick(rng);
      const int i1 = std::min(n, i0 + 2 + pick(rng) / 2), j1 = std::min(n, j0 + 2 + pick(rng) / 2);
      for (int j = j0; j < j1; ++j)
        for (int i = i0; i < i1; ++i) row[f * face + std::size_t(j) * n + i] = 0.0f;
    }
  }
  std::vector<double> ref(rows * 3);
  for (std::size_t r = 0; r < rows; ++r) {
    long double acc[3] = {0, 0, 0};
    for (std::size_t x = 0; x < lights; ++x)
      for (int c = 0; c < 3; ++c)
        acc[c] += (long double)t[r * lights + x] * cube.faces[x / face].rgb[(x % face) * 3 + c];
    for (int c = 0; c < 3; ++c) ref[3 * r + c] = double(acc[c]);
  }

  core::WaveletBuildOptions o;
  o.quantize = false;
  auto tr = core::buildWaveletTransport(t.data(), rows, n, o);
  ASSERT_TRUE(tr) << tr.status().message();
  runtime::WaveletRelighter relighter(*tr, 2);
  ASSERT_TRUE(relighter.setLighting(cube));

  auto error = [&](core::WaveletPriority p, std::size_t k) {
    runtime::WaveletRelightOptions ro;
    ro.priority = p;
    ro.terms = k;
    std::vector<float> out(rows * 3);
    relighter.relight(ro, out.data());
    long double e2 = 0, r2 = 0;
    for (std::size_t i = 0; i < out.size(); ++i) {
      e2 += (out[i] - ref[i]) * (out[i] - ref[i]);
      r2 += ref[i] * ref[i];
    }
    return std::sqrt(double(e2 / r2));
  };
  std::printf("pedestrian_overpass, 6x%dx%d, %zu shadowed-like vertices: relative L2 error of B\n",
              n, n, rows);
  std::printf("%8s %12s %12s %12s\n", "terms", "unweighted", "transport", "area");
  for (std::size_t k : {10u, 30u, 100u, 300u, 1000u}) {
    std::printf("%8zu %12.4f %12.4f %12.4f\n", k, error(core::WaveletPriority::kUnweighted, k),
                error(core::WaveletPriority::kTransport, k),
                error(core::WaveletPriority::kArea, k));
  }
  const double unweighted = error(core::WaveletPriority::kUnweighted, 100);
  const double area = error(core::WaveletPriority::kArea, 100);
  EXPECT_LT(area, unweighted);
  EXPECT_LT(error(core::WaveletPriority::kArea, 6 * face), 1e-5);
}

}  // namespace
