// ShRotation against direct evaluation: the rotated coefficients must reproduce f(Rᵀω).
#include <penumbra/core/sh.h>
#include <penumbra/core/sh_rotation.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace pc = penumbra::core;

namespace {

glm::dvec3 randomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  glm::dvec3 d(g(rng), g(rng), g(rng));
  return d / std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
}

// Uniform random rotation from a random unit quaternion (written out, no glm helpers).
glm::dmat3 randomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  double w = g(rng), x = g(rng), y = g(rng), z = g(rng);
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  w /= n, x /= n, y /= n, z /= n;
  glm::dmat3 r;  // r[col][row]
  r[0][0] = 1 - 2 * (y * y + z * z), r[1][0] = 2 * (x * y - w * z), r[2][0] = 2 * (x * z + w * y);
  r[0][1] = 2 * (x * y + w * z), r[1][1] = 1 - 2 * (x * x + z * z), r[2][1] = 2 * (y * z - w * x);
  r[0][2] = 2 * (x * z - w * y), r[1][2] = 2 * (y * z + w * x), r[2][2] = 1 - 2 * (x * x + y * y);
  return r;
}

double reconstruct(int order, const std::vector<double>& c, const glm::dvec3& d) {
  std::vector<double> y(order * order);
  pc::shEvaluate(order, d, y.data());
  double s = 0;
  for (int i = 0; i < order * order; ++i) s += c[i] * y[i];
  return s;
}

}  // namespace

TEST(ShRotation, MatchesRotatedEvaluationToBand10) {
  const int order = 11, n = order * order;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const glm::dmat3 R = randomRotation(rng);
    std::vector<double> c(n), out(n);
    for (double& v : c) v = u(rng);
    pc::ShRotation rot(order, R);
    rot.apply(c.data(), out.data());
    for (int k = 0; k < 50; ++k) {
      const glm::dvec3 w = randomUnit(rng);
      const double want = reconstruct(order, c, glm::transpose(R) * w);
      worst = std::fmax(worst, std::fabs(reconstruct(order, out, w) - want));
    }
  }
  std::printf("[measured] rotated vs direct evaluation to l=10: %.3e\n", worst);
  EXPECT_LT(worst, 1e-11);
}

// A light at d projects to Y(d); after rotation it must be Y(R·d) exactly (meaning of
// sh_rotation.h).
TEST(ShRotation, CarriesALightAlongR) {
  const int order = 6, n = order * order;
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 10; ++trial) {
    const glm::dmat3 R = randomRotation(rng);
    const glm::dvec3 d = randomUnit(rng);
    std::vector<double> c(n), want(n);
    pc::shEvaluate(order, d, c.data());
    pc::shEvaluate(order, R * d, want.data());
    pc::ShRotation(order, R).apply(c.data(), c.data());  // in place
    for (int i = 0; i < n; ++i) EXPECT_NEAR(c[i], want[i], 1e-12) << i;
  }
}

TEST(ShRotation, QuarterTurnAboutZMovesXToY) {
  glm::dmat3 R(0.0);  // +x → +y, +y → −x
  R[0][1] = 1, R[1][0] = -1, R[2][2] = 1;
  std::vector<double> c(4), want(4);
  pc::shEvaluate(2, glm::dvec3(1, 0, 0), c.data());
  pc::ShRotation(2, R).apply(c.data(), c.data());
  EXPECT_NEAR(c[1], -std::sqrt(3 / (4 * M_PI)), 1e-15);  // Y_1,-1 = −√(3/4π)·y at +y
  EXPECT_NEAR(c[3], 0.0, 1e-15);
}

TEST(ShRotation, StrideAndFloat) {
  const int order = 5, n = order * order;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  const glm::dmat3 R = randomRotation(rng);
  pc::ShRotation rot(order, R);
  std::vector<double> rgb(3 * n), ref(n), one(n);
  for (double& v : rgb) v = u(rng);
  std::vector<float> rgbf(rgb.begin(), rgb.end());
  std::vector<double> rgbOut(3 * n);
  for (int ch = 0; ch < 3; ++ch) {
    rot.apply(rgb.data() + ch, rgbOut.data() + ch, 3);
    rot.apply(rgbf.data() + ch, rgbf.data() + ch, 3);  // float, in place
  }
  for (int ch = 0; ch < 3; ++ch) {
    for (int i = 0; i < n; ++i) one[i] = rgb[3 * i + ch];
    rot.apply(one.data(), ref.data());
    for (int i = 0; i < n; ++i) {
      EXPECT_NEAR(rgbOut[3 * i + ch], ref[i], 1e-15);
      EXPECT_NEAR(rgbf[3 * i + ch], ref[i], 2e-6);
    }
  }
}
