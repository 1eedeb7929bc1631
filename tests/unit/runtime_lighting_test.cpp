// runtime::Lighting: validation in build(), and the rotation into an object's frame checked by
// evaluation: a delta light at d has coefficients Y_i(d), so after carrying it by R they must be
// Y_i(R·d) — the basis evaluated at a rotated direction, not the rotation code run backwards.
#include <penumbra/core/sh.h>
#include <penumbra/runtime/lighting.h>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <limits>

namespace {

using namespace penumbra;

std::vector<glm::dvec3> deltaLight(int order, const glm::dvec3& d, const glm::dvec3& rgb) {
  std::vector<double> y(std::size_t(core::shCount(order)));
  core::shEvaluate(order, d, y.data());
  std::vector<glm::dvec3> out;
  for (double v : y) out.push_back(v * rgb);
  return out;
}

glm::dmat3 rotation(double angleRad, const glm::dvec3& axis) {
  return glm::dmat3(glm::rotate(glm::dmat4(1.0), angleRad, glm::normalize(axis)));
}

TEST(RuntimeLighting, BuildRejectsBadInput) {
  EXPECT_FALSE(runtime::Lighting::Builder().radiance(0, {}).build());
  EXPECT_FALSE(runtime::Lighting::Builder().radiance(9, std::vector<glm::dvec3>(81)).build());
  EXPECT_FALSE(runtime::Lighting::Builder().radiance(3, std::vector<glm::dvec3>(8)).build());
  std::vector<glm::dvec3> nan(9, glm::dvec3(0));
  nan[4].y = std::numeric_limits<double>::quiet_NaN();
  const auto bad = runtime::Lighting::Builder().radiance(3, nan).build();
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.status().message().find("non-finite"), std::string::npos);
  EXPECT_FALSE(runtime::Lighting::Builder()
                   .radiance(3, std::vector<glm::dvec3>(9))
                   .rotation(glm::dmat3(2.0))
                   .build());
  EXPECT_FALSE(
      runtime::Lighting::Builder()  // a mirror is orthogonal but not a rotation
          .radiance(3, std::vector<glm::dvec3>(9))
          .rotation(glm::dmat3(glm::dvec3(-1, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 1)))
          .build());
}

TEST(RuntimeLighting, RotationCarriesADeltaLight) {
  const int order = 6;
  const glm::dvec3 d = glm::normalize(glm::dvec3(0.3, 0.8, -0.5));
  const glm::dvec3 rgb(1.0, 0.5, 0.25);
  const glm::dmat3 env = rotation(0.7, {0.2, 1.0, 0.1});
  const auto lighting =
      runtime::Lighting::Builder().radiance(order, deltaLight(order, d, rgb)).rotation(env).build();
  ASSERT_TRUE(lighting) << lighting.status().message();
  const auto expectWorld = deltaLight(order, env * d, rgb);
  for (std::size_t i = 0; i < expectWorld.size(); ++i)
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(lighting->worldRadiance()[i][c], expectWorld[i][c], 1e-12) << i;

  // An object turned by Q sees the light at Qᵀ·(env·d) in its bake frame.
  const glm::dmat3 q = rotation(-1.1, {1.0, 0.3, -0.4});
  std::vector<glm::vec3> local;
  lighting->inObjectFrame(q, order, &local);
  const auto expectLocal = deltaLight(order, glm::transpose(q) * (env * d), rgb);
  ASSERT_EQ(local.size(), expectLocal.size());
  for (std::size_t i = 0; i < local.size(); ++i)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(local[i][c], expectLocal[i][c], 1e-5) << i;

  // Truncation and zero padding to the object's order.
  lighting->inObjectFrame(glm::dmat3(1.0), 3, &local);
  EXPECT_EQ(local.size(), 9u);
  lighting->inObjectFrame(glm::dmat3(1.0), 8, &local);
  ASSERT_EQ(local.size(), 64u);
  EXPECT_EQ(local[40], glm::vec3(0.0f));
}

}  // namespace
