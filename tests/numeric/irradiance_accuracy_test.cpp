// Ramamoorthi & Hanrahan 2001 report ~1% average error for 9-coefficient irradiance. This measures
// ours per map against brute force: E(n) = Σ_texels L·max(n·d, 0)·ΔΩ summed in long double over
// every texel for a spherical Fibonacci set of normals — an independent integral that does not go
// through SH at all.
#include "test_data.h"

#include <penumbra/bake/env_loader.h>
#include <penumbra/core/environment.h>
#include <penumbra/core/sh_irradiance.h>
#include <penumbra/core/sh_projection.h>

#include <glm/geometric.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace {

using namespace penumbra;

struct Texel {
  glm::dvec3 d;
  double weight;  // luminance × solid angle
};

std::vector<Texel> texelsOf(const core::EnvironmentMap& env) {
  std::vector<Texel> out;
  auto lum = [](const glm::vec3& c) { return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z; };
  if (env.kind == core::EnvironmentMap::Kind::kEquirect) {
    const core::ImageRgb& im = env.equirect;
    for (int j = 0; j < im.height; ++j)
      for (int i = 0; i < im.width; ++i)
        out.push_back({core::equirectTexelDirection(env.mapping, im.width, im.height, i, j),
                       lum(im.at(i, j)) *
                           core::equirectTexelSolidAngle(env.mapping, im.width, im.height, i, j)});
  } else {
    const int n = env.cubeSize();
    for (int f = 0; f < 6; ++f)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          out.push_back({core::cubeTexelDirection(core::CubeFace(f), n, i, j),
                         lum(env.faces[f].at(i, j)) * core::cubeTexelSolidAngle(n, i, j)});
  }
  return out;
}

std::vector<glm::dvec3> fibonacciNormals(int count) {
  std::vector<glm::dvec3> out;
  const double golden = 3.14159265358979323846 * (3 - std::sqrt(5.0));
  for (int k = 0; k < count; ++k) {
    const double z = 1 - (2 * k + 1.0) / count;
    const double r = std::sqrt(1 - z * z);
    out.push_back({r * std::cos(golden * k), r * std::sin(golden * k), z});
  }
  return out;
}

struct MapCase {
  const char* file;
  double maxMeanError;  // mean |E9 − E| / mean E over the normals, asserted
  double maxL2Error;    // √(Σ (E9 − E)² / Σ E²), asserted
};

TEST(IrradianceAccuracy, NineTermsAgainstBruteForceOnEveryRealMap) {
  // Bounds sit above what we measure (printed below; docs/CONVENTIONS.md) so the test fails if
  // projection, the A_l or the basis drift, while maps with a small bright sun are allowed the
  // larger truncation error that 9 terms have there.
  // Measured (Release, 256 normals), mean / L2: royal_esplanade 4.37% / 3.98%, courtyard 3.47% /
  // 3.69%, stage 4.62% / 4.73%, pisa 1.89% / 2.10%, pedestrian_overpass 7.70% / 6.70%, spot1Lux
  // 12.2% / 8.94%. RH01's "~1%" is over their (smooth) light probes; maps with a sharp horizon or
  // a small sun keep more energy above band 2.
  const MapCase cases[] = {
      {"envmaps/royal_esplanade_1k.hdr", 0.055, 0.05},
      {"envmaps/blender_courtyard.exr", 0.045, 0.045},
      {"envmaps/StageEnvLatLong.exr", 0.06, 0.06},
      {"envmaps/pisa_cube", 0.025, 0.03},
      {"envmaps/pedestrian_overpass_1k.hdr", 0.09, 0.08},
      {"envmaps/spot1Lux.hdr", 0.15, 0.11},
  };
  const std::vector<glm::dvec3> normals = fibonacciNormals(256);
  for (const MapCase& c : cases) {
    SCOPED_TRACE(c.file);
    PENUMBRA_REQUIRE_DATA(path, c.file);
    core::Expected<core::EnvironmentMap> env = bake::loadEnvironment(path, {}, nullptr);
    ASSERT_TRUE(env) << env.status().message();
    const std::vector<Texel> texels = texelsOf(*env);

    const std::vector<glm::dvec3> radiance = core::projectEnvironment(*env, 3);
    const std::vector<glm::dvec3> irradiance =
        core::irradianceFromRadiance(3, radiance, std::vector<double>(3, 1.0));

    long double sumAbs = 0, sumRef = 0, maxRel = 0, sumSq = 0, sumRefSq = 0;
    for (const glm::dvec3& n : normals) {
      long double ref = 0;
      for (const Texel& t : texels) {
        const double c = glm::dot(n, t.d);
        if (c > 0) ref += (long double)t.weight * c;
      }
      const glm::dvec3 e = core::evaluateIrradiance(3, irradiance, n);
      const double e9 = 0.2126 * e.x + 0.7152 * e.y + 0.0722 * e.z;
      sumAbs += std::fabs((long double)e9 - ref);
      sumRef += ref;
      sumSq += ((long double)e9 - ref) * ((long double)e9 - ref);
      sumRefSq += ref * ref;
      maxRel = std::max(maxRel, std::fabs((long double)e9 - ref) / std::max(ref, 1e-12L));
    }
    const double meanError = double(sumAbs / sumRef);
    const double l2Error = double(std::sqrt(sumSq / sumRefSq));
    std::printf("[irradiance] %-36s mean error %.3f%%  L2 error %.3f%%  max %.2f%%\n", c.file,
                100 * meanError, 100 * l2Error, double(100 * maxRel));
    RecordProperty(std::string("mean_error_") + c.file, std::to_string(meanError));
    EXPECT_LT(meanError, c.maxMeanError);
    EXPECT_LT(l2Error, c.maxL2Error);
    EXPECT_GT(sumRef, 0);
  }
}

}  // namespace
