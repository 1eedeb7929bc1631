// Float against double accumulation over 10^8 samples: a naive float sum of the projection's
// per-texel terms drifts; the library's double path (core::projectEnvironment) does not.
#include <penumbra/core/environment.h>
#include <penumbra/core/sh_projection.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

namespace {

using namespace penumbra;
constexpr long double kPi = 3.141592653589793238462643383279502884L;

// 10^8 samples: a 4083² cube (1.0003e8 texels, 1.2 GB as float RGB) of constant radiance c.
// Accumulating L·Y00·ΔΩ in float in texel order (what a naive float loop does) stalls once the
// running sum's ulp exceeds twice a term; the library's double path must hold 1e-12.
TEST(RobustEnvValues, FloatDriftsOverOneHundredMillionSamplesDoubleDoesNot) {
  const int n = 4083;
  const double c = 1.5;
  const std::size_t samples = std::size_t(6) * n * n;
  ASSERT_GE(samples, std::size_t(100000000));
  // Float accumulation of the exact per-texel terms (solid angles from the library, independent of
  // the projection's own loop, which is what is under test below).
  std::vector<double> faceDw(std::size_t(n) * n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) faceDw[std::size_t(j) * n + i] = core::cubeTexelSolidAngle(n, i, j);
  const double y00 = 0.5 / std::sqrt(double(kPi));
  float sumF = 0;
  long double sumL = 0;
  for (int f = 0; f < 6; ++f)
    for (double dw : faceDw) {
      sumF += float(c * y00 * dw);
      sumL += (long double)c * y00 * dw;
    }
  const double want = double(c * 2 * std::sqrt(kPi));
  const double floatErr = std::abs(double(sumF) - want) / want;
  std::printf("10^8-sample float sum: %.9g vs %.9g (relative error %.3g); long double %.3g\n",
              double(sumF), want, floatErr, double(std::abs(sumL - want) / want));
  EXPECT_GT(floatErr, 1e-2);  // float drifts by more than 1% (measured: see RELIABILITY.md)
  EXPECT_NEAR(double(sumL), want, 1e-12 * want);

  core::EnvironmentMap env;
  env.kind = core::EnvironmentMap::Kind::kCube;
  for (auto& face : env.faces) {
    face = core::ImageRgb(n, n);
    std::fill(face.rgb.begin(), face.rgb.end(), float(c));
  }
  const auto t0 = std::chrono::steady_clock::now();
  core::ShProjectionStats st;
  const std::vector<glm::dvec3> L = core::projectEnvironment(env, 1, &st);
  std::printf("10^8-texel order-1 projection: %.2f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  EXPECT_EQ(st.texels, samples);
  EXPECT_NEAR(st.solidAngle, double(4 * kPi), 1e-12 * double(4 * kPi));
  EXPECT_NEAR(L[0].x, want, 1e-12 * want);  // the double path: 1e-12 relative
}

}  // namespace
