// Hostile glTF input: each case used to hang, crash, exhaust memory or bake a silent wrong answer
// (docs/RELIABILITY.md, "hostile input"). Each must now fail fast with a Status of the right class
// whose message names the file and the problem.
#include <penumbra/bake/import.h>
#include <penumbra/bake/input_file.h>

#include "run_process.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <fstream>

namespace penumbra::bake {
namespace {

using core::ErrorClass;
using nlohmann::json;

void put(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// One triangle in a data URI; `nodes` and the scene's root list are the caller's.
json triangleDoc(const json& nodes, const json& roots) {
  // Three float positions (0,0,0) (1,0,0) (0,1,0), base64.
  const std::string positions = "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA";
  return {{"asset", {{"version", "2.0"}}},
          {"buffers",
           {{{"byteLength", 36}, {"uri", "data:application/octet-stream;base64," + positions}}}},
          {"bufferViews", {{{"buffer", 0}, {"byteLength", 36}}}},
          {"accessors",
           {{{"bufferView", 0},
             {"componentType", 5126},
             {"count", 3},
             {"type", "VEC3"},
             {"min", {0, 0, 0}},
             {"max", {1, 1, 0}}}}},
          {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}}}}}}},
          {"nodes", nodes},
          {"scenes", {{{"nodes", roots}}}},
          {"scene", 0}};
}

class ImportHostile : public ::testing::Test {
 protected:
  void TearDown() override { ASSERT_TRUE(setInputRoot("")); }
  std::string write(const std::string& name, const json& doc) {
    const std::string p = dir_.file(name);
    put(p, doc.dump());
    return p;
  }
  // Fails with `cls` and `needle` in a message naming the file, within `seconds`.
  void expectError(const std::string& path, ErrorClass cls, const std::string& needle,
                   double seconds = 2.0) {
    const auto t0 = std::chrono::steady_clock::now();
    auto r = importScene(path, ImportOptions{});
    const double took =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_FALSE(r) << path << " imported although it is hostile";
    EXPECT_EQ(r.status().errorClass(), cls) << r.status().message();
    EXPECT_NE(r.status().message().find(needle), std::string::npos) << r.status().message();
    EXPECT_NE(r.status().message().find(std::filesystem::path(path).filename().string()),
              std::string::npos)
        << r.status().message();
    EXPECT_LT(took, seconds) << path;
  }
  test::TempDir dir_;
};

TEST_F(ImportHostile, NodeListedTwiceAsAChildIsNotExpanded) {
  // 40 levels of "children": [k, k] would expand to 2^40 instances of the triangle.
  json nodes = json::array({{{"mesh", 0}}});
  for (int i = 0; i < 40; ++i) nodes.push_back({{"children", {i, i}}});
  expectError(write("dag.gltf", triangleDoc(nodes, {40})), ErrorClass::kInvalidInput,
              "reached twice");
  // The same node twice among the scene's roots.
  expectError(write("twice.gltf", triangleDoc(json::array({{{"mesh", 0}}}), {0, 0})),
              ErrorClass::kInvalidInput, "reached twice");
}

TEST_F(ImportHostile, InstanceCountIsCapped) {
  json nodes = json::array();
  json roots = json::array();
  for (int i = 0; i <= 100000; ++i) {
    nodes.push_back({{"mesh", 0}});
    roots.push_back(i);
  }
  expectError(write("many.gltf", triangleDoc(nodes, roots)), ErrorClass::kInvalidInput,
              "100000 mesh primitive instances", 10.0);
}

TEST_F(ImportHostile, DeepJsonIsRejectedBeforeParsing) {
  // 30 000 nested arrays in extras overflowed tinygltf's recursive parser (SIGSEGV).
  std::string text = triangleDoc(json::array({{{"mesh", 0}}}), {0}).dump();
  text.pop_back();
  text += ",\"extras\":" + std::string(30000, '[') + std::string(30000, ']') + "}";
  const std::string p = dir_.file("deep.gltf");
  put(p, text);
  expectError(p, ErrorClass::kInvalidInput, "nests deeper than 256");
  // 200 levels are fine.
  text = triangleDoc(json::array({{{"mesh", 0}}}), {0}).dump();
  text.pop_back();
  text += ",\"extras\":" + std::string(200, '[') + std::string(200, ']') + "}";
  put(p, text);
  EXPECT_TRUE(importScene(p, ImportOptions{}));
}

TEST_F(ImportHostile, DegenerateTransformsAreInvalid) {
  expectError(
      write("scale0.gltf", triangleDoc(json::array({{{"mesh", 0}, {"scale", {0, 0, 0}}}}), {0})),
      ErrorClass::kInvalidInput, "singular");
  expectError(write("flat_scale.gltf",
                    triangleDoc(json::array({{{"mesh", 0}, {"scale", {1, 1, 0}}}}), {0})),
              ErrorClass::kInvalidInput, "singular");
  expectError(
      write("zero_matrix.gltf",
            triangleDoc(json::array({{{"mesh", 0}, {"matrix", json(std::vector<int>(16, 0))}}}),
                        {0})),
      ErrorClass::kInvalidInput, "singular");
  expectError(
      write("tiny.gltf",
            triangleDoc(json::array({{{"mesh", 0}, {"scale", {1e-300, 1e-300, 1e-300}}}}), {0})),
      ErrorClass::kInvalidInput, "outside 1e-30..1e30");
  // A zero scale on a node without a mesh (hiding nothing) is no error.
  EXPECT_TRUE(
      importScene(write("hidden.gltf",
                        triangleDoc(json::array({{{"mesh", 0}}, {{"scale", {0, 0, 0}}}}), {0, 1})),
                  ImportOptions{}));
}

TEST_F(ImportHostile, SpecialFilesAsBuffersAreRefusedWithoutReading) {
  json doc = triangleDoc(json::array({{{"mesh", 0}}}), {0});
  doc["buffers"][0]["uri"] = "zero.bin";
  std::filesystem::create_symlink("/dev/zero", dir_.file("zero.bin"));
  expectError(write("devzero.gltf", doc), ErrorClass::kIo, "character device");
  doc["buffers"][0]["uri"] = "fifo.bin";
  ASSERT_EQ(::mkfifo(dir_.file("fifo.bin").c_str(), 0600), 0);
  expectError(write("fifo.gltf", doc), ErrorClass::kIo, "FIFO");
  doc["buffers"][0]["uri"] = "sub";
  std::filesystem::create_directories(dir_.file("sub"));
  expectError(write("dir.gltf", doc), ErrorClass::kIo, "directory");
}

TEST_F(ImportHostile, ConfinementRefusesUrisAboveTheRoot) {
  // Outside the root: a buffer two levels up (legal glTF, read when not confined).
  std::filesystem::create_directories(dir_.file("assets/models"));
  json doc = triangleDoc(json::array({{{"mesh", 0}}}), {0});
  const std::string bin(
      "\0\0\0\0\0\0\0\0\0\0\0\0\0\0\x80?\0\0\0\0\0\0\0\0\0\0\0\0\0\0\x80?\0\0\0\0", 36);
  put(dir_.file("shared.bin"), bin);
  doc["buffers"][0]["uri"] = "../../shared.bin";
  const std::string p = dir_.file("assets/models/up.gltf");
  put(p, doc.dump());
  EXPECT_TRUE(importScene(p, ImportOptions{})) << "relative URIs above the asset are legal glTF";
  ASSERT_TRUE(setInputRoot(dir_.file("assets")));
  expectError(p, ErrorClass::kInvalidInput, "outside the confinement root");
  // Percent-encoded dots are decoded before the check.
  doc["buffers"][0]["uri"] = "%2E%2E/%2E%2E/shared.bin";
  put(p, doc.dump());
  expectError(p, ErrorClass::kInvalidInput, "outside the confinement root");
  // Inside the root is still read.
  ASSERT_TRUE(setInputRoot(dir_.path().string()));
  EXPECT_TRUE(importScene(p, ImportOptions{}));
}

}  // namespace
}  // namespace penumbra::bake
