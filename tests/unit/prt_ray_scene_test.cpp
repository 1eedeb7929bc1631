// RayScene, the Wächter–Binder origin offset and the direction sets of bake/transfer.
#include <penumbra/bake/ray_scene.h>
#include <penumbra/bake/sample_directions.h>
#include <penumbra/core/sh.h>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include <cmath>
#include <limits>
#include <random>

namespace penumbra::bake {
namespace {

// Independent reference for the integer-ULP step: std::nextafter, one ULP at a time.
float stepUlps(float x, int ulps) {
  const float toward =
      ulps >= 0 ? std::numeric_limits<float>::infinity() : -std::numeric_limits<float>::infinity();
  for (int k = 0; k < std::abs(ulps); ++k) x = std::nextafter(x, toward);
  return x;
}

TEST(PrtRayOffset, MatchesNextafterStepsAndScalesWithMagnitude) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> mag(-3.0f, 4.0f);
  std::normal_distribution<float> g;
  for (int trial = 0; trial < 2000; ++trial) {
    glm::vec3 p;
    for (int c = 0; c < 3; ++c) p[c] = (rng() & 1 ? 1.0f : -1.0f) * std::pow(10.0f, mag(rng));
    const glm::vec3 n = glm::normalize(glm::vec3(g(rng), g(rng), g(rng)));
    const glm::vec3 o = offsetRayOrigin(p, n);
    for (int c = 0; c < 3; ++c) {
      if (std::fabs(p[c]) < 1.0f / 32.0f) {
        EXPECT_FLOAT_EQ(o[c], p[c] + n[c] / 65536.0f);
      } else {
        // Along +n means away from zero when p and n agree in sign, toward zero otherwise.
        const int ulps = static_cast<int>(256.0f * n[c]);
        const int signedSteps = (p[c] < 0.0f) == (n[c] < 0.0f) ? std::abs(ulps) : -std::abs(ulps);
        const float ref = stepUlps(std::fabs(p[c]), signedSteps) * (p[c] < 0.0f ? -1.0f : 1.0f);
        EXPECT_EQ(o[c], ref) << "p=" << p[c] << " n=" << n[c];
      }
    }
    // Always on the normal's side of p.
    EXPECT_GT(glm::dot(glm::dvec3(o) - glm::dvec3(p), glm::dvec3(n)), 0.0);
  }
  // Scale awareness: at 1000 the step is 256 ULPs of 1000 (6.1e-5 each), near 1 it is 256·1.19e-7.
  EXPECT_NEAR(offsetRayOrigin({1000, 0, 0}, {1, 0, 0}).x - 1000.0f, 256 * 6.103515625e-5, 1e-9);
  EXPECT_NEAR(offsetRayOrigin({1, 0, 0}, {1, 0, 0}).x - 1.0f, 256 * 1.1920929e-7, 1e-12);
}

TEST(PrtDirections, FibonacciSetIntegratesLowBandsAndIsUnit) {
  const int kCount = 1024;
  const auto dirs = sphericalFibonacci(kCount);
  ASSERT_EQ(dirs.size(), std::size_t(kCount));
  // Equal-area QMC rule: Σ Y_i(ω_k)·4π/R ≈ ∫ Y_i = 0 for i > 0, and 4π·Y_00 for i = 0.
  std::vector<double> y(16), sum(16, 0.0);
  for (const auto& d : dirs) {
    EXPECT_NEAR(glm::length(d), 1.0, 1e-14);
    core::shEvaluate(4, d, y.data());
    for (int i = 0; i < 16; ++i) sum[i] += y[i] * 4.0 * M_PI / kCount;
  }
  EXPECT_NEAR(sum[0], 4.0 * M_PI * 0.28209479177387814, 1e-12);
  for (int i = 1; i < 16; ++i) EXPECT_NEAR(sum[i], 0.0, 5e-3) << "i=" << i;
}

TEST(PrtDirections, VertexRotationsAreProperUniformAndKeyed) {
  glm::dvec3 mean(0.0);
  const int kKeys = 20000;
  for (int v = 0; v < kKeys; ++v) {
    const glm::dmat3 r = vertexRotation(42, 3, static_cast<std::uint32_t>(v));
    const glm::dmat3 e = glm::transpose(r) * r;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) ASSERT_NEAR(e[a][b], a == b ? 1.0 : 0.0, 1e-12);
    ASSERT_NEAR(glm::determinant(r), 1.0, 1e-12);
    mean += r * glm::dvec3(0, 0, 1);
  }
  // A uniform rotation carries +Z to a uniform direction: mean 0, standard error 1/√(3N).
  EXPECT_LT(glm::length(mean / double(kKeys)), 4.0 * std::sqrt(3.0 / (3.0 * kKeys)));
  const glm::dmat3 a = vertexRotation(42, 3, 5), b = vertexRotation(42, 3, 5);
  const glm::dmat3 c = vertexRotation(42, 5, 3), d = vertexRotation(43, 3, 5);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_NE(a, d);
}

WorldMesh singleTriangle() {
  WorldMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  m.indices = {0, 1, 2};
  return m;
}

TEST(PrtRayScene, IntersectReportsObjectPrimitiveAndBarycentrics) {
  WorldMesh far = singleTriangle();
  for (auto& p : far.positions) p.z = 5.0f;
  auto scene = RayScene::build({singleTriangle(), far});
  ASSERT_TRUE(scene) << scene.status().message();
  const RayHit h = scene->intersect({0.25f, 0.5f, -1.0f}, {0, 0, 1});
  ASSERT_TRUE(h.hit());
  EXPECT_EQ(h.object, 0u);
  EXPECT_EQ(h.primitive, 0u);
  // hit = (1−u−v)·p0 + u·p1 + v·p2 with p1 = +X, p2 = +Y: u = x, v = y.
  EXPECT_NEAR(h.u, 0.25f, 1e-6);
  EXPECT_NEAR(h.v, 0.5f, 1e-6);
  EXPECT_NEAR(h.t, 1.0f, 1e-6);
  const RayHit h2 = scene->intersect({0.25f, 0.5f, 1.0f}, {0, 0, 1});
  ASSERT_TRUE(h2.hit());
  EXPECT_EQ(h2.object, 1u);
  EXPECT_NEAR(h2.t, 4.0f, 1e-5);
  EXPECT_FALSE(scene->intersect({0.8f, 0.8f, -1.0f}, {0, 0, 1}).hit());
  EXPECT_TRUE(scene->occluded({0.1f, 0.1f, -1.0f}, {0, 0, 1}));
  EXPECT_FALSE(scene->occluded({0.1f, 0.1f, -1.0f}, {0, 0, 1}, 0.5f));
  EXPECT_FALSE(scene->occluded({0.1f, 0.1f, -1.0f}, {0, 0, -1}));
}

TEST(PrtRayScene, StreamAndSingleQueriesAgree) {
  // Small triangles scattered around one origin, rays in many directions.
  WorldMesh m;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-2.0f, 2.0f);
  std::uniform_real_distribution<float> small(-0.4f, 0.4f);
  for (int t = 0; t < 60; ++t) {
    const glm::vec3 centre(u(rng), u(rng), u(rng));
    for (int k = 0; k < 3; ++k) {
      m.positions.push_back(centre + glm::vec3(small(rng), small(rng), small(rng)));
      m.normals.push_back({0, 0, 1});
      m.indices.push_back(static_cast<std::uint32_t>(m.indices.size()));
    }
  }
  auto scene = RayScene::build({m});
  ASSERT_TRUE(scene);
  std::vector<glm::vec3> dirs;
  for (const auto& d : sphericalFibonacci(777)) dirs.emplace_back(d);
  const glm::vec3 o(0.1f, -0.2f, 0.3f);
  std::vector<std::uint8_t> a(dirs.size()), b(dirs.size());
  scene->occludedBatch(o, dirs.data(), dirs.size(), a.data(), RayQuery::kSingle);
  scene->occludedBatch(o, dirs.data(), dirs.size(), b.data(), RayQuery::kStream);
  EXPECT_EQ(a, b);
  std::vector<RayHit> ha(dirs.size()), hb(dirs.size());
  scene->intersectBatch(o, dirs.data(), dirs.size(), ha.data(), RayQuery::kSingle);
  scene->intersectBatch(o, dirs.data(), dirs.size(), hb.data(), RayQuery::kStream);
  int hits = 0;
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    EXPECT_EQ(ha[k].hit(), a[k] != 0);
    EXPECT_EQ(ha[k].primitive, hb[k].primitive);
    EXPECT_FLOAT_EQ(ha[k].t, hb[k].t);
    hits += ha[k].hit();
  }
  EXPECT_GT(hits, 50);
  EXPECT_LT(hits, int(dirs.size()) - 50);
}

TEST(PrtRayScene, ToWorldRejectsNonFiniteAndBadIndices) {
  MeshObject o;
  o.name = "wedge";
  o.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  o.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 0}};
  o.indices = {0, 1, 2};
  auto ok = toWorld(o);
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->normals[2], glm::vec3(0.0f));  // zero normal stays zero: the bake skips it
  o.positions[1].y = std::numeric_limits<float>::quiet_NaN();
  auto bad = toWorld(o);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.status().errorClass(), core::ErrorClass::kInvalidInput);
  EXPECT_NE(bad.status().message().find("'wedge'"), std::string::npos);
  EXPECT_NE(bad.status().message().find("vertex 1"), std::string::npos);
  o.positions[1].y = 0;
  o.indices[2] = 3;
  EXPECT_FALSE(toWorld(o));
  o.indices[2] = 2;
  o.worldFromObject[3][0] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(toWorld(o));
}

}  // namespace
}  // namespace penumbra::bake
