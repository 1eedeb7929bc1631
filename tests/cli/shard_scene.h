// The scene the sharded-bake tests bake (tests/cli/shard_test.cpp, slurm_test.cpp), written into a
// test's directory, and the comparison of two bake directories: every pack and both manifests
// byte for byte, the report apart from its timings and output directory.
#pragma once

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_process.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>

namespace penumbra::test {

namespace fs = std::filesystem;
using nlohmann::json;

inline const char* kShardCube = "/usr/share/assimp/models/OFF/Cube.off";
inline const char* kShardStudio = "/usr/share/blender/datafiles/studiolights/world/studio.exr";
inline const char* kShardCourtyard =
    "/usr/share/blender/datafiles/studiolights/world/courtyard.exr";

// An n × n grid of quads in the y = 0 plane over [-2, 2]², normals up (OBJ).
inline void writeGrid(const fs::path& path, int n) {
  std::ofstream f(path);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      f << "v " << -2.0 + 4.0 * i / n << " 0 " << -2.0 + 4.0 * j / n << "\n";
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i + 1, b = a + 1, c = a + n + 1, d = c + 1;
      f << "f " << a << " " << c << " " << b << "\n"
        << "f " << b << " " << c << " " << d << "\n";
    }
}

// Every kind of shard item: two environments; a hero grid of (gridQuads + 1)² vertices (shadowed,
// not refined: vertex blocks; 101² gives three) traced with gridRays rays, with the teapot standing
// on it (shadowed and interreflected, whole units); a refined receiver with an irradiance-only box
// on it; a convex, isolated crate and its rotated instance (analytic); a wavelet hero.
inline fs::path writeShardScene(const fs::path& dir, const std::string& teapot, int gridQuads = 100,
                                int gridRays = 16) {
  writeGrid(dir / "grid.obj", gridQuads);
  fs::copy_file(teapot, dir / "teapot.obj");
  const json shadowed16 = {{"order", 3}, {"rays", 16}, {"refine", false}};
  const json scene = {
      {"version", 1},
      {"name", "shards"},
      {"environments",
       {{{"name", "studio"}, {"map", kShardStudio}},
        {{"name", "courtyard"}, {"map", kShardCourtyard}}}},
      {"objects",
       {{{"name", "grid"},
         {"mesh", "grid.obj"},
         {"hero", true},
         {"effects", {{"shadowed", {{"order", 3}, {"rays", gridRays}}}}}},
        {{"name", "pot"},
         {"mesh", "teapot.obj"},
         {"transform", {{"translation", {0, -0.01, 0}}, {"scale", {0.5, 0.5, 0.5}}}},
         {"effects",
          {{"shadowed", shadowed16},
           {"interreflected", {{"order", 2}, {"rays", 16}, {"bounces", 2}, {"refine", false}}}}}},
        {{"name", "floor"},
         {"mesh", kShardCube},
         {"transform", {{"translation", {10, -0.275, 0}}, {"scale", {2, 0.05, 2}}}},
         {"effects",
          {{"shadowed", {{"order", 3}, {"rays", 16}, {"refine", {{"max_vertices", 600}}}}}}}},
        {{"name", "box"},
         {"mesh", kShardCube},
         {"transform", {{"translation", {10, 0, 0}}, {"scale", {0.5, 0.5, 0.5}}}}},
        {{"name", "crate"},
         {"mesh", kShardCube},
         {"transform", {{"translation", {-10, 0, 0}}}},
         {"effects", {{"shadowed", shadowed16}}}},
        {{"name", "crate2"},
         {"mesh", kShardCube},
         {"transform",
          {{"translation", {-14, 0, 0}}, {"rotation", {0, 0.38268343, 0, 0.92387953}}}},
         {"effects", {{"shadowed", shadowed16}}}},
        {{"name", "gem"},
         {"mesh", kShardCube},
         {"hero", true},
         {"transform", {{"translation", {0, 0, 12}}}},
         {"effects", {{"all-frequency", {{"cube", 8}, {"bits", 8}}}}}}}}};
  std::ofstream(dir / "scene.json") << scene.dump(2);
  return dir / "scene.json";
}

// Drops what differs between any two bakes of one scene: timings and the output directory.
inline json withoutTimings(json j) {
  if (j.is_object()) {
    json out = json::object();
    for (auto& [k, v] : j.items())
      if (k != "seconds" && k != "output_dir") out[k] = withoutTimings(v);
    return out;
  }
  if (j.is_array())
    for (json& v : j) v = withoutTimings(v);
  return j;
}

// Every file of a bake directory (shards/ aside) and its bytes.
inline std::map<std::string, std::string> bakeFiles(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) files[e.path().filename().string()] = readWholeFile(e.path().string());
  return files;
}

inline void expectSameBake(const fs::path& one, const fs::path& merged, const std::string& what) {
  const auto a = bakeFiles(one), b = bakeFiles(merged);
  std::set<std::string> na, nb;
  for (const auto& [n, bytes] : a) na.insert(n);
  for (const auto& [n, bytes] : b) nb.insert(n);
  ASSERT_EQ(na, nb) << what;
  for (const auto& [name, bytes] : a) {
    if (name == "scene_report.json") {
      EXPECT_EQ(withoutTimings(json::parse(bytes)), withoutTimings(json::parse(b.at(name))))
          << what << ": " << name;
    } else {
      EXPECT_TRUE(bytes == b.at(name)) << what << ": " << name << " differs";
    }
  }
}

}  // namespace penumbra::test
