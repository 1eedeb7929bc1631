// penumbra-editor as a lighting artist uses it, under xvfb-run: a baked scene of a teapot on a
// floor whose refinement budget runs out. Each test drives one scripted session and reads what
// the editor wrote — its report (per-object numbers, warnings, layout), its view and whole-window
// screenshots and the scene file it saved — and checks them against independent facts: the
// ray-traced reference (tests/unit/reference_radiance_test.cpp checks it against closed forms),
// the window's own pixels, the scene file as written, the bake's own outputs.
#include "png_file.h"
#include "run_process.h"
#include "test_data.h"

#include <penumbra/bake/image_writer.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace penumbra::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

void writeText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

json readJson(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return json::parse(s.str(), nullptr, false);
}

std::string editorCommand(const std::string& args) {
  return shellQuote(PENUMBRA_XVFB_WRAPPER) + " " + shellQuote(PENUMBRA_EDITOR_EXE) + " " + args;
}

const json* objectNamed(const json& report, const std::string& name) {
  for (const json& o : report["objects"])
    if (o["name"] == name) return &o;
  return nullptr;
}

bool hasWarning(const json& report, const std::string& kind, const std::string& text) {
  for (const json& w : report["warnings"])
    if (w["kind"] == kind && w["text"].get<std::string>().find(text) != std::string::npos)
      return true;
  return false;
}

class EditorArtistTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    const TempDir& d = *dir_;
    // The mesh is a copy the test may age (stale packs).
    std::error_code ec;
    fs::copy_file(dataPath("meshes/teapot.obj"), d.file("teapot.obj"), ec);
    sceneText_ =
        json{{"version", 1},
             {"name", "artist"},
             {"environments",
              {{{"name", "esplanade"}, {"map", dataPath("envmaps/royal_esplanade_1k.hdr")}},
               {{"name", "court"}, {"map", dataPath("envmaps/blender_courtyard.exr")}}}},
             {"objects",
              {{{"name", "pot"},
                {"mesh", "teapot.obj"},
                {"albedo", {0.7, 0.5, 0.3}},
                {"effects", {{"shadowed", {{"order", 4}, {"rays", 128}}}}}},
               {{"name", "floor"},
                {"mesh", "/usr/share/assimp/models/OFF/Cube.off"},
                {"transform", {{"translation", {0, -0.1, 0}}, {"scale", {12, 0.2, 10}}}},
                {"albedo", {0.6, 0.6, 0.6}},
                {"effects",
                 {{"shadowed",
                   {{"order", 4},
                    {"rays", 128},
                    {"refine", {{"max_vertices", 600}, {"min_edge", 0.05}}}}}}}}}}}
            .dump(2);
    writeText(d.file("scene.json"), sceneText_);
    bake_ =
        runCommand(shellQuote(PENUMBRA_BAKE_EXE) + " scene " + shellQuote(d.file("scene.json")) +
                   " -o " + shellQuote(d.file("out")) + " --quiet");
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  void SetUp() override {
    PENUMBRA_REQUIRE_DATA(mesh, "meshes/teapot.obj");
    PENUMBRA_REQUIRE_DATA(map, "envmaps/royal_esplanade_1k.hdr");
    ASSERT_EQ(bake_.exitCode, 0) << bake_.err;
  }
  // Runs `script` on the baked scene (extra editor arguments in `args`); false when skipped.
  static ProcessResult edit(const std::string& script, const std::string& args = "") {
    writeText(dir_->file("script.txt"), script);
    return runCommand(editorCommand(shellQuote(dir_->file("out")) + " " + args + " --script " +
                                    shellQuote(dir_->file("script.txt"))));
  }
  static TempDir* dir_;
  static ProcessResult bake_;
  static std::string sceneText_;
};
TempDir* EditorArtistTest::dir_ = nullptr;
ProcessResult EditorArtistTest::bake_;
std::string EditorArtistTest::sceneText_;

// Layout: the panel column is the window's left, the view its own region; the view region of
// the whole-window screenshot is the view screenshot, and the scene is framed inside it.
TEST_F(EditorArtistTest, TheViewIsItsOwnRegionAndFramesTheScene) {
  const TempDir& d = *dir_;
  const ProcessResult r = edit("size 320 240\npanel 300\nbackground grey\nframes 3\nscreenshot " +
                               d.file("view.png") + "\nscreenshot-window " + d.file("window.png") +
                               "\nreport " + d.file("layout.json") + "\nquit\n");
  if (r.exitCode == 77) GTEST_SKIP() << r.err;
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  const json report = readJson(d.file("layout.json"));
  EXPECT_EQ(report["layout"]["view_region"], json({300, 0, 320, 240}));
  EXPECT_EQ(report["layout"]["window"], json({620, 240}));
  const Png view = loadPng(d.file("view.png")), window = loadPng(d.file("window.png"));
  ASSERT_EQ(view.width, 320);
  ASSERT_EQ(window.width, 620);
  ASSERT_EQ(window.height, 240);
  // The window's view region shows the view (GPU tone mapping against the CPU's: rounding).
  double sum = 0;
  int worst = 0;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x)
      for (int c = 0; c < 3; ++c) {
        const int e = std::abs(int(view.at(x, y)[c]) - int(window.at(300 + x, y)[c]));
        sum += e;
        worst = std::max(worst, e);
      }
  EXPECT_LT(sum / (320.0 * 240 * 3), 0.5);
  EXPECT_LE(worst, 3);
  // The panel is not the scene: its pixels differ from the grey background the view has there.
  std::size_t panelDiffers = 0;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 300; ++x)
      panelDiffers += std::abs(int(window.at(x, y)[0]) - int(view.at(0, 0)[0])) > 8;
  EXPECT_GT(panelDiffers, 300u * 240u / 2);
  // Framed: the objects' pixels (not the grey) lie inside the view, about its centre.
  int x0 = 320, x1 = -1, y0 = 240, y1 = -1;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x)
      if (!std::equal(view.at(x, y), view.at(x, y) + 3, view.at(0, 0))) {
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
        y0 = std::min(y0, y);
        y1 = std::max(y1, y);
      }
  ASSERT_GE(x1, 0) << "nothing drawn";
  EXPECT_GT(x0, 0);
  EXPECT_LT(x1, 319);
  EXPECT_NEAR(0.5 * (x0 + x1), 160, 320 * 0.15);
  EXPECT_GT(x1 - x0, 320 / 3);  // and large enough to see
}

// Honest numbers: each object's estimate comes from its own transfer, so the teapot and the
// floor differ; against the ray-traced reference (complete, one ray per texel of a 6×16² cube)
// the estimate is within a factor 3 of the measured error at the baked order and at order 2, and
// both grow when the order drops. Warnings: the floor's refinement budget (the bake's report) and
// the error budget.
TEST_F(EditorArtistTest, NumbersAreEachObjectsOwnAndTrackTheReference) {
  const TempDir& d = *dir_;
  const ProcessResult r = edit(
      "size 240 180\nbudget 0.0001\nframes 2\nreference on 16\n"
      "reference-wait\nreport " +
      d.file("order4.json") + "\noverride pot sh 2\noverride floor sh 2\nframes 2\nreport " +
      d.file("order2.json") + "\nview difference\nframes 2\nscreenshot " +
      d.file("difference.png") + "\nquit\n");
  if (r.exitCode == 77) GTEST_SKIP() << r.err;
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  const json o4 = readJson(d.file("order4.json")), o2 = readJson(d.file("order2.json"));
  ASSERT_TRUE(o4.is_object() && o2.is_object());
  EXPECT_EQ(o4["reference"]["texels_done"], 6 * 16 * 16);
  EXPECT_GT(o4["reference"]["rays"].get<double>(), 1e5);
  const json *pot4 = objectNamed(o4, "pot"), *floor4 = objectNamed(o4, "floor");
  const json *pot2 = objectNamed(o2, "pot"), *floor2 = objectNamed(o2, "floor");
  ASSERT_TRUE(pot4 && floor4 && pot2 && floor2);
  for (const json* o : {pot4, floor4, pot2, floor2}) {
    ASSERT_TRUE(o->contains("estimate") && o->contains("measured")) << o->dump();
    EXPECT_EQ((*o)["estimate"]["model"], "transfer");
    EXPECT_EQ((*o)["measured"]["reference_fraction"], 1.0);
    const double est = (*o)["estimate"]["total"], measured = (*o)["measured"]["error"];
    std::printf("%s %s %d: estimate %.4f (truncation %.4f, tail %.4f), measured %.4f\n",
                (*o)["name"].get<std::string>().c_str(), (*o)["path"].get<std::string>().c_str(),
                (*o)["sh_order"].get<int>(), est, (*o)["estimate"]["truncation"].get<double>(),
                (*o)["estimate"]["tail"].get<double>(), measured);
    EXPECT_GT(est, measured / 3) << o->dump();
    EXPECT_LT(est, measured * 3) << o->dump();
    EXPECT_TRUE(o->contains("cost_measured_ms")) << o->dump();
  }
  EXPECT_EQ((*pot2)["sh_order"], 2);
  const double a = (*pot4)["estimate"]["total"], b = (*floor4)["estimate"]["total"];
  EXPECT_GT(std::abs(a - b), 0.05 * std::max(a, b)) << "the same number for different objects";
  EXPECT_GT((*pot2)["estimate"]["total"].get<double>(), a);
  EXPECT_GT((*pot2)["measured"]["error"].get<double>(), (*pot4)["measured"]["error"].get<double>());
  EXPECT_TRUE(hasWarning(o4, "budget", "misses the error budget"));
  EXPECT_TRUE(hasWarning(o4, "bake", "floor")) << o4["warnings"].dump();
  const Png diff = loadPng(d.file("difference.png"));
  EXPECT_EQ(diff.width, 240);
}

// The lighting setup goes into the scene file (every other key as it was), is validated by the
// bake without re-baking anything, and comes back in a new session; a stale pack and a map's
// bad texels are warned.
TEST_F(EditorArtistTest, LightingSetupsRoundTripThroughTheSceneFile) {
  const TempDir& d = *dir_;
  const std::string scene = d.file("scene.json");
  ProcessResult r = edit(
      "rotate-y 30\nexposure 0.5\ntone reinhard\nenvironment court\n"
      "override pot sh 3\nframes 1\nsave-lighting " +
      scene + "\nquit\n");
  if (r.exitCode == 77) GTEST_SKIP() << r.err;
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  json saved = readJson(scene);
  ASSERT_TRUE(saved.contains("lighting")) << saved.dump();
  const json lighting = saved["lighting"];
  EXPECT_EQ(lighting["environment"], "court");
  EXPECT_EQ(lighting["rotation_y_deg"], 30.0);
  EXPECT_EQ(lighting["exposure_ev"], 0.5);
  EXPECT_EQ(lighting["tone"], "reinhard");
  EXPECT_EQ(lighting["overrides"]["pot"], "sh 3");
  saved.erase("lighting");
  EXPECT_EQ(saved, json::parse(sceneText_));

  // The bake accepts it and bakes nothing again (no pack is rewritten).
  const auto before = fs::last_write_time(d.file("out/pot.shadowed.pnb"));
  r = runCommand(shellQuote(PENUMBRA_BAKE_EXE) + " scene " + shellQuote(scene) + " -o " +
                 shellQuote(d.file("out")) + " --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(fs::last_write_time(d.file("out/pot.shadowed.pnb")), before);

  // A new session with --scene-file starts from it.
  r = edit("frames 2\nreport " + d.file("loaded.json") + "\nquit\n",
           "--scene-file " + shellQuote(scene));
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  const json loaded = readJson(d.file("loaded.json"));
  EXPECT_EQ(loaded["environment"], "court");
  EXPECT_EQ(loaded["rotation_y_deg"], 30.0);
  EXPECT_EQ(loaded["exposure_ev"], 0.5);
  EXPECT_EQ((*objectNamed(loaded, "pot"))["sh_order"], 3);

  // A hand edit naming an unknown environment: the bake says where.
  json bad = readJson(scene);
  bad["lighting"]["environment"] = "nowhere";
  writeText(d.file("bad.json"), bad.dump());
  r = runCommand(shellQuote(PENUMBRA_BAKE_EXE) + " scene " + shellQuote(d.file("bad.json")) +
                 " -o " + shellQuote(d.file("out_bad")) + " --quiet");
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.err.find("/lighting/environment: no environment named 'nowhere'"), std::string::npos)
      << r.err;

  // Stale: the mesh changed after the bake. Bad texels: a map with NaN and negative values.
  fs::last_write_time(d.file("teapot.obj"),
                      fs::file_time_type::clock::now() + std::chrono::hours(1));
  std::vector<float> rgba(64 * 32 * 4, 1.0f);
  rgba[0] = NAN;
  rgba[4 * 7 + 1] = -2.0f;
  rgba[4 * 9 + 2] = -1.0f;
  ASSERT_TRUE(bool(bake::writeLinearExrRgba(d.file("bad_texels.exr"), 64, 32, rgba)));
  r = edit("env " + d.file("bad_texels.exr") + "\nframes 1\nreport " + d.file("warned.json") +
           "\nquit\n");
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  const json warned = readJson(d.file("warned.json"));
  EXPECT_TRUE(hasWarning(warned, "stale", "older than its input")) << warned["warnings"].dump();
  EXPECT_TRUE(hasWarning(warned, "map", "1 of 2048 texels are NaN or infinite"))
      << warned["warnings"].dump();
  EXPECT_TRUE(hasWarning(warned, "map", "2 of 2048 texels are negative"))
      << warned["warnings"].dump();
}

}  // namespace
}  // namespace penumbra::test
