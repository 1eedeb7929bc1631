// SH projection of environment maps against independent references: the analytic projection of a
// constant, a single-texel light (spot1Lux) against closed-form real SH written out here, the cube
// resampling of a real map, and byte-identical results at any thread count.
#include <penumbra/bake/env_loader.h>
#include <penumbra/core/sh.h>
#include <penumbra/core/sh_projection.h>

#include <gtest/gtest.h>

#include "test_data.h"

#include <cmath>
#include <cstdio>
#include <cstring>

using namespace penumbra;
using core::EnvironmentMap;
using core::EquirectMapping;
using core::ImageRgb;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Order-3 real SH with the Condon–Shortley phase (sh.h; Sloan, "Stupid SH Tricks", appendix).
void closedFormSh9(const glm::dvec3& d, double* y) {
  const double x = d.x, yy = d.y, z = d.z;
  y[0] = 0.5 * std::sqrt(1 / kPi);
  y[1] = -std::sqrt(3 / (4 * kPi)) * yy;
  y[2] = std::sqrt(3 / (4 * kPi)) * z;
  y[3] = -std::sqrt(3 / (4 * kPi)) * x;
  y[4] = 0.5 * std::sqrt(15 / kPi) * x * yy;
  y[5] = -0.5 * std::sqrt(15 / kPi) * yy * z;
  y[6] = 0.25 * std::sqrt(5 / kPi) * (3 * z * z - 1);
  y[7] = -0.5 * std::sqrt(15 / kPi) * x * z;
  y[8] = 0.25 * std::sqrt(15 / kPi) * (x * x - yy * yy);
}

EnvironmentMap constantEquirect(int w, int h, EquirectMapping m, const glm::vec3& c) {
  EnvironmentMap env;
  env.mapping = m;
  env.equirect = ImageRgb(w, h);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) env.equirect.set(i, j, c);
  return env;
}

}  // namespace

TEST(Projection, ConstantMapGivesOnlyL00) {
  const glm::vec3 c(1.0f, 2.0f, 3.0f);
  EnvironmentMap cube;
  cube.kind = EnvironmentMap::Kind::kCube;
  for (auto& f : cube.faces) {
    f = ImageRgb(32, 32);
    for (int j = 0; j < 32; ++j)
      for (int i = 0; i < 32; ++i) f.set(i, j, c);
  }
  const EnvironmentMap maps[3] = {constantEquirect(256, 128, EquirectMapping::kThreeJs, c),
                                  constantEquirect(257, 129, EquirectMapping::kOpenExrLatLong, c),
                                  cube};
  for (const EnvironmentMap& env : maps) {
    core::ShProjectionStats stats;
    const auto L = core::projectEnvironment(env, 5, &stats);
    ASSERT_EQ(L.size(), 25u);
    EXPECT_NEAR(stats.solidAngle, 4 * kPi, 1e-11);
    EXPECT_EQ(stats.texels, env.texels());
    for (int ch = 0; ch < 3; ++ch) {
      EXPECT_NEAR(L[0][ch], 2 * std::sqrt(kPi) * c[ch], 1e-12 * c[ch]);
      // Point sampling of Y_lm over exact cells: odd and most terms cancel by symmetry, the rest
      // are quadrature error, O(1/N²): < 2e-4·c for the 128-row equirects; the cube keeps its
      // cubic invariant at l = 4 (Y_4,0 and Y_4,4), 1.6e-3·c at N = 32.
      const double tol = env.kind == EnvironmentMap::Kind::kCube ? 2e-3 : 2e-4;
      for (int k = 1; k < 25; ++k) EXPECT_NEAR(L[k][ch], 0.0, tol * c[ch]) << "k=" << k;
    }
  }
}

TEST(Projection, Spot1LuxEqualsOneTexelTimesItsBasis) {
  PENUMBRA_REQUIRE_DATA(path, "envmaps/spot1Lux.hdr");
  auto env = bake::loadEnvironment(path, {});
  ASSERT_TRUE(env) << env.status().message();
  // Texel (597, 213) of 1024×512 by the design formula (three.js mapping).
  const double u = 597.5 / 1024, v = 1 - 213.5 / 512;
  const double a = 2 * kPi * (u - 0.5), e = kPi * (v - 0.5);
  const glm::dvec3 d(std::cos(e) * std::cos(a), std::sin(e), std::cos(e) * std::sin(a));
  const double dOmega = (2 * kPi / 1024) *
                        (std::sin(kPi * (0.5 - 213.0 / 512)) - std::sin(kPi * (0.5 - 214.0 / 512)));
  double y[9];
  closedFormSh9(d, y);
  const auto L3 = core::projectEnvironment(*env, 3);
  for (int k = 0; k < 9; ++k) {
    for (int ch = 0; ch < 3; ++ch) {
      EXPECT_NEAR(L3[k][ch], 26368.0 * dOmega * y[k], 1e-12 * 26368.0 * dOmega) << "k=" << k;
    }
  }
  const auto L8 = core::projectEnvironment(*env, 8);
  double y64[64];
  core::shEvaluate(8, d, y64);
  for (int k = 0; k < 64; ++k) {
    EXPECT_NEAR(L8[k].x, 26368.0 * dOmega * y64[k], 1e-12 * 26368.0 * dOmega) << "k=" << k;
  }
}

TEST(Projection, EquirectAndItsCubeResamplingAgree) {
  PENUMBRA_REQUIRE_DATA(path, "envmaps/royal_esplanade_1k.hdr");
  auto env = bake::loadEnvironment(path, {});
  ASSERT_TRUE(env) << env.status().message();
  const auto Le = core::projectEnvironment(*env, 3);
  const EnvironmentMap cube = core::equirectToCube(*env, 256, 4);
  const auto Lc = core::projectEnvironment(cube, 3);
  double worst = 0;
  for (int k = 0; k < 9; ++k)
    for (int ch = 0; ch < 3; ++ch) worst = std::max(worst, std::abs(Le[k][ch] - Lc[k][ch]));
  const double scale = Le[0].y;  // L00 of the green channel
  std::printf("royal_esplanade order 3: L00 = %.6f, max |equirect - cube| = %.3g (%.3g of L00)\n",
              scale, worst, worst / scale);
  // Bilinear 4×4-supersampled resampling to 256² faces: measured 1.1e-4 of L00; allowed 5e-4.
  EXPECT_LT(worst, 5e-4 * scale);
}

TEST(Projection, ByteIdenticalAtAnyThreadCount) {
  PENUMBRA_REQUIRE_DATA(path, "envmaps/pedestrian_overpass_1k.hdr");
  auto env = bake::loadEnvironment(path, {});
  ASSERT_TRUE(env) << env.status().message();
  const EnvironmentMap cube = core::equirectToCube(*env, 64, 2);
  for (const EnvironmentMap* m : {static_cast<const EnvironmentMap*>(&*env), &cube}) {
    const auto one = core::projectEnvironment(*m, 4, nullptr, 1);
    for (int threads : {2, 3, 7}) {
      const auto many = core::projectEnvironment(*m, 4, nullptr, threads);
      ASSERT_EQ(std::memcmp(one.data(), many.data(), one.size() * sizeof(one[0])), 0)
          << threads << " threads";
    }
  }
}
