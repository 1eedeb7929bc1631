// glTF import: the Draco engine and Suzanne decode to the counts their accessors/manifest give,
// node transforms (matrix and TRS) match hand-computed ones, strips/fans become lists, albedo.
#include <penumbra/bake/import.h>

#include "run_process.h"
#include "test_data.h"

#include <gtest/gtest.h>
#include <stb_image.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>

namespace penumbra::bake {
namespace {

using Json = nlohmann::json;

std::string base64(const std::vector<unsigned char>& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < in.size(); i += 3) {
    std::uint32_t v = in[i] << 16;
    if (i + 1 < in.size()) v |= in[i + 1] << 8;
    if (i + 2 < in.size()) v |= in[i + 2];
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += i + 1 < in.size() ? k[(v >> 6) & 63] : '=';
    out += i + 2 < in.size() ? k[v & 63] : '=';
  }
  return out;
}

template <typename T>
void append(std::vector<unsigned char>& b, const std::vector<T>& v) {
  const auto* p = reinterpret_cast<const unsigned char*>(v.data());
  b.insert(b.end(), p, p + v.size() * sizeof(T));
}

// One primitive with float positions and uint16 indices in an embedded buffer, under `nodes`.
std::string writeGltf(const std::string& file, const std::vector<float>& pos,
                      const std::vector<std::uint16_t>& idx, int mode, const Json& nodes) {
  std::vector<unsigned char> bin;
  append(bin, pos);
  const std::size_t posBytes = bin.size();
  append(bin, idx);
  Json doc = {
      {"asset", {{"version", "2.0"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", nodes},
      {"meshes",
       {{{"name", "m"},
         {"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}, {"mode", mode}}}}}}},
      {"buffers",
       {{{"byteLength", bin.size()},
         {"uri", "data:application/octet-stream;base64," + base64(bin)}}}},
      {"bufferViews",
       {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", posBytes}},
        {{"buffer", 0}, {"byteOffset", posBytes}, {"byteLength", bin.size() - posBytes}}}},
      {"accessors",
       {{{"bufferView", 0}, {"componentType", 5126}, {"count", pos.size() / 3}, {"type", "VEC3"}},
        {{"bufferView", 1}, {"componentType", 5123}, {"count", idx.size()}, {"type", "SCALAR"}}}}};
  static const test::TempDir dir;  // this process's own, removed at exit
  const std::string path = dir.file(file);
  std::ofstream(path) << doc.dump();
  return path;
}

ImportOptions raw() {
  ImportOptions o;
  o.prepare = false;
  return o;
}

TEST(ImportGltf, DracoEngineDecodesToAccessorCounts) {
  PENUMBRA_REQUIRE_DATA(path, "meshes/2CylinderEngine_draco/2CylinderEngine.gltf");
  Json doc = Json::parse(std::ifstream(path));
  auto scene = importScene(path, raw());
  ASSERT_TRUE(scene) << scene.status().message();
  EXPECT_EQ(scene->sourceMeshes, 29u);
  EXPECT_EQ(scene->sourcePrimitives, 34u);
  // Every mesh node reachable from scene 0 (all 67 of them) gives one object per primitive.
  std::size_t instances = 0;
  for (const auto& n : doc["nodes"])
    if (n.contains("mesh")) instances += doc["meshes"][n["mesh"].get<int>()]["primitives"].size();
  EXPECT_EQ(scene->objects.size(), instances);
  // Decoded vertex / index counts equal the counts the JSON accessors declare.
  std::set<std::pair<int, int>> seen;
  std::size_t vertices = 0, triangles = 0;
  for (const auto& o : scene->objects) {
    ASSERT_GE(o.sourceMesh, 0);
    const Json& prim = doc["meshes"][o.sourceMesh]["primitives"][o.sourcePrimitive];
    EXPECT_EQ(
        o.vertexCount(),
        doc["accessors"][prim["attributes"]["POSITION"].get<int>()]["count"].get<std::size_t>());
    EXPECT_EQ(o.normals.size(), o.vertexCount());
    EXPECT_EQ(o.indices.size(),
              doc["accessors"][prim["indices"].get<int>()]["count"].get<std::size_t>());
    if (seen.insert({o.sourceMesh, o.sourcePrimitive}).second) {
      vertices += o.vertexCount();
      triangles += o.triangleCount();
    }
  }
  EXPECT_EQ(seen.size(), 34u);
  EXPECT_EQ(vertices, 55887u);
  EXPECT_EQ(triangles, 65311u);
  // Decoded positions lie inside the accessor's declared min/max (Draco quantisation error aside).
  const Json& acc = doc["accessors"][2];  // mesh 0 primitive 0 POSITION
  for (const auto& o : scene->objects)
    if (o.sourceMesh == 0 && o.sourcePrimitive == 0)
      for (const auto& p : o.positions)
        for (int c = 0; c < 3; ++c) {
          EXPECT_GE(p[c], acc["min"][c].get<double>() - 1e-2);
          EXPECT_LE(p[c], acc["max"][c].get<double>() + 1e-2);
        }
}

TEST(ImportGltf, EngineWorldTransformMatchesNodeMatrices) {
  PENUMBRA_REQUIRE_DATA(path, "meshes/2CylinderEngine_draco/2CylinderEngine.gltf");
  auto scene = importScene(path, raw());
  ASSERT_TRUE(scene) << scene.status().message();
  // Node 0 (no transform) → node 1 (translation (136.860107421875, -64.45372009277344,
  // -36.179630279541016)) → node 2 (mesh 0; 180° about z, translation (-294.67718505859375,
  // 73.97987365722656, 16.17963218688965)). By hand: world = [R2 | t1 + t2].
  const double t[3] = {136.860107421875 - 294.67718505859375,
                       -64.45372009277344 + 73.97987365722656,
                       -36.179630279541016 + 16.17963218688965};
  const double e = 8.979318677493353e-11;
  const double r[3][3] = {{-1, e, 0}, {-e, -1, 0}, {0, 0, 1}};  // r[col][row] as in the file
  int matches = 0;
  for (const auto& o : scene->objects) {
    if (o.sourceMesh != 0) continue;
    const glm::dmat4& m = o.worldFromObject;
    bool same = true;
    for (int c = 0; c < 3; ++c)
      for (int rr = 0; rr < 3; ++rr) same &= std::abs(m[c][rr] - r[c][rr]) < 1e-12;
    for (int k = 0; k < 3; ++k) same &= std::abs(m[3][k] - t[k]) < 1e-9;
    same &= m[3][3] == 1.0;
    matches += same;
  }
  EXPECT_EQ(matches, 2);  // both primitives of mesh 0 under node 2
}

TEST(ImportGltf, TrsNodeComposesTranslateRotateScale) {
  // Parent translates by (1, 2, 3); child scales by 2, rotates 90° about +Y (quaternion x,y,z,w =
  // 0, sin45°, 0, cos45°) and translates by (10, 0, 0). x̂ ↦ S: (2,0,0) ↦ R: (0,0,-2) ↦ +T.
  const double h = std::sqrt(0.5);
  Json nodes = {{{"translation", {1, 2, 3}}, {"children", {1}}},
                {{"mesh", 0},
                 {"name", "child"},
                 {"translation", {10, 0, 0}},
                 {"rotation", {0, h, 0, h}},
                 {"scale", {2, 2, 2}}}};
  const std::string path = writeGltf("trs.gltf", {0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2}, 4, nodes);
  auto scene = importScene(path, raw());
  ASSERT_TRUE(scene) << scene.status().message();
  ASSERT_EQ(scene->objects.size(), 1u);
  EXPECT_EQ(scene->objects[0].name, "child");
  const glm::dvec4 x = scene->objects[0].worldFromObject * glm::dvec4(1, 0, 0, 1);
  EXPECT_NEAR(x.x, 11.0, 1e-12);
  EXPECT_NEAR(x.y, 2.0, 1e-12);
  EXPECT_NEAR(x.z, 3.0 - 2.0, 1e-12);
  const glm::dvec4 y = scene->objects[0].worldFromObject * glm::dvec4(0, 1, 0, 1);
  EXPECT_NEAR(y.x, 11.0, 1e-12);
  EXPECT_NEAR(y.y, 4.0, 1e-12);
  EXPECT_NEAR(y.z, 3.0, 1e-12);
}

TEST(ImportGltf, StripsAndFansBecomeCounterClockwiseLists) {
  // A 2×1 quad strip in the z = 0 plane (4 vertices, 2 triangles) and the same quad as a fan.
  const std::vector<float> pos = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
  Json nodes = {{{"mesh", 0}}};
  for (int mode : {5, 6}) {
    const std::vector<std::uint16_t> idx =
        mode == 5 ? std::vector<std::uint16_t>{0, 1, 2, 3} : std::vector<std::uint16_t>{0, 1, 3, 2};
    auto scene = importScene(writeGltf("strip.gltf", pos, idx, mode, nodes), raw());
    ASSERT_TRUE(scene) << scene.status().message();
    const MeshObject& o = scene->objects[0];
    EXPECT_EQ(o.name, "m");  // unnamed node: the mesh's name
    ASSERT_EQ(o.triangleCount(), 2u) << "mode " << mode;
    for (std::size_t f = 0; f < 2; ++f) {
      const glm::vec3 a = o.positions[o.indices[3 * f]], b = o.positions[o.indices[3 * f + 1]],
                      c = o.positions[o.indices[3 * f + 2]];
      EXPECT_GT(glm::cross(b - a, c - a).z, 0.0f) << "mode " << mode << " face " << f;
    }
  }
}

TEST(ImportGltf, PointsAndLinesAreSkippedAndCounted) {
  Json nodes = {{{"mesh", 0}}};
  auto scene = importScene(writeGltf("lines.gltf", {0, 0, 0, 1, 0, 0}, {0, 1}, 1, nodes), raw());
  ASSERT_FALSE(scene);
  EXPECT_EQ(scene.status().errorClass(), core::ErrorClass::kInvalidInput);
  EXPECT_NE(scene.status().message().find("1 point/line primitives skipped"), std::string::npos)
      << scene.status().message();
}

TEST(ImportGltf, SuzanneGlbDracoCounts) {
  PENUMBRA_REQUIRE_DATA(path, "meshes/suzi_draco.glb");
  auto scene = importScene(path, raw());
  ASSERT_TRUE(scene) << scene.status().message();
  ASSERT_EQ(scene->objects.size(), 1u);
  EXPECT_EQ(scene->objects[0].vertexCount(), 7503u);
  EXPECT_EQ(scene->objects[0].triangleCount(), 14842u);
  EXPECT_EQ(scene->objects[0].normals.size(), 7503u);

  auto prepared = importScene(path, ImportOptions{});
  ASSERT_TRUE(prepared) << prepared.status().message();
  const MeshObject& o = prepared->objects[0];
  const MeshPrepStats& st = prepared->prep[0];
  EXPECT_EQ(st.inputVertices, 7503u);
  EXPECT_EQ(o.vertexCount(), 7503u - st.weldedVertices - st.unreferencedVertices);
  EXPECT_EQ(o.triangleCount(), 14842u - st.degenerateTriangles);
  for (const auto& n : o.normals) ASSERT_NEAR(glm::length(n), 1.0f, 1e-5f);
  std::cout << "suzi prepared: " << o.vertexCount() << " v / " << o.triangleCount()
            << " tri, welded " << st.weldedVertices << ", degenerate " << st.degenerateTriangles
            << ", unreferenced " << st.unreferencedVertices << "\n";
}

TEST(ImportGltf, AlbedoFromFactorTextureAndOverrides) {
  PENUMBRA_REQUIRE_DATA(engine, "meshes/2CylinderEngine_draco/2CylinderEngine.gltf");
  auto scene = importScene(engine, raw());
  ASSERT_TRUE(scene);
  Json doc = Json::parse(std::ifstream(engine));
  for (const auto& o : scene->objects) {
    const Json& prim = doc["meshes"][o.sourceMesh]["primitives"][o.sourcePrimitive];
    const Json& f =
        doc["materials"][prim["material"].get<int>()]["pbrMetallicRoughness"]["baseColorFactor"];
    for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(o.albedo[c], f[c].get<float>());
  }

  // Textured box: albedo is the factor (1,1,1); the texture is kept, its texels are the sRGB
  // decode of the PNG (decoded here by stb directly), and each vertex's albedo is an average of
  // the texture, so it lies within the image's range (import_material_test.cpp checks the
  // filter against closed forms).
  const std::string box = "/usr/share/assimp/models/glTF2/BoxTextured-glTF/BoxTextured.gltf";
  ASSERT_TRUE(std::filesystem::exists(box)) << "install assimp-testmodels";
  int w = 0, h = 0, comp = 0;
  unsigned char* px = stbi_load(
      "/usr/share/assimp/models/glTF2/BoxTextured-glTF/CesiumLogoFlat.png", &w, &h, &comp, 3);
  ASSERT_NE(px, nullptr);
  auto decode = [](long double s) {
    return s <= 0.04045L ? s / 12.92L : std::pow((s + 0.055L) / 1.055L, 2.4L);
  };
  auto boxScene = importScene(box, ImportOptions{});
  ASSERT_TRUE(boxScene) << boxScene.status().message();
  ASSERT_EQ(boxScene->objects.size(), 1u);
  const MeshObject& bo = boxScene->objects[0];
  EXPECT_EQ(bo.albedo, glm::vec3(1.0f));
  ASSERT_TRUE(bo.material.baseColorTexture);
  const Texture& tex = *bo.material.baseColorTexture;
  ASSERT_EQ(tex.width, w);
  ASSERT_EQ(tex.height, h);
  for (int y : {0, h / 3, h - 1})
    for (int x : {0, w / 2, w - 1})
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(tex.texel(x, y)[c], double(decode(px[3 * (long(y) * w + x) + c] / 255.0L)),
                    1e-6);
  stbi_image_free(px);
  ASSERT_EQ(bo.texcoords.size(), bo.positions.size());
  ASSERT_EQ(bo.vertexAlbedo.size(), bo.positions.size());
  for (const glm::vec3& a : bo.vertexAlbedo)
    for (int c = 0; c < 3; ++c) {
      EXPECT_GE(a[c], 0.0f);
      EXPECT_LE(a[c], 1.0f);
    }

  ImportOptions opt;
  opt.albedoOverride = glm::vec3(0.5f);
  opt.albedoByName[boxScene->objects[0].name] = glm::vec3(0.1f, 0.2f, 0.3f);
  auto overridden = importScene(box, opt);
  ASSERT_TRUE(overridden);
  EXPECT_EQ(overridden->objects[0].albedo, glm::vec3(0.1f, 0.2f, 0.3f));
  opt.albedoByName.clear();
  overridden = importScene(box, opt);
  EXPECT_EQ(overridden->objects[0].albedo, glm::vec3(0.5f));
  // An override is the whole ρ: the texture goes.
  EXPECT_FALSE(overridden->objects[0].material.baseColorTexture);
  EXPECT_TRUE(overridden->objects[0].vertexAlbedo.empty());
}

TEST(ImportGltf, PreparedEngineHasFiniteUnitNormals) {
  PENUMBRA_REQUIRE_DATA(path, "meshes/2CylinderEngine_draco/2CylinderEngine.gltf");
  auto scene = importScene(path, ImportOptions{});
  ASSERT_TRUE(scene) << scene.status().message();
  std::size_t v = 0, t = 0, welded = 0, degenerate = 0;
  std::set<std::string> names;
  for (std::size_t i = 0; i < scene->objects.size(); ++i) {
    const auto& o = scene->objects[i];
    names.insert(o.name);
    v += o.vertexCount();
    t += o.triangleCount();
    welded += scene->prep[i].weldedVertices;
    degenerate += scene->prep[i].degenerateTriangles;
    for (const auto& n : o.normals) ASSERT_NEAR(glm::length(n), 1.0f, 1e-5f) << o.name;
  }
  EXPECT_EQ(names.size(), scene->objects.size()) << "object names must be unique";
  std::cout << "engine prepared (all instances): " << scene->objects.size() << " objects, " << v
            << " v / " << t << " tri, welded " << welded << ", degenerate " << degenerate << "\n";
}

}  // namespace
}  // namespace penumbra::bake
