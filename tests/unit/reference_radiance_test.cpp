// bake::ReferenceRadiance (the editor's ground truth) against answers that share nothing with it:
// an unoccluded vertex under constant light (∫cos⁺/π = 1), one bright texel (L·Δω·cos/π), and a
// vertex under a square occluder — against the closed-form view factor of a parallel rectangle
// and against the same texel sum with the square intersected analytically (no Embree).
#include "test_meshes.h"

#include <penumbra/bake/ray_scene.h>
#include <penumbra/bake/reference_radiance.h>
#include <penumbra/core/environment.h>
#include <penumbra/core/job_system.h>

#include <gtest/gtest.h>

#include <glm/ext/scalar_constants.hpp>

#include <cmath>

namespace penumbra::bake {
namespace {

core::EnvironmentMap constantCube(int n, float value) {
  core::EnvironmentMap m;
  m.kind = core::EnvironmentMap::Kind::kCube;
  for (auto& f : m.faces) {
    f = core::ImageRgb(n, n);
    std::fill(f.rgb.begin(), f.rgb.end(), value);
  }
  return m;
}

WorldMesh toWorldMesh(const MeshObject& m) {
  auto w = toWorld(m);
  EXPECT_TRUE(bool(w)) << w.status().message();
  return *w;
}

// A tiny upward-facing triangle at the origin (its three vertices are the receivers).
WorldMesh receiver() {
  WorldMesh w;
  w.positions = {{-1e-3f, 0, -1e-3f}, {1e-3f, 0, -1e-3f}, {0, 0, 1e-3f}};
  w.normals = {{0, 1, 0}, {0, 1, 0}, {0, 1, 0}};
  w.indices = {0, 2, 1};
  return w;
}

// An opaque square of half side a at height h above the origin, facing down.
WorldMesh occluder(float a, float h) {
  WorldMesh w;
  w.positions = {{-a, h, -a}, {a, h, -a}, {a, h, a}, {-a, h, a}};
  w.normals = {{0, -1, 0}, {0, -1, 0}, {0, -1, 0}, {0, -1, 0}};
  w.indices = {0, 1, 2, 0, 2, 3};
  return w;
}

TEST(ReferenceRadiance, UnoccludedSphereUnderConstantLightIsOne) {
  std::vector<WorldMesh> meshes = {toWorldMesh(test::icosphere(2, 1.0f, false, "ball"))};
  auto ref = ReferenceRadiance::create(meshes, constantCube(16, 1.0f));
  ASSERT_TRUE(bool(ref)) << ref.status().message();
  while (ref->runPass(500)) {
  }
  ASSERT_TRUE(ref->done());
  double worst = 0;
  for (const glm::vec3& e : ref->estimate(0)) worst = std::max(worst, std::abs(double(e.x) - 1.0));
  // Midpoint rule over 6·16² texels with exact solid angles: the cosine's curvature alone.
  EXPECT_LT(worst, 4e-3);
}

TEST(ReferenceRadiance, OneBrightTexelGivesItsCosineTimesSolidAngleOverPi) {
  const int n = 8;
  core::EnvironmentMap cube = constantCube(n, 0.0f);
  const int i = 5, j = 2;  // on +Y, the receiver's hemisphere
  cube.faces[2].set(i, j, glm::vec3(100.0f, 50.0f, 25.0f));
  std::vector<WorldMesh> meshes = {receiver()};
  auto ref = ReferenceRadiance::create(meshes, cube);
  ASSERT_TRUE(bool(ref));
  ASSERT_TRUE(ref->runPass(ref->texelCount()));
  const glm::dvec3 d = core::cubeTexelDirection(core::CubeFace::kPosY, n, i, j);
  const double expected = 100.0 * core::cubeTexelSolidAngle(n, i, j) * d.y / glm::pi<double>();
  for (const glm::vec3& e : ref->estimate(0)) {
    EXPECT_NEAR(e.x, expected, 1e-5 * expected);
    EXPECT_NEAR(e.y, expected / 2, 1e-5 * expected);
  }
}

// View factor from a point to a parallel rectangle x ∈ [0, a], z ∈ [0, b] at height c, the point
// under its corner (Howell's catalogue, configuration B-3).
double cornerViewFactor(double a, double b, double c) {
  const double x = a / c, y = b / c;
  return (x / std::sqrt(1 + x * x) * std::atan(y / std::sqrt(1 + x * x)) +
          y / std::sqrt(1 + y * y) * std::atan(x / std::sqrt(1 + y * y))) /
         (2 * glm::pi<double>());
}

TEST(ReferenceRadiance, SquareOccluderMatchesItsViewFactorAndAnAnalyticTexelSum) {
  const int n = 32;
  const float a = 0.5f, h = 0.4f;
  std::vector<WorldMesh> meshes = {receiver(), occluder(a, h)};
  auto ref = ReferenceRadiance::create(meshes, constantCube(n, 1.0f));
  ASSERT_TRUE(bool(ref));
  while (ref->runPass(1000)) {
  }
  const double got = ref->estimate(0)[0].x;
  // The same texel sum with the square intersected in closed form.
  double sum = 0;
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const glm::dvec3 d = core::cubeTexelDirection(core::CubeFace(f), n, i, j);
        if (d.y <= 0) continue;
        const glm::dvec3 p(-1e-3, 0, -1e-3);  // the vertex estimated above
        const double t = (h - p.y) / d.y;
        const double x = p.x + t * d.x, z = p.z + t * d.z;
        if (std::abs(x) <= a && std::abs(z) <= a) continue;
        sum += core::cubeTexelSolidAngle(n, i, j) * d.y / glm::pi<double>();
      }
  EXPECT_NEAR(got, sum, 1e-6);
  // Visible fraction 1 − F of the whole square (four corner rectangles), within what 6·32²
  // texels resolve of the square's edge.
  const double visible = 1.0 - 4 * cornerViewFactor(a, a, h);
  EXPECT_NEAR(got, visible, 0.01) << "view factor " << 1 - visible;
  EXPECT_LT(got, 0.6);  // the square really shadows
}

TEST(ReferenceRadiance, PassesAreUnbiasedAndTheEndIsTheSameAtAnyThreadCount) {
  std::vector<WorldMesh> meshes = {toWorldMesh(test::plane(12, 1.0f, 0.0f, 1.0f, "floor")),
                                   toWorldMesh(test::icosphere(1, 0.3f, false, "ball"))};
  for (glm::vec3& p : meshes[1].positions) p.z += 0.5f;  // above the floor (+Z is its normal)
  core::EnvironmentMap cube = constantCube(16, 1.0f);
  cube.faces[4].set(3, 7, glm::vec3(500.0f));  // a sun on +Z
  auto serial = ReferenceRadiance::create(meshes, cube);
  auto pooled = ReferenceRadiance::create(meshes, cube);
  ASSERT_TRUE(serial && pooled);
  ASSERT_TRUE(serial->runPass(serial->texelCount(), &core::serialJobSystem()));
  std::size_t passes = 0;
  while (pooled->runPass(97, &core::defaultJobSystem())) ++passes;
  EXPECT_GT(passes, 10u);
  for (std::size_t m = 0; m < 2; ++m) {
    const auto a = serial->estimate(m), b = pooled->estimate(m);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t v = 0; v < a.size(); ++v) ASSERT_EQ(a[v], b[v]) << "mesh " << m << " v " << v;
  }
  // Restart under other light: the sums start over.
  ASSERT_TRUE(bool(pooled->restart(constantCube(16, 2.0f))));
  EXPECT_EQ(pooled->texelsDone(), 0u);
  while (pooled->runPass(4096)) {
  }
  const auto top = pooled->estimate(1);
  double worst = 0;
  for (std::size_t v = 0; v < top.size(); ++v)
    if (meshes[1].normals[v].z > 0.99f) worst = std::max(worst, std::abs(top[v].x - 2.0));
  EXPECT_LT(worst, 1e-2);  // the ball's top sees the whole sky, twice as bright
}

TEST(ReferenceRadiance, RefusesWhatIsNotACubeOrNotFinite) {
  core::EnvironmentMap equirect;
  equirect.equirect = core::ImageRgb(8, 4);
  EXPECT_FALSE(ReferenceRadiance::create({receiver()}, equirect));
  core::EnvironmentMap cube = constantCube(4, 1.0f);
  cube.faces[1].set(0, 0, glm::vec3(NAN));
  EXPECT_FALSE(ReferenceRadiance::create({receiver()}, cube));
}

}  // namespace
}  // namespace penumbra::bake
