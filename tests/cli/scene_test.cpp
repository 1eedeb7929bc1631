// `penumbra-bake scene` end to end: a convex object casts no rays, only the hero gets wavelets,
// touching an input re-bakes only what depends on it, identical output at 1 and 2 threads.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_process.h"
#include "test_data.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

namespace penumbra::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const char* kCube = "/usr/share/assimp/models/OFF/Cube.off";
const char* kMap = "/usr/share/blender/datafiles/studiolights/world/studio.exr";

fs::path freshDir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("penumbra-scene-" + name + "-" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

ProcessResult bake(const fs::path& scene, const fs::path& out, const std::string& extra = "") {
  return runCommand(shellQuote(PENUMBRA_BAKE) + " scene " + shellQuote(scene.string()) + " -o " +
                    shellQuote(out.string()) + " --quiet " + extra);
}

json readJson(const fs::path& p) { return json::parse(readWholeFile(p.string())); }

// teapot (hero, non-convex) standing on nothing; a cube far away (convex, isolated); a second
// teapot-less object: a copy of the cube mesh under another file name for the incremental test.
fs::path writeScene(const fs::path& dir, const std::string& teapot) {
  fs::copy_file(kCube, dir / "box.off");
  fs::copy_file(teapot, dir / "teapot.obj");
  const json scene = {{"version", 1},
                      {"environments", {{{"name", "studio"}, {"map", kMap}}}},
                      {"objects",
                       {{{"name", "pot"},
                         {"mesh", "teapot.obj"},
                         {"hero", true},
                         {"effects",
                          {{"shadowed", {{"order", 3}, {"rays", 32}}},
                           {"all-frequency", {{"cube", 8}, {"bits", 8}}}}}},
                        {{"name", "box"},
                         {"mesh", "box.off"},
                         {"transform", {{"translation", {10, 0, 0}}}},
                         {"effects", {{"shadowed", {{"order", 3}, {"rays", 32}}}}}}}}};
  std::ofstream(dir / "scene.json") << scene.dump(2);
  return dir / "scene.json";
}

const json& objectNamed(const json& report, const std::string& name) {
  for (const json& o : report["objects"])
    if (o["name"] == name) return o;
  throw std::runtime_error("no object " + name);
}

std::map<std::string, std::string> unitStatus(const json& report) {
  std::map<std::string, std::string> s;
  for (const json& u : report["units"]) s[u["id"]] = u["status"];
  for (const json& e : report["environments"])
    s["env." + e["name"].get<std::string>()] = e["status"];
  return s;
}

TEST(SceneCli, ConvexObjectCastsNoRaysAndOnlyTheHeroGetsWavelets) {
  PENUMBRA_REQUIRE_DATA(teapot, "meshes/teapot.obj");
  const fs::path dir = freshDir("convex");
  const fs::path scene = writeScene(dir, teapot);
  const ProcessResult r = bake(scene, dir / "out", "--depfile " + shellQuote((dir / "d").string()));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json report = readJson(dir / "out/scene_report.json");
  const json& box = objectNamed(report, "box");
  EXPECT_TRUE(box["convex"].get<bool>());
  EXPECT_TRUE(box["isolated"].get<bool>());
  ASSERT_EQ(box["computed"].size(), 1u);
  EXPECT_EQ(box["computed"][0]["effect"], "shadowed");
  EXPECT_EQ(box["computed"][0]["rays_cast"], 0);
  EXPECT_EQ(box["computed"][0]["reason"], "convex and isolated");
  const json& pot = objectNamed(report, "pot");
  EXPECT_FALSE(pot["convex"].get<bool>());
  bool potWavelet = false;
  for (const json& c : pot["computed"]) {
    if (c["effect"] == "shadowed") {
      EXPECT_GT(c["rays_cast"].get<long>(), 0);
    }
    if (c["effect"] == "wavelet") {
      potWavelet = true;
      EXPECT_GT(c["rays_cast"].get<long>(), 0);
    }
  }
  EXPECT_TRUE(potWavelet);
  // Wavelet units exist for the hero only.
  for (const json& u : report["units"])
    if (u["kind"] == "wavelet") {
      EXPECT_EQ(u["targets"], json::array({"pot"}));
    }
  EXPECT_TRUE(fs::exists(dir / "out/pot.wavelet.pnb"));
  EXPECT_FALSE(fs::exists(dir / "out/box.wavelet.pnb"));
  const std::string dep = readWholeFile((dir / "d").string());
  EXPECT_NE(dep.find("teapot.obj"), std::string::npos);
  EXPECT_NE(dep.find("box.off"), std::string::npos);
  EXPECT_NE(dep.find("studio.exr"), std::string::npos);
  EXPECT_NE(dep.find("scene.json"), std::string::npos);
  fs::remove_all(dir);
}

TEST(SceneCli, TouchingAnInputRebakesOnlyWhatDependsOnIt) {
  PENUMBRA_REQUIRE_DATA(teapot, "meshes/teapot.obj");
  const fs::path dir = freshDir("incremental");
  const fs::path scene = writeScene(dir, teapot);
  ASSERT_EQ(bake(scene, dir / "out").exitCode, 0);
  // Unchanged: everything up to date.
  ProcessResult r = bake(scene, dir / "out");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  for (const auto& [id, status] : unitStatus(readJson(dir / "out/scene_report.json")))
    EXPECT_EQ(status, "up to date") << id;
  // Same bytes, new mtime: still up to date.
  const std::string bytes = readWholeFile((dir / "box.off").string());
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::ofstream(dir / "box.off", std::ios::binary) << bytes;
  ASSERT_EQ(bake(scene, dir / "out").exitCode, 0);
  for (const auto& [id, status] : unitStatus(readJson(dir / "out/scene_report.json")))
    EXPECT_EQ(status, "up to date") << id;
  // Different content (a bigger box): only the box's unit.
  std::string bigger = "OFF\n8 6 0\n";
  for (int i = 0; i < 8; ++i)
    bigger += std::to_string((i & 1) ? 0.6 : -0.6) + " " + std::to_string((i & 2) ? 0.6 : -0.6) +
              " " + std::to_string((i & 4) ? 0.6 : -0.6) + "\n";
  bigger += "4 0 2 3 1\n4 4 5 7 6\n4 0 1 5 4\n4 2 6 7 3\n4 0 4 6 2\n4 1 3 7 5\n";
  std::ofstream(dir / "box.off", std::ios::binary) << bigger;
  r = bake(scene, dir / "out");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto status = unitStatus(readJson(dir / "out/scene_report.json"));
  EXPECT_EQ(status.at("box.shadowed"), "baked");
  EXPECT_EQ(status.at("pot.shadowed"), "up to date");
  EXPECT_EQ(status.at("pot.wavelet"), "up to date");
  EXPECT_EQ(status.at("env.studio"), "up to date");
  // A deleted output is rebuilt; --force rebuilds all.
  fs::remove(dir / "out/pot.shadowed.pnb");
  ASSERT_EQ(bake(scene, dir / "out").exitCode, 0);
  EXPECT_EQ(unitStatus(readJson(dir / "out/scene_report.json")).at("pot.shadowed"), "baked");
  ASSERT_EQ(bake(scene, dir / "out", "--force").exitCode, 0);
  for (const auto& [id, s] : unitStatus(readJson(dir / "out/scene_report.json")))
    EXPECT_EQ(s, "baked") << id;
  fs::remove_all(dir);
}

TEST(SceneCli, OutputIsIdenticalAtOneAndTwoThreads) {
  PENUMBRA_REQUIRE_DATA(teapot, "meshes/teapot.obj");
  const fs::path dir = freshDir("threads");
  const fs::path scene = writeScene(dir, teapot);
  ASSERT_EQ(bake(scene, dir / "t1", "--threads 1").exitCode, 0);
  ASSERT_EQ(bake(scene, dir / "t2", "--threads 2").exitCode, 0);
  std::size_t compared = 0;
  for (const auto& e : fs::directory_iterator(dir / "t1")) {
    const std::string name = e.path().filename().string();
    if (name == "scene_report.json") continue;  // holds timings
    EXPECT_EQ(readWholeFile(e.path().string()), readWholeFile((dir / "t2" / name).string()))
        << name;
    ++compared;
  }
  EXPECT_EQ(compared, 6u);  // manifest (.json, .pnb), env, pot.shadowed, pot.wavelet, box.shadowed
  fs::remove_all(dir);
}

TEST(SceneCli, BadScenesFailWithThePointerAndExitCode) {
  const fs::path dir = freshDir("bad");
  std::ofstream(dir / "s.json") << R"({"version": 1, "environments": [{"map": "x.exr"}],
      "objects": [{"name": "a", "mesh": "a.ply", "effects": {"shadowed": {"rays": 2}}}]})";
  ProcessResult r = bake(dir / "s.json", dir / "out");
  EXPECT_EQ(r.exitCode, 3);
  EXPECT_NE(r.err.find("s.json: /objects/0/effects/shadowed/rays: must be an integer in 16..65536"),
            std::string::npos)
      << r.err;
  // The map exists (the files a scene names are checked before anything is read) but is never
  // decoded: the node is resolved first.
  std::ofstream(dir / "x.exr") << "not read";
  std::ofstream(dir / "s2.json") << R"({"version": 1, "environments": [{"map": "x.exr"}],
      "objects": [{"name": "a", "mesh": "/usr/share/assimp/models/OFF/Cube.off", "node": "nope"}]})";
  r = bake(dir / "s2.json", dir / "out");
  EXPECT_EQ(r.exitCode, 3);
  EXPECT_NE(r.err.find("/objects/0/node: no object named 'nope'"), std::string::npos) << r.err;
  r = bake(dir / "missing.json", dir / "out");
  EXPECT_EQ(r.exitCode, 2);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace penumbra::test
