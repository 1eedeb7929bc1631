// penumbra-bake prt → info → relight, end to end, against references computed here without any
// Penumbra code: the 9 closed-form SH written out below, A_l = π, 2π/3, π/4, stb_image's decode of
// the map and the three.js texel mapping with its exact solid angles.
#include "run_process.h"
#include "test_data.h"

#include <gtest/gtest.h>
#include <stb_image.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <sstream>

namespace {

using penumbra::test::ProcessResult;
using penumbra::test::readWholeFile;
using penumbra::test::runCommand;
using penumbra::test::shellQuote;
using penumbra::test::TempDir;

constexpr double kPi = 3.14159265358979323846;

ProcessResult bake(const std::string& args) {
  return runCommand(shellQuote(PENUMBRA_BAKE) + " " + args);
}

// docs/CONVENTIONS.md's table, Condon–Shortley phase included.
std::array<double, 9> sh9(double x, double y, double z) {
  return {0.282094791773878,
          -0.488602511902920 * y,
          0.488602511902920 * z,
          -0.488602511902920 * x,
          1.092548430592079 * x * y,
          -1.092548430592079 * y * z,
          0.315391565252520 * (3 * z * z - 1),
          -1.092548430592079 * x * z,
          0.546274215296040 * (x * x - y * y)};
}
constexpr double kA[9] = {kPi,     2 * kPi / 3, 2 * kPi / 3, 2 * kPi / 3, kPi / 4,
                          kPi / 4, kPi / 4,     kPi / 4,     kPi / 4};

struct Csv {
  std::vector<std::string> object;
  std::vector<std::array<double, 7>> row;  // index, x, y, z, r, g, b
};

Csv parseCsv(const std::string& text) {
  Csv csv;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "object,index,x,y,z,r,g,b");
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string name, cell;
    std::getline(fields, name, ',');
    std::array<double, 7> r{};
    for (double& v : r) {
      std::getline(fields, cell, ',');
      v = std::stod(cell);
    }
    csv.object.push_back(name);
    csv.row.push_back(r);
  }
  return csv;
}

class CliPrt : public ::testing::Test {
 protected:
  TempDir dir;
};

TEST_F(CliPrt, UnshadowedTeapotIsTheAnalyticTransferAndRelightsToTheProjectedIrradiance) {
  PENUMBRA_REQUIRE_DATA(teapot, "meshes/teapot.obj");
  PENUMBRA_REQUIRE_DATA(map, "envmaps/royal_esplanade_1k.hdr");
  const std::string pack = dir.file("teapot.pnb"), report = dir.file("r.json"),
                    dep = dir.file("teapot.d");
  ProcessResult r =
      bake("prt " + shellQuote(teapot) + " --mode unshadowed --order 3 -o " + shellQuote(pack) +
           " --report " + shellQuote(report) + " --depfile " + shellQuote(dep) + " --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << "--quiet prints nothing: " << r.err;

  const nlohmann::json rep = nlohmann::json::parse(readWholeFile(report));
  EXPECT_EQ(rep["rays_cast"].get<long>(), 0);
  ASSERT_FALSE(rep["skipped"].empty());
  EXPECT_NE(rep["skipped"][0].get<std::string>().find("analytic"), std::string::npos);
  EXPECT_EQ(rep["objects"][0]["vertices"].get<int>(), 3241);  // 3,644 minus 403 welded
  EXPECT_EQ(readWholeFile(dep), pack + ": " + teapot + "\n");

  // info: the stored transfer of the first vertices equals (ρ/π)·A_l·Y_lm(n), ρ = 0.8 (grey,
  // so one channel).
  r = bake("info " + shellQuote(pack) + " --vertices 0:6");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const nlohmann::json info = nlohmann::json::parse(r.out);
  ASSERT_EQ(info["objects"].size(), 1u);
  const nlohmann::json& obj = info["objects"][0];
  EXPECT_EQ(obj["order"].get<int>(), 3);
  EXPECT_EQ(obj["channels"].get<int>(), 1);
  EXPECT_EQ(info["metadata"]["settings"]["mode"], "unshadowed");
  ASSERT_EQ(obj["vertices"].size(), 6u);
  for (const nlohmann::json& v : obj["vertices"]) {
    const auto n = v["normal"];
    const auto y = sh9(n[0].get<double>(), n[1].get<double>(), n[2].get<double>());
    ASSERT_EQ(v["transfer"].size(), 9u);
    for (int i = 0; i < 9; ++i)
      EXPECT_NEAR(v["transfer"][i].get<double>(), 0.8 / kPi * kA[i] * y[i], 2e-7) << i;
  }

  // relight: B = Σ L_i T_i = (ρ/π) Σ A_l L_lm Y_lm(n), with L_lm projected here from stb's decode.
  int w = 0, h = 0, comp = 0;
  float* px = stbi_loadf(map.c_str(), &w, &h, &comp, 3);
  ASSERT_NE(px, nullptr);
  std::array<std::array<long double, 3>, 9> L{};
  for (int j = 0; j < h; ++j) {
    const double eTop = kPi * (0.5 - double(j) / h), eBottom = kPi * (0.5 - double(j + 1) / h);
    const double dOmega = 2 * kPi / w * (std::sin(eTop) - std::sin(eBottom));
    const double e = kPi * (0.5 - (j + 0.5) / h);
    for (int i = 0; i < w; ++i) {
      const double a = 2 * kPi * ((i + 0.5) / w - 0.5);
      const auto y = sh9(std::cos(e) * std::cos(a), std::sin(e), std::cos(e) * std::sin(a));
      const float* p = px + 3 * (std::size_t(j) * w + i);
      for (int k = 0; k < 9; ++k)
        for (int c = 0; c < 3; ++c) L[k][c] += (long double)p[c] * y[k] * dOmega;
    }
  }
  stbi_image_free(px);

  r = bake("relight " + shellQuote(pack) + " --env " + shellQuote(map));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const Csv csv = parseCsv(r.out);
  ASSERT_EQ(csv.row.size(), 3241u);
  for (std::size_t v = 0; v < 6; ++v) {
    const auto n = obj["vertices"][v]["normal"];
    const auto y = sh9(n[0].get<double>(), n[1].get<double>(), n[2].get<double>());
    for (int c = 0; c < 3; ++c) {
      long double b = 0;
      for (int k = 0; k < 9; ++k) b += L[k][c] * kA[k] * y[k];
      b *= 0.8 / kPi;
      EXPECT_NEAR(csv.row[v][4 + c], double(b), 1e-5 * std::fabs(double(b)) + 1e-6) << v;
    }
    EXPECT_NEAR(csv.row[v][1], obj["vertices"][v]["position"][0].get<double>(), 1e-6);
  }
}

TEST_F(CliPrt, ShadowedAndInterreflectedReportWhatTheyDid) {
  PENUMBRA_REQUIRE_DATA(suzi, "meshes/suzi_draco.glb");
  const std::string pack = dir.file("s.pnb"), report = dir.file("s.json");
  ProcessResult r = bake("prt " + shellQuote(suzi) +
                         " --mode interreflected --bounces 2 --rays 64 --order 4 --rgb -o " +
                         shellQuote(pack) + " --report " + shellQuote(report));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("penumbra-bake prt:"), std::string::npos) << "a progress line";
  const nlohmann::json rep = nlohmann::json::parse(readWholeFile(report));
  EXPECT_GT(rep["rays_cast"].get<double>(), 7000 * 16);
  EXPECT_GT(rep["rays_occluded"].get<double>(), 0);  // Suzanne's ears and brows shadow her
  EXPECT_EQ(rep["seconds"]["bounces"].size(), 2u);
  EXPECT_GT(rep["rays_per_second"].get<double>(), 0);
  EXPECT_EQ(rep["settings"]["channels"].get<int>(), 3);
  r = bake("info " + shellQuote(pack) + " --vertices 10:11");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const nlohmann::json info = nlohmann::json::parse(r.out);
  EXPECT_EQ(info["objects"][0]["vertices"][0]["transfer"].size(), 16u);
  EXPECT_EQ(info["objects"][0]["vertices"][0]["transfer"][0].size(), 3u);
}

TEST_F(CliPrt, BadInputsGiveTheirExitCodeAndMessage) {
  PENUMBRA_REQUIRE_DATA(teapot, "meshes/teapot.obj");
  PENUMBRA_REQUIRE_DATA(map, "envmaps/spot1Lux.hdr");
  const std::string pack = dir.file("t.pnb");
  ASSERT_EQ(
      bake("prt " + shellQuote(teapot) + " --mode unshadowed -o " + shellQuote(pack)).exitCode, 0);
  { std::ofstream(dir.file("junk.pnb")) << "not a pack at all, just text"; }
  struct Case {
    const char* name;
    std::string args;
    int code;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"missing mesh", "prt " + shellQuote(dir.file("nope.obj")) + " -o x.pnb", 2, "nope.obj"},
      {"order too high", "prt " + shellQuote(teapot) + " --order 9 -o x.pnb", 1, "order"},
      {"unknown mode", "prt " + shellQuote(teapot) + " --mode glossy -o x.pnb", 1, "glossy"},
      {"albedo out of range", "prt " + shellQuote(teapot) + " --albedo 2,0,0 -o x.pnb", 1,
       "albedo"},
      {"albedo with two values", "prt " + shellQuote(teapot) + " --albedo 0.5,0.5 -o x.pnb", 1,
       "albedo"},
      {"no output", "prt " + shellQuote(teapot), 1, "output"},
      {"info on a missing pack", "info " + shellQuote(dir.file("no.pnb")), 2, "no.pnb"},
      {"info on text", "info " + shellQuote(dir.file("junk.pnb")), 3, "junk.pnb"},
      {"info bad range", "info " + shellQuote(pack) + " --vertices 5:2", 1, "--vertices"},
      {"info range past the end", "info " + shellQuote(pack) + " --vertices 0:99999", 1, "past"},
      {"info unknown object", "info " + shellQuote(pack) + " --object kettle", 1, "kettle"},
      {"relight missing map",
       "relight " + shellQuote(pack) + " --env " + shellQuote(dir.file("m.hdr")), 2, "m.hdr"},
      {"relight junk pack",
       "relight " + shellQuote(dir.file("junk.pnb")) + " --env " + shellQuote(map), 3, "junk.pnb"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const ProcessResult r = bake(c.args);
    EXPECT_EQ(r.exitCode, c.code) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
  }
}

}  // namespace
