// The three.js export of `penumbra-bake irradiance` (exports.threejs_light_probe) against three.js
// itself (npm three r187 under node, tools/oracles/threejs_oracle.mjs):
//  - LightProbeGenerator.fromCubeTexture on the six faces of a cube map, decoded by three.js's
//    own HDRLoader, against Penumbra's export of the same faces;
//  - SphericalHarmonics3.getIrradianceAt / getAt of a LightProbe made from the export, at
//    directions in three.js's world, against Penumbra's irradiance and radiance at the directions
//    Penumbra places the same texels (placement: d_three = Q·d_penumbra).
#include "export_oracle.h"
#include "run_process.h"
#include "test_data.h"

#include <penumbra/core/sh.h>
#include <penumbra/core/sh_irradiance.h>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace {

using penumbra::test::ProcessResult;
using penumbra::test::runCommand;
using penumbra::test::runNodeOracle;
using penumbra::test::shellQuote;
using penumbra::test::TempDir;

nlohmann::json bakeIrradiance(const std::string& args) {
  const ProcessResult r = runCommand(shellQuote(PENUMBRA_BAKE) + " irradiance " + args);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  return r.exitCode == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
}

std::vector<glm::dvec3> rgb(const nlohmann::json& rows) {
  std::vector<glm::dvec3> out;
  for (const auto& r : rows)
    out.emplace_back(r[0].get<double>(), r[1].get<double>(), r[2].get<double>());
  return out;
}

// Row-major JSON rows → glm (column-major) matrix.
glm::dmat3 matrix(const nlohmann::json& rows) {
  glm::dmat3 q;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) q[c][r] = rows[r][c].get<double>();
  return q;
}

}  // namespace

TEST(ExportThreeJs, LightProbeGeneratorOnCubeFacesAgreesWithTheExport) {
  PENUMBRA_REQUIRE_NODE_ORACLES();
  PENUMBRA_REQUIRE_DATA(faces, "envmaps/pisa_cube");
  const nlohmann::json j = bakeIrradiance(shellQuote(faces));
  ASSERT_TRUE(j.contains("exports"));
  const nlohmann::json& e = j["exports"]["threejs_light_probe"];
  for (const char* key : {"api", "quantity", "frame", "placement"}) EXPECT_TRUE(e.contains(key));
  const ProcessResult r = runNodeOracle("threejs_oracle.mjs", "light-probe " + shellQuote(faces));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::vector<glm::dvec3> three = rgb(nlohmann::json::parse(r.out)["coefficients"]);
  const std::vector<glm::dvec3> ours = rgb(e["values"]);
  // Penumbra's frame in three.js's basis, without the cube's x mirror.
  const std::vector<glm::dvec3> unmirrored =
      rgb(j["exports"]["ramamoorthi_hanrahan_radiance_sh"]["values"]);
  ASSERT_EQ(three.size(), 9u);
  ASSERT_EQ(ours.size(), 9u);
  // three.js's HDRLoader decodes RGBE as m·2^(e−128)/255 (HDRLoader.js RGBEByteToRGBFloat), stb
  // as m·2^(e−136) = m·2^(e−128)/256: three.js's radiance is 256/255 of Penumbra's, texel for
  // texel, so its coefficients are compared after that exact factor.
  const double decode = 255.0 / 256.0;
  double worst = 0, worstUnmirrored = 0;
  for (int i = 0; i < 9; ++i)
    for (int c = 0; c < 3; ++c) {
      worst = std::fmax(worst, std::fabs(three[i][c] * decode - ours[i][c]) / ours[0][c]);
      worstUnmirrored = std::fmax(worstUnmirrored,
                                  std::fabs(three[i][c] * decode - unmirrored[i][c]) / ours[0][c]);
    }
  std::printf(
      "[measured] LightProbeGenerator vs the three.js export (of L00): %.2e; vs the "
      "unmirrored coefficients: %.3f\n",
      worst, worstUnmirrored);
  // LightProbeGenerator weighs texels by the differential solid angle 4/|c|³ normalised to 4π
  // where Penumbra integrates each texel exactly, and three.js's basis constants have 6 digits:
  // measured 1.6e-6.
  EXPECT_LT(worst, 1e-5);
  EXPECT_GT(worstUnmirrored, 0.05);
}

TEST(ExportThreeJs, GetIrradianceAtMatchesPenumbrasIrradiance) {
  PENUMBRA_REQUIRE_NODE_ORACLES();
  PENUMBRA_REQUIRE_DATA(royal, "envmaps/royal_esplanade_1k.hdr");
  PENUMBRA_REQUIRE_DATA(stage, "envmaps/StageEnvLatLong.exr");
  PENUMBRA_REQUIRE_DATA(pisa, "envmaps/pisa_cube");
  TempDir dir;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g;
  nlohmann::json directions = nlohmann::json::array();
  std::vector<glm::dvec3> dirs;
  for (int k = 0; k < 500; ++k) {
    const glm::dvec3 d = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
    dirs.push_back(d);
    directions.push_back({d.x, d.y, d.z});
  }
  struct Map {
    std::string path, reading;
  };
  for (const Map& m :
       {Map{royal, "equirect-threejs"}, Map{stage, "equirect-latlong"}, Map{pisa, "cube"}}) {
    SCOPED_TRACE(m.path);
    const nlohmann::json j = bakeIrradiance(shellQuote(m.path));
    ASSERT_TRUE(j.contains("exports"));
    EXPECT_EQ(j["exports"]["map_reading"], m.reading);
    const nlohmann::json& e = j["exports"]["threejs_light_probe"];
    std::ofstream(dir.file("in.json"))
        << nlohmann::json({{"coefficients", e["values"]}, {"directions", directions}});
    const ProcessResult r =
        runNodeOracle("threejs_oracle.mjs", "irradiance " + shellQuote(dir.file("in.json")));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const nlohmann::json out = nlohmann::json::parse(r.out);
    const std::vector<glm::dvec3> irr = rgb(out["irradiance"]), rad = rgb(out["radiance"]);
    ASSERT_EQ(irr.size(), dirs.size());
    const std::vector<glm::dvec3> E = rgb(j["irradiance_sh"]), L = rgb(j["radiance_sh"]);
    const glm::dmat3 q = matrix(e["placement"]);
    double worstE = 0, worstL = 0;
    std::vector<double> y(9);
    for (std::size_t k = 0; k < dirs.size(); ++k) {
      // three.js looks along dirs[k]; Penumbra holds the same texels at Qᵀ·dirs[k].
      const glm::dvec3 n = glm::transpose(q) * dirs[k];
      const glm::dvec3 want = penumbra::core::evaluateIrradiance(3, E, n);
      penumbra::core::shEvaluate(3, n, y.data());
      glm::dvec3 wantL(0);
      for (int i = 0; i < 9; ++i) wantL += L[i] * y[i];
      for (int c = 0; c < 3; ++c) {
        worstE = std::fmax(worstE, std::fabs(irr[k][c] - want[c]) / E[0][c]);
        worstL = std::fmax(worstL, std::fabs(rad[k][c] - wantL[c]) / L[0][c]);
      }
    }
    std::printf(
        "[measured] %s: three.js getIrradianceAt / getAt vs Penumbra (of the mean): "
        "%.2e / %.2e\n",
        m.reading.c_str(), worstE, worstL);
    // three.js's constants have 6 digits (SphericalHarmonics3.js); measured below 1e-6.
    EXPECT_LT(worstE, 5e-6);
    EXPECT_LT(worstL, 5e-6);
  }
}
