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
#include <cstring>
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

// ---- PLY / OBJ / OFF / STL: counts are checked against the bytes present ----

std::string binaryPlyHeader(const std::string& vertexCount, const std::string& faceList) {
  return "ply\nformat binary_little_endian 1.0\nelement vertex " + vertexCount +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list " +
         faceList + " vertex_indices\nend_header\n";
}

std::string threeVertices() {
  const float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  return std::string(reinterpret_cast<const char*>(xyz), sizeof xyz);
}

TEST_F(ImportHostile, PlyVertexCountThatWrapsIsTruncated) {
  // 2^62 + 1 vertices: ×12 bytes wraps to 12 in 64 bits.
  std::string ply = binaryPlyHeader("4611686018427387905", "uchar int") + threeVertices();
  ply.push_back(3);
  ply.append(std::string(12, '\0'));
  ASSERT_LT(ply.size(), 300u);
  const std::string p = dir_.file("wrap.ply");
  put(p, ply);
  expectError(p, ErrorClass::kInvalidInput, "truncated PLY");
}

TEST_F(ImportHostile, PlyElementWithoutPropertiesCannotCountForever) {
  // No bytes per item, 2^64 − 1 items: iterated, it would never end.
  std::string ply = "ply\nformat binary_little_endian 1.0\nelement junk 18446744073709551615\n" +
                    binaryPlyHeader("3", "uchar int").substr(36) + threeVertices();
  ply.push_back(3);
  ply.append(std::string(12, '\0'));
  const std::string p = dir_.file("junk.ply");
  put(p, ply);
  expectError(p, ErrorClass::kInvalidInput, "truncated PLY");
}

TEST_F(ImportHostile, PlyFaceListLengthsOutOfReason) {
  for (const auto& [name, count] :
       {std::pair<std::string, std::int32_t>{"minus5.ply", -5}, {"huge_list.ply", 2147483647}}) {
    std::string ply = binaryPlyHeader("3", "int int") + threeVertices();
    ply.append(reinterpret_cast<const char*>(&count), 4);
    ply.append(std::string(12, '\0'));
    const std::string p = dir_.file(name);
    put(p, ply);
    expectError(p, ErrorClass::kInvalidInput, count < 0 ? "list of -5" : "more than the file");
  }
}

TEST_F(ImportHostile, OffCountsOutOfReason) {
  const std::string faces = dir_.file("faces.off");
  put(faces, "OFF\n3 300000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  expectError(faces, ErrorClass::kInvalidInput, "truncated OFF");
  const std::string polygon = dir_.file("polygon.off");
  put(polygon, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2000000000 0 1 2\n");
  expectError(polygon, ErrorClass::kInvalidInput, "more than the file holds");
  const std::string negative = dir_.file("negative.off");
  put(negative, "OFF\n-3 1 0\n");
  expectError(negative, ErrorClass::kInvalidInput, "non-negative");
}

TEST_F(ImportHostile, DroppedFacesAreCounted) {
  const std::string obj = dir_.file("dropped.obj");
  put(obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 99\nf 1 -9 3\nf 1 2\nf 1 3 4\n");
  auto r = importScene(obj, ImportOptions{});
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_EQ(r->droppedFaces, 3u);
  EXPECT_EQ(r->objects[0].triangleCount(), 2u);
  ASSERT_FALSE(r->warnings.empty());
  EXPECT_NE(r->warnings.back().find("3 faces dropped"), std::string::npos) << r->warnings.back();

  const std::string ply = dir_.file("dropped.ply");
  put(ply,
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 2\nproperty list uchar int vertex_indices\n"
      "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 7\n");
  auto p = importScene(ply, ImportOptions{});
  ASSERT_TRUE(p) << p.status().message();
  EXPECT_EQ(p->droppedFaces, 1u);

  const std::string off = dir_.file("dropped.off");
  put(off, "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 -1\n");
  auto o = importScene(off, ImportOptions{});
  ASSERT_TRUE(o) << o.status().message();
  EXPECT_EQ(o->droppedFaces, 1u);
}

TEST_F(ImportHostile, PolygonsAreFannedAndNormalsKept) {
  const std::string off = dir_.file("quad.off");
  put(off,
      "NOFF\n# a quad\n4 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n1 1 0 0 0 1\n0 1 0 0 0 1\n"
      "4 0 1 2 3 0.5 0.5 0.5\n");
  ImportOptions raw;
  raw.prepare = false;
  auto r = importScene(off, raw);
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_EQ(r->objects[0].triangleCount(), 2u);
  ASSERT_EQ(r->objects[0].normals.size(), 4u);
  EXPECT_EQ(r->objects[0].normals[2].z, 1.0f);
  const std::string obj = dir_.file("quad.obj");
  put(obj, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1 -1//1\n");
  auto q = importScene(obj, raw);
  ASSERT_TRUE(q) << q.status().message();
  EXPECT_EQ(q->objects[0].triangleCount(), 2u);
  ASSERT_EQ(q->objects[0].normals.size(), 4u);
  EXPECT_EQ(q->objects[0].normals[3].z, 1.0f);
}

TEST_F(ImportHostile, StlTruncatedAndBigEndianPly) {
  const std::string stl = dir_.file("cut.stl");
  put(stl, std::string(80, 'x') + std::string("\x10\x00\x00\x00", 4) + std::string(60, '\0'));
  expectError(stl, ErrorClass::kInvalidInput, "truncated binary STL");
  // Big-endian PLY: one triangle.
  std::string ply =
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar ushort vertex_indices\nend_header\n";
  const float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  for (float f : xyz) {
    unsigned char b[4];
    std::memcpy(b, &f, 4);
    for (int k = 3; k >= 0; --k) ply.push_back(char(b[k]));
  }
  ply += std::string("\x03\x00\x00\x00\x01\x00\x02", 7);
  const std::string be = dir_.file("be.ply");
  put(be, ply);
  ImportOptions raw;
  raw.prepare = false;
  auto r = importScene(be, raw);
  ASSERT_TRUE(r) << r.status().message();
  ASSERT_EQ(r->objects[0].triangleCount(), 1u);
  EXPECT_EQ(r->objects[0].positions[1].x, 1.0f);
  EXPECT_EQ(r->objects[0].indices[2], 2u);
}

}  // namespace
}  // namespace penumbra::bake
