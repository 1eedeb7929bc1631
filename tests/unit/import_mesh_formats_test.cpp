// PLY / OBJ / OFF / STL import through Penumbra's readers, then preparation: the Stanford bunny
// (extra vertex properties, unreferenced vertices) and the Utah teapot (positions only), plus small
// files.
#include <penumbra/bake/import.h>

#include "run_process.h"
#include "test_data.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>

namespace penumbra::bake {
namespace {

ImportOptions raw() {
  ImportOptions o;
  o.prepare = false;
  return o;
}

// Faces with a repeated index or zero area (in long double), counted independently of prepareMesh.
std::size_t countDegenerate(const MeshObject& m, std::vector<bool>* referencedByGood) {
  std::size_t bad = 0;
  if (referencedByGood) referencedByGood->assign(m.vertexCount(), false);
  for (std::size_t f = 0; f < m.triangleCount(); ++f) {
    const std::uint32_t i[3] = {m.indices[3 * f], m.indices[3 * f + 1], m.indices[3 * f + 2]};
    long double e1[3], e2[3];
    for (int c = 0; c < 3; ++c) {
      e1[c] = (long double)m.positions[i[1]][c] - m.positions[i[0]][c];
      e2[c] = (long double)m.positions[i[2]][c] - m.positions[i[0]][c];
    }
    const long double cx = e1[1] * e2[2] - e1[2] * e2[1], cy = e1[2] * e2[0] - e1[0] * e2[2],
                      cz = e1[0] * e2[1] - e1[1] * e2[0];
    if (i[0] == i[1] || i[1] == i[2] || i[0] == i[2] || cx * cx + cy * cy + cz * cz == 0) {
      ++bad;
      continue;
    }
    if (referencedByGood)
      for (auto v : i) (*referencedByGood)[v] = true;
  }
  return bad;
}

TEST(ImportMeshFormats, BunnyDropsUnreferencedVerticesAndHasNoNanNormals) {
  PENUMBRA_REQUIRE_DATA(path, "meshes/bun_zipper.ply");
  auto rawScene = importScene(path, raw());
  ASSERT_TRUE(rawScene) << rawScene.status().message();
  ASSERT_EQ(rawScene->objects.size(), 1u);
  const MeshObject& r = rawScene->objects[0];
  EXPECT_EQ(r.name, "bun_zipper");
  EXPECT_EQ(r.vertexCount(), 35947u);  // PLY header
  EXPECT_EQ(r.triangleCount(), 69451u);
  EXPECT_TRUE(r.normals.empty());
  std::vector<bool> used;
  const std::size_t degenerate = countDegenerate(r, &used);
  std::size_t unreferenced = 0;
  for (bool u : used) unreferenced += !u;
  EXPECT_GT(unreferenced, 0u) << "the zipper bunny is known to have isolated vertices";

  auto scene = importScene(path, ImportOptions{});
  ASSERT_TRUE(scene) << scene.status().message();
  const MeshObject& m = scene->objects[0];
  const MeshPrepStats& st = scene->prep[0];
  EXPECT_EQ(st.degenerateTriangles, degenerate);
  EXPECT_EQ(st.unreferencedVertices, unreferenced);
  EXPECT_EQ(m.triangleCount(), 69451u - degenerate);
  EXPECT_EQ(m.vertexCount(), 35947u - unreferenced - st.weldedVertices);
  EXPECT_EQ(st.generatedNormals, m.vertexCount());
  for (const auto& n : m.normals) {
    ASSERT_TRUE(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z));
    ASSERT_NEAR(glm::length(n), 1.0f, 1e-5f);
  }
  std::cout << "bunny: unreferenced " << unreferenced << ", degenerate " << degenerate
            << ", welded " << st.weldedVertices << " -> " << m.vertexCount() << " v / "
            << m.triangleCount() << " tri\n";
}

TEST(ImportMeshFormats, TeapotGetsUnitNormals) {
  PENUMBRA_REQUIRE_DATA(path, "meshes/teapot.obj");
  auto rawScene = importScene(path, raw());
  ASSERT_TRUE(rawScene) << rawScene.status().message();
  EXPECT_EQ(rawScene->objects[0].vertexCount(), 3644u);    // 'v ' lines
  EXPECT_EQ(rawScene->objects[0].triangleCount(), 6320u);  // 'f ' lines (triangles)
  EXPECT_TRUE(rawScene->objects[0].normals.empty());

  auto scene = importScene(path, ImportOptions{});
  ASSERT_TRUE(scene) << scene.status().message();
  const MeshObject& m = scene->objects[0];
  const MeshPrepStats& st = scene->prep[0];
  EXPECT_EQ(st.generatedNormals, m.vertexCount());
  ASSERT_EQ(m.normals.size(), m.vertexCount());
  for (const auto& n : m.normals) ASSERT_NEAR(glm::length(n), 1.0f, 1e-5f);
  // Each generated normal agrees with the geometric normal of at least one of its faces
  // within 90° (it is a positive-weighted average of them).
  std::vector<int> ok(m.vertexCount(), 0);
  for (std::size_t f = 0; f < m.triangleCount(); ++f) {
    const glm::vec3 a = m.positions[m.indices[3 * f]], b = m.positions[m.indices[3 * f + 1]],
                    c = m.positions[m.indices[3 * f + 2]];
    const glm::vec3 fn = glm::cross(b - a, c - a);
    for (int k = 0; k < 3; ++k)
      ok[m.indices[3 * f + k]] |= glm::dot(fn, m.normals[m.indices[3 * f + k]]) > 0;
  }
  for (std::size_t v = 0; v < ok.size(); ++v) ASSERT_TRUE(ok[v]) << "vertex " << v;
  std::cout << "teapot: welded " << st.weldedVertices << ", degenerate " << st.degenerateTriangles
            << ", unreferenced " << st.unreferencedVertices << " -> " << m.vertexCount() << " v / "
            << m.triangleCount() << " tri\n";
}

TEST(ImportMeshFormats, OffAndStlAndNormalsFromPly) {
  const test::TempDir temp;
  const std::string dir = temp.path().string() + "/";
  {
    std::ofstream off(dir + "tet.off");
    off << "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  }
  auto tet = importScene(dir + "tet.off", ImportOptions{});
  ASSERT_TRUE(tet) << tet.status().message();
  EXPECT_EQ(tet->objects[0].vertexCount(), 4u);
  EXPECT_EQ(tet->objects[0].triangleCount(), 4u);
  EXPECT_EQ(tet->objects[0].name, "tet");

  {
    std::ofstream stl(dir + "tri.stl");
    stl << "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
           "endloop\nendfacet\nendsolid t\n";
  }
  auto tri = importScene(dir + "tri.stl", ImportOptions{});
  ASSERT_TRUE(tri) << tri.status().message();
  EXPECT_EQ(tri->objects[0].triangleCount(), 1u);
  EXPECT_NEAR(tri->objects[0].normals[0].z, 1.0f, 1e-6f);

  {
    // A PLY that carries normals (tilted on purpose so they can be told from generated ones).
    std::ofstream ply(dir + "n.ply");
    ply << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
           "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
           "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
           "0 0 0 0 0.6 0.8\n1 0 0 0 0.6 0.8\n0 1 0 0 0.6 0.8\n3 0 1 2\n";
  }
  auto withNormals = importScene(dir + "n.ply", raw());
  ASSERT_TRUE(withNormals) << withNormals.status().message();
  ASSERT_EQ(withNormals->objects[0].normals.size(), 3u);
  EXPECT_NEAR(withNormals->objects[0].normals[1].y, 0.6f, 1e-6f);
  EXPECT_NEAR(withNormals->objects[0].normals[1].z, 0.8f, 1e-6f);
}

}  // namespace
}  // namespace penumbra::bake
