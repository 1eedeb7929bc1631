// shEvaluate to l = 30 against the explicit (factorial) formula for P_l^m, including the poles.
// Reference: P_l^m(x) = (−1)^m (1−x²)^(m/2) 2^(−l) Σ_k (−1)^k (2l−2k)! / (k!(l−k)!(l−2k−m)!)
// x^(l−2k−m), summed in __float128 (the terms reach ~1e8 while the sum is O(1), too much
// cancellation for long double), normalised in long double with K_l^m from factorials.
#include <penumbra/core/sh.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace pc = penumbra::core;

namespace {

using ld = long double;
using quad = __float128;
const ld kPiL = 3.141592653589793238462643383279502884L;

quad factorialQ(int n) {
  quad f = 1;
  for (int i = 2; i <= n; ++i) f *= i;
  return f;
}

// Y_l^m at (cos θ = z, sin θ = s, φ) in the sh.h convention.
ld reference(int l, int m, ld z, ld s, ld phi) {
  const int am = m < 0 ? -m : m;
  quad sum = 0;
  const quad zq = static_cast<quad>(z);
  for (int k = 0; 2 * k <= l - am; ++k) {
    quad term = factorialQ(2 * l - 2 * k) /
                (factorialQ(k) * factorialQ(l - k) * factorialQ(l - 2 * k - am));
    for (int p = 0; p < l - 2 * k - am; ++p) term *= zq;
    sum += (k & 1) ? -term : term;
  }
  for (int i = 0; i < l; ++i) sum /= 2;
  ld p = static_cast<ld>(sum);
  for (int i = 0; i < am; ++i) p *= s;
  if (am & 1) p = -p;
  const ld k2 = (2 * l + 1) / (4 * kPiL) * static_cast<ld>(factorialQ(l - am) / factorialQ(l + am));
  const ld k = std::sqrt(k2);
  if (m == 0) return k * p;
  const ld trig = m > 0 ? std::cos(am * phi) : std::sin(am * phi);
  return std::sqrt(2.0L) * k * p * trig;
}

struct Dir {
  glm::dvec3 d;
  ld z, s, phi;
};

Dir fromAngles(ld theta, ld phi) {
  const ld z = std::cos(theta), s = std::sin(theta);
  return {glm::dvec3(double(s * std::cos(phi)), double(s * std::sin(phi)), double(z)), z, s, phi};
}

double worstError(int order, const std::vector<Dir>& dirs) {
  std::vector<double> y(order * order);
  double worst = 0;
  for (const Dir& d : dirs) {
    pc::shEvaluate(order, d.d, y.data());
    for (int l = 0; l < order; ++l)
      for (int m = -l; m <= l; ++m) {
        const ld want = reference(l, m, d.z, d.s, d.phi);
        // Absolute below 1, relative above (the largest values at l = 30 are a few units).
        const double err =
            double(std::fabs(y[pc::shIndex(l, m)] - want) / std::fmax(1.0L, std::fabs(want)));
        if (!(err <= worst)) worst = err;  // NaN sticks
      }
  }
  return worst;
}

}  // namespace

constexpr int kOrder = 31;      // l = 0..30
constexpr double kTol = 1e-12;  // absolute (relative above magnitude 1)

TEST(ShHighOrder, Poles) {
  // Exactly at the poles the sectoral factor (x + iy)^m is exactly zero for m > 0.
  std::vector<Dir> dirs = {{glm::dvec3(0, 0, 1), 1, 0, 0}, {glm::dvec3(0, 0, -1), -1, 0, 0}};
  const double worst = worstError(kOrder, dirs);
  std::printf("[measured] l<=30 at the poles: %.3e\n", worst);
  EXPECT_LT(worst, kTol);
  std::vector<double> y(kOrder * kOrder);
  pc::shEvaluate(kOrder, glm::dvec3(0, 0, 1), y.data());
  for (int l = 1; l < kOrder; ++l) {
    for (int m = -l; m <= l; ++m) {
      if (m != 0) {
        EXPECT_EQ(y[pc::shIndex(l, m)], 0.0);
      }
    }
  }
}

TEST(ShHighOrder, JustOffThePoles) {
  std::vector<Dir> dirs;
  for (ld phi : {0.0L, 0.7L, 2.0L, -2.9L}) {
    dirs.push_back(fromAngles(1e-8L, phi));
    dirs.push_back(fromAngles(kPiL - 1e-8L, phi));
  }
  const double worst = worstError(kOrder, dirs);
  std::printf("[measured] l<=30 at theta = 1e-8 and pi - 1e-8: %.3e\n", worst);
  EXPECT_LT(worst, kTol);
}

TEST(ShHighOrder, RandomPoints) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Dir> dirs;
  for (int i = 0; i < 60; ++i)
    dirs.push_back(fromAngles(std::acos(1 - 2 * u(rng)), 2 * kPiL * u(rng) - kPiL));
  dirs.push_back(fromAngles(kPiL / 2, 0.3L));  // equator: z = 0 exactly
  const double worst = worstError(kOrder, dirs);
  std::printf("[measured] l<=30 at random points: %.3e\n", worst);
  EXPECT_LT(worst, kTol);
}

TEST(ShHighOrder, StaysFiniteAtBand100) {
  const int order = 101;
  std::vector<double> y(order * order);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> g;
  for (int k = 0; k < 20; ++k) {
    glm::dvec3 d(g(rng), g(rng), g(rng));
    d /= std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
    pc::shEvaluate(order, d, y.data());
    // Σ_m Y_lm² = (2l+1)/(4π) for every l (addition theorem): no overflow, no loss.
    for (int l = 0; l < order; ++l) {
      double s = 0;
      for (int m = -l; m <= l; ++m) s += y[pc::shIndex(l, m)] * y[pc::shIndex(l, m)];
      ASSERT_NEAR(s, (2 * l + 1) / (4 * M_PI), 1e-12 * (2 * l + 1)) << "l = " << l;
    }
  }
}
