// sh.h basis: orthonormality by exact quadrature and values against the textbook closed forms.
#include <penumbra/core/sh.h>

#include <gtest/gtest.h>

#include "quadrature.h"

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace pc = penumbra::core;

namespace {

using ld = long double;
using penumbra::test::gaussLegendre;
const ld kPiL = 3.141592653589793238462643383279502884L;

// Real SH with the Condon–Shortley phase written from the standard table in (θ, φ), l <= 4.
ld closedForm(int l, int m, ld theta, ld phi) {
  const ld ct = std::cos(theta), st = std::sin(theta);
  const ld pi = kPiL;
  const int am = m < 0 ? -m : m;
  const ld trig = m < 0 ? std::sin(am * phi) : std::cos(am * phi);
  switch (l) {
    case 0:
      return 0.5L * std::sqrt(1 / pi);
    case 1:
      if (m == 0) return std::sqrt(3 / (4 * pi)) * ct;
      return -std::sqrt(3 / (4 * pi)) * st * trig;
    case 2:
      if (m == 0) return 0.25L * std::sqrt(5 / pi) * (3 * ct * ct - 1);
      if (am == 1) return -0.5L * std::sqrt(15 / pi) * st * ct * trig;
      return 0.25L * std::sqrt(15 / pi) * st * st * trig;
    case 3:
      if (m == 0) return 0.25L * std::sqrt(7 / pi) * (5 * ct * ct * ct - 3 * ct);
      if (am == 1) return -0.25L * std::sqrt(21 / (2 * pi)) * st * (5 * ct * ct - 1) * trig;
      if (am == 2) return 0.25L * std::sqrt(105 / pi) * st * st * ct * trig;
      return -0.25L * std::sqrt(35 / (2 * pi)) * st * st * st * trig;
    case 4:
      if (m == 0)
        return 3 / 16.0L * std::sqrt(1 / pi) * (35 * ct * ct * ct * ct - 30 * ct * ct + 3);
      if (am == 1)
        return -0.75L * std::sqrt(5 / (2 * pi)) * st * (7 * ct * ct * ct - 3 * ct) * trig;
      if (am == 2) return 3 / 8.0L * std::sqrt(5 / pi) * st * st * (7 * ct * ct - 1) * trig;
      if (am == 3) return -0.75L * std::sqrt(35 / (2 * pi)) * st * st * st * ct * trig;
      return 3 / 16.0L * std::sqrt(35 / pi) * st * st * st * st * trig;
  }
  return 0;
}

std::vector<glm::dvec3> testDirections() {
  std::vector<glm::dvec3> dirs = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                  {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  std::mt19937_64 rng(12345);
  std::normal_distribution<double> g;
  for (int i = 0; i < 2000; ++i) {
    glm::dvec3 d(g(rng), g(rng), g(rng));
    dirs.push_back(d / std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z));
  }
  return dirs;
}

}  // namespace

TEST(ShBasis, IndexAndBand) {
  EXPECT_EQ(pc::shIndex(0, 0), 0);
  EXPECT_EQ(pc::shIndex(1, -1), 1);
  EXPECT_EQ(pc::shIndex(2, 2), 8);
  EXPECT_EQ(pc::shCount(8), 64);
  for (int l = 0; l < 200; ++l)
    for (int m = -l; m <= l; ++m) ASSERT_EQ(pc::shBand(pc::shIndex(l, m)), l);
}

// Gram matrix by Gauss–Legendre in cos θ (20 nodes: exact to degree 39) × 40 uniform φ (exact for
// trig degree < 40): exact for products of bands <= 8, so |G − I| is only rounding.
TEST(ShBasis, OrthonormalToBand8) {
  const int order = 9, n = order * order;
  std::vector<ld> gx, gw;
  gaussLegendre(20, &gx, &gw);
  const int nphi = 40;
  std::vector<ld> gram(n * n, 0);
  std::vector<double> y(n);
  for (std::size_t i = 0; i < gx.size(); ++i) {
    const ld z = gx[i], r = std::sqrt(1 - z * z);
    for (int k = 0; k < nphi; ++k) {
      const ld phi = 2 * kPiL * k / nphi;
      pc::shEvaluate(order,
                     glm::dvec3(double(r * std::cos(phi)), double(r * std::sin(phi)), double(z)),
                     y.data());
      const ld wt = gw[i] * 2 * kPiL / nphi;
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) gram[a * n + b] += wt * y[a] * y[b];
    }
  }
  ld worst = 0;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) worst = std::fmax(worst, std::fabs(gram[a * n + b] - (a == b)));
  std::printf("[measured] max |Gram - I| to l=8: %.3Le\n", worst);
  EXPECT_LT(worst, 1e-12L);
}

TEST(ShBasis, DoubleMatchesClosedFormsToBand4) {
  ld worst = 0;
  double y[25];
  for (const glm::dvec3& d : testDirections()) {
    pc::shEvaluate(5, d, y);
    const ld theta = std::atan2(std::hypot((ld)d.x, (ld)d.y), (ld)d.z);
    const ld phi = std::atan2((ld)d.y, (ld)d.x);
    for (int l = 0; l <= 4; ++l)
      for (int m = -l; m <= l; ++m)
        worst = std::fmax(worst, std::fabs(y[pc::shIndex(l, m)] - closedForm(l, m, theta, phi)));
  }
  std::printf("[measured] double overload vs closed forms, l<=4: %.3Le\n", worst);
  EXPECT_LT(worst, 1e-14L);
}

TEST(ShBasis, FloatMatchesClosedFormsToBand4) {
  ld worst = 0;
  float y[25];
  for (const glm::dvec3& dd : testDirections()) {
    const glm::vec3 d(dd);
    for (int order = 1; order <= 5; ++order) {
      for (float& v : y) v = 1e30f;
      pc::shEvaluate(order, d, y);
      // The reference sits at the float direction itself, normalised in long double.
      const ld r = std::sqrt((ld)d.x * d.x + (ld)d.y * d.y + (ld)d.z * d.z);
      const ld theta = std::acos(std::fmax(-1.0L, std::fmin(1.0L, d.z / r)));
      const ld phi = std::atan2((ld)d.y, (ld)d.x);
      for (int l = 0; l < order; ++l)
        for (int m = -l; m <= l; ++m)
          worst = std::fmax(worst, std::fabs(y[pc::shIndex(l, m)] - closedForm(l, m, theta, phi)));
      for (int i = order * order; i < 25; ++i) ASSERT_EQ(y[i], 1e30f) << "wrote past order²";
    }
  }
  std::printf("[measured] float overload vs closed forms, l<=4: %.3Le\n", worst);
  EXPECT_LT(worst, 1e-6L);
}

TEST(ShBasis, FloatBeyondFastOrderFollowsDouble) {
  const int order = 9;
  std::vector<float> yf(order * order);
  std::vector<double> yd(order * order);
  for (const glm::dvec3& d : testDirections()) {
    // volatile: g++ 12 -O2 was seen to fold double(float(x)) back to x here, which is wrong.
    volatile float fx = static_cast<float>(d.x), fy = static_cast<float>(d.y),
                   fz = static_cast<float>(d.z);
    const glm::vec3 f(fx, fy, fz);
    const glm::dvec3 fd{double(fx), double(fy), double(fz)};
    pc::shEvaluate(order, f, yf.data());
    pc::shEvaluate(order, fd, yd.data());
    for (int i = 0; i < order * order; ++i) ASSERT_EQ(yf[i], static_cast<float>(yd[i])) << i;
  }
}

TEST(ShBasis, ReconstructSumsTheBasis) {
  // c = e_i picks Y_i; compare with the closed form, so the sum cannot be silently skipped.
  std::vector<double> c(25, 0.0);
  c[pc::shIndex(3, -2)] = 2.0;
  c[pc::shIndex(1, 1)] = -0.5;
  const glm::dvec3 d = glm::dvec3(0.3, -0.4, std::sqrt(1 - 0.25));
  const ld theta = std::acos((ld)d.z), phi = std::atan2((ld)d.y, (ld)d.x);
  const ld want = 2 * closedForm(3, -2, theta, phi) - 0.5L * closedForm(1, 1, theta, phi);
  EXPECT_NEAR(pc::shReconstruct(5, c.data(), d), (double)want, 1e-14);
}
