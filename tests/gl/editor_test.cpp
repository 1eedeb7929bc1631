// penumbra-editor under xvfb-run: a scripted session on a freshly baked teapot pack rotates the
// environment and saves screenshots of the 3D view; each must match penumbra-render's PNG of the
// same settings (an independent program: headless EGL, its own CLI and frame setup) and the two
// rotations must differ. PNG pixels are compared as 8-bit sRGB values.
#include "png_file.h"
#include "run_process.h"
#include "test_data.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace penumbra::test {
namespace {

struct Difference {
  double mean = 0;  // mean |a − b| over all channels, in 8-bit steps / 255
  double max = 0;   // largest |a − b| / 255
};

// Over all pixels, or with `mask` only over pixels whose mask value differs from the mask's
// top-left pixel (the grey background): the object's own pixels.
Difference compare(const Png& a, const Png& b, const Png* mask = nullptr) {
  Difference d;
  if (a.rgb.size() != b.rgb.size() || a.rgb.empty()) return {1e9, 1e9};
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t px = 0; px < a.rgb.size() / 3; ++px) {
    if (mask && std::equal(&mask->rgb[px * 3], &mask->rgb[px * 3 + 3], &mask->rgb[0])) continue;
    for (std::size_t i = px * 3; i < px * 3 + 3; ++i) {
      const double e = std::abs(int(a.rgb[i]) - int(b.rgb[i])) / 255.0;
      sum += e;
      d.max = std::max(d.max, e);
      ++n;
    }
  }
  d.mean = n ? sum / double(n) : 1e9;
  return d;
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

std::string editorCommand(const std::string& args) {
  return shellQuote(PENUMBRA_XVFB_WRAPPER) + " " + shellQuote(PENUMBRA_EDITOR_EXE) + " " + args;
}

class EditorTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    const std::string mesh = dataPath("meshes/teapot.obj");
    pack_ = dir_->file("teapot.pnb");
    bakeResult_ = runCommand(shellQuote(PENUMBRA_BAKE_EXE) + " prt " + shellQuote(mesh) +
                             " --order 4 --rays 64 --quiet -o " + shellQuote(pack_));
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  void SetUp() override {
    PENUMBRA_REQUIRE_DATA(mesh, "meshes/teapot.obj");
    ASSERT_EQ(bakeResult_.exitCode, 0) << bakeResult_.err;
  }
  static TempDir* dir_;
  static std::string pack_;
  static ProcessResult bakeResult_;
};
TempDir* EditorTest::dir_ = nullptr;
std::string EditorTest::pack_;
ProcessResult EditorTest::bakeResult_;

TEST_F(EditorTest, ScriptedRotationMatchesPenumbraRender) {
  PENUMBRA_REQUIRE_DATA(env, "envmaps/royal_esplanade_1k.hdr");
  const TempDir& d = *dir_;
  const std::string script = d.file("rotate.txt");
  writeText(script,
            "# rotation sequence for gl_editor_test\n"
            "size 320 240\n"
            "rotate-y 0\n"
            "frames 3\n"
            "screenshot " +
                d.file("e_env_0.png") +
                "\n"
                "background grey\n"
                "screenshot " +
                d.file("e_grey_0.png") +
                "\n"
                "rotate-y 90\n"
                "frames 30\n"
                "screenshot " +
                d.file("e_grey_90.png") +
                "\n"
                "background env\n"
                "screenshot " +
                d.file("e_env_90.png") +
                "\n"
                "quit\n");
  const ProcessResult editor = runCommand(editorCommand(
      shellQuote(pack_) + " --env " + shellQuote(env) + " --script " + shellQuote(script)));
  if (editor.exitCode == 77) GTEST_SKIP() << editor.err;
  ASSERT_EQ(editor.exitCode, 0) << editor.out << editor.err;
  std::printf("%s", editor.out.c_str());  // frame time on this machine's GL

  for (const char* bg : {"env", "grey"}) {
    for (int deg : {0, 90}) {
      const std::string out = d.file(std::string("r_") + bg + "_" + std::to_string(deg) + ".png");
      const ProcessResult r =
          runCommand(shellQuote(PENUMBRA_RENDER_EXE) + " --pack " + shellQuote(pack_) + " --env " +
                     shellQuote(env) + " --width 320 --height 240 --rotate-y " +
                     std::to_string(deg) + " --background " + bg + " -o " + shellQuote(out));
      ASSERT_EQ(r.exitCode, 0) << r.err;
    }
  }
  for (const char* bg : {"env", "grey"}) {
    const std::string b = bg;
    const Png e0 = loadPng(d.file("e_" + b + "_0.png")),
              e90 = loadPng(d.file("e_" + b + "_90.png"));
    const Png r0 = loadPng(d.file("r_" + b + "_0.png")),
              r90 = loadPng(d.file("r_" + b + "_90.png"));
    ASSERT_EQ(e0.width, 320);
    ASSERT_EQ(e0.height, 240);
    const Difference same0 = compare(e0, r0), same90 = compare(e90, r90);
    // With the grey background only the teapot changes: compare its pixels.
    const Png* mask = b == "grey" ? &r0 : nullptr;
    const Difference turned = compare(e0, e90, mask), wrong = compare(e90, r0, mask);
    std::printf(
        "background %s: editor vs render at 0 deg mean %.5f max %.5f; at 90 deg mean %.5f "
        "max %.5f; editor 0 vs 90 mean %.5f; editor 90 vs render 0 mean %.5f\n",
        bg, same0.mean, same0.max, same90.mean, same90.max, turned.mean, wrong.mean);
    // Same settings, same GL programs: within one 8-bit step on average, a few steps at worst
    // (GLX vs EGL contexts may round differently).
    EXPECT_LT(same0.mean, 1.0 / 255) << bg;
    EXPECT_LT(same0.max, 8.0 / 255) << bg;
    EXPECT_LT(same90.mean, 1.0 / 255) << bg;
    EXPECT_LT(same90.max, 8.0 / 255) << bg;
    // The rotation changes the picture (the map behind, the teapot's shading) far beyond that
    // tolerance, and to penumbra-render's rotated image, not to its unrotated one.
    const double changed = b == "env" ? 10.0 / 255 : 4.0 / 255;  // measured 42 and 8.7
    EXPECT_GT(turned.mean, changed) << bg;
    EXPECT_GT(wrong.mean, changed) << bg;
  }
}

TEST_F(EditorTest, BadCommandFailsBeforeAnyWindowWithItsLine) {
  const TempDir& d = *dir_;
  const std::string script = d.file("bad.txt");
  writeText(script, "size 320 240\nrotate-y ninety\n");
  // No xvfb: scripts are checked before a window opens.
  const ProcessResult r = runCommand(shellQuote(PENUMBRA_EDITOR_EXE) + " " + shellQuote(pack_) +
                                     " --script " + shellQuote(script));
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_NE(r.err.find("bad.txt:2"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("rotate-y"), std::string::npos) << r.err;

  writeText(script, "frobnicate 3\n");
  const ProcessResult u =
      runCommand(shellQuote(PENUMBRA_EDITOR_EXE) + " --script " + shellQuote(script));
  EXPECT_EQ(u.exitCode, 1);
  EXPECT_NE(u.err.find("unknown command"), std::string::npos) << u.err;
}

TEST_F(EditorTest, RuntimeErrorsNameTheLineAndExitNonZero) {
  PENUMBRA_REQUIRE_DATA(env, "envmaps/royal_esplanade_1k.hdr");
  const TempDir& d = *dir_;
  const std::string script = d.file("override.txt");
  writeText(script, "size 160 120\noverride no-such-object sh 2\n");
  const ProcessResult r = runCommand(editorCommand(shellQuote(pack_) + " --env " + shellQuote(env) +
                                                   " --script " + shellQuote(script)));
  if (r.exitCode == 77) GTEST_SKIP() << r.err;
  EXPECT_EQ(r.exitCode, 3) << r.err;  // invalid input
  EXPECT_NE(r.err.find("line 2"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no-such-object"), std::string::npos) << r.err;

  writeText(script, "env " + d.file("missing.hdr") + "\n");
  const ProcessResult m =
      runCommand(editorCommand(shellQuote(pack_) + " --script " + shellQuote(script)));
  EXPECT_EQ(m.exitCode, 2) << m.err;  // I/O
  EXPECT_NE(m.err.find("missing.hdr"), std::string::npos) << m.err;
}

}  // namespace
}  // namespace penumbra::test

namespace penumbra::test {
namespace {

// A wavelet pack (penumbra-bake wavelet --cube 8): the editor's default view draws it on the
// all-frequency path exactly as penumbra-render (same K = 200, area selection, rotation); the
// all-frequency toggle (off: unshadowed SH irradiance, the object has no SH transfer) and a
// `wavelet 5` override change the teapot's pixels; the rotated wavelet lighting matches too.
TEST_F(EditorTest, WaveletPackMatchesRenderAndAllFrequencyToggles) {
  PENUMBRA_REQUIRE_DATA(env, "envmaps/pedestrian_overpass_1k.hdr");
  const TempDir& d = *dir_;
  const std::string mesh = dataPath("meshes/teapot.obj");
  const std::string wpack = d.file("teapot_w8.pnb");
  const ProcessResult baked =
      runCommand(shellQuote(PENUMBRA_BAKE_EXE) + " wavelet " + shellQuote(mesh) +
                 " --cube 8 --quiet -o " + shellQuote(wpack));
  ASSERT_EQ(baked.exitCode, 0) << baked.err;
  const std::string script = d.file("wavelet.txt");
  writeText(script, "size 200 150\nbackground grey\nframes 2\nscreenshot " + d.file("w_on.png") +
                        "\nrotate-y 60\nframes 2\nscreenshot " + d.file("w_on_60.png") +
                        "\nrotate-y 0\neffect all-frequency off\nframes 2\nscreenshot " +
                        d.file("w_off.png") +
                        "\neffect all-frequency on\noverride teapot wavelet 5\n"
                        "frames 2\nscreenshot " +
                        d.file("w_k5.png") + "\noverride teapot auto\nframes 2\nscreenshot " +
                        d.file("w_auto.png") + "\nquit\n");
  const ProcessResult editor = runCommand(editorCommand(
      shellQuote(wpack) + " --env " + shellQuote(env) + " --script " + shellQuote(script)));
  if (editor.exitCode == 77) GTEST_SKIP() << editor.err;
  ASSERT_EQ(editor.exitCode, 0) << editor.out << editor.err;
  for (int deg : {0, 60}) {
    const ProcessResult r = runCommand(
        shellQuote(PENUMBRA_RENDER_EXE) + " --pack " + shellQuote(wpack) + " --env " +
        shellQuote(env) + " --width 200 --height 150 --background grey --rotate-y " +
        std::to_string(deg) + " -o " + shellQuote(d.file("wr_" + std::to_string(deg) + ".png")));
    ASSERT_EQ(r.exitCode, 0) << r.err;
  }
  const Png on = loadPng(d.file("w_on.png")), on60 = loadPng(d.file("w_on_60.png")),
            off = loadPng(d.file("w_off.png")), k5 = loadPng(d.file("w_k5.png")),
            autoPath = loadPng(d.file("w_auto.png"));
  const Png r0 = loadPng(d.file("wr_0.png")), r60 = loadPng(d.file("wr_60.png"));
  ASSERT_EQ(on.width, 200);
  const Difference same0 = compare(on, r0), same60 = compare(on60, r60);
  const Difference toggled = compare(on, off, &r0), fewer = compare(on, k5, &r0);
  const Difference autoVsOn = compare(on, autoPath, &r0);
  std::printf(
      "wavelet pack: editor vs render mean %.5f max %.5f (60 deg: %.5f %.5f); "
      "all-frequency off vs on (teapot) mean %.5f; K 5 vs 200 mean %.5f; auto vs "
      "default mean %.5f\n",
      same0.mean, same0.max, same60.mean, same60.max, toggled.mean, fewer.mean, autoVsOn.mean);
  EXPECT_LT(same0.mean, 1.0 / 255);
  EXPECT_LT(same0.max, 8.0 / 255);
  EXPECT_LT(same60.mean, 1.0 / 255);
  EXPECT_LT(same60.max, 8.0 / 255);
  EXPECT_GT(toggled.mean, 4.0 / 255);
  EXPECT_GT(fewer.mean, 2.0 / 255);
  EXPECT_LT(autoVsOn.mean, 1e9);  // the chooser's path rendered (either path is valid)
}

TEST_F(EditorTest, WaveletOverridesAndAccuracyErrors) {
  const TempDir& d = *dir_;
  const std::string script = d.file("ovr.txt");
  // The SH teapot has no wavelet transport: invalid input naming the line.
  writeText(script, "size 160 120\noverride teapot wavelet 10\n");
  ProcessResult r =
      runCommand(editorCommand(shellQuote(pack_) + " --script " + shellQuote(script)));
  if (r.exitCode == 77) GTEST_SKIP() << r.err;
  EXPECT_EQ(r.exitCode, 3) << r.err;
  EXPECT_NE(r.err.find("script line 2"), std::string::npos) << r.err;
  // An accuracy directory without CSVs: I/O error.
  writeText(script, "size 160 120\naccuracy " + d.file("no-such-dir") + "\n");
  r = runCommand(editorCommand(shellQuote(pack_) + " --script " + shellQuote(script)));
  EXPECT_EQ(r.exitCode, 2) << r.err;
  // A bench CSV loads (and auto on an SH-only object is accepted).
  const std::string acc = d.file("acc");
  std::filesystem::create_directories(acc);
  writeText(
      acc + "/wavelet_terms.csv",
      "knob,value,error_vertex_rel_l2,error_image_rel_l2,bake_s,frame_ms,negative_vertex_frac,"
      "vertices,map,mesh,reference,scene\n"
      "wavelet_terms,10,1.0e-01,1.2e-01,2.0,0.10,0,3644,m,meshes/teapot.obj,r,s\n"
      "wavelet_terms,100,2.0e-02,2.5e-02,2.0,0.50,0,3644,m,meshes/teapot.obj,r,s\n");
  writeText(script, "size 160 120\naccuracy " + acc + "\noverride teapot auto\nframes 2\nquit\n");
  r = runCommand(editorCommand(shellQuote(pack_) + " --script " + shellQuote(script)));
  EXPECT_EQ(r.exitCode, 0) << r.err;
  writeText(acc + "/bad.csv", "knob,value\nx,1\n");
  writeText(script, "accuracy " + acc + "\n");
  r = runCommand(editorCommand(shellQuote(pack_) + " --script " + shellQuote(script)));
  EXPECT_EQ(r.exitCode, 3) << r.err;
}

}  // namespace
}  // namespace penumbra::test

namespace penumbra::test {
namespace {

// Fraction of pixels of `a` that differ from `background` (a background-only image).
double coverage(const Png& a, const Png& background) {
  if (a.rgb.size() != background.rgb.size() || a.rgb.empty()) return -1;
  std::size_t n = 0;
  for (std::size_t px = 0; px < a.rgb.size() / 3; ++px)
    if (!std::equal(&a.rgb[px * 3], &a.rgb[px * 3 + 3], &background.rgb[px * 3])) ++n;
  return double(n) / double(a.rgb.size() / 3);
}

// A small scene (penumbra-bake scene): a wavelet + SH hero teapot, an SH cube, a rotated and
// scaled cube that the bake turns into an instance of the first (lit in its prototype's frame),
// and an irradiance-only cube. The editor opens the OUT_DIR (argument and `open`), lights it with
// the scene's first map by default, draws every object (close-ups differ from the background-only
// image), and the all-frequency toggle changes the hero. The cubes are convex, so their SH
// transfer is unshadowed irradiance up to Monte Carlo noise: with `shadows off` (SH irradiance
// from world normals, no bake frame involved) the instance must look the same, which it only does
// when its lighting is rotated by worldFromBake.
TEST_F(EditorTest, BakedSceneDirectoryDrawsEveryObjectOnItsPath) {
  PENUMBRA_REQUIRE_DATA(env, "envmaps/pedestrian_overpass_1k.hdr");
  const std::string cube = "/usr/share/assimp/models/OFF/Cube.off";  // as samples/scenes/demo.json
  ASSERT_TRUE(std::filesystem::exists(cube))
      << cube << " missing (Debian package assimp-testmodels)";
  const TempDir& d = *dir_;
  const std::string json = d.file("scene.json"), out = d.file("scene_out");
  writeText(json, R"({"version": 1, "name": "editor_test", "seed": 1,
  "environments": [{"name": "overpass", "map": ")" +
                      env + R"(", "clamp_negative": true}],
  "objects": [
    {"name": "teapot", "mesh": ")" +
                      dataPath("meshes/teapot.obj") + R"(", "hero": true,
     "albedo": [0.75, 0.6, 0.45],
     "effects": {"shadowed": {"order": 3, "rays": 64}, "all-frequency": {"cube": 8}}},
    {"name": "crate", "mesh": ")" +
                      cube + R"(",
     "transform": {"translation": [8, 0, 0], "rotation": [0, 0.3826834, 0, 0.9238795]},
     "albedo": [0.6, 0.4, 0.2], "effects": {"shadowed": {"order": 3, "rays": 256}}},
    {"name": "crate2", "mesh": ")" +
                      cube + R"(",
     "transform": {"translation": [-8, 0, 0], "rotation": [0.2705981, 0.2705981, 0, 0.9238795],
                   "scale": [1.5, 1.5, 1.5]},
     "albedo": [0.6, 0.4, 0.2], "effects": {"shadowed": {"order": 3, "rays": 256}}},
    {"name": "twin", "mesh": ")" +
                      cube + R"(",
     "transform": {"translation": [-16, 0, 0], "rotation": [0.2705981, 0.2705981, 0, 0.9238795],
                   "scale": [1.5, 1.5, 1.5]},
     "albedo": [0.6, 0.4, 0.2001], "effects": {"shadowed": {"order": 3, "rays": 256}}},
    {"name": "plain", "mesh": ")" +
                      cube + R"(", "transform": {"translation": [0, 0, -8]},
     "albedo": [0.5, 0.5, 0.5]}]})");
  const ProcessResult baked = runCommand(shellQuote(PENUMBRA_BAKE_EXE) + " scene " +
                                         shellQuote(json) + " -o " + shellQuote(out) + " --quiet");
  ASSERT_EQ(baked.exitCode, 0) << baked.err;
  std::ifstream manifest(out + "/scene_manifest.json");
  const std::string text((std::istreambuf_iterator<char>(manifest)), {});
  ASSERT_NE(text.find("\"instance_of\": \"crate\""), std::string::npos) << text;
  // Only crate2 is an instance: the twin's albedo differs by 1e-4 (below one 8-bit step), so it
  // gets a bake of its own, in the instance's pose.
  ASSERT_EQ(text.find("instance_of", text.find("instance_of") + 1), std::string::npos) << text;

  // Close-ups: eye 5 m in front (+Z) and 2 m above each object, 40° field of view.
  struct Shot {
    const char* name;
    const char* camera;
  };
  const Shot shots[] = {{"all", "auto"},
                        {"away", "eye=0,0,30;target=0,0,60;fov=40"},  // background only
                        {"teapot", "eye=0,2,6;target=0,0.5,0;fov=40"},
                        {"crate", "eye=8,2,5;target=8,0,0;fov=40"},
                        {"crate2", "eye=-8,2,5;target=-8,0,0;fov=40"},
                        {"twin", "eye=-16,2,5;target=-16,0,0;fov=40"},
                        {"plain", "eye=0,2,-3;target=0,0,-8;fov=40"}};
  std::string script = "size 200 150\nbackground grey\n";
  for (const Shot& s : shots)
    script += std::string("camera ") + s.camera + "\nframes 2\nscreenshot " +
              d.file(std::string("s_") + s.name + ".png") + "\n";
  script += "camera auto\neffect all-frequency off\nframes 2\nscreenshot " + d.file("s_off.png") +
            "\nquit\n";
  writeText(d.file("scene.txt"), script);
  const ProcessResult editor =
      runCommand(editorCommand(shellQuote(out) + " --script " + shellQuote(d.file("scene.txt"))));
  if (editor.exitCode == 77) GTEST_SKIP() << editor.err;
  ASSERT_EQ(editor.exitCode, 0) << editor.out << editor.err;
  // The same scene through the script's `open` (default map again: none loaded before).
  writeText(d.file("open.txt"), "size 200 150\nbackground grey\nopen " + out +
                                    "\nframes 2\nscreenshot " + d.file("o_all.png") + "\nquit\n");
  const ProcessResult opened =
      runCommand(editorCommand("--script " + shellQuote(d.file("open.txt"))));
  ASSERT_EQ(opened.exitCode, 0) << opened.out << opened.err;

  const Png all = loadPng(d.file("s_all.png")), away = loadPng(d.file("s_away.png"));
  ASSERT_EQ(all.width, 200);
  EXPECT_EQ(coverage(away, away), 0.0);
  const double covered = coverage(all, away);
  std::printf("baked scene: objects cover %.4f of the auto view\n", covered);
  EXPECT_GT(covered, 0.01);
  for (const char* name : {"teapot", "crate", "crate2", "twin", "plain"}) {
    const double c = coverage(loadPng(d.file(std::string("s_") + name + ".png")), away);
    std::printf("  close-up %s covers %.4f\n", name, c);
    EXPECT_GT(c, 0.05) << name;
  }
  const Difference viaOpen = compare(all, loadPng(d.file("o_all.png")));
  EXPECT_EQ(viaOpen.max, 0.0) << "open OUT_DIR vs OUT_DIR argument";
  const Difference toggled = compare(all, loadPng(d.file("s_off.png")), &all);
  // The instance (prototype baked in another pose, lit rotated by worldFromBake) against its twin
  // baked in the instance's own pose, over the cube's pixels (distant lighting: same view, same
  // picture, up to the bakes' Monte Carlo noise).
  const Png twin = loadPng(d.file("s_twin.png"));
  const Difference instance = compare(loadPng(d.file("s_crate2.png")), twin, &twin);
  std::printf(
      "  all-frequency off vs on over the objects mean %.5f max %.5f; instance vs its own-bake "
      "twin mean %.5f max %.5f\n",
      toggled.mean, toggled.max, instance.mean, instance.max);
  EXPECT_GT(toggled.mean, 1.0 / 255);
  EXPECT_LT(instance.mean, 2.0 / 255);  // measured 0.00004 (0.043 lit without the rotation)

  // The object table is the scene's: an unknown name lists them; the hero takes wavelet K.
  writeText(d.file("table.txt"),
            "size 160 120\noverride teapot wavelet 5\noverride crate2 sh 2\n"
            "frames 1\noverride nosuch sh 2\n");
  const ProcessResult table =
      runCommand(editorCommand(shellQuote(out) + " --script " + shellQuote(d.file("table.txt"))));
  EXPECT_EQ(table.exitCode, 3) << table.err;
  EXPECT_NE(table.err.find("script line 5"), std::string::npos) << table.err;
  EXPECT_NE(table.err.find("objects: teapot, crate, crate2, twin, plain"), std::string::npos)
      << table.err;
}

}  // namespace
}  // namespace penumbra::test
