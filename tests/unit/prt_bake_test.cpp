// SH PRT bake (bake/transfer): analytic unshadowed transfer against brute-force quadrature,
// shadowed against unshadowed within Monte Carlo error, no acne, no leaks, a closed box, a white
// furnace for interreflection, thread-count determinism and bad input.
#include <penumbra/bake/prt_bake.h>
#include <penumbra/bake/sample_directions.h>
#include <penumbra/core/sh.h>

#include "test_meshes.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <tuple>

namespace penumbra::bake {
namespace {

using test::icosphere;
using test::plane;

constexpr long double kPiL = 3.141592653589793238462643383279502884L;

// ---- procedural meshes -------------------------------------------------------------------------

// Axis-aligned cube [-h, h]³, each face an n×n grid, vertices shared along edges (watertight),
// normals = normalized sum of the adjacent faces' inward normals.
MeshObject closedBox(int n, float h, const std::string& name) {
  MeshObject m;
  m.name = name;
  std::map<std::tuple<int, int, int>, std::uint32_t> ids;
  std::vector<glm::dvec3> nsum;
  auto vertex = [&](int i, int j, int k) {
    const auto key = std::make_tuple(i, j, k);
    auto it = ids.find(key);
    if (it != ids.end()) return it->second;
    m.positions.push_back(
        glm::vec3(h * (2.0f * i / n - 1), h * (2.0f * j / n - 1), h * (2.0f * k / n - 1)));
    nsum.emplace_back(0.0);
    return ids[key] = static_cast<std::uint32_t>(m.positions.size() - 1);
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      glm::dvec3 inward(0.0);
      inward[axis] = side ? -1.0 : 1.0;
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
          std::uint32_t q[4];
          const int corners[4][2] = {{a, b}, {a + 1, b}, {a + 1, b + 1}, {a, b + 1}};
          for (int c = 0; c < 4; ++c) {
            int ijk[3];
            ijk[axis] = side ? n : 0;
            ijk[(axis + 1) % 3] = corners[c][0];
            ijk[(axis + 2) % 3] = corners[c][1];
            q[c] = vertex(ijk[0], ijk[1], ijk[2]);
            nsum[q[c]] += inward;
          }
          m.indices.insert(m.indices.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
        }
    }
  // Each face adds its normal to a shared vertex once per quad touching it; count faces, not quads.
  m.normals.resize(m.positions.size());
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    glm::dvec3 s(0.0);
    for (int axis = 0; axis < 3; ++axis)
      if (std::fabs(std::fabs(m.positions[i][axis]) - h) < 1e-6f)
        s[axis] = m.positions[i][axis] > 0 ? -1.0 : 1.0;
    m.normals[i] = glm::vec3(glm::normalize(s));
  }
  return m;
}

// ---- references
// ----------------------------------------------------------------------------------

// Gauss–Legendre nodes and weights on [0, 1] (Newton on P_n in long double).
void gaussLegendre01(int n, std::vector<long double>& x, std::vector<long double>& w) {
  x.resize(n);
  w.resize(n);
  for (int i = 0; i < n; ++i) {
    long double z = std::cos(kPiL * (i + 0.75L) / (n + 0.5L)), dp = 0;
    for (int it = 0; it < 100; ++it) {
      long double p0 = 1, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const long double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1);
      const long double dz = p1 / dp;
      z -= dz;
      if (std::fabs(dz) < 1e-19L) break;
    }
    x[i] = (z + 1) / 2;
    w[i] = 1 / ((1 - z * z) * dp * dp);  // 2/((1−z²)P'²) halved for [0, 1]
  }
}

// Q_i = ∫ max(n·ω,0)·Y_i(ω) dω and S_i = ∫ max(n·ω,0)²·Y_i(ω)² dω over the hemisphere around n,
// by Gauss–Legendre in cos θ × uniform φ in n's own frame (the integrands are polynomials there,
// so both rules are exact up to rounding).
void hemisphereMoments(int order, const glm::dvec3& n, std::vector<long double>& q,
                       std::vector<long double>& s) {
  const int n2 = order * order;
  std::vector<long double> gx, gw;
  gaussLegendre01(24, gx, gw);
  const int kPhi = 64;
  const glm::dvec3 helper = std::fabs(n.z) < 0.9 ? glm::dvec3(0, 0, 1) : glm::dvec3(1, 0, 0);
  const glm::dvec3 t = glm::normalize(glm::cross(helper, n)), b = glm::cross(n, t);
  q.assign(n2, 0.0L);
  s.assign(n2, 0.0L);
  std::vector<double> y(n2);
  for (std::size_t a = 0; a < gx.size(); ++a) {
    const long double c = gx[a], st = std::sqrt(1 - c * c);
    for (int p = 0; p < kPhi; ++p) {
      const long double phi = 2 * kPiL * (p + 0.5L) / kPhi;
      const glm::dvec3 w =
          double(st * std::cos(phi)) * t + double(st * std::sin(phi)) * b + double(c) * n;
      core::shEvaluate(order, glm::normalize(w), y.data());
      const long double dw = gw[a] * 2 * kPiL / kPhi;
      for (int i = 0; i < n2; ++i) {
        q[i] += dw * c * y[i];
        s[i] += dw * c * c * y[i] * y[i];
      }
    }
  }
}

std::vector<MeshObject> one(MeshObject m) { return {std::move(m)}; }

double rowNorm(const std::vector<float>& t, std::size_t row, std::size_t rowSize) {
  double s = 0;
  for (std::size_t j = 0; j < rowSize; ++j)
    s += double(t[row * rowSize + j]) * t[row * rowSize + j];
  return std::sqrt(s);
}

// ---- tests
// ----------------------------------------------------------------------------------------

TEST(PrtBake, UnshadowedEqualsHemisphereQuadrature) {
  MeshObject sphere = icosphere(1, 1.0f, false, "ball");
  sphere.albedo = {0.9f, 0.5f, 0.2f};
  // Rotation, uniform scale and translation: normals must come out rotated only.
  const glm::dmat4 world = glm::translate(glm::dmat4(1.0), glm::dvec3(3, -2, 7)) *
                           glm::rotate(glm::dmat4(1.0), 0.8, glm::normalize(glm::dvec3(1, 2, 3))) *
                           glm::scale(glm::dmat4(1.0), glm::dvec3(2.5));
  sphere.worldFromObject = world;
  const glm::dmat3 rot =
      glm::dmat3(glm::rotate(glm::dmat4(1.0), 0.8, glm::normalize(glm::dvec3(1, 2, 3))));
  double worst = 0;
  for (int order : {2, 3, 5, 8}) {
    PrtSettings s;
    s.order = order;
    s.mode = PrtMode::kUnshadowed;
    PrtStats stats;
    auto r = bakePrt(one(sphere), s, &stats);
    ASSERT_TRUE(r) << r.status().message();
    ASSERT_EQ(r->channels, 3);
    ASSERT_EQ(stats.raysCast, 0u);  // analytic: no rays
    const int n2 = order * order;
    const auto& t = r->objects[0].transfer;
    ASSERT_EQ(t.size(), sphere.positions.size() * n2 * 3);
    std::vector<long double> q, sq;
    for (std::size_t v = 0; v < sphere.positions.size(); ++v) {
      const glm::dvec3 n = glm::normalize(rot * glm::dvec3(sphere.normals[v]));
      hemisphereMoments(order, n, q, sq);
      for (int i = 0; i < n2; ++i)
        for (int c = 0; c < 3; ++c) {
          const long double ref = sphere.albedo[c] / kPiL * q[i];
          const double err = std::fabs(double(t[(v * n2 + i) * 3 + c] - ref));
          worst = std::max(worst, err);
          ASSERT_LT(err, 2e-7) << "order " << order << " vertex " << v << " i " << i << " c " << c;
        }
    }
  }
  // Published constant: T_00 = ρ/π·π·Y_00 = ρ/(2√π) for any normal.
  PrtSettings s;
  s.mode = PrtMode::kUnshadowed;
  auto r = bakePrt(one(sphere), s);
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->objects[0].transfer[0], 0.9 / (2 * std::sqrt(M_PI)), 1e-7);
  std::printf("unshadowed vs quadrature: worst |error| %.3g\n", worst);
}

TEST(PrtBake, ShadowedConvexSphereMatchesUnshadowedWithinMonteCarloError) {
  MeshObject sphere = icosphere(3, 1.0f, false, "ball");
  sphere.albedo = glm::vec3(0.7f);
  const int order = 4, n2 = 16, rays = 256;
  PrtSettings s;
  s.order = order;
  s.rays = rays;
  s.mode = PrtMode::kShadowed;
  PrtStats stats;
  auto sh = bakePrt(one(sphere), s, &stats);
  ASSERT_TRUE(sh) << sh.status().message();
  ASSERT_EQ(sh->channels, 1);
  // Convex: every traced ray leaves above the tangent plane, and the polyhedron lies below it.
  EXPECT_EQ(stats.raysOccluded, 0u);
  EXPECT_NEAR(double(stats.raysCast) / sphere.positions.size(), rays / 2.0, 2.0);
  const double rho = 0.7;
  double worstSigmas = 0, worstAbs = 0;
  std::vector<long double> q, sq;
  for (std::size_t v = 0; v < sphere.positions.size(); ++v) {
    hemisphereMoments(order, glm::dvec3(sphere.normals[v]), q, sq);
    for (int i = 0; i < n2; ++i) {
      // Estimator (ρ/π)(4π/R)Σf(ω_k), ω_k uniform: σ² = (ρ/π)²·(4π)²·Var[f]/R, with
      // E[f] = Q/(4π), E[f²] = S/(4π).
      const long double ef = q[i] / (4 * kPiL), ef2 = sq[i] / (4 * kPiL);
      const double sigma = rho / M_PI * 4 * M_PI * std::sqrt(double(ef2 - ef * ef) / rays);
      const double ref = rho / M_PI * double(q[i]);
      const double err = std::fabs(sh->objects[0].transfer[v * n2 + i] - ref);
      worstAbs = std::max(worstAbs, err);
      worstSigmas = std::max(worstSigmas, err / sigma);
      ASSERT_LT(err, 4 * sigma + 1e-6) << "vertex " << v << " i " << i;
    }
  }
  std::printf("convex sphere: worst |shadowed − unshadowed| %.3g = %.3f σ (iid σ)\n", worstAbs,
              worstSigmas);
}

TEST(PrtBake, ClosedBoxInteriorGetsNothing) {
  MeshObject box = closedBox(8, 1.0f, "room");
  PrtSettings s;
  s.rays = 256;
  PrtStats stats;
  auto r = bakePrt(one(box), s, &stats);
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_EQ(stats.raysOccluded, stats.raysCast);
  double worst = 0;
  for (std::size_t v = 0; v < box.positions.size(); ++v) {
    const double norm = rowNorm(r->objects[0].transfer, v, 9);
    worst = std::max(worst, norm);
    // Includes the floor's centre, its edges and the corners where three faces meet.
    ASSERT_LT(norm, 1e-6) << "vertex " << v << " at " << box.positions[v].x << ","
                          << box.positions[v].y << "," << box.positions[v].z;
  }
  std::printf("closed box: %zu vertices, worst transfer norm %.3g\n", box.positions.size(), worst);
}

TEST(PrtBake, TiltedFarPlaneHasNoAcne) {
  MeshObject p = plane(16, 1.0f, 0.0f, 1.0f, "floor");
  p.albedo = glm::vec3(0.6f);
  const glm::dmat4 rotation =
      glm::rotate(glm::dmat4(1.0), 0.7, glm::normalize(glm::dvec3(1, 2, 3)));
  p.worldFromObject =
      glm::translate(glm::dmat4(1.0), glm::dvec3(1234.5, -567.25, 89.125)) * rotation;
  const glm::dvec3 n = glm::normalize(glm::dmat3(rotation) * glm::dvec3(0, 0, 1));
  PrtSettings s;
  s.rays = 128;
  s.order = 3;
  for (PrtDirections mode : {PrtDirections::kSharedFibonacci, PrtDirections::kRotatedFibonacci}) {
    s.directions = mode;
    PrtStats stats;
    auto r = bakePrt(one(p), s, &stats);
    ASSERT_TRUE(r) << r.status().message();
    EXPECT_EQ(stats.raysOccluded, 0u) << "self-hits on a flat plane";
    // Without occlusion the bake must equal the same Monte Carlo sum with V ≡ 1, formed here.
    const auto set = sphericalFibonacci(s.rays);
    std::vector<double> y(9);
    double worst = 0;
    for (std::uint32_t v = 0; v < p.positions.size(); ++v) {
      const glm::dmat3 rot =
          mode == PrtDirections::kRotatedFibonacci ? vertexRotation(s.seed, 0, v) : glm::dmat3(1.0);
      std::vector<double> sum(9, 0.0);
      for (const auto& d0 : set) {
        const glm::dvec3 d = glm::normalize(rot * d0);
        const double c = glm::dot(n, d);
        if (c <= 0) continue;
        core::shEvaluate(3, d, y.data());
        for (int i = 0; i < 9; ++i) sum[i] += c * y[i];
      }
      for (int i = 0; i < 9; ++i) {
        const double ref = 0.6 / M_PI * 4 * M_PI / s.rays * sum[i];
        worst = std::max(worst, std::fabs(r->objects[0].transfer[v * 9 + i] - ref));
        ASSERT_NEAR(r->objects[0].transfer[v * 9 + i], ref, 2e-6) << "vertex " << v;
      }
    }
    std::printf("far tilted plane (%s): 0 self-hits, worst |bake − V≡1 sum| %.3g\n",
                mode == PrtDirections::kRotatedFibonacci ? "rotated" : "shared", worst);
  }
  PrtStats stats;
  auto r = bakePrt(one(p), s, &stats);
  ASSERT_TRUE(r);
  // Interreflection on a lone plane finds nothing to gather: bitwise the shadowed result.
  s.mode = PrtMode::kInterreflected;
  s.bounces = 2;
  auto ir = bakePrt(one(p), s);
  ASSERT_TRUE(ir);
  EXPECT_EQ(ir->objects[0].transfer, r->objects[0].transfer);
}

TEST(PrtBake, ThinParallelWallsDoNotLeak) {
  // The back wall faces +Z toward a front wall 1e-4 above it; nothing else in the scene.
  MeshObject back = plane(20, 5.0f, 0.5f, 1.0f, "back");
  MeshObject front = plane(20, 5.0f, 0.5f + 1e-4f, 1.0f, "front");
  PrtSettings s;
  s.rays = 1024;
  auto r = bakePrt({back, front}, s);
  ASSERT_TRUE(r) << r.status().message();
  double worst = 0;
  int checked = 0;
  for (std::size_t v = 0; v < back.positions.size(); ++v) {
    if (std::fabs(back.positions[v].x) > 2.0f || std::fabs(back.positions[v].y) > 2.0f) continue;
    const double norm = rowNorm(r->objects[0].transfer, v, 9);
    worst = std::max(worst, norm);
    ++checked;
    ASSERT_LT(norm, 1e-6) << "light leaks through to back-wall vertex " << v;
    // The front wall's vertex at the same place sees the open sky: T_00 ≈ ρ/(2√π).
    EXPECT_NEAR(r->objects[1].transfer[v * 9], 0.8 / (2 * std::sqrt(M_PI)), 0.01);
  }
  EXPECT_GT(checked, 50);
  std::printf("thin walls 1e-4 apart: %d back-wall vertices, worst norm %.3g\n", checked, worst);
}

TEST(PrtBake, FurnaceInterreflectionIsGeometricSeries) {
  // Inside a closed sphere under uniform radiance L0 (L_00 = 2√π·L0). If light reached every
  // vertex directly (unshadowedDirect), B⁰ = (ρ/π)·π·L0 = ρ·L0, so T⁰_00 = ρ/(2√π). Every bounce
  // ray hits the sphere's inside (front) face; with B^{b−1} uniform, B^b = (ρ/π)·∫_H B^{b−1}cos =
  // ρ·B^{b−1}. Hence T_00 after K bounces = ρ/(2√π)·(1 + ρ + … + ρ^K) < ρ/(2√π)/(1−ρ).
  const float rho = 0.6f;
  MeshObject shell = icosphere(3, 1.0f, true, "shell");
  shell.albedo = glm::vec3(rho);
  const double t0 = rho / (2 * std::sqrt(M_PI));
  const double bound = t0 / (1 - rho);
  for (int bounces : {0, 1, 2, 4, 8}) {
    PrtSettings s;
    s.mode = PrtMode::kInterreflected;
    s.unshadowedDirect = true;
    s.bounces = bounces;
    s.rays = 256;
    PrtStats stats;
    auto r = bakePrt(one(shell), s, &stats);
    ASSERT_TRUE(r) << r.status().message();
    EXPECT_EQ(stats.raysOccluded, stats.raysCast);
    EXPECT_EQ(stats.backFaceHits, 0u);
    double expected = 0, pw = 1;
    for (int b = 0; b <= bounces; ++b, pw *= rho) expected += t0 * pw;
    double mean = 0, worstRel = 0, maxT = 0;
    const std::size_t nv = shell.positions.size();
    for (std::size_t v = 0; v < nv; ++v) {
      const double t = r->objects[0].transfer[v * 9];
      mean += t / nv;
      maxT = std::max(maxT, t);
      worstRel = std::max(worstRel, std::fabs(t / expected - 1));
      ASSERT_LT(t, bound) << "exceeds unshadowed/(1−ρ) at vertex " << v;
    }
    EXPECT_NEAR(mean / expected, 1.0, 2e-3) << bounces << " bounces";
    EXPECT_LT(worstRel, 0.02) << bounces << " bounces";
    std::printf(
        "furnace ρ=%.1f K=%d: mean T_00 %.6f expected %.6f (bound %.6f), worst vertex rel %.2e\n",
        rho, bounces, mean, expected, bound, worstRel);
  }
  // The real (shadowed) direct term is zero inside a closed shell, and so is every bounce.
  PrtSettings s;
  s.mode = PrtMode::kInterreflected;
  s.bounces = 3;
  auto dark = bakePrt(one(shell), s);
  ASSERT_TRUE(dark);
  for (float t : dark->objects[0].transfer) ASSERT_EQ(t, 0.0f);
}

std::vector<MeshObject> determinismScene() {
  MeshObject room = closedBox(6, 2.0f, "room");
  room.albedo = {0.8f, 0.6f, 0.4f};
  // Open the room's ceiling so light gets in: drop the +Y face's triangles.
  std::vector<std::uint32_t> kept;
  for (std::size_t t = 0; t < room.indices.size(); t += 3) {
    bool top = true;
    for (int k = 0; k < 3; ++k) top = top && room.positions[room.indices[t + k]].y > 1.999f;
    if (!top) kept.insert(kept.end(), room.indices.begin() + t, room.indices.begin() + t + 3);
  }
  room.indices = kept;
  MeshObject ball = icosphere(2, 0.7f, false, "ball");
  ball.albedo = glm::vec3(0.5f);
  ball.worldFromObject = glm::translate(glm::dmat4(1.0), glm::dvec3(0.3, -1.2, 0.1));
  return {room, ball};
}

TEST(PrtBake, ByteIdenticalAtAnyThreadCount) {
  const auto scene = determinismScene();
  PrtSettings s;
  s.order = 4;
  s.rays = 96;
  s.mode = PrtMode::kInterreflected;
  s.bounces = 2;
  std::vector<std::vector<float>> runs;
  PrtStats first;
  for (int threads : {1, 2, 8}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    PrtStats stats;
    auto r = bakePrt(scene, s, &stats);
    ASSERT_TRUE(r) << r.status().message();
    ASSERT_EQ(r->channels, 3);
    std::vector<float> all;
    for (const auto& o : r->objects) all.insert(all.end(), o.transfer.begin(), o.transfer.end());
    runs.push_back(all);
    if (threads == 1) first = stats;
    EXPECT_EQ(stats.raysCast, first.raysCast);
    EXPECT_EQ(stats.hitsStored, first.hitsStored);
  }
  s.threads = 3;  // an explicit arena
  auto r3 = bakePrt(scene, s);
  ASSERT_TRUE(r3);
  std::vector<float> all;
  for (const auto& o : r3->objects) all.insert(all.end(), o.transfer.begin(), o.transfer.end());
  runs.push_back(all);
  for (std::size_t k = 1; k < runs.size(); ++k) {
    ASSERT_EQ(runs[k].size(), runs[0].size());
    EXPECT_EQ(std::memcmp(runs[k].data(), runs[0].data(), runs[0].size() * sizeof(float)), 0)
        << "run " << k;
  }
  // Sanity: the scene is not trivially dark, and bounces added light somewhere.
  EXPECT_GT(first.hitsStored, 1000u);
  double total = 0;
  for (float t : runs[0]) total += std::fabs(t);
  EXPECT_GT(total, 1.0);
}

TEST(PrtBake, VertexRangesBakeTheSameRowsAsAWholeBake) {
  // A sharded bake's vertex blocks: the rows inside each range are the whole bake's bytes, the
  // rows outside are zero, and ranges that tile the object reassemble the whole bake exactly.
  const auto scene = determinismScene();
  PrtSettings s;
  s.order = 3;
  s.rays = 64;
  s.mode = PrtMode::kShadowed;
  s.rgb = true;
  auto whole = bakePrt(scene, s);
  ASSERT_TRUE(whole) << whole.status().message();
  const std::size_t row = 9 * 3;
  const auto nv = std::uint32_t(scene[0].positions.size());
  ASSERT_GT(nv, 200u);
  std::vector<float> tiled(whole->objects[0].transfer.size(), 0.0f);
  std::size_t rays = 0;
  for (std::uint32_t begin = 0; begin < nv; begin += 77) {
    const std::uint32_t end = std::min(nv, begin + 77);
    PrtSettings part = s;
    part.bakeObjects = {1, 0};
    part.bakeVertexRanges = {{begin, end}};
    PrtStats st;
    auto r = bakePrt(scene, part, &st);
    ASSERT_TRUE(r) << r.status().message();
    rays += st.raysCast;
    const std::vector<float>& t = r->objects[0].transfer;
    for (std::size_t v = 0; v < nv; ++v)
      for (std::size_t j = 0; j < row; ++j) {
        if (v >= begin && v < end)
          tiled[v * row + j] = t[v * row + j];
        else
          ASSERT_EQ(t[v * row + j], 0.0f)
              << "vertex " << v << " outside [" << begin << ", " << end << ")";
      }
    for (float x : r->objects[1].transfer) ASSERT_EQ(x, 0.0f);
  }
  EXPECT_EQ(
      std::memcmp(tiled.data(), whole->objects[0].transfer.data(), tiled.size() * sizeof(float)),
      0);
  // The ranges traced the room's rays once, and the room's rows are not all zero.
  PrtSettings roomOnly = s;
  roomOnly.bakeObjects = {1, 0};
  PrtStats st;
  ASSERT_TRUE(bakePrt(scene, roomOnly, &st));
  EXPECT_EQ(rays, st.raysCast);
  double total = 0;
  for (float x : tiled) total += std::fabs(x);
  EXPECT_GT(total, 1.0);
}

TEST(PrtBake, ProgressCoversEveryPhaseOnce) {
  std::map<std::string, std::vector<double>> seen;
  PrtSettings s;
  s.mode = PrtMode::kInterreflected;
  s.bounces = 2;
  s.rays = 32;
  auto r = bakePrt(determinismScene(), s, nullptr, [&](const char* phase, double f) {
    seen[phase].push_back(f);  // calls never overlap, so no lock here
  });
  ASSERT_TRUE(r) << r.status().message();
  ASSERT_EQ(seen.size(), 3u);
  for (const char* phase : {"visibility", "bounce 1", "bounce 2"}) {
    auto& f = seen[phase];
    ASSERT_FALSE(f.empty()) << phase;
    std::sort(f.begin(), f.end());
    EXPECT_DOUBLE_EQ(f.back(), 1.0) << phase;
    EXPECT_GT(f.front(), 0.0) << phase;
  }
}

TEST(PrtBake, BadInputIsReportedNotCrashed) {
  MeshObject m = icosphere(1, 1.0f, false, "ball");
  m.positions[5].x = std::numeric_limits<float>::quiet_NaN();
  PrtSettings s;
  auto r = bakePrt(one(m), s);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().errorClass(), core::ErrorClass::kInvalidInput);
  EXPECT_NE(r.status().message().find("'ball'"), std::string::npos) << r.status().message();
  EXPECT_NE(r.status().message().find("vertex 5"), std::string::npos) << r.status().message();

  // A NaN or zero normal (e.g. a vertex no face uses) is skipped, its row zero, the rest baked.
  MeshObject k = icosphere(1, 1.0f, false, "ball");
  k.normals[3] = glm::vec3(std::numeric_limits<float>::quiet_NaN());
  k.normals[4] = glm::vec3(0.0f);
  k.positions.push_back({0, 0, 0});  // unreferenced, zero normal: the bunny has such vertices
  k.normals.push_back({0, 0, 0});
  PrtStats stats;
  auto ok = bakePrt(one(k), s, &stats);
  ASSERT_TRUE(ok) << ok.status().message();
  EXPECT_EQ(stats.skippedVertices, 3u);
  EXPECT_EQ(ok->objects[0].skippedVertices, (std::vector<std::uint32_t>{3, 4, 42}));
  EXPECT_EQ(rowNorm(ok->objects[0].transfer, 3, 9), 0.0);
  EXPECT_GT(rowNorm(ok->objects[0].transfer, 5, 9), 0.1);

  MeshObject albedo = icosphere(0, 1.0f, false, "ball");
  albedo.albedo = {1.5f, 0.2f, 0.2f};
  auto a = bakePrt(one(albedo), s);
  ASSERT_FALSE(a);
  EXPECT_EQ(a.status().errorClass(), core::ErrorClass::kInvalidInput);

  PrtSettings bad;
  bad.order = 9;
  auto o = bakePrt(one(icosphere(0, 1.0f, false, "ball")), bad);
  ASSERT_FALSE(o);
  EXPECT_EQ(o.status().errorClass(), core::ErrorClass::kUsage);
  bad.order = 3;
  bad.rays = 0;
  EXPECT_FALSE(bakePrt(one(icosphere(0, 1.0f, false, "ball")), bad));
}

}  // namespace
}  // namespace penumbra::bake
