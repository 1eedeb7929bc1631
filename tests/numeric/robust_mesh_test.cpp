// Meshes with zero-area faces, repeated indices, duplicate vertices, non-manifold (fin) edges,
// missing/zero/NaN/flipped normals and a vertex lying on another surface, through importScene
// (glTF via tinygltf, OBJ via OpenMesh), prepareMesh and bakePrt: finite transfer, no crash, and
// preparation counts exactly as constructed. The flipped-normal check uses the analytic unshadowed
// transfer (odd bands change sign with n, Sloan et al. 2002).
#include <penumbra/bake/import.h>
#include <penumbra/bake/mesh_prep.h>
#include <penumbra/bake/prt_bake.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "run_process.h"

namespace {

using namespace penumbra;

std::string base64(const std::string& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v =
        (unsigned char)in[i] << 16 | (unsigned char)in[i + 1] << 8 | (unsigned char)in[i + 2];
    for (int s = 18; s >= 0; s -= 6) out += t[(v >> s) & 63];
  }
  if (i + 1 == in.size()) {
    const unsigned v = (unsigned char)in[i] << 16;
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == in.size()) {
    const unsigned v = (unsigned char)in[i] << 16 | (unsigned char)in[i + 1] << 8;
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += t[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

// One-primitive glTF (positions and uint32 indices, no normals) with an embedded buffer.
std::string gltfOf(const std::vector<glm::vec3>& p, const std::vector<std::uint32_t>& idx) {
  std::string buf(reinterpret_cast<const char*>(p.data()), p.size() * 12);
  buf.append(reinterpret_cast<const char*>(idx.data()), idx.size() * 4);
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const auto& v : p) lo = glm::min(lo, v), hi = glm::max(hi, v);
  char acc[512];
  std::snprintf(
      acc, sizeof acc,
      R"([{"bufferView":0,"componentType":5126,"count":%zu,"type":"VEC3","min":[%g,%g,%g],"max":[%g,%g,%g]},)"
      R"({"bufferView":1,"componentType":5125,"count":%zu,"type":"SCALAR"}])",
      p.size(), lo.x, lo.y, lo.z, hi.x, hi.y, hi.z, idx.size());
  return std::string(R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],)") +
         R"("nodes":[{"mesh":0,"name":"hard"}],)" +
         R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],"accessors":)" +
         acc + R"(,"bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":)" +
         std::to_string(p.size() * 12) + R"(},{"buffer":0,"byteOffset":)" +
         std::to_string(p.size() * 12) + R"(,"byteLength":)" + std::to_string(idx.size() * 4) +
         R"(}],"buffers":[{"byteLength":)" + std::to_string(buf.size()) +
         R"(,"uri":"data:application/octet-stream;base64,)" + base64(buf) + R"("}]})";
}

// The hard mesh: a floor quad plus every defect once.
struct HardMesh {
  std::vector<glm::vec3> p = {
      {0, 0, 0},          {1, 0, 0},          {1, 0, 1},          {0, 0, 1},  // 0-3 floor
      {0, 0.5f, 0},       {0.5f, 0.5f, 0},    {1, 0.5f, 0},                   // 4-6 collinear
      {1, 0, 0},          {1.5f, 0.3f, 0.5f},                                 // 7 = dup of 1, 8
      {0.2f, 0.6f, 0.2f}, {0.8f, 0.6f, 0.2f},                                 // 9-10 fin edge
      {0.5f, 1.0f, 0.2f}, {0.5f, 0.6f, 0.7f}, {0.5f, 0.2f, 0.2f},             // 11-13 fins
      {0.5f, 0, 0.5f},    {0.4f, 0.3f, 0.6f}, {0.6f, 0.3f, 0.6f},             // 14 on the floor
  };
  std::vector<std::uint32_t> idx = {
      0,  2,  1,  0,  3, 2,              // floor (normal +Y: counter-clockwise seen from above)
      4,  5,  6,                         // zero area, distinct indices
      0,  0,  1,                         // repeated index
      7,  2,  8,                         // uses the duplicate of vertex 1
      9,  10, 11, 10, 9, 12, 9, 10, 13,  // three faces on edge 9-10 (non-manifold)
      14, 15, 16,                        // vertex 14 lies in the floor's plane, inside it
  };
  static constexpr std::size_t kTriangles = 9;
  static constexpr std::size_t kDegenerate = 2;    // zero area + repeated index
  static constexpr std::size_t kUnreferenced = 3;  // 4, 5, 6 once their face is gone
  static constexpr std::size_t kWelded = 1;        // 7 onto 1
};

void expectFiniteTransfer(const bake::PrtResult& r, const std::vector<bake::MeshObject>& objects) {
  ASSERT_EQ(r.objects.size(), objects.size());
  for (std::size_t o = 0; o < objects.size(); ++o) {
    EXPECT_EQ(r.objects[o].transfer.size(),
              objects[o].vertexCount() * std::size_t(r.order * r.order * r.channels));
    std::size_t bad = 0;
    for (float x : r.objects[o].transfer) bad += !std::isfinite(x);
    EXPECT_EQ(bad, 0u) << objects[o].name;
  }
}

bake::PrtSettings settings(bake::PrtMode mode) {
  bake::PrtSettings s;
  s.order = 4;
  s.mode = mode;
  s.rays = 512;
  s.bounces = 2;
  return s;
}

TEST(RobustMesh, GltfWithEveryDefectImportsPreparesAndBakes) {
  test::TempDir dir;
  HardMesh m;
  const std::string path = dir.file("hard.gltf");
  std::ofstream(path) << gltfOf(m.p, m.idx);
  auto scene = bake::importScene(path, bake::ImportOptions{});
  ASSERT_TRUE(scene) << scene.status().message();
  ASSERT_EQ(scene->objects.size(), 1u);
  const bake::MeshPrepStats& st = scene->prep[0];
  EXPECT_EQ(st.inputVertices, m.p.size());
  EXPECT_EQ(st.inputTriangles, HardMesh::kTriangles);
  EXPECT_EQ(st.degenerateTriangles, HardMesh::kDegenerate);
  EXPECT_EQ(st.unreferencedVertices, HardMesh::kUnreferenced);
  EXPECT_EQ(st.weldedVertices, HardMesh::kWelded);
  const std::size_t left = m.p.size() - HardMesh::kUnreferenced - HardMesh::kWelded;
  EXPECT_EQ(scene->objects[0].vertexCount(), left);
  EXPECT_EQ(scene->objects[0].triangleCount(), HardMesh::kTriangles - HardMesh::kDegenerate);
  EXPECT_EQ(st.generatedNormals, left);  // the file has no normals
  for (const glm::vec3& n : scene->objects[0].normals)
    EXPECT_NEAR(double(glm::length(n)), 1.0, 1e-6);  // unit normals everywhere, fins included

  for (bake::PrtMode mode :
       {bake::PrtMode::kUnshadowed, bake::PrtMode::kShadowed, bake::PrtMode::kInterreflected}) {
    bake::PrtStats ps;
    auto r = bake::bakePrt(scene->objects, settings(mode), &ps);
    ASSERT_TRUE(r) << r.status().message();
    expectFiniteTransfer(*r, scene->objects);
    EXPECT_EQ(ps.skippedVertices, 0u);
  }
}

TEST(RobustMesh, ObjWithEveryDefectThroughOpenMeshDoesNotCrash) {
  test::TempDir dir;
  HardMesh m;
  const std::string path = dir.file("hard.obj");
  {
    std::ofstream f(path);
    for (const auto& v : m.p) f << "v " << v.x << ' ' << v.y << ' ' << v.z << '\n';
    for (std::size_t i = 0; i < m.idx.size(); i += 3)
      f << "f " << m.idx[i] + 1 << ' ' << m.idx[i + 1] + 1 << ' ' << m.idx[i + 2] + 1 << '\n';
  }
  auto scene = bake::importScene(path, bake::ImportOptions{});
  ASSERT_TRUE(scene) << scene.status().message();
  ASSERT_EQ(scene->objects.size(), 1u);
  // OpenMesh's OBJ reader drops the repeated-index face itself; preparation drops the zero-area
  // one; the fins come through (re-added on duplicated vertices where OpenMesh must). What is left
  // is the 7 good triangles, exactly as for glTF.
  std::printf("OBJ: %zu triangles, %zu vertices, %zu warnings\n", scene->objects[0].triangleCount(),
              scene->objects[0].vertexCount(), scene->warnings.size());
  EXPECT_EQ(scene->objects[0].triangleCount(), HardMesh::kTriangles - HardMesh::kDegenerate);
  auto r = bake::bakePrt(scene->objects, settings(bake::PrtMode::kInterreflected));
  ASSERT_TRUE(r) << r.status().message();
  expectFiniteTransfer(*r, scene->objects);
}

TEST(RobustMesh, OnlyDegenerateFacesIsInvalidInputNotACrash) {
  test::TempDir dir;
  const std::string path = dir.file("flat.gltf");
  std::ofstream(path) << gltfOf({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}},
                                {0, 1, 2, 1, 2, 3, 0, 0, 3});
  auto scene = bake::importScene(path, bake::ImportOptions{});
  ASSERT_FALSE(scene);
  EXPECT_EQ(scene.status().errorClass(), core::ErrorClass::kInvalidInput);
  EXPECT_NE(scene.status().message().find(path), std::string::npos) << scene.status().message();
}

TEST(RobustMesh, ZeroNaNAndFlippedNormalsArePreparedAndBakeFinite) {
  bake::MeshObject m;
  m.name = "normals";
  // Two triangles of a floor plus a roof above it (so shadowed rays hit something).
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1},
                 {0, 1, 0}, {1, 1, 0}, {1, 1, 1}, {0, 1, 1}};
  m.indices = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7};
  const float nan = std::nanf("");
  m.normals = {{0, 1, 0},
               {0, 0, 0},
               {0, -1, 0} /* flipped */,
               {nan, 0, 0},
               {0, -3, 0} /* renormalised */,
               {0, -1, 0},
               {0, 0, 0},
               {0, 1, 0} /* flipped */};
  bake::MeshPrepStats st;
  ASSERT_TRUE(bake::prepareMesh(m, bake::PrepOptions{}, &st));
  EXPECT_EQ(st.generatedNormals, 3u);  // two zero and one NaN
  EXPECT_EQ(st.weldedVertices, 0u);
  for (const glm::vec3& n : m.normals) EXPECT_NEAR(double(glm::length(n)), 1.0, 1e-6);
  EXPECT_NEAR(m.normals[2].y, -1.0f, 1e-6f);  // a given (flipped) normal is kept, not "fixed"
  EXPECT_NEAR(m.normals[4].y, -1.0f, 1e-6f);

  std::vector<bake::MeshObject> objects = {m};
  for (bake::PrtMode mode :
       {bake::PrtMode::kUnshadowed, bake::PrtMode::kShadowed, bake::PrtMode::kInterreflected}) {
    auto r = bake::bakePrt(objects, settings(mode));
    ASSERT_TRUE(r) << r.status().message();
    expectFiniteTransfer(*r, objects);
    if (mode == bake::PrtMode::kUnshadowed) {
      // Vertex 0 (n = +Y) against vertex 2 (n = −Y): T_lm(−n) = (−1)^l T_lm(n) analytically.
      const auto& t = r->objects[0].transfer;
      const int k = r->order * r->order;
      for (int l = 0; l < r->order; ++l)
        for (int mm = -l; mm <= l; ++mm) {
          const int i = l * (l + 1) + mm;
          const double sign = (l % 2) ? -1.0 : 1.0;
          EXPECT_NEAR(t[2 * k + i], sign * t[0 * k + i], 1e-6) << "l " << l << " m " << mm;
        }
    }
  }
}

}  // namespace
