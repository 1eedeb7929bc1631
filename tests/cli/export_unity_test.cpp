// The Unity export of `penumbra-bake irradiance` (exports.unity) in Unity's frame: Unity's
// published SH9 polynomial, ShadeSH9 (UnityCG.cginc: SHEvalLinearL0L1 + SHEvalLinearL2, written
// out below), evaluated at the mirrored direction n_unity = (−x, y, z) that a glTF importer for
// Unity gives a glTF direction n, against Penumbra's irradiance E(n)/π — on every real map.
#include "run_process.h"
#include "test_data.h"

#include <penumbra/core/sh_irradiance.h>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace {

using penumbra::test::ProcessResult;
using penumbra::test::runCommand;
using penumbra::test::shellQuote;

constexpr double kPi = 3.14159265358979323846;

struct UnitySh {
  glm::dvec4 a[3], b[3], c;
};

UnitySh fromJson(const nlohmann::json& u) {
  auto v4 = [](const nlohmann::json& v) {
    return glm::dvec4(v[0].get<double>(), v[1].get<double>(), v[2].get<double>(),
                      v[3].get<double>());
  };
  return {{v4(u["SHAr"]), v4(u["SHAg"]), v4(u["SHAb"])},
          {v4(u["SHBr"]), v4(u["SHBg"]), v4(u["SHBb"])},
          v4(u["SHC"])};
}

// ShadeSH9(half4(normal, 1)) in Unity's frame.
glm::dvec3 shadeSH9(const UnitySh& s, const glm::dvec3& n) {
  const glm::dvec4 n1(n, 1.0);
  const glm::dvec4 vB(n.x * n.y, n.y * n.z, n.z * n.z, n.z * n.x);  // normal.xyzz * normal.yzzx
  const double vC = n.x * n.x - n.y * n.y;
  glm::dvec3 out;
  for (int ch = 0; ch < 3; ++ch) {
    const glm::dvec4& a = s.a[ch];
    const glm::dvec4& b = s.b[ch];
    out[ch] = (a.x * n1.x + a.y * n1.y + a.z * n1.z + a.w * n1.w) +
              (b.x * vB.x + b.y * vB.y + b.z * vB.z + b.w * vB.w) + s.c[ch] * vC;
  }
  return out;
}

}  // namespace

TEST(ExportUnity, ShadeSH9AtMirroredDirectionsIsPenumbrasIrradianceOverPi) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g;
  for (const char* map :
       {"envmaps/royal_esplanade_1k.hdr", "envmaps/pedestrian_overpass_1k.hdr",
        "envmaps/StageEnvLatLong.exr", "envmaps/pisa_cube", "envmaps/spot1Lux.hdr"}) {
    SCOPED_TRACE(map);
    PENUMBRA_REQUIRE_DATA(path, map);
    const ProcessResult r =
        runCommand(shellQuote(PENUMBRA_BAKE) + " irradiance " + shellQuote(path));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    const nlohmann::json& u = j["exports"]["unity"];
    EXPECT_NE(u["frame"].get<std::string>().find("left-handed"), std::string::npos);
    EXPECT_EQ(u["placement"], nlohmann::json::parse("[[-1,0,0],[0,1,0],[0,0,1]]"));
    const UnitySh sh = fromJson(u);
    EXPECT_EQ(sh.c.w, 1.0);
    std::vector<glm::dvec3> E;
    for (const auto& e : j["irradiance_sh"])
      E.emplace_back(e[0].get<double>(), e[1].get<double>(), e[2].get<double>());
    double mean = 0;
    for (int c = 0; c < 3; ++c) mean = std::fmax(mean, E[0][c] * 0.28209479177387814 / kPi);
    double worst = 0, unmirrored = 0;
    for (int k = 0; k < 2000; ++k) {
      const glm::dvec3 n = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
      const glm::dvec3 want = penumbra::core::evaluateIrradiance(3, E, n) / kPi;
      const glm::dvec3 got = shadeSH9(sh, glm::dvec3(-n.x, n.y, n.z));
      const glm::dvec3 same = shadeSH9(sh, n);
      for (int c = 0; c < 3; ++c) {
        worst = std::fmax(worst, std::fabs(got[c] - want[c]) / mean);
        unmirrored = std::fmax(unmirrored, std::fabs(same[c] - want[c]) / mean);
      }
    }
    std::printf(
        "[measured] %s: ShadeSH9(-x, y, z) vs E(n)/pi: %.2e of the mean (at n itself: "
        "%.3f)\n",
        map, worst, unmirrored);
    EXPECT_LT(worst, 1e-12);
    EXPECT_GT(unmirrored, 0.05);  // every map here has light off the x = 0 plane
  }
}
