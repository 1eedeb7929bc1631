// One baked scene, one environment, rotation and camera, drawn by the three programs that use the
// scene layer — the game-loop sample (what a game draws), penumbra-render and penumbra-editor —
// must give the same picture: the sample and penumbra-render byte for byte (both headless EGL),
// the editor (a GLFW window under Xvfb, GLX) within its context's rounding. A different rotation
// must give a different picture, so the comparison can fail.
#include "png_file.h"
#include "run_process.h"
#include "test_data.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace penumbra::test {
namespace {

// Mean and largest |a − b| over every channel of every pixel, in 8-bit steps.
std::pair<double, int> difference(const Png& a, const Png& b) {
  if (a.rgb.empty() || a.rgb.size() != b.rgb.size()) return {1e9, 1 << 20};
  double sum = 0;
  int worst = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) {
    const int e = std::abs(int(a.rgb[i]) - int(b.rgb[i]));
    sum += e;
    worst = std::max(worst, e);
  }
  return {sum / double(a.rgb.size()), worst};
}

TEST(SameImage, GameLoopRenderAndEditorDrawTheSamePixels) {
  PENUMBRA_REQUIRE_DATA(teapot, "meshes/teapot.obj");
  PENUMBRA_REQUIRE_DATA(sun, "envmaps/pedestrian_overpass_1k.hdr");
  const TempDir dir;
  // A hero on a receiver under a small sun (its path is chosen per frame), an SH box and a
  // mesh-only cube lit by irradiance: every path the scene layer has.
  const std::string scene = dir.file("scene.json");
  std::ofstream(scene) << R"({"version": 1, "name": "same", "seed": 3,
    "environments": [{"name": "sun", "map": ")"
                       << sun << R"("}],
    "objects": [
      {"name": "pot", "mesh": ")"
                       << teapot << R"(", "hero": true,
       "effects": {"shadowed": {"order": 4, "rays": 32}, "all-frequency": {"cube": 8, "bits": 8}}},
      {"name": "floor", "mesh": "/usr/share/assimp/models/OFF/Cube.off",
       "transform": {"translation": [0, -0.1, 0], "scale": [8, 0.1, 8]},
       "effects": {"shadowed": {"order": 3, "rays": 32}}},
      {"name": "box", "mesh": "/usr/share/assimp/models/OFF/Cube.off",
       "transform": {"translation": [0, 0, -6]}}]})";
  const std::string out = dir.file("out");
  const ProcessResult bake = runCommand(shellQuote(PENUMBRA_BAKE_EXE) + " scene " +
                                        shellQuote(scene) + " -o " + shellQuote(out) + " --quiet");
  ASSERT_EQ(bake.exitCode, 0) << bake.err;

  auto game = [&](int degrees, const std::string& png) {
    return runCommand(shellQuote(PENUMBRA_GAME_LOOP_EXE) + " " + shellQuote(out) + " " +
                      shellQuote(png) + " --environment sun --rotate-y " + std::to_string(degrees) +
                      " --width 320 --height 240 --frames 12");
  };
  const ProcessResult g = game(40, dir.file("game.png"));
  ASSERT_EQ(g.exitCode, 0) << g.err;
  const ProcessResult g2 = game(130, dir.file("game_turned.png"));
  ASSERT_EQ(g2.exitCode, 0) << g2.err;
  const ProcessResult r = runCommand(
      shellQuote(PENUMBRA_RENDER_EXE) + " --scene " + shellQuote(out) +
      " --environment sun --rotate-y 40 --width 320 --height 240 --path auto --budget 0.05 "
      "--background grey -o " +
      shellQuote(dir.file("render.png")));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::string script = dir.file("script.txt");
  std::ofstream(script) << "size 320 240\nenvironment sun\npath auto\nbudget 0.05\nrotate-y 40\n"
                           "background grey\nframes 12\nscreenshot "
                        << dir.file("editor.png") << "\nquit\n";
  const ProcessResult e =
      runCommand(shellQuote(PENUMBRA_XVFB_WRAPPER) + " " + shellQuote(PENUMBRA_EDITOR_EXE) + " " +
                 shellQuote(out) + " --script " + shellQuote(script));
  const bool haveEditor = e.exitCode != 77;
  if (haveEditor) {
    ASSERT_EQ(e.exitCode, 0) << e.out << e.err;
  }

  const Png gamePng = loadPng(dir.file("game.png")), renderPng = loadPng(dir.file("render.png"));
  const Png turned = loadPng(dir.file("game_turned.png"));
  ASSERT_EQ(gamePng.width, 320);
  ASSERT_EQ(gamePng.height, 240);
  const auto gr = difference(gamePng, renderPng), gt = difference(gamePng, turned);
  std::printf("game vs render: mean %.4f max %d steps; game at 40° vs 130°: mean %.4f\n", gr.first,
              gr.second, gt.first);
  EXPECT_EQ(gr.second, 0) << "the sample and penumbra-render must draw identical pixels";
  EXPECT_GT(gt.first, 0.5) << "turning the sky must change the picture";
  // The hero is on its wavelet path under the sun in every program (the sample prints it).
  EXPECT_NE(g.out.find("\n  pot          wavelet"), std::string::npos) << g.out;
  if (!haveEditor) GTEST_SKIP() << "no xvfb-run: the editor part was skipped: " << e.err;
  const Png editorPng = loadPng(dir.file("editor.png"));
  const auto ge = difference(gamePng, editorPng);
  std::printf("game vs editor: mean %.4f max %d steps\n", ge.first, ge.second);
  // GLX (editor) and EGL (the others) contexts on the same driver: within rounding.
  EXPECT_LT(ge.first, 0.05);
  EXPECT_LE(ge.second, 2);
}

}  // namespace
}  // namespace penumbra::test
