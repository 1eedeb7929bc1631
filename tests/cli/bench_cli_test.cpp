// `penumbra-bench accuracy` end to end: --quick writes one CSV per knob with the documented
// columns, a PNG per CSV (matplotlib) and summary.md; --scene benches a scene file's objects,
// heroes and maps (scene/map/mesh columns); exit codes.
#include "run_process.h"
#include "test_data.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace {

using namespace penumbra::test;
namespace fs = std::filesystem;

const std::string kBench = PENUMBRA_BENCH;

fs::path freshDir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("penumbra-bench-" + std::to_string(getpid()) + "-" + name);
  fs::remove_all(d);
  return d;
}

TEST(BenchCli, QuickRunWritesCsvPlotsAndSummary) {
  PENUMBRA_REQUIRE_DATA(data, "envmaps/spot1Lux.hdr");
  const fs::path out = freshDir("quick");
  const auto r = runCommand(shellQuote(kBench) + " accuracy --quick --vertices 150 --out " +
                            shellQuote(out.string()));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const char* files[] = {"sh_order",
                         "sh_window",
                         "prt_rays",
                         "prt_bounces",
                         "wavelet_terms",
                         "wavelet_bits",
                         "wavelet_cube",
                         "wavelet_rays_per_texel",
                         "ng2003_sh_vs_wavelet",
                         "light_field"};
  for (const char* f : files) {
    const std::string csv = readWholeFile((out / (std::string(f) + ".csv")).string());
    std::stringstream ss(csv);
    std::string header, line;
    std::getline(ss, header);
    EXPECT_EQ(header,
              "knob,value,error_vertex_rel_l2,error_image_rel_l2,bake_s,frame_ms,"
              "negative_vertex_frac,vertices,map,mesh,reference,scene")
        << f;
    int lines = 0;
    while (std::getline(ss, line)) {
      ++lines;
      int commas = 0;
      for (char c : line) commas += c == ',';
      EXPECT_EQ(commas, 11) << f << ": " << line;
      std::stringstream fs(line);
      std::string knob, value, ev, ei, bake, frame;
      std::getline(fs, knob, ',');
      std::getline(fs, value, ',');
      std::getline(fs, ev, ',');
      std::getline(fs, ei, ',');
      std::getline(fs, bake, ',');
      std::getline(fs, frame, ',');
      EXPECT_GE(std::stod(ev), 0.0) << line;
      EXPECT_GT(std::stod(bake), 0.0) << line;
      EXPECT_GT(std::stod(frame), 0.0) << line;
      EXPECT_LT(std::stod(bake), 60.0) << "bake_s is seconds: " << line;
    }
    EXPECT_GE(lines, 3) << f;
    const fs::path png = out / (std::string(f) + ".png");
    ASSERT_TRUE(fs::exists(png)) << png;
    EXPECT_EQ(readWholeFile(png.string()).substr(1, 3), "PNG");
  }
  const std::string md = readWholeFile((out / "summary.md").string());
  EXPECT_NE(md.find("cheapest within 5%"), std::string::npos);
  fs::remove_all(out);
}

// Rows of one CSV as field vectors (header dropped).
std::vector<std::vector<std::string>> csvRows(const fs::path& p) {
  std::stringstream ss(readWholeFile(p.string()));
  std::string line;
  std::getline(ss, line);
  std::vector<std::vector<std::string>> rows;
  while (std::getline(ss, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    std::string x;
    while (std::getline(ls, x, ',')) f.push_back(x);
    rows.push_back(f);
  }
  return rows;
}

// A two-object scene: a slab and a coloured box standing on it (the hero, all-frequency at N = 8),
// one Blender map under its scene name.
fs::path writeScene(const fs::path& dir, const std::string& extra = "") {
  fs::create_directories(dir);
  const fs::path p = dir / "two.json";
  std::ofstream(p) << R"({
  "version": 1, "name": "twoboxes", "seed": 3,
  "environments": [{"name": "yard",
    "map": "/usr/share/blender/datafiles/studiolights/world/courtyard.exr",
    "clamp_negative": true}],
  "objects": [
    {"name": "slab", "mesh": "/usr/share/assimp/models/OFF/Cube.off",
     "transform": {"translation": [0, -0.05, 0], "scale": [4, 0.1, 4]},
     "albedo": [0.5, 0.5, 0.5], "effects": {"shadowed": true}},
    {"name": "box", "mesh": "/usr/share/assimp/models/OFF/Cube.off", "hero": true,
     "transform": {"translation": [0, 0.5, 0], "scale": [0.5, 0.5, 0.5]},
     "albedo": [0.7, 0.5, 0.3], "effects": {"all-frequency": {"cube": 8, "bits": 8}})" +
                          extra + R"(}
  ]
})";
  return p;
}

TEST(BenchCli, SceneBenchesItsObjectsHeroesAndMaps) {
  const fs::path out = freshDir("scene");
  const fs::path scene = writeScene(freshDir("scene-in"));
  const auto r = runCommand(shellQuote(kBench) + " accuracy --quick --no-plots --scene " +
                            shellQuote(scene.string()) + " --out " + shellQuote(out.string()));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  // SH and PRT knobs on both objects, wavelet knobs on the hero only; map = the scene's name for
  // it; scene column = the scene's name.
  auto meshesOf = [&](const char* file) {
    std::set<std::string> meshes;
    const auto rows = csvRows(out / (std::string(file) + ".csv"));
    EXPECT_FALSE(rows.empty()) << file;
    for (const auto& f : rows) {
      EXPECT_EQ(f.size(), 12u) << file;
      if (f.size() < 12) continue;
      EXPECT_EQ(f[8], "yard") << file;
      EXPECT_EQ(f[11], "twoboxes") << file;
      meshes.insert(f[9]);
    }
    return meshes;
  };
  const std::set<std::string> both = {"box", "slab"}, hero = {"box"};
  EXPECT_EQ(meshesOf("sh_order"), both);
  EXPECT_EQ(meshesOf("prt_rays"), both);
  EXPECT_EQ(meshesOf("prt_bounces"), both);
  EXPECT_EQ(meshesOf("wavelet_terms"), hero);
  EXPECT_EQ(meshesOf("wavelet_cube"), hero);
  // The hero's declared cube (8) is the resolution of its terms / rays-per-texel sweeps.
  for (const auto& f : csvRows(out / "wavelet_rays_per_texel.csv"))
    EXPECT_EQ(f[0], "wavelet_rays_per_texel:n8");
  // The box stands on the slab (one planner component): the slab shadows the box's bottom, so
  // PRT at 4096 rays is within a few percent of the reference on both.
  for (const auto& f : csvRows(out / "prt_rays.csv"))
    if (f[1] == "4096") {
      EXPECT_LT(std::stod(f[2]), 0.05) << f[9];
    }
  fs::remove_all(out);
  fs::remove_all(scene.parent_path());
}

TEST(BenchCli, BadScenesSayWhereAndExitByClass) {
  const fs::path dir = freshDir("scene-bad");
  // A typo'd key: invalid input (3), the message names the file and the JSON pointer.
  const fs::path bad = writeScene(dir, R"(, "heroo": true)");
  auto r = runCommand(shellQuote(kBench) + " accuracy --quick --no-plots --scene " +
                      shellQuote(bad.string()) + " --out " + shellQuote((dir / "o").string()));
  EXPECT_EQ(r.exitCode, 3) << r.err;
  EXPECT_NE(r.err.find("two.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/objects/1"), std::string::npos) << r.err;
  // A missing file: I/O (2).
  r = runCommand(shellQuote(kBench) + " accuracy --quick --no-plots --scene " +
                 shellQuote((dir / "none.json").string()) + " --out " +
                 shellQuote((dir / "o").string()));
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("none.json"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

TEST(BenchCli, UsageAndIoErrors) {
  EXPECT_EQ(runCommand(shellQuote(kBench)).exitCode, 1);
  EXPECT_EQ(runCommand(shellQuote(kBench) + " accuracy --bogus").exitCode, 1);
  const auto r = runCommand(shellQuote(kBench) +
                            " accuracy --quick --vertices 50 --no-plots --out /proc/no/such");
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("/proc/no/such"), std::string::npos) << r.err;
}

}  // namespace
