// Irradiance convolution (Ramamoorthi–Hanrahan 2001) and windows against independent references.
#include <penumbra/core/sh.h>
#include <penumbra/core/sh_irradiance.h>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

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

ld legendre(int l, ld t) {
  ld p0 = 1, p1 = t;
  if (l == 0) return 1;
  for (int k = 2; k <= l; ++k) {
    const ld p2 = ((2 * k - 1) * t * p1 - (k - 1) * p0) / k;
    p0 = p1;
    p1 = p2;
  }
  return p1;
}

// Radiance of a unit delta light at d: L_lm = Y_lm(d) (one channel, copied to RGB).
std::vector<glm::dvec3> deltaLight(int order, const glm::dvec3& d) {
  std::vector<double> y(order * order);
  pc::shEvaluate(order, d, y.data());
  std::vector<glm::dvec3> out(order * order);
  for (int i = 0; i < order * order; ++i) out[i] = glm::dvec3(y[i]);
  return out;
}

// Independent 1°×1° lat-long check grid (cell centres): min of each channel's E(n).
double gridMin(int order, const std::vector<glm::dvec3>& e) {
  double lo = 1e300;
  for (int i = 0; i < 180; ++i) {
    const double theta = (i + 0.5) * M_PI / 180;
    for (int j = 0; j < 360; ++j) {
      const double phi = (j + 0.5) * M_PI / 180;
      const glm::dvec3 n(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                         std::cos(theta));
      const glm::dvec3 v = pc::evaluateIrradiance(order, e, n);
      lo = std::fmin(lo, std::fmin(v.x, std::fmin(v.y, v.z)));
    }
  }
  return lo;
}

}  // namespace

TEST(ShIrradiance, LambertZonalPublishedValues) {
  EXPECT_NEAR(pc::lambertZonal(0), M_PI, 1e-15);
  EXPECT_NEAR(pc::lambertZonal(1), 2 * M_PI / 3, 1e-15);
  EXPECT_NEAR(pc::lambertZonal(2), M_PI / 4, 1e-15);
  EXPECT_EQ(pc::lambertZonal(3), 0.0);
  EXPECT_EQ(pc::lambertZonal(7), 0.0);
}

// A_l = 2π ∫₀¹ t P_l(t) dt (the clamped cosine's Funk–Hecke coefficient), Gauss–Legendre on [0, 1].
TEST(ShIrradiance, LambertZonalMatchesQuadratureToBand20) {
  std::vector<ld> gx, gw;
  gaussLegendre(32, &gx, &gw);
  ld worst = 0;
  for (int l = 0; l <= 20; ++l) {
    ld sum = 0;
    for (std::size_t i = 0; i < gx.size(); ++i) {
      const ld t = 0.5L * (gx[i] + 1);
      sum += 0.5L * gw[i] * t * legendre(l, t);
    }
    const ld want = 2 * kPiL * sum;
    worst = std::fmax(worst, std::fabs(pc::lambertZonal(l) - want));
    EXPECT_NEAR(pc::lambertZonal(l), (double)want, 1e-14) << "l = " << l;
  }
  std::printf("[measured] lambertZonal vs quadrature, l<=20: %.3Le\n", worst);
}

TEST(ShIrradiance, ConstantRadianceGivesPiL) {
  for (int order : {1, 3, 8}) {
    std::vector<glm::dvec3> L(order * order, glm::dvec3(0));
    const glm::dvec3 radiance(0.5, 2.0, 3.0);
    L[0] = radiance * (2 * std::sqrt(M_PI));  // ∫ L·Y_00 dω = L·4π/(2√π)
    const auto E =
        pc::irradianceFromRadiance(order, L, pc::shWindowFactors(pc::ShWindow::kNone, order, 0));
    std::mt19937_64 rng(5);
    std::normal_distribution<double> g;
    for (int k = 0; k < 100; ++k) {
      glm::dvec3 n(g(rng), g(rng), g(rng));
      n /= std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
      const glm::dvec3 e = pc::evaluateIrradiance(order, E, n);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(e[c], M_PI * radiance[c], 1e-13);
    }
  }
}

// Condon–Shortley signs: a light at d gives L_1,-1 ∝ −d.y, L_1,0 ∝ +d.z, L_1,1 ∝ −d.x.
TEST(ShIrradiance, DeltaLightBandOneSigns) {
  const double k = std::sqrt(3 / (4 * M_PI));
  const glm::dvec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const glm::dvec3& d : axes) {
    const auto L = deltaLight(2, d);
    EXPECT_NEAR(L[pc::shIndex(1, -1)].x, -k * d.y, 1e-15);
    EXPECT_NEAR(L[pc::shIndex(1, 0)].x, k * d.z, 1e-15);
    EXPECT_NEAR(L[pc::shIndex(1, 1)].x, -k * d.x, 1e-15);
    // And irradiance is largest facing the light.
    const auto E = pc::irradianceFromRadiance(2, L, {1.0, 1.0});
    EXPECT_GT(pc::evaluateIrradiance(2, E, d).x, pc::evaluateIrradiance(2, E, -d).x);
  }
}

// E_N(n) − max(n·d, 0) = −Σ_{l>=N} A_l (2l+1)/(4π) P_l(n·d), so |error| <= T_N = Σ_{l>=N}
// |A_l|(2l+1)/(4π). T_N is computed here from the factorial form of A_l through lgamma (not
// lambertZonal), summed to l = 2·10⁵ plus the tail bound √(2/π)·L^(-1/2) (|A_l|(2l+1)/4π <
// √(2/π)·l^(-3/2) for large l).
TEST(ShIrradiance, DeltaLightMatchesClampedCosineWithinTailBound) {
  const glm::dvec3 d = glm::normalize(glm::dvec3(0.3, -0.7, 0.5));
  for (int order : {3, 9, 17, 31}) {
    ld tail = 0;
    const int lMax = 200000;
    for (int l = order + (order & 1); l <= lMax; l += 2) {  // odd l > 1 have A_l = 0
      const ld logc = std::lgamma((ld)l + 1) - l * std::log(2.0L) - 2 * std::lgamma((ld)l / 2 + 1);
      const ld al = 2 * kPiL / ((l + 2.0L) * (l - 1.0L)) * std::exp(logc);
      tail += al * (2 * l + 1) / (4 * kPiL);
    }
    tail += std::sqrt(2 / kPiL) / std::sqrt((ld)lMax);
    const auto E = pc::irradianceFromRadiance(order, deltaLight(order, d),
                                              pc::shWindowFactors(pc::ShWindow::kNone, order, 0));
    double worst = 0;
    std::mt19937_64 rng(9);
    std::normal_distribution<double> g;
    for (int k = 0; k < 4000; ++k) {
      glm::dvec3 n(g(rng), g(rng), g(rng));
      n /= std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
      const double want = std::fmax(0.0, n.x * d.x + n.y * d.y + n.z * d.z);
      worst = std::fmax(worst, std::fabs(pc::evaluateIrradiance(order, E, n).x - want));
    }
    std::printf("[measured] delta light order %d: max |E - max(n.d,0)| = %.4f, bound T_N = %.4Lf\n",
                order, worst, tail);
    EXPECT_LE(worst, (double)tail);
    if (order >= 9) {
      EXPECT_LT(worst, 0.05);  // the 1/N decay at the terminator, with slack
    }
  }
}

TEST(ShWindow, NamesRoundTrip) {
  for (pc::ShWindow w :
       {pc::ShWindow::kNone, pc::ShWindow::kHann, pc::ShWindow::kLanczos, pc::ShWindow::kAuto}) {
    pc::ShWindow back = pc::ShWindow::kNone;
    ASSERT_TRUE(pc::parseShWindow(pc::shWindowName(w), &back));
    EXPECT_EQ(back, w);
  }
  pc::ShWindow w = pc::ShWindow::kHann;
  EXPECT_FALSE(pc::parseShWindow("hanning", &w));
  EXPECT_EQ(w, pc::ShWindow::kHann);
  EXPECT_STREQ(pc::shWindowName(pc::ShWindow::kLanczos), "lanczos");
}

TEST(ShWindow, FactorsFollowTheirFormulas) {
  for (double width : {3.0, 5.5, 9.0}) {
    const int order = 9;
    const auto h = pc::shWindowFactors(pc::ShWindow::kHann, order, width);
    const auto s = pc::shWindowFactors(pc::ShWindow::kLanczos, order, width);
    const auto one = pc::shWindowFactors(pc::ShWindow::kNone, order, width);
    ASSERT_EQ(h.size(), 9u);
    for (int l = 0; l < order; ++l) {
      const double x = l / width;
      const double wantH = x < 1 ? 0.5 * (1 + std::cos(M_PI * x)) : 0.0;
      const double wantS = x == 0 ? 1.0 : (x < 1 ? std::sin(M_PI * x) / (M_PI * x) : 0.0);
      EXPECT_NEAR(h[l], wantH, 1e-15);
      EXPECT_NEAR(s[l], wantS, 1e-15);
      EXPECT_EQ(one[l], 1.0);
    }
  }
  EXPECT_NEAR(pc::shWindowFactors(pc::ShWindow::kHann, 3, 3.0)[1], 0.75, 1e-15);
  EXPECT_NEAR(pc::shWindowFactors(pc::ShWindow::kLanczos, 3, 3.0)[1],
              3 * std::sqrt(3.0) / (2 * M_PI), 1e-15);
}

TEST(ShWindow, AutoRemovesNegativeIrradianceOfADeltaLight) {
  const glm::dvec3 d = glm::normalize(glm::dvec3(0.2, 0.9, -0.35));
  for (int order = 3; order <= 8; ++order) {
    const auto L = deltaLight(order, d);
    const auto raw =
        pc::irradianceFromRadiance(order, L, pc::shWindowFactors(pc::ShWindow::kNone, order, 0));
    const double rawMin = gridMin(order, raw);
    EXPECT_LT(rawMin, 0.0) << "order " << order << ": the test needs ringing to remove";

    const pc::WindowChoice c = pc::chooseShWindow(pc::ShWindow::kAuto, order, L);
    EXPECT_EQ(c.mode, pc::ShWindow::kAuto);
    EXPECT_EQ(c.shape, pc::ShWindow::kHann);
    EXPECT_GT(c.width, 1.0);
    const auto E = pc::irradianceFromRadiance(order, L, c.factors);
    const double winMin = gridMin(order, E);
    EXPECT_GE(winMin, 0.0) << "order " << order;
    EXPECT_GE(c.minIrradiance, 0.0);
    // Weakest: a 10% wider Hann window rings below zero again on the check grid.
    const auto wider = pc::irradianceFromRadiance(
        order, L, pc::shWindowFactors(pc::ShWindow::kHann, order, 1.1 * c.width));
    const double widerMin = gridMin(order, wider);
    EXPECT_LT(widerMin, 0.0) << "order " << order;
    std::printf(
        "[measured] order %d: unwindowed min E %.3e, auto Hann width %.4f, min E %.3e "
        "(x1.1 width: %.3e)\n",
        order, rawMin, c.width, winMin, widerMin);
  }
}

TEST(ShWindow, AutoLeavesASmoothPositiveMapAlone) {
  // L(ω) = 1 + 0.4·z + 0.2·x·y (positive everywhere) projected by hand onto the basis.
  const int order = 5;
  std::vector<glm::dvec3> L(order * order, glm::dvec3(0));
  L[0] = glm::dvec3(2 * std::sqrt(M_PI));
  L[pc::shIndex(1, 0)] = glm::dvec3(0.4 / std::sqrt(3 / (4 * M_PI)));    // z = Y_10/√(3/4π)
  L[pc::shIndex(2, -2)] = glm::dvec3(0.2 / std::sqrt(15 / (4 * M_PI)));  // xy = Y_2-2/√(15/4π)
  const pc::WindowChoice c = pc::chooseShWindow(pc::ShWindow::kAuto, order, L);
  EXPECT_EQ(c.shape, pc::ShWindow::kNone);
  EXPECT_EQ(c.width, 0.0);
  for (double f : c.factors) EXPECT_EQ(f, 1.0);
  EXPECT_GT(c.minIrradiance, 0.0);
}

TEST(ShWindow, FixedModesUseWidthOrder) {
  const int order = 4;
  const auto L = deltaLight(order, glm::dvec3(0, 0, 1));
  const pc::WindowChoice h = pc::chooseShWindow(pc::ShWindow::kHann, order, L);
  EXPECT_EQ(h.shape, pc::ShWindow::kHann);
  EXPECT_EQ(h.width, 4.0);
  EXPECT_EQ(h.factors, pc::shWindowFactors(pc::ShWindow::kHann, order, 4.0));
  const pc::WindowChoice n = pc::chooseShWindow(pc::ShWindow::kNone, order, L);
  EXPECT_EQ(n.width, 0.0);
  EXPECT_LT(n.minIrradiance, 0.0);  // the unwindowed ringing is reported
}
