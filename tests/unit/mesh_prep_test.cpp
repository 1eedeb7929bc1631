// prepareMesh: normals against analytic ones, welding with and without seams, degenerate and
// unreferenced removal, invalid input, midpoint subdivision against the octahedron's surface.
#include <penumbra/bake/mesh_prep.h>

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <utility>

namespace penumbra::bake {
namespace {

// Latitude-longitude sphere with duplicated seam and pole vertices (as exporters write them).
MeshObject uvSphere(int slices, int stacks, double radius) {
  MeshObject m;
  m.name = "sphere";
  for (int j = 0; j <= stacks; ++j) {
    const double theta = M_PI * j / stacks;
    for (int i = 0; i <= slices; ++i) {
      const double phi = 2 * M_PI * i / slices;
      m.positions.emplace_back(radius * std::sin(theta) * std::cos(phi), radius * std::cos(theta),
                               radius * std::sin(theta) * std::sin(phi));
    }
  }
  auto at = [&](int i, int j) { return static_cast<std::uint32_t>(j * (slices + 1) + i); };
  for (int j = 0; j < stacks; ++j)
    for (int i = 0; i < slices; ++i) {
      // Outward (counter-clockwise seen from outside); pole rows give one degenerate each.
      m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return m;
}

// 24-vertex cube: each face has its own four vertices and the face normal.
MeshObject seamCube(bool withNormals) {
  MeshObject m;
  m.name = "cube";
  const glm::vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int a = 0; a < 3; ++a)
    for (int s = -1; s <= 1; s += 2) {
      const glm::vec3 n = axes[a] * float(s);
      const glm::vec3 u = axes[(a + 1) % 3], v = axes[(a + 2) % 3];
      const auto base = static_cast<std::uint32_t>(m.positions.size());
      for (int k = 0; k < 4; ++k) {
        const float su = (k == 1 || k == 2) ? 1.f : -1.f;
        const float sv = (k >= 2) ? 1.f : -1.f;
        m.positions.push_back(n + su * u + sv * v);
        if (withNormals) m.normals.push_back(n);
      }
      if (s > 0)
        m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
      else
        m.indices.insert(m.indices.end(), {base, base + 2, base + 1, base, base + 3, base + 2});
    }
  return m;
}

double angleDeg(glm::dvec3 a, glm::dvec3 b) {
  return std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0)) * 180 /
         M_PI;
}

TEST(MeshPrep, SphereNormalsMatchRadialWithinOneDegree) {
  MeshObject m = uvSphere(64, 32, 2.0);
  MeshPrepStats st;
  ASSERT_TRUE(prepareMesh(m, PrepOptions{}, &st).isOk());
  // 65×33 grid, seam column welded (33 → gone, except poles) and both poles collapsed to one each.
  EXPECT_EQ(m.vertexCount(), 64u * 31u + 2u);
  EXPECT_EQ(st.degenerateTriangles, 2u * 64u);  // the pole rows' zero-area triangles
  EXPECT_EQ(st.generatedNormals, m.vertexCount());
  double worst = 0;
  for (std::size_t v = 0; v < m.vertexCount(); ++v) {
    EXPECT_NEAR(glm::length(glm::dvec3(m.normals[v])), 1.0, 1e-6);
    worst = std::max(worst, angleDeg(m.normals[v], m.positions[v]));
  }
  EXPECT_LT(worst, 1.0) << "worst normal deviation from radial, degrees";
}

TEST(MeshPrep, WeldKeepsCubeSeamsWhenNormalsPresent) {
  MeshObject m = seamCube(true);
  MeshPrepStats st;
  ASSERT_TRUE(prepareMesh(m, PrepOptions{}, &st).isOk());
  EXPECT_EQ(m.vertexCount(), 24u);
  EXPECT_EQ(st.weldedVertices, 0u);
  EXPECT_EQ(m.triangleCount(), 12u);
  EXPECT_EQ(st.generatedNormals, 0u);
  // Each vertex keeps its face normal (axis-aligned, one component ±1).
  for (const auto& n : m.normals)
    EXPECT_FLOAT_EQ(std::abs(n.x) + std::abs(n.y) + std::abs(n.z), 1.0f);
}

TEST(MeshPrep, WeldMergesCubeToEightWithoutNormals) {
  MeshObject m = seamCube(false);
  MeshPrepStats st;
  ASSERT_TRUE(prepareMesh(m, PrepOptions{}, &st).isOk());
  EXPECT_EQ(m.vertexCount(), 8u);
  EXPECT_EQ(st.weldedVertices, 16u);
  EXPECT_EQ(m.triangleCount(), 12u);
  // Smooth corner normals of a cube point along the diagonal (±1,±1,±1)/√3.
  for (std::size_t v = 0; v < 8; ++v) EXPECT_LT(angleDeg(m.normals[v], m.positions[v]), 1e-3);
}

TEST(MeshPrep, WeldAngleThresholdDecides) {
  // Two coincident vertices whose normals differ by 20°: welded at 30°, kept apart at 10°.
  for (double limit : {30.0, 10.0}) {
    MeshObject m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 0}, {-1, 0, 0}, {0, -1, 0}};
    const double a = 20.0 * M_PI / 180;
    m.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {float(std::sin(a)), 0, float(std::cos(a))},
                 {0, 0, 1}, {0, 0, 1}};
    m.indices = {0, 1, 2, 3, 4, 5};
    PrepOptions opt;
    opt.weldNormalAngleDeg = limit;
    MeshPrepStats st;
    ASSERT_TRUE(prepareMesh(m, opt, &st).isOk());
    EXPECT_EQ(st.weldedVertices, limit > 20 ? 1u : 0u) << "limit " << limit;
  }
}

TEST(MeshPrep, DropsDegenerateAndUnreferenced) {
  MeshObject m;
  m.name = "junk";
  m.positions = {{0, 0, 0},     {1, 0, 0}, {0, 1, 0}, {2, 0, 0},  // 0..3
                 {5, 5, 5},                                       // 4: unreferenced
                 {0, 0, 1e-9f}, {1, 1, 0}};                       // 5: near-duplicate of 0
  m.indices = {0, 1, 2,                                           // good
               0, 0, 1,                                           // repeated index
               0, 1, 3,                                           // collinear: zero area
               1, 6, 2,                                           // good
               0, 1, 5};  // area 5e-10, above 1e-12 × diagonal² (diagonal √5 over the
                          // referenced vertices): only the weld collapses it
  MeshPrepStats st;
  ASSERT_TRUE(prepareMesh(m, PrepOptions{}, &st).isOk());
  EXPECT_EQ(st.inputTriangles, 5u);
  EXPECT_EQ(st.unreferencedVertices, 2u);  // vertex 4, and vertex 3 once its face is gone
  EXPECT_EQ(st.weldedVertices, 1u);        // 5 merges into 0 (within 1e-6 of the diagonal)
  EXPECT_EQ(st.degenerateTriangles, 3u);   // repeated, collinear, collapsed by the weld
  EXPECT_EQ(m.triangleCount(), 2u);
  EXPECT_EQ(m.vertexCount(), 4u);
  for (auto i : m.indices) EXPECT_LT(i, m.vertexCount());
}

TEST(MeshPrep, InvalidInputIsReported) {
  MeshObject nan;
  nan.name = "bad";
  nan.positions = {{0, 0, 0}, {1, 0, 0}, {0, std::nanf(""), 0}};
  nan.indices = {0, 1, 2};
  core::Status s = prepareMesh(nan, PrepOptions{}, nullptr);
  EXPECT_EQ(s.errorClass(), core::ErrorClass::kInvalidInput);
  EXPECT_NE(s.message().find("non-finite"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("'bad'"), std::string::npos) << s.message();

  MeshObject inf = nan;
  inf.positions[2].y = INFINITY;
  EXPECT_EQ(prepareMesh(inf, PrepOptions{}, nullptr).errorClass(), core::ErrorClass::kInvalidInput);

  MeshObject range;
  range.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  range.indices = {0, 1, 3};
  s = prepareMesh(range, PrepOptions{}, nullptr);
  EXPECT_EQ(s.errorClass(), core::ErrorClass::kInvalidInput);
  EXPECT_NE(s.message().find("out of range"), std::string::npos) << s.message();

  MeshObject ragged = range;
  ragged.indices = {0, 1};
  EXPECT_EQ(prepareMesh(ragged, PrepOptions{}, nullptr).errorClass(),
            core::ErrorClass::kInvalidInput);
}

TEST(MeshPrep, ZeroAndNanNormalsAreRegenerated) {
  MeshObject m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.normals = {{0, 0, 0}, {NAN, 0, 0}, {0, 0, 3}};
  m.indices = {0, 1, 2};
  MeshPrepStats st;
  ASSERT_TRUE(prepareMesh(m, PrepOptions{}, &st).isOk());
  EXPECT_EQ(st.generatedNormals, 2u);
  for (const auto& n : m.normals) {
    EXPECT_NEAR(n.z, 1.0f, 1e-6f);
    EXPECT_NEAR(glm::length(n), 1.0f, 1e-6f);
  }
}

TEST(MeshPrep, NonManifoldInputIsKept) {
  // Three triangles on one edge (a fin) plus a second fan touching only at vertex 0 (a bowtie).
  MeshObject m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, 0, -1}};
  m.indices = {0, 1, 2, 1, 0, 3, 0, 1, 4, 0, 5, 6};
  MeshPrepStats st;
  ASSERT_TRUE(prepareMesh(m, PrepOptions{}, &st).isOk());
  EXPECT_EQ(m.triangleCount(), 4u);
  EXPECT_EQ(m.vertexCount(), 7u);
  PrepOptions sub;
  sub.subdivideToVertices = 30;
  ASSERT_TRUE(prepareMesh(m, sub, &st).isOk());
  EXPECT_GE(m.vertexCount(), 30u);
}

// Unit octahedron |x|+|y|+|z| = 1: 6 vertices, 8 equilateral faces of side √2.
MeshObject octahedron() {
  MeshObject m;
  m.name = "octa";
  m.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  m.indices = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
  return m;
}

TEST(MeshPrep, MidpointSubdivisionReachesTargetAndKeepsSurface) {
  MeshObject m = octahedron();
  PrepOptions opt;
  opt.subdivideToVertices = 200;
  MeshPrepStats st;
  ASSERT_TRUE(prepareMesh(m, opt, &st).isOk());
  // V_k = 4^(k+1) + 2 for a closed genus-0 mesh: 6, 18, 66, 258.
  EXPECT_EQ(st.subdivisionSteps, 3u);
  EXPECT_EQ(m.vertexCount(), 258u);
  EXPECT_EQ(m.triangleCount(), 8u * 64u);
  // Every vertex on the octahedron's surface, total area 4√3 unchanged, closed 2-manifold.
  double area = 0;
  for (const auto& p : m.positions)
    EXPECT_NEAR(std::abs(p.x) + std::abs(p.y) + std::abs(p.z), 1.0, 1e-6);
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (std::size_t f = 0; f < m.triangleCount(); ++f) {
    glm::dvec3 a(m.positions[m.indices[3 * f]]), b(m.positions[m.indices[3 * f + 1]]),
        c(m.positions[m.indices[3 * f + 2]]);
    const glm::dvec3 cr = glm::cross(b - a, c - a);
    area += 0.5 * glm::length(cr);
    // Winding kept: every face normal points away from the origin.
    EXPECT_GT(glm::dot(cr, a + b + c), 0.0);
    for (int k = 0; k < 3; ++k) {
      std::uint32_t u = m.indices[3 * f + k], v = m.indices[3 * f + (k + 1) % 3];
      edges[{std::min(u, v), std::max(u, v)}]++;
    }
  }
  EXPECT_NEAR(area, 4 * std::sqrt(3.0), 1e-5);
  for (const auto& [e, count] : edges) EXPECT_EQ(count, 2);
  EXPECT_EQ(static_cast<long>(m.vertexCount()) - static_cast<long>(edges.size()) +
                static_cast<long>(m.triangleCount()),
            2);
  for (const auto& n : m.normals) EXPECT_NEAR(glm::length(n), 1.0f, 1e-5f);
}

TEST(MeshPrep, SubdivisionKeepsSeamsSplit) {
  MeshObject m = seamCube(true);
  PrepOptions opt;
  opt.subdivideToVertices = 25;
  MeshPrepStats st;
  ASSERT_TRUE(prepareMesh(m, opt, &st).isOk());
  EXPECT_EQ(st.subdivisionSteps, 1u);
  // Per face: 4 corners + 5 edge midpoints (4 sides + 1 diagonal) = 9, six faces.
  EXPECT_EQ(m.vertexCount(), 54u);
  for (const auto& n : m.normals)
    EXPECT_FLOAT_EQ(std::abs(n.x) + std::abs(n.y) + std::abs(n.z), 1.0f);
}

TEST(MeshPrep, Deterministic) {
  MeshObject a = uvSphere(40, 20, 1.0), b = uvSphere(40, 20, 1.0);
  PrepOptions opt;
  opt.subdivideToVertices = 5000;
  ASSERT_TRUE(prepareMesh(a, opt, nullptr).isOk());
  ASSERT_TRUE(prepareMesh(b, opt, nullptr).isOk());
  ASSERT_EQ(a.indices, b.indices);
  ASSERT_EQ(a.positions.size(), b.positions.size());
  for (std::size_t i = 0; i < a.positions.size(); ++i) {
    EXPECT_EQ(a.positions[i], b.positions[i]);
    EXPECT_EQ(a.normals[i], b.normals[i]);
  }
}

}  // namespace
}  // namespace penumbra::bake
