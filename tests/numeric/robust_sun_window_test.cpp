// A single-texel sun 10^6 times brighter than a dim sky: the auto window (Ramamoorthi & Hanrahan
// 2001 irradiance, Hann-windowed) must keep irradiance non-negative on a dense sphere of normals
// that is NOT the window's own check set, and must leave E00 = π·L00 and the energy alone.
// References: long-double texel quadrature with our own solid-angle formula.
#include <penumbra/core/environment.h>
#include <penumbra/core/sh.h>
#include <penumbra/core/sh_irradiance.h>
#include <penumbra/core/sh_projection.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace {

using namespace penumbra::core;
constexpr long double kPi = 3.141592653589793238462643383279502884L;

struct SunCase {
  int i, j;  // sun texel
  int order;
  float sun;  // sun texel radiance; the sky is 1
};

// Independent three.js-mapping texel solid angle (2π/W)(sin e_top − sin e_bottom), long double.
long double solidAngle(int w, int h, int j) {
  const long double eTop = kPi * (0.5L - (long double)j / h);
  const long double eBot = kPi * (0.5L - (long double)(j + 1) / h);
  return (2 * kPi / w) * (std::sin(eTop) - std::sin(eBot));
}

class SunWindow : public ::testing::TestWithParam<SunCase> {};

TEST_P(SunWindow, AutoWindowIsNonNegativeAndKeepsEnergy) {
  const SunCase c = GetParam();
  const int w = 256, h = 128;
  const float sky = 1.0f, sun = c.sun;
  EnvironmentMap env;
  env.kind = EnvironmentMap::Kind::kEquirect;
  env.equirect = ImageRgb(w, h);
  std::fill(env.equirect.rgb.begin(), env.equirect.rgb.end(), sky);
  env.equirect.set(c.i, c.j, glm::vec3(sun));

  // Reference flux Φ = ∫L dω and L00 = Φ·Y00 by long-double quadrature.
  long double flux = 0;
  for (int j = 0; j < h; ++j) flux += w * sky * solidAngle(w, h, j);
  flux += ((long double)sun - sky) * solidAngle(w, h, c.j);
  const long double y00 = 0.5L / std::sqrt(kPi);

  const std::vector<glm::dvec3> L = projectEnvironment(env, c.order);
  EXPECT_NEAR(L[0].x, double(flux * y00), 1e-12 * double(flux * y00));  // tolerance 1e-12 rel

  const WindowChoice none = chooseShWindow(ShWindow::kNone, c.order, L);
  const WindowChoice autoW = chooseShWindow(ShWindow::kAuto, c.order, L);
  const std::vector<glm::dvec3> E0 = irradianceFromRadiance(c.order, L, none.factors);
  const std::vector<glm::dvec3> E = irradianceFromRadiance(c.order, L, autoW.factors);
  // Windowing never touches band 0: E00 = π·L00 to the last few ulps (tolerance 1e-14 rel).
  EXPECT_EQ(autoW.factors[0], 1.0);
  EXPECT_NEAR(E[0].x, double(kPi) * L[0].x, 1e-14 * E[0].x);

  // A dense spherical Fibonacci set with an offset (so it is not the window's own check set).
  const int kNormals = 100003;
  const double golden = kPi * (3.0 - std::sqrt(5.0L));
  double minWin = 1e300, minRaw = 1e300, maxWin = -1e300, sumWin = 0;
  for (int k = 0; k < kNormals; ++k) {
    const double z = 1.0 - (2.0 * k + 1.0) / kNormals;
    const double r = std::sqrt(std::max(0.0, 1 - z * z));
    const double phi = golden * k + 0.123;
    const glm::dvec3 n(r * std::cos(phi), z, r * std::sin(phi));
    const double e = evaluateIrradiance(c.order, E, n).x;
    minWin = std::min(minWin, e);
    maxWin = std::max(maxWin, e);
    sumWin += e;
    minRaw = std::min(minRaw, evaluateIrradiance(c.order, E0, n).x);
  }
  const double meanRef = double(flux) / 4.0;  // mean over n of E(n) = π·Φ / (4π)
  RecordProperty("min_raw", std::to_string(minRaw));
  RecordProperty("min_windowed", std::to_string(minWin));
  std::printf(
      "sun (%d,%d) order %d: width %.3f  min E raw %.4g  windowed %.4g  max %.4g  "
      "flux %.6g\n",
      c.i, c.j, c.order, autoW.width, minRaw, minWin, maxWin, double(flux));
  if (minRaw < 0) {
    // Without a window the sun rings below zero (so the window has work to do) ...
    EXPECT_LT(minRaw, -1e-3 * meanRef);
    EXPECT_GT(autoW.width, 0.0);
  } else {
    // A sun near a pole holds too little energy (tiny texel) to ring: auto must not window.
    EXPECT_EQ(autoW.width, 0.0);
    for (double f : autoW.factors) EXPECT_EQ(f, 1.0);
  }
  // ... the auto window lifts it: non-negative up to 1e-6 of the mean irradiance between the
  // window's own check normals.
  EXPECT_GE(minWin, -1e-6 * meanRef);
  // Energy: the sphere average of E is Φ/4 exactly for any window (band 0 only); the Fibonacci
  // quadrature of a band-limited function holds it to 1e-4 relative at 10^5 points.
  EXPECT_NEAR(sumWin / kNormals, meanRef, 1e-4 * meanRef);
  // No normal receives more than the whole flux (true E(n) <= Φ); ringing may overshoot the true
  // peak but must stay below Φ.
  EXPECT_LE(maxWin, double(flux));
}

INSTANTIATE_TEST_SUITE_P(Robust, SunWindow,
                         // 10^6:1 in radiance (equator, seam, low, pole) and in
                         // energy (2·10^10 radiance: the sun texel holds 10^6 × the sky's flux).
                         ::testing::Values(SunCase{128, 64, 3, 1e6f}, SunCase{37, 3, 3, 1e6f},
                                           SunCase{0, 40, 5, 1e6f}, SunCase{200, 100, 8, 1e6f},
                                           SunCase{91, 0, 12, 1e6f}, SunCase{128, 64, 3, 2.0e10f},
                                           SunCase{64, 30, 9, 2.0e10f},
                                           SunCase{10, 120, 16, 2.0e10f}));

}  // namespace
