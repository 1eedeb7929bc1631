// Lighting bases for inverse lighting (Marschner & Greenberg 1997): SH and a fixed coarse-to-fine
// set of cube Haar wavelets, their first-order smoothness and their non-negativity directions.
#include <penumbra/bake/lighting_basis.h>

#include <penumbra/core/haar2d.h>
#include <penumbra/core/sh.h>
#include <penumbra/core/wavelet_cube.h>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

namespace penumbra::bake {
namespace {

constexpr int kShConstraintCube = 16;  // 6·16² directions for SH non-negativity
constexpr std::size_t kMaxHaarTerms = 1536;

// Coarse-to-fine group of in-face coefficient k on an N×N face (haar2d.h layout): 0 for the
// scaling coefficient, g = log2(s) + 1 for the details at level s.
int haarGroup(int n, int k) {
  const int x = k % n, y = k / n;
  const int m = std::max(x, y);
  if (m == 0) return 0;
  int g = 1;
  for (int s = 1; s * 2 <= m; s *= 2) ++g;
  return g;
}

// The texel of an N×N cube face holding direction d: face·N² + j·N + i.
std::uint32_t cubeTexelOf(int n, const glm::dvec3& d) {
  double u = 0, v = 0;
  const core::CubeFace f = core::cubeFaceOf(d, &u, &v);
  const int i = std::clamp(int(std::floor((u + 1) * 0.5 * n)), 0, n - 1);
  const int j = std::clamp(int(std::floor((v + 1) * 0.5 * n)), 0, n - 1);
  return std::uint32_t((int(f) * n + j) * n + i);
}

}  // namespace

core::Expected<LightingBasis> LightingBasis::sh(int order) {
  if (order < 2 || order > 8)
    return core::Status::usage("SH order " + std::to_string(order) + " is outside 2..8");
  LightingBasis b;
  b.kind_ = Kind::kSh;
  b.order_ = order;
  b.count_ = std::size_t(core::shCount(order));
  return b;
}

core::Expected<LightingBasis> LightingBasis::haar(int n, std::size_t terms) {
  if (n < 8 || n > 64 || !core::isHaarSize(n))
    return core::Status::usage("Haar cube size " + std::to_string(n) +
                               " is not a power of two in 8..64");
  const std::size_t all = core::cubeWaveletCount(n);
  if (terms < 1 || terms > std::min(all, kMaxHaarTerms))
    return core::Status::usage("Haar terms " + std::to_string(terms) + " outside 1.." +
                               std::to_string(std::min(all, kMaxHaarTerms)) + " for a 6x" +
                               std::to_string(n) + "x" + std::to_string(n) + " cube");
  LightingBasis b;
  b.kind_ = Kind::kHaar;
  b.faceSize_ = n;
  b.count_ = terms;
  const int n2 = n * n;
  std::vector<std::uint32_t> order(all);
  for (std::size_t j = 0; j < all; ++j) order[j] = std::uint32_t(j);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t c) {
    return haarGroup(n, int(a % n2)) < haarGroup(n, int(c % n2));
  });
  b.haarTerms_.assign(order.begin(), order.begin() + std::ptrdiff_t(terms));
  b.termOfCoefficient_.assign(all, -1);
  b.haarTexels_.assign(terms * std::size_t(n2), 0.0);
  std::vector<double> face(static_cast<std::size_t>(n2));
  for (std::size_t t = 0; t < terms; ++t) {
    const std::uint32_t j = b.haarTerms_[t];
    b.termOfCoefficient_[j] = int(t);
    std::fill(face.begin(), face.end(), 0.0);
    face[j % n2] = 1.0;
    core::haarInverse2d(face.data(), n);
    std::copy(face.begin(), face.end(), b.haarTexels_.begin() + std::ptrdiff_t(t * n2));
  }
  return b;
}

std::string LightingBasis::describe() const {
  if (kind_ == Kind::kSh)
    return "sh order " + std::to_string(order_) + " (" + std::to_string(count_) + " coefficients)";
  return "haar 6x" + std::to_string(faceSize_) + "x" + std::to_string(faceSize_) + ", " +
         std::to_string(count_) + " terms";
}

void LightingBasis::haarTexelValues(std::uint32_t texel,
                                    std::vector<std::pair<std::size_t, double>>* out) const {
  out->clear();
  const std::size_t n2 = std::size_t(faceSize_) * std::size_t(faceSize_);
  const std::size_t face = texel / n2, k = texel % n2;
  for (std::size_t t = 0; t < count_; ++t) {
    if (haarTerms_[t] / n2 != face) continue;
    const double v = haarTexels_[t * n2 + k];
    if (v != 0.0) out->push_back({t, v});
  }
}

void LightingBasis::evaluate(const glm::dvec3& d, double* out) const {
  if (kind_ == Kind::kSh) {
    core::shEvaluate(order_, d, out);
    return;
  }
  std::fill(out, out + count_, 0.0);
  std::vector<std::pair<std::size_t, double>> values;
  haarTexelValues(cubeTexelOf(faceSize_, d), &values);
  for (const auto& [t, v] : values) out[t] = v;
}

std::vector<double> LightingBasis::smoothnessGram() const {
  std::vector<double> g(count_ * count_, 0.0);
  if (kind_ == Kind::kSh) {
    for (std::size_t i = 0; i < count_; ++i) {
      const double l = core::shBand(int(i));
      g[i * count_ + i] = l * (l + 1);
    }
    return g;
  }
  // Neighbouring texel pairs: within faces, and across each edge the texel a step beyond it
  // (found by direction, so the face table decides the seams, never a hand-written adjacency).
  const int n = faceSize_;
  std::set<std::pair<std::uint32_t, std::uint32_t>> pairs;
  auto add = [&](std::uint32_t a, std::uint32_t b) {
    if (a != b) pairs.insert({std::min(a, b), std::max(a, b)});
  };
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const std::uint32_t a = std::uint32_t((f * n + j) * n + i);
        const double u = (2.0 * i + 1) / n - 1, v = (2.0 * j + 1) / n - 1, step = 2.0 / n;
        const std::pair<int, int> dirs[4] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
        for (const auto& [di, dj] : dirs) {
          const int ni = i + di, nj = j + dj;
          if (ni >= 0 && ni < n && nj >= 0 && nj < n) {
            add(a, std::uint32_t((f * n + nj) * n + ni));
          } else {
            const glm::dvec3 beyond =
                core::cubeDirection(core::CubeFace(f), u + di * step, v + dj * step);
            add(a, cubeTexelOf(n, glm::normalize(beyond)));
          }
        }
      }
  std::vector<std::pair<std::size_t, double>> va, vb;
  std::vector<std::pair<std::size_t, double>> diff;
  for (const auto& [a, b] : pairs) {
    haarTexelValues(a, &va);
    haarTexelValues(b, &vb);
    diff = va;
    for (const auto& [t, v] : vb) {
      auto it = std::find_if(diff.begin(), diff.end(), [&](const auto& e) { return e.first == t; });
      if (it != diff.end())
        it->second -= v;
      else
        diff.push_back({t, -v});
    }
    for (const auto& [s, x] : diff)
      for (const auto& [t, y] : diff) g[s * count_ + t] += x * y;
  }
  return g;
}

std::size_t LightingBasis::constraintCount() const {
  return kind_ == Kind::kSh ? 6 * std::size_t(kShConstraintCube * kShConstraintCube)
                            : core::cubeWaveletCount(faceSize_);
}

std::vector<double> LightingBasis::constraintMatrix() const {
  const std::size_t rows = constraintCount();
  std::vector<double> g(rows * count_, 0.0);
  if (kind_ == Kind::kSh) {
    const int n = kShConstraintCube;
    std::size_t r = 0;
    for (int f = 0; f < 6; ++f)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i, ++r)
          core::shEvaluate(order_, core::cubeTexelDirection(core::CubeFace(f), n, i, j),
                           &g[r * count_]);
    return g;
  }
  std::vector<std::pair<std::size_t, double>> values;
  for (std::size_t r = 0; r < rows; ++r) {
    haarTexelValues(std::uint32_t(r), &values);
    for (const auto& [t, v] : values) g[r * count_ + t] = v;
  }
  return g;
}

std::vector<glm::dvec3> LightingBasis::coefficientsOf(
    const core::EnvironmentLighting& lighting) const {
  std::vector<glm::dvec3> x(count_, glm::dvec3(0.0));
  if (kind_ == Kind::kSh) {
    for (std::size_t i = 0; i < count_ && i < lighting.radiance.size(); ++i)
      x[i] = lighting.radiance[i];
    return x;
  }
  const core::EnvironmentMap cube = core::lightingCube(lighting.cube, faceSize_, glm::dmat3(1.0));
  core::Expected<core::CubeWaveletsRgb> w = core::cubeHaarForwardRgb(cube);
  if (!w) return x;  // lightingCube always returns a valid power-of-two cube
  for (std::size_t t = 0; t < count_; ++t) {
    const std::uint32_t j = haarTerms_[t];
    x[t] = {w->r[j], w->g[j], w->b[j]};
  }
  return x;
}

core::EnvironmentMap LightingBasis::toCube(const std::vector<glm::dvec3>& c, int n) const {
  if (kind_ == Kind::kHaar) n = faceSize_;
  core::EnvironmentMap m;
  m.kind = core::EnvironmentMap::Kind::kCube;
  std::vector<double> y(count_);
  const std::size_t n2 = std::size_t(n) * std::size_t(n);
  for (int f = 0; f < 6; ++f) {
    m.faces[f] = core::ImageRgb(n, n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        glm::dvec3 v(0.0);
        if (kind_ == Kind::kSh) {
          evaluate(core::cubeTexelDirection(core::CubeFace(f), n, i, j), y.data());
          for (std::size_t t = 0; t < count_; ++t) v += y[t] * c[t];
        } else {
          const std::size_t k = std::size_t(j) * std::size_t(n) + std::size_t(i);
          for (std::size_t t = 0; t < count_; ++t)
            if (haarTerms_[t] / n2 == std::size_t(f)) v += haarTexels_[t * n2 + k] * c[t];
        }
        m.faces[f].set(i, j, glm::vec3(v));
      }
  }
  return m;
}

core::ImageRgb LightingBasis::toEquirect(const std::vector<glm::dvec3>& c, int width) const {
  const int height = std::max(1, width / 2);
  core::ImageRgb img(width, height);
  std::vector<double> y(count_);
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) {
      evaluate(core::equirectTexelDirection(core::EquirectMapping::kThreeJs, width, height, i, j),
               y.data());
      glm::dvec3 v(0.0);
      for (std::size_t t = 0; t < count_; ++t) v += y[t] * c[t];
      img.set(i, j, glm::vec3(v));
    }
  return img;
}

}  // namespace penumbra::bake
