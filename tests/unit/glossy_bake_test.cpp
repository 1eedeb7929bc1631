// Glossy transfer matrices (bake/transfer/glossy_bake.h): the analytic unshadowed matrix against
// quadrature in each normal's own frame (no SH rotation involved), a convex sphere's baked matrices
// against it, shadowed matrices against Monte Carlo with analytic visibility, the interreflected
// first bounce against nested quadrature with the analytic point-to-rectangle form factor,
// thread-count determinism and bad settings.
#include <penumbra/bake/glossy_bake.h>
#include <penumbra/core/sh.h>

#include "quadrature.h"
#include "test_meshes.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

namespace penumbra::bake {
namespace {

constexpr double kPi = 3.14159265358979323846;

// ∫_{n·s>0} Y_i Y_j ds by Gauss–Legendre in cos θ about n × 64 steps in φ (exact for these
// polynomials), in long double.
std::vector<long double> hemisphereReference(int order, const glm::dvec3& n) {
  const int n2 = order * order;
  std::vector<long double> gx, gw;
  penumbra::test::gaussLegendre(24, &gx, &gw);
  const glm::dvec3 helper = std::fabs(n.z) < 0.9 ? glm::dvec3(0, 0, 1) : glm::dvec3(1, 0, 0);
  const glm::dvec3 t = glm::normalize(glm::cross(helper, n)), b = glm::cross(n, t);
  std::vector<long double> m(std::size_t(n2 * n2), 0.0L);
  std::vector<double> y(static_cast<std::size_t>(n2));
  constexpr int kPhi = 64;
  for (std::size_t a = 0; a < gx.size(); ++a) {
    const long double c = (gx[a] + 1) / 2, st = std::sqrt(1 - c * c);
    for (int p = 0; p < kPhi; ++p) {
      const long double phi = 2 * kPi * (p + 0.5L) / kPhi;
      const glm::dvec3 w =
          double(st * std::cos(phi)) * t + double(st * std::sin(phi)) * b + double(c) * n;
      core::shEvaluate(order, glm::normalize(w), y.data());
      const long double dw = gw[a] / 2 * 2 * kPi / kPhi;
      for (int i = 0; i < n2; ++i)
        for (int j = 0; j < n2; ++j) m[std::size_t(i * n2 + j)] += dw * y[i] * y[j];
    }
  }
  return m;
}

TEST(GlossyBake, HemisphereMatrixMatchesQuadratureInTheNormalsFrame) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  for (int order = 2; order <= kMaxGlossyOrder; ++order)
    for (int k = 0; k < 4; ++k) {
      const glm::dvec3 n =
          k == 0 ? glm::dvec3(0, 0, -1) : glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
      const std::vector<double> m = hemisphereTransferMatrix(order, n);
      const std::vector<long double> ref = hemisphereReference(order, n);
      for (std::size_t e = 0; e < m.size(); ++e)
        ASSERT_NEAR(m[e], double(ref[e]), 1e-12) << "order " << order << ", entry " << e;
    }
}

TEST(GlossyBake, UnshadowedConvexSphereIsTheHemisphereAtEveryNormal) {
  MeshObject ball = test::icosphere(2, 1.0f, false, "ball");
  ball.worldFromObject = glm::translate(glm::dmat4(1.0), glm::dvec3(3, -1, 2)) *
                         glm::rotate(glm::dmat4(1.0), 0.7, glm::dvec3(1, 2, 3)) *
                         glm::scale(glm::dmat4(1.0), glm::dvec3(2.0));
  GlossySettings s;
  s.order = 5;
  s.mode = PrtMode::kUnshadowed;
  auto r = bakeGlossy({ball}, s);
  ASSERT_TRUE(r) << r.status().message();
  ASSERT_EQ(r->channels, 1);
  const std::size_t n2 = 25;
  const glm::dmat3 rot(glm::rotate(glm::dmat4(1.0), 0.7, glm::dvec3(1, 2, 3)));
  for (std::size_t v = 0; v < ball.positions.size(); v += 7) {
    const glm::dvec3 n = glm::normalize(rot * glm::dvec3(ball.normals[v]));
    const std::vector<long double> ref = hemisphereReference(5, n);
    for (std::size_t e = 0; e < n2 * n2; ++e)
      ASSERT_NEAR(r->objects[0].matrices[v * n2 * n2 + e], double(ref[e]), 2e-6)
          << "vertex " << v << ", entry " << e;
  }
}

// The ground z = 0 (±2, normal +z) under a square occluder at z = 0.6 (±0.5, facing down).
std::vector<MeshObject> groundAndOccluder(int occluderGrid) {
  MeshObject ground = test::plane(8, 2.0f, 0.0f, 1.0f, "ground");
  ground.albedo = glm::vec3(0.5f);
  MeshObject roof = test::plane(occluderGrid, 0.5f, 0.6f, -1.0f, "roof");
  roof.albedo = glm::vec3(0.8f);
  // plane() winds counter-clockwise seen from +z: flip so the facing side is the underside.
  for (std::size_t f = 0; f < roof.indices.size(); f += 3)
    std::swap(roof.indices[f + 1], roof.indices[f + 2]);
  return {ground, roof};
}

bool hitsRoof(const glm::dvec3& o, const glm::dvec3& d) {
  if (d.z <= 0) return false;
  const double t = (0.6 - o.z) / d.z;
  const glm::dvec3 p = o + t * d;
  return std::fabs(p.x) <= 0.5 && std::fabs(p.y) <= 0.5;
}

// Ground vertices under, at the edge of and beside the occluder.
const std::size_t kProbe[] = {40, 41, 42, 49, 50, 31};

TEST(GlossyBake, ShadowedMatchesMonteCarloWithAnalyticVisibility) {
  const std::vector<MeshObject> scene = groundAndOccluder(1);
  GlossySettings s;
  s.order = 4;
  s.rays = 8192;
  s.bakeObjects = {1, 0};
  auto r = bakeGlossy(scene, s);
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_TRUE(r->objects[1].matrices.empty());
  const int n2 = 16;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> y(static_cast<std::size_t>(n2));
  for (std::size_t v : kProbe) {
    const glm::dvec3 o(scene[0].positions[v]);
    std::vector<double> ref(std::size_t(n2 * n2), 0.0);
    constexpr int kSamples = 400000;
    for (int k = 0; k < kSamples; ++k) {  // uniform on the upper hemisphere
      const double z = u(rng), phi = 2 * kPi * u(rng), st = std::sqrt(1 - z * z);
      const glm::dvec3 d(st * std::cos(phi), st * std::sin(phi), z);
      if (hitsRoof(o, d)) continue;
      core::shEvaluate(4, d, y.data());
      for (int i = 0; i < n2; ++i)
        for (int j = 0; j < n2; ++j) ref[std::size_t(i * n2 + j)] += y[i] * y[j];
    }
    double diff = 0, norm = 0, fromUnshadowed = 0;
    const std::vector<double> open = hemisphereTransferMatrix(4, {0, 0, 1});
    for (int e = 0; e < n2 * n2; ++e) {
      const double m = r->objects[0].matrices[v * n2 * n2 + std::size_t(e)];
      const double rv = ref[std::size_t(e)] * 2 * kPi / kSamples;
      diff += (m - rv) * (m - rv);
      norm += rv * rv;
      fromUnshadowed += (open[std::size_t(e)] - rv) * (open[std::size_t(e)] - rv);
    }
    EXPECT_LT(std::sqrt(diff / norm), 0.012) << "vertex " << v;
    if (v != 31) {
      EXPECT_GT(std::sqrt(fromUnshadowed / norm), 0.05) << "vertex " << v << " is shadowed";
    }
  }
}

// Point-to-parallel-rectangle form factor, one corner of the rectangle below the point at height
// h, sides a and b (Howell's catalogue, C-11).
double cornerFormFactor(double a, double b, double h) {
  const double x = a / h, yv = b / h;
  return (x / std::sqrt(1 + x * x) * std::atan(yv / std::sqrt(1 + x * x)) +
          yv / std::sqrt(1 + yv * yv) * std::atan(x / std::sqrt(1 + yv * yv))) /
         (2 * kPi);
}

TEST(GlossyBake, InterreflectedFirstBounceMatchesNestedQuadrature) {
  const std::vector<MeshObject> scene = groundAndOccluder(16);
  GlossySettings s;
  s.order = 3;
  s.rays = 8192;
  s.bakeObjects = {1, 0};
  auto shadowed = bakeGlossy(scene, s);
  s.mode = PrtMode::kInterreflected;
  s.bounces = 1;
  auto bounced = bakeGlossy(scene, s);
  ASSERT_TRUE(shadowed && bounced);
  ASSERT_EQ(bounced->channels, 1);
  const int n2 = 9;
  const double y0 = 0.5 / std::sqrt(kPi), rho = 0.8;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> y(static_cast<std::size_t>(n2));
  for (std::size_t v : {std::size_t(40), std::size_t(41), std::size_t(50)}) {
    const glm::dvec3 o(scene[0].positions[v]);
    // Column j = 0 of the bounce part: Y_0·∫ H Y_i(s)·(1 − V(s))·(ρ/π)·E(hit) ds, E(hit) the
    // roof underside's sky irradiance per unit radiance, π·(1 − F_ground).
    std::vector<double> ref(static_cast<std::size_t>(n2), 0.0);
    constexpr int kSamples = 400000;
    for (int k = 0; k < kSamples; ++k) {
      const double z = u(rng), phi = 2 * kPi * u(rng), st = std::sqrt(1 - z * z);
      const glm::dvec3 d(st * std::cos(phi), st * std::sin(phi), z);
      if (!hitsRoof(o, d)) continue;
      const glm::dvec3 p = o + (0.6 - o.z) / d.z * d;
      const double f =
          cornerFormFactor(2 - p.x, 2 - p.y, 0.6) + cornerFormFactor(2 + p.x, 2 - p.y, 0.6) +
          cornerFormFactor(2 - p.x, 2 + p.y, 0.6) + cornerFormFactor(2 + p.x, 2 + p.y, 0.6);
      const double exit = y0 * rho / kPi * kPi * (1 - f);
      core::shEvaluate(3, d, y.data());
      for (int i = 0; i < n2; ++i) ref[std::size_t(i)] += y[i] * exit;
    }
    for (int i = 0; i < n2; ++i) {
      const std::size_t e = v * n2 * n2 + std::size_t(i * n2);
      const double bake =
          double(bounced->objects[0].matrices[e]) - shadowed->objects[0].matrices[e];
      const double want = ref[std::size_t(i)] * 2 * kPi / kSamples;
      EXPECT_NEAR(bake, want, 0.03 * std::fabs(ref[0] * 2 * kPi / kSamples) + 2e-4)
          << "vertex " << v << ", row " << i;
    }
    EXPECT_GT(ref[0], 0.0);
  }
}

TEST(GlossyBake, ByteIdenticalAtAnyThreadCount) {
  const std::vector<MeshObject> scene = groundAndOccluder(4);
  GlossySettings s;
  s.order = 3;
  s.rays = 128;
  s.mode = PrtMode::kInterreflected;
  s.bounces = 2;
  std::vector<std::vector<float>> runs;
  for (int threads : {1, 2, 8}) {
    s.threads = threads;
    auto r = bakeGlossy(scene, s);
    ASSERT_TRUE(r) << r.status().message();
    std::vector<float> all;
    for (const GlossyObjectTransfer& o : r->objects)
      all.insert(all.end(), o.matrices.begin(), o.matrices.end());
    runs.push_back(std::move(all));
  }
  ASSERT_FALSE(runs[0].empty());
  for (std::size_t k = 1; k < runs.size(); ++k) {
    ASSERT_EQ(runs[k].size(), runs[0].size());
    EXPECT_EQ(std::memcmp(runs[k].data(), runs[0].data(), runs[0].size() * sizeof(float)), 0);
  }
}

TEST(GlossyBake, BadSettingsAreUsageErrors) {
  const std::vector<MeshObject> scene = groundAndOccluder(1);
  GlossySettings s;
  s.order = 7;
  auto r = bakeGlossy(scene, s);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().errorClass(), core::ErrorClass::kUsage);
  EXPECT_NE(r.status().message().find("order 7"), std::string::npos);
  s.order = 3;
  s.rays = 0;
  EXPECT_FALSE(bakeGlossy(scene, s));
  s.rays = 16;
  s.mode = PrtMode::kInterreflected;
  s.bounces = 0;
  EXPECT_FALSE(bakeGlossy(scene, s));
  PrtResult wrong;
  wrong.order = 2;
  s.bounces = 1;
  s.diffuse = &wrong;
  auto w = bakeGlossy(scene, s);
  ASSERT_FALSE(w);
  EXPECT_EQ(w.status().errorClass(), core::ErrorClass::kInvalidInput);
}

}  // namespace
}  // namespace penumbra::bake
