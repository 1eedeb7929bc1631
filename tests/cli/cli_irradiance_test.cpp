// penumbra-bake irradiance, end to end: JSON for every map in ../shared/data/envmaps, the numbers
// that can be checked against published or analytic values, and every bad-input class.
#include "run_process.h"
#include "test_data.h"

#include <ImfRgbaFile.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <limits>

namespace {

using penumbra::test::ProcessResult;
using penumbra::test::runCommand;
using penumbra::test::shellQuote;
using penumbra::test::TempDir;

constexpr double kPi = 3.14159265358979323846;

ProcessResult bake(const std::string& args) {
  return runCommand(shellQuote(PENUMBRA_BAKE) + " irradiance " + args);
}

nlohmann::json bakeJson(const std::string& args) {
  const ProcessResult r = bake(args);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

void writeFile(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// Every field the issue asks for, with the sizes the order implies.
void expectWellFormed(const nlohmann::json& j, int order) {
  ASSERT_TRUE(j.contains("convention"));
  EXPECT_TRUE(j["convention"].contains("basis"));
  EXPECT_EQ(j["order"].get<int>(), order);
  ASSERT_EQ(j["radiance_sh"].size(), std::size_t(order * order));
  ASSERT_EQ(j["irradiance_sh"].size(), std::size_t(order * order));
  EXPECT_EQ(j["radiance_sh"][0].size(), 3u);
  EXPECT_TRUE(j["window"].contains("mode"));
  EXPECT_EQ(j["window"]["factors"].size(), std::size_t(order));
  EXPECT_GT(j["texels"].get<double>(), 0);
  EXPECT_GE(j["nonfinite_texels"].get<double>(), 0);
  EXPECT_GE(j["negative_texels"].get<double>(), 0);
  EXPECT_FALSE(j.contains("seconds")) << "timing only with --timing (the JSON is deterministic)";
  EXPECT_NEAR(j["solid_angle"].get<double>(), 4 * kPi, 1e-6);
}

TEST(CliIrradiance, EveryRealMapGivesItsJson) {
  for (const char* map : {"envmaps/pedestrian_overpass_1k.hdr", "envmaps/royal_esplanade_1k.hdr",
                          "envmaps/spot1Lux.hdr", "envmaps/blender_courtyard.exr",
                          "envmaps/StageEnvLatLong.exr", "envmaps/pisa_cube"}) {
    SCOPED_TRACE(map);
    PENUMBRA_REQUIRE_DATA(path, map);
    const nlohmann::json j = bakeJson(shellQuote(path));
    expectWellFormed(j, 3);
    // No window by default: E_lm = A_l L_lm with A = π, 2π/3, π/4 (RH01).
    const double a[3] = {kPi, 2 * kPi / 3, kPi / 4};
    for (int i = 0; i < 9; ++i) {
      const int l = i == 0 ? 0 : (i < 4 ? 1 : 2);
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(j["irradiance_sh"][i][c].get<double>(),
                    a[l] * j["radiance_sh"][i][c].get<double>(),
                    1e-9 * (1 + std::fabs(j["irradiance_sh"][i][c].get<double>())));
    }
  }
}

TEST(CliIrradiance, SingleTexelLightMatchesItsPublishedEnergy) {
  // MANIFEST: one texel of 26368 at (597, 213) of 1024×512; its integral is 0.959.
  PENUMBRA_REQUIRE_DATA(path, "envmaps/spot1Lux.hdr");
  const nlohmann::json j = bakeJson(shellQuote(path));
  const double y00 = 0.5 / std::sqrt(kPi);
  EXPECT_NEAR(j["radiance_sh"][0][0].get<double>(), 0.959 * y00, 0.002);
  // Direction of that texel (three.js mapping); the band-1 signs follow −y, +z, −x.
  const double u = (597 + 0.5) / 1024, v = 1 - (213 + 0.5) / 512;
  const double az = 2 * kPi * (u - 0.5), el = kPi * (v - 0.5);
  const double d[3] = {std::cos(el) * std::cos(az), std::sin(el), std::cos(el) * std::sin(az)};
  const double k = 0.959 * std::sqrt(3 / (4 * kPi));
  EXPECT_NEAR(j["radiance_sh"][1][0].get<double>(), -k * d[1], 0.003);
  EXPECT_NEAR(j["radiance_sh"][2][0].get<double>(), k * d[2], 0.003);
  EXPECT_NEAR(j["radiance_sh"][3][0].get<double>(), -k * d[0], 0.003);
  EXPECT_EQ(j["nonfinite_texels"].get<int>(), 0);
}

TEST(CliIrradiance, RotateYMovesTheLightByTheRightHandRule) {
  PENUMBRA_REQUIRE_DATA(path, "envmaps/spot1Lux.hdr");
  const nlohmann::json a = bakeJson(shellQuote(path));
  const nlohmann::json b = bakeJson(shellQuote(path) + " --rotate-y 90");
  // Direction from band 1: d ∝ (−L11, −L1−1, L10). R_y(90°)·(x, y, z) = (z, y, −x).
  auto dir = [](const nlohmann::json& j) {
    return std::array<double, 3>{-j["radiance_sh"][3][0].get<double>(),
                                 -j["radiance_sh"][1][0].get<double>(),
                                 j["radiance_sh"][2][0].get<double>()};
  };
  const auto da = dir(a), db = dir(b);
  EXPECT_NEAR(db[0], da[2], 1e-9);
  EXPECT_NEAR(db[1], da[1], 1e-9);
  EXPECT_NEAR(db[2], -da[0], 1e-9);
}

TEST(CliIrradiance, AutoWindowKeepsASunNonNegative) {
  PENUMBRA_REQUIRE_DATA(path, "envmaps/spot1Lux.hdr");
  const nlohmann::json none = bakeJson(shellQuote(path) + " --order 5");
  EXPECT_LT(none["window"]["min_irradiance"].get<double>(), 0) << "the test needs ringing";
  const nlohmann::json j = bakeJson(shellQuote(path) + " --order 5 --window auto");
  expectWellFormed(j, 5);
  EXPECT_EQ(j["window"]["mode"], "auto");
  EXPECT_GE(j["window"]["min_irradiance"].get<double>(), 0);
  EXPECT_LT(j["window"]["factors"][4].get<double>(), 1);
  for (const char* w : {"hann", "lanczos"}) {
    const nlohmann::json k = bakeJson(shellQuote(path) + " --order 4 --window " + w);
    EXPECT_EQ(k["window"]["mode"], w);
    EXPECT_DOUBLE_EQ(k["window"]["factors"][0].get<double>(), 1.0);
  }
}

TEST(CliIrradiance, NegativeTexelsOfLossyExrAreCountedOrClamped) {
  PENUMBRA_REQUIRE_DATA(path, "envmaps/blender_courtyard.exr");
  const nlohmann::json j = bakeJson(shellQuote(path));
  EXPECT_GT(j["negative_texels"].get<int>(), 1000);  // MANIFEST: about 1,188
  EXPECT_LT(j["negative_texels"].get<int>(), 1400);
  const nlohmann::json c = bakeJson(shellQuote(path) + " --clamp-negative");
  EXPECT_GT(c["radiance_sh"][0][0].get<double>(), j["radiance_sh"][0][0].get<double>());
}

TEST(CliIrradiance, OutputFileReplacesTheOldOneWhole) {
  PENUMBRA_REQUIRE_DATA(path, "envmaps/royal_esplanade_1k.hdr");
  TempDir dir;
  const std::string out = dir.file("sh.json");
  writeFile(out, "old");
  const ProcessResult r = bake(shellQuote(path) + " -o " + shellQuote(out));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(r.out.empty());
  const nlohmann::json j = nlohmann::json::parse(penumbra::test::readWholeFile(out));
  expectWellFormed(j, 3);
  std::size_t files = 0;
  for (auto& e : std::filesystem::directory_iterator(dir.path())) files += e.is_regular_file();
  EXPECT_EQ(files, 1u) << "a temporary file was left behind";
}

void writeExr(const std::string& path, int w, int h, float value, int nanTexels) {
  std::vector<Imf::Rgba> px(std::size_t(w) * h, Imf::Rgba(value, value, value, 1));
  for (int i = 0; i < nanTexels; ++i)
    px[i * 7] = Imf::Rgba(std::numeric_limits<float>::quiet_NaN(), 0, 0, 1);
  Imf::RgbaOutputFile file(path.c_str(), w, h, Imf::WRITE_RGBA);
  file.setFrameBuffer(px.data(), 1, w);
  file.writePixels(h);
}

TEST(CliIrradiance, ExportsAreLabelledWithTheirEngineFrameAndQuantity) {
  // docs/CONVENTIONS.md "Exports to other engines"; the values themselves are tested against the
  // engines' tools in tests/cli/export_*_test.cpp.
  struct Map {
    const char* path;
    const char* reading;
  };
  for (const Map m :
       {Map{"envmaps/royal_esplanade_1k.hdr", "equirect-threejs"},
        Map{"envmaps/StageEnvLatLong.exr", "equirect-latlong"}, Map{"envmaps/pisa_cube", "cube"}}) {
    SCOPED_TRACE(m.path);
    PENUMBRA_REQUIRE_DATA(path, m.path);
    const nlohmann::json e = bakeJson(shellQuote(path))["exports"];
    EXPECT_EQ(e["map_reading"], m.reading);
    for (const char* key : {"filament_irradiance_sh", "unity", "threejs_light_probe"}) {
      SCOPED_TRACE(key);
      for (const char* label : {"api", "quantity", "frame", "placement"})
        EXPECT_TRUE(e[key].contains(label)) << label;
      // The placement is orthogonal: Q·Qᵀ = I.
      const nlohmann::json& q = e[key]["placement"];
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
          double dot = 0;
          for (int k = 0; k < 3; ++k) dot += q[r][k].get<double>() * q[c][k].get<double>();
          EXPECT_NEAR(dot, r == c ? 1.0 : 0.0, 1e-15);
        }
    }
    EXPECT_TRUE(e["ramamoorthi_hanrahan_radiance_sh"].contains("frame"));
    EXPECT_EQ(e["filament_irradiance_sh"]["values"].size(), 9u);
    EXPECT_EQ(e["threejs_light_probe"]["values"].size(), 9u);
    EXPECT_NE(e["unity"]["frame"].get<std::string>().find("left-handed"), std::string::npos);
    EXPECT_TRUE(e["filament_irradiance_sh"].contains("cmgen_equivalent"));
  }
  // cmgen's own output is comparable only unwindowed and unrotated.
  PENUMBRA_REQUIRE_DATA(royal, "envmaps/royal_esplanade_1k.hdr");
  for (const char* extra : {" --window hann", " --rotate-y 30"}) {
    const nlohmann::json e = bakeJson(shellQuote(royal) + extra)["exports"];
    EXPECT_FALSE(e["filament_irradiance_sh"].contains("cmgen_equivalent")) << extra;
  }
  // Below order 3 there is nothing to export.
  EXPECT_FALSE(bakeJson(shellQuote(royal) + " --order 2").contains("exports"));
}

struct BadCase {
  std::string name;
  std::string args;
  int exitCode;
  std::string message;  // a part of the stderr line
};

TEST(CliIrradiance, BadInputsGiveTheirExitCodeAndMessage) {
  PENUMBRA_REQUIRE_DATA(stage, "envmaps/StageEnvLatLong.exr");
  PENUMBRA_REQUIRE_DATA(royal, "envmaps/royal_esplanade_1k.hdr");
  TempDir dir;
  writeFile(dir.file("text.hdr"), "this is not an image\n");
  const std::string stageBytes = penumbra::test::readWholeFile(stage);
  writeFile(dir.file("truncated.exr"), stageBytes.substr(0, stageBytes.size() / 2));
  const std::string royalBytes = penumbra::test::readWholeFile(royal);
  writeFile(dir.file("truncated.hdr"), royalBytes.substr(0, royalBytes.size() / 3));
  writeFile(dir.file("zero.hdr"), "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 0 +X 0\n");
  writeExr(dir.file("nan.exr"), 64, 32, 1.0f, 5);
  writeExr(dir.file("fine.exr"), 64, 32, 1.0f, 0);
  std::filesystem::create_directories(dir.file("emptydir"));

  const std::vector<BadCase> cases = {
      {"missing file", shellQuote(dir.file("nope.hdr")), 2, "nope.hdr"},
      {"not an image", shellQuote(dir.file("text.hdr")), 3, "text.hdr"},
      {"truncated EXR", shellQuote(dir.file("truncated.exr")), 3, "truncated.exr"},
      {"truncated HDR", shellQuote(dir.file("truncated.hdr")), 3, "truncated.hdr"},
      {"zero size", shellQuote(dir.file("zero.hdr")), 3, "zero.hdr"},
      {"wrong aspect for layout", shellQuote(royal) + " --layout hcross", 3, "royal_esplanade"},
      {"NaN texels", shellQuote(dir.file("nan.exr")), 3, "non-finite"},
      {"face directory without faces", shellQuote(dir.file("emptydir")), 2, "emptydir"},
      {"order out of range", shellQuote(dir.file("fine.exr")) + " --order 0", 1, "order"},
      {"unknown window", shellQuote(dir.file("fine.exr")) + " --window gauss", 1, "gauss"},
      {"unknown layout", shellQuote(dir.file("fine.exr")) + " --layout sphere", 1, "sphere"},
      {"no map", "", 1, "MAP"},
      {"output in a missing directory",
       shellQuote(dir.file("fine.exr")) + " -o " + shellQuote(dir.file("no/such/dir/x.json")), 2,
       "x.json"},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.name);
    const ProcessResult r = bake(c.args);
    EXPECT_EQ(r.exitCode, c.exitCode) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
  }
  // The same NaN map is accepted when asked, and the texels are counted.
  const nlohmann::json j = bakeJson(shellQuote(dir.file("nan.exr")) + " --replace-nonfinite");
  EXPECT_EQ(j["nonfinite_texels"].get<int>(), 5);
}

}  // namespace
