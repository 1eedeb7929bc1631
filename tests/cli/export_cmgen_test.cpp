// The Filament export of `penumbra-bake irradiance` against what Filament's own cmgen (Debian
// libfilament-tools 1.9.25) writes for the same file — `cmgen --sh=3 --sh-shader --sh-window=no
// --sh-output=sh.txt MAP` — for each way a map is read (three.js equirect, OpenEXR lat-long, cube
// faces as a cross), and cmgen's sh.txt read back as a scene environment.
//
// Agreement is measured on the lighting, not on single coefficients: the largest difference over
// 4000 directions of Filament's shader polynomial Σ f_i·poly_i(n) between the two sets, relative
// to the mean (f_0) of each channel. cmgen resamples every map into a 256² cube before projecting
// (libs/ibl CubemapUtils::equirectangularToCubemap: nearest source texel at Hammersley points,
// columns and rows scaled by (W−1)/W and (H−1)/H, so the map is stretched by up to one texel) and
// accumulates in float. Reproducing that resampling in numpy from cmgen's source gives cmgen's
// output to 1.8e-5 and differs from Penumbra's exact projection by the amounts measured here, so
// each tolerance below is cmgen's resampling error with a margin (docs/EXPORTS.md). Each test also
// shows that the export in Penumbra's placement (no quarter turn, no mirror) is far outside it.
#include "export_oracle.h"
#include "run_process.h"
#include "test_data.h"

#include <penumbra/bake/env_loader.h>
#include <penumbra/bake/exr_writer.h>
#include <penumbra/core/environment.h>
#include <penumbra/runtime/pack.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

using penumbra::test::ProcessResult;
using penumbra::test::readWholeFile;
using penumbra::test::runCommand;
using penumbra::test::shellQuote;
using penumbra::test::TempDir;
using Sh = std::vector<std::array<double, 3>>;

constexpr double kPi = 3.14159265358979323846;
// Filament's basis constants K_i (IndirectLight.h's A_l^m column) and the clamped-cosine A_l.
constexpr double kK[9] = {0.28209479177387814,  -0.48860251190291992, 0.48860251190291992,
                          -0.48860251190291992, 1.0925484305920791,   -1.0925484305920791,
                          0.31539156525252001,  -1.0925484305920791,  0.54627421529603954};
constexpr double kA[9] = {kPi,     2 * kPi / 3, 2 * kPi / 3, 2 * kPi / 3, kPi / 4,
                          kPi / 4, kPi / 4,     kPi / 4,     kPi / 4};

nlohmann::json bakeIrradiance(const std::string& args) {
  const ProcessResult r = runCommand(shellQuote(PENUMBRA_BAKE) + " irradiance " + args);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  return r.exitCode == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
}

Sh fromJson(const nlohmann::json& rows) {
  Sh out;
  for (const auto& r : rows)
    out.push_back({r[0].get<double>(), r[1].get<double>(), r[2].get<double>()});
  return out;
}

// cmgen's text, read here with sscanf (independent of core::parseCmgenSh).
Sh readCmgen(const std::string& path) {
  Sh out;
  std::istringstream in(readWholeFile(path));
  std::string line;
  while (std::getline(in, line)) {
    std::array<double, 3> v;
    if (std::sscanf(line.c_str(), " (%lf, %lf, %lf)", &v[0], &v[1], &v[2]) == 3) out.push_back(v);
  }
  return out;
}

// cmgen's pre-scaled (or radiance / irradiance) SH of `map`, written in `dir`.
Sh runCmgen(const TempDir& dir, const std::string& map, const std::string& kind = "--sh-shader",
            const std::string& out = "sh.txt") {
  const std::string sh = dir.file(out);
  const ProcessResult r =
      runCommand("cd " + shellQuote(dir.path().string()) + " && " + shellQuote(PENUMBRA_CMGEN) +
                 " -q --sh=3 " + kind + " --sh-window=no --sh-output=" + shellQuote(sh) + " " +
                 shellQuote(map));
  EXPECT_EQ(r.exitCode, 0) << r.err;
  Sh v = readCmgen(sh);
  EXPECT_EQ(v.size(), 9u) << "cmgen wrote no sh.txt for " << map << ": " << r.out << r.err;
  return v;
}

// Pre-scaled values in Penumbra's placement: f_i = E_i·K_i/π from the JSON's irradiance_sh.
Sh unplaced(const nlohmann::json& j) {
  Sh f = fromJson(j["irradiance_sh"]);
  f.resize(9);
  for (int i = 0; i < 9; ++i)
    for (double& x : f[i]) x *= kK[i] / kPi;
  return f;
}

// max over directions and channels of |Σ a_i poly_i(n) − Σ b_i poly_i(n)| / b_0.
double lightingError(const Sh& a, const Sh& b) {
  if (a.size() != 9 || b.size() != 9) return 1e9;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  double worst = 0;
  for (int k = 0; k < 4000; ++k) {
    double x = g(rng), y = g(rng), z = g(rng);
    const double l = std::sqrt(x * x + y * y + z * z);
    x /= l, y /= l, z /= l;
    const double poly[9] = {1, y, z, x, y * x, y * z, 3 * z * z - 1, z * x, x * x - y * y};
    for (int c = 0; c < 3; ++c) {
      double ea = 0, eb = 0;
      for (int i = 0; i < 9; ++i) ea += a[i][c] * poly[i], eb += b[i][c] * poly[i];
      worst = std::fmax(worst, std::fabs(ea - eb) / b[0][c]);
    }
  }
  return worst;
}

// An equirect map written as float EXR (no envmap attribute: both tools read the same floats,
// with three.js's mapping for Penumbra).
std::string asFloatExr(const TempDir& dir, const std::string& map, const std::string& name) {
  penumbra::core::Expected<penumbra::core::EnvironmentMap> env =
      penumbra::bake::loadEnvironment(map, {}, nullptr);
  EXPECT_TRUE(env) << env.status().message();
  const std::string out = dir.file(name);
  if (env) {
    EXPECT_TRUE(penumbra::bake::writeExrRgb(out, env->equirect));
  }
  return out;
}

// The six faces of a face directory as the horizontal cross both tools read (env_loader.h's and
// cmgen's crossToCubemap: +Y above −X +Z +X −Z, −Y below, each block a face as is).
std::string asHorizontalCross(const TempDir& dir, const std::string& faces) {
  penumbra::bake::EnvLoadOptions o;
  o.layout = penumbra::bake::EnvLayout::kFaces;
  penumbra::core::Expected<penumbra::core::EnvironmentMap> env =
      penumbra::bake::loadEnvironment(faces, o, nullptr);
  EXPECT_TRUE(env) << env.status().message();
  if (!env) return "";
  const int n = env->faces[0].width;
  const int block[6][2] = {{2, 1}, {0, 1}, {1, 0}, {1, 2}, {1, 1}, {3, 1}};  // +X −X +Y −Y +Z −Z
  penumbra::core::ImageRgb cross(4 * n, 3 * n);
  for (int f = 0; f < 6; ++f)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x)
        for (int c = 0; c < 3; ++c)
          cross.rgb[((std::size_t(block[f][1] * n + y) * 4 * n) + block[f][0] * n + x) * 3 + c] =
              env->faces[f].rgb[(std::size_t(y) * n + x) * 3 + c];
  const std::string out = dir.file("cross.exr");
  EXPECT_TRUE(penumbra::bake::writeExrRgb(out, cross));
  return out;
}

const nlohmann::json& filament(const nlohmann::json& j) {
  return j["exports"]["filament_irradiance_sh"];
}

}  // namespace

TEST(ExportCmgen, ThreeJsEquirectIsAQuarterTurnForCmgen) {
  PENUMBRA_REQUIRE_ORACLE(PENUMBRA_CMGEN, "cmgen (Debian libfilament-tools)");
  PENUMBRA_REQUIRE_DATA(hdr, "envmaps/royal_esplanade_1k.hdr");
  TempDir dir;
  const std::string exr = asFloatExr(dir, hdr, "royal.exr");
  const nlohmann::json j = bakeIrradiance(shellQuote(exr));
  ASSERT_TRUE(j.contains("exports"));
  EXPECT_EQ(j["exports"]["map_reading"], "equirect-threejs");
  const nlohmann::json& f = filament(j);
  EXPECT_EQ(f["placement"], nlohmann::json::parse("[[0,0,-1],[0,1,0],[1,0,0]]"));
  EXPECT_TRUE(f.contains("cmgen_equivalent"));
  const Sh cmgen = runCmgen(dir, exr);
  const double placed = lightingError(fromJson(f["values"]), cmgen);
  const double penumbraFrame = lightingError(unplaced(j), cmgen);
  std::printf(
      "[measured] royal_esplanade (float EXR) vs cmgen: %.4f of the mean (Penumbra's own "
      "placement: %.3f)\n",
      placed, penumbraFrame);
  EXPECT_LT(placed, 0.02);  // measured 0.013: cmgen's resampling
  EXPECT_GT(penumbraFrame, 0.3);
}

TEST(ExportCmgen, OpenExrLatLongNeedsNoTurnForCmgen) {
  PENUMBRA_REQUIRE_ORACLE(PENUMBRA_CMGEN, "cmgen (Debian libfilament-tools)");
  PENUMBRA_REQUIRE_DATA(exr, "envmaps/StageEnvLatLong.exr");
  TempDir dir;
  const nlohmann::json j = bakeIrradiance(shellQuote(exr));
  ASSERT_TRUE(j.contains("exports"));
  EXPECT_EQ(j["exports"]["map_reading"], "equirect-latlong");
  EXPECT_EQ(filament(j)["placement"], nlohmann::json::parse("[[1,0,0],[0,1,0],[0,0,1]]"));
  const Sh cmgen = runCmgen(dir, exr);
  const double placed = lightingError(fromJson(filament(j)["values"]), cmgen);
  // The quarter turn that three.js-mapped files need would be wrong here.
  const nlohmann::json turned = bakeIrradiance(shellQuote(exr) + " --rotate-y -90");
  ASSERT_TRUE(turned.contains("exports"));
  const double wrong = lightingError(fromJson(filament(turned)["values"]), cmgen);
  std::printf("[measured] StageEnvLatLong vs cmgen: %.4f of the mean (turned a quarter: %.3f)\n",
              placed, wrong);
  // Measured 0.027: cmgen's nearest-texel resampling of the stage's small bright lamps (a third
  // of the energy in 0.1% of the texels) is coarser than on a smooth sky.
  EXPECT_LT(placed, 0.04);
  EXPECT_GT(wrong, 0.3);
}

TEST(ExportCmgen, CubeFacesAreMirroredForCmgen) {
  PENUMBRA_REQUIRE_ORACLE(PENUMBRA_CMGEN, "cmgen (Debian libfilament-tools)");
  PENUMBRA_REQUIRE_DATA(faces, "envmaps/pisa_cube");
  TempDir dir;
  const std::string cross = asHorizontalCross(dir, faces);
  const nlohmann::json j = bakeIrradiance(shellQuote(faces));
  ASSERT_TRUE(j.contains("exports"));
  EXPECT_EQ(j["exports"]["map_reading"], "cube");
  EXPECT_EQ(filament(j)["placement"], nlohmann::json::parse("[[-1,0,0],[0,1,0],[0,0,1]]"));
  const Sh cmgen = runCmgen(dir, cross);
  const double placed = lightingError(fromJson(filament(j)["values"]), cmgen);
  const double penumbraFrame = lightingError(unplaced(j), cmgen);
  std::printf("[measured] pisa_cube vs cmgen on its cross: %.2e of the mean (unmirrored: %.3f)\n",
              placed, penumbraFrame);
  // cmgen copies a 256² cross into its 256² cube texel for texel: only its float sums differ
  // (measured 2.2e-5).
  EXPECT_LT(placed, 1e-4);
  EXPECT_GT(penumbraFrame, 0.3);
}

TEST(ExportCmgen, RadianceHdrFileAgreesWithinRgbeDecoding) {
  PENUMBRA_REQUIRE_ORACLE(PENUMBRA_CMGEN, "cmgen (Debian libfilament-tools)");
  PENUMBRA_REQUIRE_DATA(hdr, "envmaps/royal_esplanade_1k.hdr");
  TempDir dir;
  const nlohmann::json j = bakeIrradiance(shellQuote(hdr));
  ASSERT_TRUE(j.contains("exports"));
  const double placed = lightingError(fromJson(filament(j)["values"]), runCmgen(dir, hdr));
  std::printf("[measured] royal_esplanade_1k.hdr vs cmgen: %.4f of the mean\n", placed);
  // On top of the resampling (0.013), cmgen's Radiance decoder adds half a mantissa step,
  // (m + 0.5)·2^(e−136), where stb_image takes m·2^(e−136): a uniform 1.0 file (RGBE 128 128 128
  // 129) comes out 1.0039 = 128.5/128, and dim channels (small m) gain more. Measured 0.027.
  EXPECT_LT(placed, 0.04);
}

TEST(ExportCmgen, CmgenShTxtIsASceneEnvironment) {
  PENUMBRA_REQUIRE_ORACLE(PENUMBRA_CMGEN, "cmgen (Debian libfilament-tools)");
  PENUMBRA_REQUIRE_DATA(hdr, "envmaps/royal_esplanade_1k.hdr");
  PENUMBRA_REQUIRE_DATA(teapot, "meshes/teapot.obj");
  TempDir dir;
  const std::string exr = asFloatExr(dir, hdr, "royal.exr");
  // The three kinds of file cmgen writes, and the radiance each means (computed here).
  struct Kind {
    const char* name;
    const char* flag;
    int form;  // 0 radiance, 1 irradiance E = A_l·L, 2 pre-scaled f = E·K/π
  };
  const Kind kinds[] = {
      {"radiance", "", 0}, {"irradiance", "--sh-irradiance", 1}, {"prescaled", "--sh-shader", 2}};
  nlohmann::json envs = nlohmann::json::array();
  std::vector<Sh> expected;
  for (const Kind& k : kinds) {
    Sh v = runCmgen(dir, exr, k.flag, std::string(k.name) + ".txt");
    ASSERT_EQ(v.size(), 9u);
    for (int i = 0; i < 9; ++i)
      for (double& x : v[i])
        x = k.form == 0 ? x : k.form == 1 ? x / kA[i] : x * kPi / (kK[i] * kA[i]);
    expected.push_back(v);
    envs.push_back({{"name", k.name}, {"sh", std::string(k.name) + ".txt"}});
  }
  const nlohmann::json scene = {
      {"version", 1},
      {"environments", envs},
      {"objects", {{{"name", "teapot"}, {"mesh", teapot}, {"effects", {{"irradiance", true}}}}}}};
  std::ofstream(dir.file("scene.json")) << scene.dump(2);
  const ProcessResult r =
      runCommand(shellQuote(PENUMBRA_BAKE) + " scene " + shellQuote(dir.file("scene.json")) +
                 " -o " + shellQuote(dir.file("out")) + " --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  double worst = 0, between = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    SCOPED_TRACE(kinds[k].name);
    auto file = penumbra::runtime::PackFile::open(
        dir.file("out/env." + std::string(kinds[k].name) + ".pnb"));
    ASSERT_TRUE(file) << file.status().message();
    ASSERT_TRUE(file->view().hasEnvironment());
    const penumbra::core::EnvironmentLighting lit = file->view().environment();
    EXPECT_EQ(lit.source, std::string(kinds[k].name) + ".txt");
    ASSERT_GE(lit.radiance.size(), 9u);
    for (int i = 0; i < 9; ++i)
      for (int c = 0; c < 3; ++c) {
        worst = std::fmax(worst, std::fabs(lit.radiance[i][c] - expected[k][i][c]) /
                                     std::fabs(expected[k][0][c]));
        between = std::fmax(between, std::fabs(expected[k][i][c] - expected[0][i][c]) /
                                         std::fabs(expected[0][0][c]));
      }
    for (std::size_t i = 9; i < lit.radiance.size(); ++i) EXPECT_EQ(lit.radiance[i].x, 0.0);
  }
  std::printf(
      "[measured] sh.txt scene environments vs the files: %.2e; the three kinds of "
      "cmgen output against each other: %.2e\n",
      worst, between);
  EXPECT_LT(worst, 1e-12);   // the same numbers, through double arithmetic
  EXPECT_LT(between, 1e-6);  // cmgen's float arithmetic (measured 9e-8)
}

TEST(ExportCmgen, ShTxtSceneEnvironmentErrors) {
  PENUMBRA_REQUIRE_DATA(teapot, "meshes/teapot.obj");
  TempDir dir;
  std::ofstream(dir.file("bad.txt")) << "(1, 2, 3); // L00\n(1, 2, 3); // L11\n";
  std::ofstream(dir.file("ok.txt")) << "(1, 2, 3); // L00\n";
  struct Case {
    nlohmann::json env;
    int exitCode;
    std::string message;
  };
  const Case cases[] = {
      {{{"name", "x"}, {"sh", "bad.txt"}}, 3, "bad.txt: line 2: label 'L11'"},
      {{{"name", "x"}, {"sh", "missing.txt"}}, 2, "missing.txt"},
      {{{"name", "x"}, {"sh", "ok.txt"}, {"layout", "equirect"}},
       3,
       "/environments/0/layout: applies to \"map\" only"},
      {{{"name", "x"}, {"sh", "ok.txt"}, {"map", "ok.txt"}},
       3,
       "/environments/0: needs exactly one of \"map\""},
      {{{"name", "x"}}, 3, "/environments/0: needs exactly one of \"map\""},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.env.dump());
    const nlohmann::json scene = {
        {"version", 1},
        {"environments", {c.env}},
        {"objects", {{{"name", "t"}, {"mesh", teapot}, {"effects", {{"irradiance", true}}}}}}};
    std::ofstream(dir.file("scene.json")) << scene.dump();
    const ProcessResult r =
        runCommand(shellQuote(PENUMBRA_BAKE) + " scene " + shellQuote(dir.file("scene.json")) +
                   " -o " + shellQuote(dir.file("out")) + " --quiet");
    EXPECT_EQ(r.exitCode, c.exitCode) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}
