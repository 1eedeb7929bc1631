// Wavelet transport bake (Ng, Ramamoorthi & Hanrahan 2003): analytic unoccluded rows, exact
// all-term relighting through the pack, a hard shadow from a one-texel light, thread-count
// determinism, and area- vs unweighted selection on the real bunny under a real sun.
#include <penumbra/bake/env_loader.h>
#include <penumbra/bake/import.h>
#include <penumbra/bake/pack_writer.h>
#include <penumbra/bake/wavelet_bake.h>
#include <penumbra/core/environment.h>
#include <penumbra/runtime/pack.h>
#include <penumbra/runtime/wavelet_relight.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "test_data.h"

namespace penumbra {
namespace {

// A square grid in the plane y = h, normal +Y (or −Y with flip), k×k vertices over [x0,x1]×[z0,z1].
bake::MeshObject grid(const std::string& name, int k, double x0, double x1, double z0, double z1,
                      double h, bool down = false) {
  bake::MeshObject m;
  m.name = name;
  for (int j = 0; j < k; ++j)
    for (int i = 0; i < k; ++i) {
      m.positions.emplace_back(x0 + (x1 - x0) * i / (k - 1), h, z0 + (z1 - z0) * j / (k - 1));
      m.normals.emplace_back(0.0f, down ? -1.0f : 1.0f, 0.0f);
    }
  for (int j = 0; j + 1 < k; ++j)
    for (int i = 0; i + 1 < k; ++i) {
      const std::uint32_t a = j * k + i, b = a + 1, c = a + k, d = c + 1;
      if (down) {
        m.indices.insert(m.indices.end(), {a, b, c, b, d, c});
      } else {
        m.indices.insert(m.indices.end(), {a, c, b, b, c, d});
      }
    }
  return m;
}

// Independent cube geometry in long double from the documented table (environment.h).
long double texelSolidAngleRef(int n, int i, int j) {
  auto f = [](long double x, long double y) {
    return std::atan2(x * y, std::sqrt(x * x + y * y + 1));
  };
  const long double x0 = 2.0L * i / n - 1, x1 = 2.0L * (i + 1) / n - 1;
  const long double y0 = 2.0L * j / n - 1, y1 = 2.0L * (j + 1) / n - 1;
  return f(x1, y1) - f(x0, y1) - f(x1, y0) + f(x0, y0);
}
void texelDirRef(int face, int n, int i, int j, long double d[3]) {
  const long double u = 2.0L * (i + 0.5L) / n - 1, v = 2.0L * (j + 0.5L) / n - 1;
  const long double t[6][3] = {{1, -v, -u}, {-1, -v, u}, {u, 1, v},
                               {u, -1, -v}, {u, -v, 1},  {-u, -v, -1}};
  const long double len =
      std::sqrt(t[face][0] * t[face][0] + t[face][1] * t[face][1] + t[face][2] * t[face][2]);
  for (int c = 0; c < 3; ++c) d[c] = t[face][c] / len;
}

core::EnvironmentMap cubeMap(int n) {
  core::EnvironmentMap env;
  env.kind = core::EnvironmentMap::Kind::kCube;
  for (auto& f : env.faces) f = core::ImageRgb(n, n);
  return env;
}

runtime::PackView parseOrDie(const std::string& bytes) {
  auto v = runtime::PackView::parse(bytes.data(), bytes.size(), "test.pnb");
  EXPECT_TRUE(v) << v.status().message();
  return *v;
}

std::string packOf(const std::vector<bake::MeshObject>& objects,
                   std::vector<bake::WaveletObjectTransport>& rows) {
  bake::PackBuilder b;
  for (auto& r : rows) {
    const bake::MeshObject& m = objects[r.objectIndex];
    bake::PackObject o;
    o.name = m.name;
    o.positions = m.positions;
    o.normals = m.normals;
    o.indices = m.indices;
    o.albedo = m.albedo;
    o.albedoInTransfer = false;
    o.hasWavelet = true;
    o.wavelet = r.transport;
    EXPECT_TRUE(b.addObject(std::move(o)));
  }
  auto s = b.serialize();
  EXPECT_TRUE(s) << s.status().message();
  return *s;
}

TEST(WaveletBake, UnoccludedPlaneRowIsAnalytic) {
  std::vector<bake::MeshObject> objects = {grid("plane", 3, -1, 1, -1, 1, 0)};
  bake::WaveletBakeSettings s;
  s.cubeSize = 8;
  s.raysPerTexel = 4;
  s.bits = 0;
  s.keepTexelRows = true;
  bake::WaveletBakeStats st;
  auto r = bake::bakeWaveletTransport(objects, s, &st);
  ASSERT_TRUE(r) << r.status().message();
  const int n = 8;
  const std::size_t lights = 6 * n * n;
  ASSERT_EQ((*r)[0].texelRows.size(), 9 * lights);
  double maxErr = 0, sum = 0;
  for (int v = 0; v < 9; ++v) {
    for (int f = 0; f < 6; ++f)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          long double d[3];
          texelDirRef(f, n, i, j, d);
          const long double ref =
              std::max(0.0L, d[1]) / 3.14159265358979323846264L * texelSolidAngleRef(n, i, j);
          const float got = (*r)[0].texelRows[v * lights + f * n * n + j * n + i];
          maxErr = std::max(maxErr, double(std::fabs(got - ref)));
          if (v == 4) sum += got;
        }
  }
  EXPECT_LT(maxErr, 1e-8);
  // Σ cos ΔΩ/π over texels with the centre above the horizon: near 1 (the horizon row is half-lit).
  EXPECT_NEAR(sum, 1.0, 0.08);
  EXPECT_EQ(st.facesSkipped, 9u);  // −Y entirely below the horizon for every vertex
  EXPECT_EQ(st.raysOccluded, 0u);
  // The side faces' lower halves are skipped: 9 vertices × (64 −Y + 4 × 32 side texels).
  EXPECT_EQ(st.texelsSkipped, 9u * (64 + 4 * 32));
}

// Plane under a partial roof: random lighting, all terms, float values: the relit colours from the
// pack equal Σ_t L_t·T_t·ρ over the bake's own unquantized texel rows.
TEST(WaveletBake, AllTermsFloatEqualsDenseProduct) {
  bake::MeshObject floor = grid("floor", 12, -1, 1, -1, 1, 0);
  floor.albedo = glm::vec3(0.9f, 0.5f, 0.2f);
  bake::MeshObject roof = grid("roof", 4, -1.5, 0.3, -1.5, 1.5, 0.4, true);
  std::vector<bake::MeshObject> objects = {floor, roof};
  bake::WaveletBakeSettings s;
  s.cubeSize = 8;
  s.raysPerTexel = 2;
  s.bits = 0;
  s.keepTexelRows = true;
  s.heroObjects = {"floor"};
  auto r = bake::bakeWaveletTransport(objects, s);
  ASSERT_TRUE(r) << r.status().message();
  ASSERT_EQ(r->size(), 1u);
  const std::string bytes = packOf(objects, *r);
  const runtime::PackView view = parseOrDie(bytes);
  ASSERT_EQ(view.versionMinor(), 1u);
  ASSERT_NE(view.wavelet(0), nullptr);
  EXPECT_FALSE(view.wavelet(0)->quantized);
  const core::WaveletTransport t = view.copyWaveletTransport(0);

  const int n = 8;
  core::EnvironmentMap env = cubeMap(n);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 5.0f);
  for (auto& f : env.faces)
    for (float& x : f.rgb) x = u(rng);
  runtime::WaveletRelighter rel(t, 2);
  ASSERT_TRUE(rel.setLighting(env));
  std::vector<float> rgb(t.rows * 3);
  runtime::WaveletRelightOptions o;
  o.terms = 6 * n * n;
  rel.relight(o, rgb.data());
  const std::size_t lights = 6 * n * n;
  double maxRel = 0;
  std::size_t shadowed = 0;
  for (std::size_t v = 0; v < t.rows; ++v) {
    long double ref[3] = {0, 0, 0};
    for (int f = 0; f < 6; ++f)
      for (int k = 0; k < n * n; ++k) {
        const long double T = (*r)[0].texelRows[v * lights + f * n * n + k];
        for (int c = 0; c < 3; ++c) ref[c] += T * env.faces[f].rgb[3 * k + c];
      }
    if ((*r)[0].texelRows[v * lights + 2 * n * n + 4 * n + 4] == 0.0f) ++shadowed;
    for (int c = 0; c < 3; ++c) {
      const long double want = ref[c] * floor.albedo[c];
      maxRel = std::max(maxRel, double(std::fabs(rgb[3 * v + c] - want) / std::max(1e-6L, want)));
    }
  }
  EXPECT_LT(maxRel, 2e-5);
  EXPECT_GT(shadowed, 10u);  // the roof really occludes
  std::printf("all-term float product vs dense: max relative error %.3g over %u rows\n", maxRel,
              t.rows);
}

// A single bright texel straight up; a vertex under an occluder edge is dark, its neighbour lit.
TEST(WaveletBake, HardShadowEdgeSurvives) {
  // Floor vertices every 0.4 in x: x = -0.2 is under the roof (x < 0), x = 0.2 is not.
  bake::MeshObject floor = grid("floor", 11, -2.2, 1.8, -2, 2, 0);
  bake::MeshObject roof = grid("roof", 3, -3, 0, -3, 3, 0.5, true);
  std::vector<bake::MeshObject> objects = {floor, roof};
  const int n = 8;
  core::EnvironmentMap env = cubeMap(n);
  const float L = 1000.0f;
  env.faces[2].set(4, 4, glm::vec3(L));  // +Y face: direction (0.125, 1, 0.125) normalised
  long double d[3];
  texelDirRef(2, n, 4, 4, d);
  const double litRef = L * 0.8 * d[1] * texelSolidAngleRef(n, 4, 4) / 3.14159265358979323846;
  for (int bits : {0, 8}) {
    bake::WaveletBakeSettings s;
    s.cubeSize = n;
    s.raysPerTexel = 4;
    s.bits = bits;
    s.heroObjects = {"floor"};
    auto r = bake::bakeWaveletTransport(objects, s);
    ASSERT_TRUE(r) << r.status().message();
    const std::string bytes = packOf(objects, *r);  // the view points into these bytes
    const runtime::PackView view = parseOrDie(bytes);
    const core::WaveletTransport t = view.copyWaveletTransport(0);
    runtime::WaveletRelighter rel(t, 1);
    ASSERT_TRUE(rel.setLighting(env));
    for (std::size_t terms : {std::size_t(6 * n * n), std::size_t(20)}) {
      std::vector<float> rgb(t.rows * 3);
      runtime::WaveletRelightOptions o;
      o.terms = terms;
      rel.relight(o, rgb.data());
      const std::size_t dark = 5 * 11 + 5, lit = 5 * 11 + 6;  // row z = 0: x = -0.2 and x = 0.2
      ASSERT_NEAR(floor.positions[dark].x, -0.2f, 1e-5);
      ASSERT_NEAR(floor.positions[lit].x, 0.2f, 1e-5);
      std::printf("bits %d terms %zu: dark %.5g lit %.5g (analytic lit %.5g)\n", bits, terms,
                  rgb[3 * dark], rgb[3 * lit], litRef);
      EXPECT_NEAR(rgb[3 * lit], litRef, litRef * (bits ? 0.02 : 1e-5));
      EXPECT_LT(std::fabs(rgb[3 * dark]), litRef * (bits ? 0.01 : 1e-6));
    }
  }
}

TEST(WaveletBake, ByteIdenticalAtAnyThreadCount) {
  PENUMBRA_REQUIRE_DATA(bunny, "meshes/bun_zipper.ply");
  auto scene = bake::importScene(bunny, {});
  ASSERT_TRUE(scene) << scene.status().message();
  std::vector<bake::MeshObject> objects = scene->objects;
  objects.push_back(grid("ground", 20, -0.12, 0.08, -0.08, 0.1, 0.033));  // 400 rows: 2 blocks
  std::string first;
  for (int threads : {1, 2, 8}) {
    bake::WaveletBakeSettings s;
    s.cubeSize = 16;
    s.raysPerTexel = 2;
    s.threads = threads;
    s.seed = 3;
    s.heroObjects = {"ground"};
    auto r = bake::bakeWaveletTransport(objects, s);
    ASSERT_TRUE(r) << r.status().message();
    const std::string bytes = packOf(objects, *r);
    if (first.empty()) {
      first = bytes;
      EXPECT_GT((*r)[0].transport.nonZeros(), 1000u);
    } else {
      EXPECT_TRUE(bytes == first) << "pack differs at " << threads << " threads";
    }
  }
}

TEST(WaveletBake, AreaBeatsUnweightedOnBunnyUnderSun) {
  PENUMBRA_REQUIRE_DATA(bunny, "meshes/bun_zipper.ply");
  PENUMBRA_REQUIRE_DATA(sky, "envmaps/pedestrian_overpass_1k.hdr");
  auto scene = bake::importScene(bunny, {});
  ASSERT_TRUE(scene) << scene.status().message();
  // Every 12th vertex of the bunny as a point-only hero object; the whole bunny occludes.
  const bake::MeshObject& full = scene->objects[0];
  bake::MeshObject hero;
  hero.name = "bunny_points";
  for (std::size_t v = 0; v < full.positions.size(); v += 12) {
    hero.positions.push_back(full.positions[v]);
    hero.normals.push_back(full.normals[v]);
  }
  std::vector<bake::MeshObject> objects = {full, hero};
  bake::WaveletBakeSettings s;
  s.cubeSize = 16;
  s.heroObjects = {"bunny_points"};
  auto r = bake::bakeWaveletTransport(objects, s);
  ASSERT_TRUE(r) << r.status().message();
  const core::WaveletTransport& t = (*r)[0].transport;
  auto env = bake::loadEnvironment(sky, {}, nullptr);
  ASSERT_TRUE(env) << env.status().message();
  const core::EnvironmentMap cube = core::equirectToCube(*env, 16, 16);
  runtime::WaveletRelighter rel(t, 2);
  ASSERT_TRUE(rel.setLighting(cube));
  std::vector<float> ref(t.rows * 3), got(t.rows * 3);
  runtime::WaveletRelightOptions o;
  o.terms = 6 * 16 * 16;
  rel.relight(o, ref.data());
  auto err = [&](core::WaveletPriority p, std::size_t k) {
    runtime::WaveletRelightOptions q;
    q.priority = p;
    q.terms = k;
    rel.relight(q, got.data());
    long double num = 0, den = 0;
    for (std::size_t i = 0; i < ref.size(); ++i) {
      num += (long double)(got[i] - ref[i]) * (got[i] - ref[i]);
      den += (long double)ref[i] * ref[i];
    }
    return double(std::sqrt(num / den));
  };
  const double eu = err(core::WaveletPriority::kUnweighted, 100);
  const double ea = err(core::WaveletPriority::kArea, 100);
  const double et = err(core::WaveletPriority::kTransport, 100);
  std::printf(
      "bunny %u rows, 6x16x16, 100 terms: relative L2 error unweighted %.4f area %.4f "
      "transport %.4f (density %.3f)\n",
      t.rows, eu, ea, et, t.density());
  EXPECT_LT(ea, eu);
}

TEST(WaveletBake, BadSettingsAndNames) {
  std::vector<bake::MeshObject> objects = {grid("plane", 3, -1, 1, -1, 1, 0)};
  bake::WaveletBakeSettings s;
  s.cubeSize = 12;
  auto r = bake::bakeWaveletTransport(objects, s);
  ASSERT_FALSE(r);
  EXPECT_NE(r.status().message().find("power of two"), std::string::npos);
  s.cubeSize = 8;
  s.bits = 5;
  r = bake::bakeWaveletTransport(objects, s);
  ASSERT_FALSE(r);
  EXPECT_NE(r.status().message().find("bits"), std::string::npos);
  s.bits = 8;
  s.heroObjects = {"nope"};
  r = bake::bakeWaveletTransport(objects, s);
  ASSERT_FALSE(r);
  EXPECT_NE(r.status().message().find("'nope' is not in the scene (objects: plane)"),
            std::string::npos);
  EXPECT_FALSE(bake::parseWaveletCamera("eye=0,0,1;target=0,0,0;fov=200;size=4x4"));
  EXPECT_FALSE(bake::parseWaveletCamera("eye=0,0,1;target=0,0,0;size=4x4"));
  auto cam = bake::parseWaveletCamera("eye=0,0,1;target=0,0,0;fov=90;size=4x2");
  ASSERT_TRUE(cam);
  EXPECT_EQ(cam->width, 4);
  EXPECT_EQ(cam->height, 2);
}

// Per-pixel rows of a camera looking straight down at a plane, Blinn–Phong with ks = 0: every
// pixel sees the plane, and its row is kd/π·cos·ΔΩ per texel (the diffuse analytic value).
TEST(WaveletBake, ImageRowsOfAPlane) {
  std::vector<bake::MeshObject> objects = {grid("plane", 3, -5, 5, -5, 5, 0)};
  auto cam = bake::parseWaveletCamera("eye=0,2,0.01;target=0,0,0;fov=30;size=6x4");
  ASSERT_TRUE(cam);
  bake::WaveletMaterial m;
  m.kd = 0.5f;
  m.ks = 0.0f;
  bake::WaveletBakeSettings s;
  s.cubeSize = 8;
  s.bits = 0;
  s.keepTexelRows = true;
  auto r = bake::bakeWaveletImage(objects, *cam, m, s);
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_EQ(r->transport.rows, 24u);
  EXPECT_TRUE(r->skippedRows.empty());
  const int n = 8;
  const std::size_t lights = 6 * n * n;
  double maxErr = 0;
  for (std::size_t p = 0; p < 24; ++p)
    for (int f = 0; f < 6; ++f)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          long double d[3];
          texelDirRef(f, n, i, j, d);
          const long double ref = 0.5L * std::max(0.0L, d[1]) / 3.14159265358979323846264L *
                                  texelSolidAngleRef(n, i, j);
          maxErr = std::max(
              maxErr, double(std::fabs(r->texelRows[p * lights + f * n * n + j * n + i] - ref)));
        }
  EXPECT_LT(maxErr, 1e-7);
  // With a specular lobe the row depends on the view: a texel near the mirror direction of the eye
  // weighs more than its diffuse share.
  m.ks = 0.5f;
  auto spec = bake::bakeWaveletImage(objects, *cam, m, s);
  ASSERT_TRUE(spec);
  float maxRatio = 0;
  for (std::size_t t = 0; t < lights; ++t)
    if (r->texelRows[t] > 0) maxRatio = std::max(maxRatio, spec->texelRows[t] / r->texelRows[t]);
  EXPECT_GT(maxRatio, 2.0f);
}

}  // namespace
}  // namespace penumbra
