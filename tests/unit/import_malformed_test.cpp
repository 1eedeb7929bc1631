// Bad input gives a Status with the right class and a message naming the file and the problem:
// missing files, wrong magic, truncated GLB/PLY, bad JSON, out-of-range indices, NaN/Inf positions,
// node cycles, and assimp-testmodels' malformed glTF samples.
#include <penumbra/bake/import.h>

#include "run_process.h"
#include "test_data.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>

namespace penumbra::bake {
namespace {

using core::ErrorClass;

const std::string kAssimp = "/usr/share/assimp/models/glTF2/";

// Every file goes into this process's own directory, removed at exit (two runs at once, or
// ctest -j, must not share names).
const test::TempDir& scratch() {
  static const test::TempDir dir;
  return dir;
}

std::string writeFile(const std::string& name, const std::string& bytes) {
  const std::string path = scratch().file(name);
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Imports `path`, expects failure of class `cls` whose message contains `needle` and the path.
void expectError(const std::string& path, ErrorClass cls, const std::string& needle) {
  auto r = importScene(path, ImportOptions{});
  ASSERT_FALSE(r) << path << " imported although it is bad";
  EXPECT_EQ(r.status().errorClass(), cls) << r.status().message();
  EXPECT_NE(r.status().message().find(needle), std::string::npos)
      << "message: " << r.status().message() << "\nexpected to contain: " << needle;
  EXPECT_NE(r.status().message().find(std::filesystem::path(path).filename().string()),
            std::string::npos)
      << "message should name the file: " << r.status().message();
}

TEST(ImportMalformed, MissingFileIsIo) {
  expectError(scratch().file("does_not_exist.glb"), ErrorClass::kIo, "no such file");
}

TEST(ImportMalformed, WrongMagic) {
  expectError(writeFile("bad_magic.glb", std::string("glTX\x02\0\0\0", 8) + std::string(40, 'x')),
              ErrorClass::kInvalidInput, "wrong magic");
  expectError(writeFile("bad_magic.ply", "plx\nformat ascii 1.0\n"), ErrorClass::kInvalidInput,
              "wrong magic");
  expectError(writeFile("json_named.glb", "{\"asset\":{\"version\":\"2.0\"}}"),
              ErrorClass::kInvalidInput, "looks like glTF JSON");
  expectError(writeFile("unknown.xyz", "hello"), ErrorClass::kInvalidInput, "unrecognised");
  expectError(writeFile("empty.glb", ""), ErrorClass::kInvalidInput, "empty");
}

TEST(ImportMalformed, TruncatedGlb) {
  PENUMBRA_REQUIRE_DATA(suzi, "meshes/suzi_draco.glb");
  const std::string bytes = readFile(suzi);
  ASSERT_GT(bytes.size(), 20000u);
  expectError(writeFile("cut.glb", bytes.substr(0, bytes.size() / 2)), ErrorClass::kInvalidInput,
              "truncated GLB");
  expectError(writeFile("cut_header.glb", bytes.substr(0, 10)), ErrorClass::kInvalidInput,
              "truncated GLB");
  // Header intact but the JSON chunk says more than the file holds.
  std::string lying = bytes;
  const std::uint32_t total = static_cast<std::uint32_t>(lying.size());
  const std::uint32_t hugeJson = total;  // JSON chunk as long as the whole file
  std::memcpy(&lying[8], &total, 4);
  std::memcpy(&lying[12], &hugeJson, 4);
  expectError(writeFile("lying.glb", lying), ErrorClass::kInvalidInput, "JSON chunk");
}

TEST(ImportMalformed, CorruptDracoPayload) {
  PENUMBRA_REQUIRE_DATA(suzi, "meshes/suzi_draco.glb");
  std::string bytes = readFile(suzi);
  // Overwrite the middle of the BIN chunk (the Draco bitstream) with garbage.
  for (std::size_t i = bytes.size() / 2; i < bytes.size() - 16; ++i) bytes[i] = char(0xA5);
  expectError(writeFile("bad_draco.glb", bytes), ErrorClass::kInvalidInput,
              "Draco decoding failed");
}

TEST(ImportMalformed, DracoAttributeIdNotInStream) {
  PENUMBRA_REQUIRE_DATA(suzi, "meshes/suzi_draco.glb");
  std::string bytes = readFile(suzi);
  // Same length: the Draco stream has attribute ids 0 and 1 only.
  const std::string from = "\"attributes\":{\"POSITION\":0,\"NORMAL\":1}";
  const std::size_t at = bytes.find(from);
  ASSERT_NE(at, std::string::npos);
  bytes.replace(at, from.size(), "\"attributes\":{\"POSITION\":7,\"NORMAL\":1}");
  expectError(writeFile("draco_bad_id.glb", bytes), ErrorClass::kInvalidInput, "Draco");
}

TEST(ImportMalformed, BadJson) {
  expectError(writeFile("bad.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"meshes\": [ }"),
              ErrorClass::kInvalidInput, "malformed JSON");
  expectError(writeFile("array.gltf", "[1, 2, 3]"), ErrorClass::kInvalidInput, "wrong magic");
}

TEST(ImportMalformed, IndexOutOfRange) {
  expectError(kAssimp + "IndexOutOfRange/IndexOutOfRange.gltf", ErrorClass::kInvalidInput,
              "out of range");
  expectError(kAssimp + "IndexOutOfRange/AllIndicesOutOfRange.gltf", ErrorClass::kInvalidInput,
              "out of range");
}

TEST(ImportMalformed, NonFinitePositions) {
  expectError(kAssimp + "BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb",
              ErrorClass::kInvalidInput, "non-finite");
  // A binary PLY whose second vertex has a NaN y (ASCII readers choke on the text "nan" first).
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  const float xyz[9] = {0, 0, 0, 1, std::nanf(""), 0, 0, 1, 0};
  ply.append(reinterpret_cast<const char*>(xyz), sizeof(xyz));
  const std::int32_t face[3] = {0, 1, 2};
  ply.push_back(3);
  ply.append(reinterpret_cast<const char*>(face), sizeof(face));
  expectError(writeFile("nan.ply", ply), ErrorClass::kInvalidInput, "non-finite");
}

TEST(ImportMalformed, MissingBufferFileIsIo) {
  expectError(kAssimp + "MissingBin/BoxTextured.gltf", ErrorClass::kIo, "BoxTextured0.bin");
}

TEST(ImportMalformed, RecursiveNodes) {
  expectError(kAssimp + "RecursiveNodes/RecursiveNodes.gltf", ErrorClass::kInvalidInput, "cycle");
}

TEST(ImportMalformed, TruncatedPly) {
  PENUMBRA_REQUIRE_DATA(bunny, "meshes/bun_zipper.ply");
  const std::string bytes = readFile(bunny);
  expectError(writeFile("cut_bunny.ply", bytes.substr(0, bytes.size() / 3)),
              ErrorClass::kInvalidInput, "truncated PLY");
  expectError(writeFile("cut_faces.ply", bytes.substr(0, bytes.size() - 5000)),
              ErrorClass::kInvalidInput, "truncated PLY");
}

TEST(ImportMalformed, AssimpWrongTypesNeverCrash) {
  // Schema violations: tinygltf rejects some and tolerates others; either way a clean Status.
  for (const char* f : {"badArray.gltf", "badExtension.gltf", "badNumber.gltf", "badObject.gltf",
                        "badString.gltf", "badUint.gltf"}) {
    auto r = importScene(kAssimp + "wrongTypes/" + f, ImportOptions{});
    if (!r) {
      EXPECT_NE(r.status().errorClass(), ErrorClass::kInternal)
          << f << ": " << r.status().message();
      EXPECT_FALSE(r.status().message().empty()) << f;
    }
    std::cout << f << ": " << (r ? "imported" : r.status().message()) << "\n";
  }
  for (const char* f :
       {"IncorrectVertexArrays/Cube.gltf", "TestNoRootNode/NoScene.gltf",
        "TestNoRootNode/SceneWithoutNodes.gltf", "SchemaFailures/sceneWrongType.gltf",
        "BoxBadNormals-glTF-Binary/BoxBadNormals.glb"}) {
    auto r = importScene(kAssimp + f, ImportOptions{});
    if (!r) {
      EXPECT_NE(r.status().errorClass(), ErrorClass::kInternal) << f;
    }
    std::cout << f << ": " << (r ? "imported" : r.status().message()) << "\n";
  }
}

TEST(ImportMalformed, DegenerateOnlyMeshIsInvalid) {
  expectError(writeFile("flat.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n"),
              ErrorClass::kInvalidInput, "no triangles");
}

}  // namespace
}  // namespace penumbra::bake
