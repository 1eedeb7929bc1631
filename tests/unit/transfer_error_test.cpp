// runtime::estimateShTransferError against an independent answer: a convex object (no occlusion)
// whose transfer is the clamped cosine projected by dense quadrature, lit by a sharp lobe; the
// true error of each drawn order is the drawn exit radiance against ∫ L max(n·ω, 0)/π dω of the
// lobe itself, by the same quadrature. The truncation part must be exact, the total within a
// factor of the truth.
#include <penumbra/core/sh.h>
#include <penumbra/runtime/transfer_error.h>

#include <gtest/gtest.h>

#include <glm/ext/scalar_constants.hpp>
#include <glm/geometric.hpp>

#include <cmath>
#include <vector>

namespace penumbra::runtime {
namespace {

constexpr int kOrder = 6;  // baked
constexpr int kLighting = 8;

struct Quadrature {
  std::vector<glm::dvec3> dirs;
  std::vector<double> weights;
};

// Midpoint rule in (cos θ, φ): equal-area cells, 256 × 512.
Quadrature sphere() {
  Quadrature q;
  const int nu = 256, nphi = 512;
  for (int a = 0; a < nu; ++a)
    for (int b = 0; b < nphi; ++b) {
      const double u = -1 + 2 * (a + 0.5) / nu, phi = 2 * glm::pi<double>() * (b + 0.5) / nphi;
      const double s = std::sqrt(1 - u * u);
      q.dirs.push_back({s * std::cos(phi), u, s * std::sin(phi)});
      q.weights.push_back(4 * glm::pi<double>() / (double(nu) * nphi));
    }
  return q;
}

glm::dvec3 lobe(const glm::dvec3& w) {
  const glm::dvec3 sun = glm::normalize(glm::dvec3(0.3, 0.8, 0.5));
  return glm::dvec3(4.0, 3.0, 2.0) * std::exp(30.0 * (glm::dot(w, sun) - 1.0)) +
         glm::dvec3(0.1, 0.15, 0.3);
}

TEST(TransferError, TracksTheTrueErrorOfAConvexObjectUnderASharpLobe) {
  const Quadrature q = sphere();
  std::vector<double> y(core::shCount(kLighting));
  // Lighting coefficients, order 8.
  std::vector<glm::dvec3> f(core::shCount(kLighting), glm::dvec3(0.0));
  for (std::size_t s = 0; s < q.dirs.size(); ++s) {
    core::shEvaluate(kLighting, q.dirs[s], y.data());
    const glm::dvec3 l = lobe(q.dirs[s]) * q.weights[s];
    for (std::size_t k = 0; k < y.size(); ++k) f[k] += l * y[k];
  }
  // Vertices with normals spread over the sphere; transfer = projected clamped cosine / π.
  PrtObject o;
  o.order = kOrder;
  o.channels = 1;
  std::vector<glm::dvec3> truth;
  for (int v = 0; v < 40; ++v) {
    const double u = -1 + 2 * (v + 0.5) / 40, phi = 2.4 * v;
    const glm::dvec3 n(std::sqrt(1 - u * u) * std::cos(phi), u,
                       std::sqrt(1 - u * u) * std::sin(phi));
    o.positions.push_back(glm::vec3(n));
    o.normals.push_back(glm::vec3(n));
    std::vector<double> t(core::shCount(kOrder), 0.0);
    glm::dvec3 b(0.0);
    for (std::size_t s = 0; s < q.dirs.size(); ++s) {
      const double c = std::max(0.0, glm::dot(n, q.dirs[s])) / glm::pi<double>() * q.weights[s];
      if (c == 0) continue;
      core::shEvaluate(kOrder, q.dirs[s], y.data());
      for (std::size_t k = 0; k < t.size(); ++k) t[k] += c * y[k];
      b += lobe(q.dirs[s]) * c;
    }
    for (double tk : t) o.transfer.push_back(float(tk));
    truth.push_back(b);
  }
  std::vector<glm::vec3> full(f.begin(), f.end());
  for (int n = 1; n <= kOrder; ++n) {
    const std::vector<glm::vec3> drawn(full.begin(), full.begin() + core::shCount(n));
    const ShTransferError e = estimateShTransferError(o, drawn, full);
    // Independently: the drawn radiance against the baked order's, and against the truth.
    double d2 = 0, n2 = 0, t2 = 0, r2 = 0;
    for (std::size_t v = 0; v < o.vertexCount(); ++v)
      for (int c = 0; c < 3; ++c) {
        double bd = 0, bn = 0;
        for (int k = 0; k < core::shCount(kOrder); ++k) {
          const double tk = o.transfer[std::size_t(v) * core::shCount(kOrder) + std::size_t(k)];
          if (k < core::shCount(n)) bd += double(drawn[std::size_t(k)][c]) * tk;
          bn += double(full[std::size_t(k)][c]) * tk;
        }
        d2 += (bd - bn) * (bd - bn);
        n2 += bn * bn;
        t2 += (bd - truth[v][c]) * (bd - truth[v][c]);
        r2 += truth[v][c] * truth[v][c];
      }
    EXPECT_NEAR(e.truncation, std::sqrt(d2 / n2), 1e-9 + 1e-6 * std::sqrt(d2 / n2))
        << "order " << n;
    const double trueError = std::sqrt(t2 / r2);
    EXPECT_GT(e.total, trueError / 2) << "order " << n;
    EXPECT_LT(e.total, trueError * 2) << "order " << n;
    EXPECT_GT(e.tail, 0.0);
    std::printf("order %d: estimate %.4f (truncation %.4f, tail %.4f), true %.4f\n", n, e.total,
                e.truncation, e.tail, trueError);
  }
}

TEST(TransferError, ZeroTransferAndZeroDifference) {
  PrtObject o;
  o.order = 2;
  o.channels = 3;
  o.positions = {glm::vec3(0)};
  o.normals = {glm::vec3(0, 1, 0)};
  o.transfer.assign(12, 0.0f);
  const std::vector<glm::vec3> l(4, glm::vec3(1));
  EXPECT_EQ(estimateShTransferError(o, l, l).total, 0.0);
  const float a[3] = {1, 2, 3}, b[3] = {1, 2, 3}, z[3] = {0, 0, 0};
  EXPECT_EQ(relativeL2Difference(a, b, 3), 0.0);
  EXPECT_EQ(relativeL2Difference(a, z, 3), 1.0);
  EXPECT_EQ(relativeL2Difference(z, z, 3), 0.0);
}

}  // namespace
}  // namespace penumbra::runtime
