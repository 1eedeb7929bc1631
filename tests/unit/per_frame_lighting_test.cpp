// A game's per-frame capture (core::EnvironmentLightingSettings::radianceOrder): only the bands it
// lights with are projected, they equal the full projection's, the rest are zero and the spectrum
// treats their energy as residual; bad settings are refused. The map is a real one (a cube of
// pedestrian_overpass, the 69,000:1 sun).
#include <penumbra/bake/env_loader.h>
#include <penumbra/core/environment_lighting.h>
#include <penumbra/runtime/lighting_spectrum.h>

#include <gtest/gtest.h>

#include "test_data.h"

#include <cmath>

using namespace penumbra;

namespace {

core::EnvironmentMap capturedCube() {
  const std::string path = test::dataPath("envmaps/pedestrian_overpass_1k.hdr");
  auto eq = bake::loadEnvironment(path, {});
  EXPECT_TRUE(eq) << eq.status().message();
  return eq ? core::equirectToCube(*eq, 64, 2) : core::EnvironmentMap();
}

}  // namespace

TEST(PerFrameLighting, RadianceOrderProjectsOnlyTheLitBands) {
  PENUMBRA_REQUIRE_DATA(path, "envmaps/pedestrian_overpass_1k.hdr");
  const core::EnvironmentMap cube = capturedCube();
  core::EnvironmentLightingSettings full;
  full.order = 3;
  full.cubeFaceSize = 64;
  core::EnvironmentLightingSettings frame = full;
  frame.radianceOrder = 3;
  auto a = core::computeEnvironmentLighting(cube, full);
  auto b = core::computeEnvironmentLighting(cube, frame);
  ASSERT_TRUE(a) << a.status().message();
  ASSERT_TRUE(b) << b.status().message();
  EXPECT_EQ(b->radianceOrder, 3);
  ASSERT_EQ(b->radiance.size(), a->radiance.size());
  for (std::size_t i = 0; i < b->radiance.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      if (i < 9)
        EXPECT_NEAR(b->radiance[i][c], a->radiance[i][c], 1e-13 * std::abs(a->radiance[0][c]));
      else
        EXPECT_EQ(b->radiance[i][c], 0.0) << i;
    }
  EXPECT_EQ(b->totalEnergy, a->totalEnergy);
  EXPECT_EQ(b->window.factors, a->window.factors);
  EXPECT_TRUE(core::validateEnvironmentLighting(*b));

  // The spectrum measures 3 bands and leaves the rest of ∫|L|² as the residual.
  runtime::LightingSpectrumOptions o;
  o.waveletFaceSize = 64;
  auto sa = runtime::LightingSpectrum::compute(*a, glm::dmat3(1.0), o);
  auto sb = runtime::LightingSpectrum::compute(*b, glm::dmat3(1.0), o);
  ASSERT_TRUE(sa && sb);
  EXPECT_EQ(sa->maxShOrder(), 8);
  EXPECT_EQ(sb->maxShOrder(), 3);
  EXPECT_NEAR(sb->shResidualEnergy(3), sa->shResidualEnergy(3), 1e-12 * sa->totalEnergy());
  EXPECT_EQ(sb->termOrder(), sa->termOrder());  // the wavelet side does not depend on the SH
  EXPECT_EQ(sb->fingerprint() == sa->fingerprint(), false);  // band energies differ
}

TEST(PerFrameLighting, BadRadianceOrderIsInvalidInput) {
  PENUMBRA_REQUIRE_DATA(path, "envmaps/pedestrian_overpass_1k.hdr");
  const core::EnvironmentMap cube = capturedCube();
  for (int ro : {2, 9}) {
    core::EnvironmentLightingSettings s;
    s.order = 3;
    s.radianceOrder = ro;
    auto l = core::computeEnvironmentLighting(cube, s);
    ASSERT_FALSE(l);
    EXPECT_EQ(l.status().errorClass(), core::ErrorClass::kInvalidInput);
    EXPECT_NE(l.status().message().find("radiance order"), std::string::npos);
  }
}
