// penumbra-bench accuracy: CSV columns and units, its references against analytic cases (constant
// sky irradiance π, convex-mesh shadowed transfer = the unshadowed closed form of Sloan et al.
// 2002, a white furnace for wavelet rows), and monotone error where theory demands it.
#include "accuracy.h"
#include "test_data.h"

#include <penumbra/bake/env_loader.h>
#include <penumbra/bake/mesh_prep.h>
#include <penumbra/core/sh.h>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>

namespace {

using namespace penumbra;

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(f);
  return out;
}

core::EnvironmentMap constantCube(int n, float value) {
  core::EnvironmentMap m;
  m.kind = core::EnvironmentMap::Kind::kCube;
  for (auto& f : m.faces) {
    f = core::ImageRgb(n, n);
    std::fill(f.rgb.begin(), f.rgb.end(), value);
  }
  return m;
}

// A unit sphere: an octahedron subdivided 1-to-4 and pushed onto the sphere; normals radial.
bake::MeshObject sphereMesh(std::size_t vertices) {
  bake::MeshObject m;
  m.name = "sphere";
  m.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  m.indices = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
  bake::PrepOptions prep;
  prep.subdivideToVertices = vertices;
  EXPECT_TRUE(bake::prepareMesh(m, prep, nullptr).isOk());
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    m.positions[v] = glm::normalize(m.positions[v]);
    m.normals[v] = m.positions[v];
  }
  return m;
}

TEST(AccuracyCsv, ColumnsAndUnits) {
  const auto header = split(bench::accuracyCsvHeader());
  const std::vector<std::string> expected = {"knob",
                                             "value",
                                             "error_vertex_rel_l2",
                                             "error_image_rel_l2",
                                             "bake_s",
                                             "frame_ms",
                                             "negative_vertex_frac",
                                             "vertices",
                                             "map",
                                             "mesh",
                                             "reference",
                                             "scene"};
  EXPECT_EQ(header, expected);
  bench::AccuracyRow r;
  r.knob = "prt_rays";
  r.value = "256";
  r.errorVertex = 0.0123;
  r.errorImage = 0.01;
  r.bakeSeconds = 1.5;
  r.frameMs = 0.25;
  r.vertices = 800;
  r.map = "courtyard";
  r.mesh = "Wuson";
  r.reference = "MC, 16384 rays";
  r.scene = "demo";
  const auto f = split(bench::accuracyCsvLine(r));
  ASSERT_EQ(f.size(), header.size());
  EXPECT_DOUBLE_EQ(std::stod(f[2]), 0.0123);
  EXPECT_DOUBLE_EQ(std::stod(f[4]), 1.5);   // seconds, not ms
  EXPECT_DOUBLE_EQ(std::stod(f[5]), 0.25);  // milliseconds
  EXPECT_EQ(f[7], "800");
  EXPECT_EQ(f[10], "MC; 16384 rays");  // commas in text would shift the columns
  EXPECT_EQ(f[11], "demo");
}

TEST(AccuracyMetrics, RelativeL2AndKnee) {
  EXPECT_DOUBLE_EQ(bench::relativeL2({1, 2, 2}, {1, 2, 2}), 0.0);
  EXPECT_NEAR(bench::relativeL2({0, 0, 4}, {0, 0, 2}), 1.0, 1e-15);
  EXPECT_NEAR(bench::relativeL2({3, 0}, {3, 4}), 0.8, 1e-15);
  // error ∝ 1/time up to 4, then flat: the knee is the point at time 4.
  std::vector<bench::AccuracyRow> c(5);
  const double t[] = {1, 2, 4, 8, 16}, e[] = {1, 0.5, 0.25, 0.24, 0.239};
  for (int i = 0; i < 5; ++i)
    c[i].frameMs = t[i], c[i].errorVertex = e[i], c[i].value = std::to_string(i);
  EXPECT_EQ(bench::kneeIndex(c, true), 2u);
}

TEST(AccuracyReference, ConstantSkyIrradianceIsPi) {
  // E(n) = ∫ max(n·ω, 0) dω = π for unit radiance, whatever n.
  const auto cube = constantCube(32, 1.0f);
  const std::vector<glm::vec3> normals = {
      {0, 1, 0}, glm::normalize(glm::vec3(1, 2, 3)), {0, 0, -1}};
  const auto e = bench::bruteForceIrradiance(cube, normals);
  for (double x : e) EXPECT_NEAR(x, M_PI, 2e-3 * M_PI);
}

TEST(AccuracyReference, BinnedCubeKeepsASingleTexelLight) {
  PENUMBRA_REQUIRE_DATA(path, "envmaps/spot1Lux.hdr");
  auto map = bake::loadEnvironment(path, {});
  ASSERT_TRUE(map.hasValue()) << map.status().message();
  const auto cube = bench::binToCube(*map, 8);
  double energy = 0;
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < 8; ++j)
      for (int i = 0; i < 8; ++i)
        energy += cube.faces[f].at(i, j).x * core::cubeTexelSolidAngle(8, i, j);
  // The manifest: one texel of 26368 over 3.6377e-5 sr, an integral of 0.959.
  EXPECT_NEAR(energy, 26368.0 * 3.6377e-5, 2e-3);
}

TEST(AccuracyReference, TurnedBinningMovesASingleTexelLight) {
  // The cube-resolution errors average over turns of the map: each turn must be a proper rotation
  // (the first the identity) and move the light to rotation·ω, keeping its integral.
  PENUMBRA_REQUIRE_DATA(path, "envmaps/spot1Lux.hdr");
  auto map = bake::loadEnvironment(path, {});
  ASSERT_TRUE(map.hasValue()) << map.status().message();
  const auto turns = bench::lightingRotations(4);
  ASSERT_EQ(turns.size(), 4u);
  EXPECT_EQ(turns[0], glm::dmat3(1.0));
  // The light's own direction, from the equirect texel that holds it.
  const auto& img = map->equirect;
  int bi = 0, bj = 0;
  for (int j = 0; j < img.height; ++j)
    for (int i = 0; i < img.width; ++i)
      if (img.at(i, j).x > img.at(bi, bj).x) bi = i, bj = j;
  const glm::dvec3 d = core::equirectTexelDirection(map->mapping, img.width, img.height, bi, bj);
  constexpr int kN = 32;
  for (const auto& r : turns) {
    const glm::dmat3 rtr = glm::transpose(r) * r;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) EXPECT_NEAR(rtr[a][b], a == b ? 1.0 : 0.0, 1e-12);
    EXPECT_NEAR(glm::determinant(r), 1.0, 1e-12);
    const auto cube = bench::binToCube(*map, kN, r);
    double energy = 0, best = 0;
    glm::dvec3 at(0.0);
    for (int f = 0; f < 6; ++f)
      for (int j = 0; j < kN; ++j)
        for (int i = 0; i < kN; ++i) {
          const double e = cube.faces[f].at(i, j).x * core::cubeTexelSolidAngle(kN, i, j);
          energy += e;
          if (e > best) best = e, at = core::cubeTexelDirection(core::CubeFace(f), kN, i, j);
        }
    EXPECT_NEAR(energy, 26368.0 * 3.6377e-5, 2e-3);
    // Within one texel (≤ 90°/32 across the diagonal at the face centre: 0.08 rad) of R·d.
    EXPECT_LT(std::acos(std::min(1.0, glm::dot(at, r * d))), 0.08);
  }
}

TEST(AccuracyReference, ConvexShadowedTransferMatchesUnshadowedClosedForm) {
  // Nothing on a sphere shadows its own upper hemisphere: shadowed T_i = (ρ/π)·A_l·Y_i(n).
  auto mesh = sphereMesh(400);
  mesh.albedo = glm::vec3(0.5f);
  constexpr int kOrder = 3;
  auto t = bench::referenceShadowedTransfer(mesh, kOrder, 16384, 3);
  ASSERT_TRUE(t.hasValue()) << t.status().message();
  std::vector<double> analytic(t->size());
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    double y[9];
    core::shEvaluate(kOrder, glm::dvec3(mesh.normals[v]), y);
    for (int i = 0; i < 9; ++i)
      analytic[v * 9 + i] = 0.5 / M_PI * core::lambertZonal(core::shBand(i)) * y[i];
  }
  const double err = bench::relativeL2(*t, analytic);
  std::printf("convex MC reference vs closed form: rel L2 %.3g\n", err);
  EXPECT_LT(err, 2e-3);
}

TEST(AccuracyReference, WaveletRowsPassTheWhiteFurnace) {
  // Convex mesh, unit sky: B = ρ·(1/π)·∫ max(n·ω,0) dω = ρ at every vertex, through the project's
  // wavelet bake (its texel rows) and the bench's dense product.
  bench::BenchMeshEntry e;
  e.name = "sphere";
  e.mesh = sphereMesh(200);
  e.mesh.albedo = glm::vec3(0.7f);
  auto t = bench::bakeWaveletRows(e, 16, 2, 0, true, 1);
  ASSERT_TRUE(t.hasValue()) << t.status().message();
  const auto b = bench::denseWaveletProduct(t->texelRows, e.mesh.positions.size(), 16,
                                            constantCube(16, 1.0f), e.mesh.albedo);
  for (double x : b) EXPECT_NEAR(x, 0.7, 0.7 * 5e-3);
}

TEST(AccuracyReference, OccludersShadowTheReferenceTransfer) {
  // A unit sphere under a 100 x 100 slab at y = 1.5 (the scene's neighbour of --scene): the
  // slab hides all but the last 0.6° above the top vertex's horizon, so its zonal coefficient
  // drops from the unshadowed closed form to almost nothing; a slab below the sphere changes
  // nothing (no upper-hemisphere ray reaches it).
  auto sphere = sphereMesh(400);
  sphere.albedo = glm::vec3(1.0f);
  auto slab = [](float y) {
    bake::MeshObject m;
    m.name = "slab";
    const float w = 50.0f;
    m.positions = {{-w, y, -w}, {w, y, -w}, {w, y, w}, {-w, y, w}};
    m.normals.assign(4, glm::vec3(0, -1, 0));
    m.indices = {0, 2, 1, 0, 3, 2};
    return m;
  };
  std::size_t top = 0;
  for (std::size_t v = 0; v < sphere.positions.size(); ++v)
    if (sphere.positions[v].y > sphere.positions[top].y) top = v;
  auto open = bench::referenceShadowedTransfer(sphere, 2, 4096, 3);
  auto near = bench::referenceShadowedTransfer(sphere, 2, 4096, 3, {slab(1.5f)});
  auto far = bench::referenceShadowedTransfer(sphere, 2, 4096, 3, {slab(-100.0f)});
  ASSERT_TRUE(open.hasValue() && near.hasValue() && far.hasValue());
  // Unshadowed pole: T_0 = (ρ/π)·A_0·Y_00 = 1/(2√π) ≈ 0.2821 (ρ = 1).
  EXPECT_NEAR((*open)[top * 4], 0.5 / std::sqrt(M_PI), 3e-3);
  EXPECT_LT((*near)[top * 4], 0.01 * (*open)[top * 4]);
  EXPECT_EQ((*far)[top * 4], (*open)[top * 4]);
}

class AccuracySmall : public ::testing::Test {
 protected:
  void SetUp() override {
    PENUMBRA_REQUIRE_DATA(meshPath, "meshes/teapot.obj");
    PENUMBRA_REQUIRE_DATA(mapPath, "envmaps/pedestrian_overpass_1k.hdr");
    auto m = bench::loadBenchMesh(meshPath);
    ASSERT_TRUE(m.hasValue()) << m.status().message();
    mesh_.name = "teapot";
    mesh_.mesh = bench::decimateMesh(*m, 250);
    mesh_.mesh.albedo = glm::vec3(0.8f);
    auto e = bake::loadEnvironment(mapPath, {});
    ASSERT_TRUE(e.hasValue()) << e.status().message();
    map_.name = "overpass";
    map_.map = std::move(*e);
  }
  bench::BenchMeshEntry mesh_;
  bench::BenchMap map_;
};

// Non-increasing up to timer-free numerical slack: each step may not raise the error.
void expectNonIncreasing(const std::vector<bench::AccuracyRow>& rows, double slack) {
  for (std::size_t i = 1; i < rows.size(); ++i)
    EXPECT_LE(rows[i].errorVertex, rows[i - 1].errorVertex * (1 + slack))
        << rows[i].knob << " " << rows[i - 1].value << " -> " << rows[i].value;
}

TEST_F(AccuracySmall, ErrorDoesNotGrowWithTermsOrBits) {
  ASSERT_GT(mesh_.mesh.positions.size(), 50u);
  const bench::VertexImage image(mesh_.mesh, 48, 48);
  mesh_.mesh.name = mesh_.name;
  bench::WaveletSweep s;
  s.n = 8;
  s.terms = {4, 16, 64, 128, 256, 384};  // 384 = 6·8²: every term, the reference itself
  s.bits = {6, 7, 8, 0};
  auto tables = bench::sweepWavelet(map_, mesh_, image, s, 1, 1);
  ASSERT_TRUE(tables.hasValue()) << tables.status().message();
  ASSERT_EQ(tables->size(), 2u);
  std::map<std::string, std::vector<bench::AccuracyRow>> curves;
  for (const auto& r : (*tables)[0].rows) curves[r.knob].push_back(r);
  ASSERT_EQ(curves.size(), 3u);
  for (const auto& [knob, rows] : curves) {
    // Unweighted selection takes the largest |L̃_j| first; the others weigh by transport or area.
    // Theory bounds the lighting error monotonically; on the vertex error we allow 2%.
    expectNonIncreasing(rows, 0.02);
    EXPECT_LT(rows.back().errorVertex, 1e-5) << knob << ": all terms must reproduce T·L";
    EXPECT_GT(rows.front().errorVertex, 1e-2) << knob;
  }
  const auto& bits = (*tables)[1].rows;
  ASSERT_EQ(bits.size(), 4u);
  expectNonIncreasing(bits, 0.0);
  EXPECT_LT(bits.back().errorVertex, 1e-5);
}

TEST_F(AccuracySmall, ErrorDoesNotGrowWithRays) {
  const bench::VertexImage image(mesh_.mesh, 48, 48);
  auto rows = bench::sweepPrtRays(map_, mesh_, image, {16, 64, 256, 1024}, 8192, 1, 1);
  ASSERT_TRUE(rows.hasValue()) << rows.status().message();
  for (const auto& r : *rows) std::printf("rays %s: %.4g\n", r.value.c_str(), r.errorVertex);
  // Monte Carlo error falls as R^-1/2 (Fibonacci sets faster): 4x the rays must not do worse.
  expectNonIncreasing(*rows, 0.0);
  EXPECT_LT(rows->back().errorVertex, 0.5 * rows->front().errorVertex);
}

// Inverse lighting's curve: a convex sphere's noise-free photo gives back the map's order-3 SH
// (every band is observable there), and 10% noise costs accuracy.
TEST(AccuracyInverse, NoiseFreeConvexRecoveryAndNoiseCost) {
  PENUMBRA_REQUIRE_DATA(path, "envmaps/royal_esplanade_1k.hdr");
  auto env = bake::loadEnvironment(path, {});
  ASSERT_TRUE(env) << env.status().message();
  bench::BenchMap map{"royal_esplanade", std::move(*env), 0.0};
  bench::BenchMeshEntry mesh{"sphere", sphereMesh(600), {}, 0};
  bench::InverseSweep sweep;
  sweep.modes = {bake::PrtMode::kUnshadowed};
  sweep.orders = {3};
  sweep.noise = {0.0, 0.1};
  sweep.imageSize = 48;
  auto rows = bench::sweepInverseLighting(map, mesh, sweep, 1, 1);
  ASSERT_TRUE(rows) << rows.status().message();
  ASSERT_EQ(rows->size(), 2u);
  EXPECT_EQ((*rows)[0].knob, "inverse_lighting:unshadowed:noise0%");
  EXPECT_LT((*rows)[0].errorVertex, 1e-4);
  EXPECT_GT((*rows)[1].errorVertex, 10 * (*rows)[0].errorVertex);
  // The observations are the vertices the camera sees: a little over half of the sphere's 600.
  EXPECT_GT((*rows)[0].vertices, 250u);
  EXPECT_LT((*rows)[0].vertices, 600u);
}

// Glossy PRT's curves on the small teapot: CPCA's guarantees (cpca.h: clusters independent of N,
// K+1 clusters refine K) make the error non-increasing in N and K with float32 weights, N at the
// clusters' full rank reproduces the whole matrices, and order approaches the order-6 reference.
class AccuracyGlossy : public AccuracySmall {};

TEST_F(AccuracyGlossy, ErrorFallsWithClustersVectorsAndOrder) {
  const bench::VertexImage image(mesh_.mesh, 48, 48);
  bench::GlossySweep s;
  s.rays = 64;
  s.weights = bake::CpcaWeights::kFloat32;
  s.clusters = {1, 4, 16, 64};
  // 250 vertices in 64 clusters: no cluster reaches 65 points, so N = 64 is every cluster's rank.
  s.vectors = {0, 1, 2, 4, 8, 16, 64};
  auto rows = bench::sweepGlossy(map_, mesh_, image, s, 1, 1);
  ASSERT_TRUE(rows.hasValue()) << rows.status().message();
  std::map<std::string, std::vector<bench::AccuracyRow>> curves;
  for (const auto& r : *rows) {
    std::printf("%s %s: %.4g (frame %.3g ms)\n", r.knob.c_str(), r.value.c_str(), r.errorVertex,
                r.frameMs);
    curves[r.knob].push_back(r);
  }
  ASSERT_EQ(curves["glossy_order"].size(), 4u);
  ASSERT_EQ(curves["glossy_clusters"].size(), 4u);
  ASSERT_EQ(curves["glossy_vectors"].size(), 7u);
  const auto& order = curves["glossy_order"];
  for (std::size_t i = 1; i < order.size(); ++i)
    EXPECT_LT(order[i].errorVertex, order[i - 1].errorVertex) << order[i].value;
  EXPECT_GT(order.front().errorVertex, 1e-3);
  EXPECT_EQ(order.back().errorVertex, 0.0);  // order 6 is the reference itself
  // Float rounding of the reconstruction only: a hair of slack.
  expectNonIncreasing(curves["glossy_clusters"], 1e-6);
  expectNonIncreasing(curves["glossy_vectors"], 1e-6);
  EXPECT_LT(curves["glossy_vectors"].back().errorVertex, 1e-5);
  EXPECT_GT(curves["glossy_vectors"].front().errorVertex, 1e-3);
  for (const char* knob : {"glossy_clusters", "glossy_vectors"})
    for (const auto& r : curves[knob]) {
      EXPECT_GT(r.frameMs, 0.0) << knob << " " << r.value;
      EXPECT_GT(r.bakeSeconds, 0.0) << knob << " " << r.value;
      EXPECT_GT(r.vertices, 50u);
    }
}

// The triple product's curves on the small teapot under the overpass sun: all lighting terms is
// the reference itself (0 error); K lighting terms select by area-weighted magnitude, and on this
// case the error does not grow with K (asserted exactly: it is what the run shows, not a theorem);
// visibility and BRDF truncation reach 0 at all terms too.
class AccuracyTriple : public AccuracySmall {};

TEST_F(AccuracyTriple, ErrorFallsWithTermsAndAllTermsIsTheReference) {
  bench::TripleSweep s;
  s.n = 8;
  s.maxVertices = 250;
  s.imageSize = 48;
  s.shRays = 128;
  auto tables = bench::sweepTriple(map_, mesh_, s, 1, 1);
  ASSERT_TRUE(tables.hasValue()) << tables.status().message();
  ASSERT_EQ(tables->size(), 2u);
  std::map<std::string, std::vector<bench::AccuracyRow>> curves;
  for (const auto& t : *tables)
    for (const auto& r : t.rows) {
      std::printf("%s %s: %.4g (frame %.3g ms, bake %.3g s)\n", r.knob.c_str(), r.value.c_str(),
                  r.errorVertex, r.frameMs, r.bakeSeconds);
      curves[r.knob].push_back(r);
    }
  for (const char* knob :
       {"triple_lighting_terms", "triple_visibility_terms", "triple_brdf_terms"}) {
    const auto& c = curves[knob];
    ASSERT_EQ(c.size(), 4u + (std::string(knob) == "triple_lighting_terms")) << knob;
    EXPECT_EQ(c.back().errorVertex, 0.0) << knob << ": all terms is the reference";
    EXPECT_GT(c.front().errorVertex, 1e-3) << knob;
    for (const auto& r : c) EXPECT_GT(r.vertices, 50u);
  }
  expectNonIncreasing(curves["triple_lighting_terms"], 0.0);
  // Equal storage on the sharp map, against one brute-force sum of the SH path's Phong lobe: the
  // teapot at N = 8 gives the triple ~0.28 (its floor is the BRDF table's normal
  // and view slots) against SH 0.77 / 0.64 / 0.50 at orders 3 / 4 / 5, the triple storing no
  // more bytes per vertex; a margin of 1.5x at every order is what we assert. (At N = 16, the
  // full run, SH order 5 edges past the triple's slot floor: this holds for N = 8 only.)
  const auto& sh = curves["triple_vs_glossy_sh:sh"];
  const auto& tri = curves["triple_vs_glossy_sh:triple"];
  ASSERT_EQ(sh.size(), 3u);
  ASSERT_EQ(tri.size(), 3u);
  for (std::size_t i = 0; i < sh.size(); ++i) {
    EXPECT_LT(1.5 * tri[i].errorVertex, sh[i].errorVertex) << sh[i].value << " / " << tri[i].value;
    EXPECT_EQ(sh[i].reference, tri[i].reference);
  }
  // SH error falls with order (the Phong-16 lobe needs high bands).
  EXPECT_LT(sh.back().errorVertex, sh.front().errorVertex);
}

}  // namespace
