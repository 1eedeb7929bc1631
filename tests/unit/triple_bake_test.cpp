// The triple product visibility bake (Ng, Ramamoorthi & Hanrahan 2004): texel values against the
// geometry (open sky, a square occluder whose texels are decided from their corner rays), thread
// counts, and the triple product with a Lambert table against the diffuse wavelet transport of
// the same vertices (Ng 2003), which is baked from the same rays.
#include <penumbra/bake/wavelet_bake.h>
#include <penumbra/core/brdf_table.h>
#include <penumbra/core/environment.h>
#include <penumbra/core/haar_rows.h>
#include <penumbra/core/wavelet_cube.h>
#include <penumbra/runtime/triple_relight.h>
#include <penumbra/runtime/wavelet_relight.h>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <cmath>
#include <vector>

#include "quad_scenes.h"

namespace penumbra {
namespace {

bake::MeshObject ground(int cells) {
  bake::MeshObject m;
  m.name = "ground";
  // y = 0, normal +Y: u × v = (2,0,0) × (0,0,−2) points up.
  test::appendQuad(m, glm::vec3(-1, 0, 1), glm::vec3(2, 0, 0), glm::vec3(0, 0, -2), cells);
  return m;
}

bake::MeshObject roof() {
  bake::MeshObject m;
  m.name = "roof";
  test::appendQuad(m, glm::vec3(-0.5f, 1, 0.5f), glm::vec3(1, 0, 0), glm::vec3(0, 0, -1), 1);
  return m;
}

// Does the ray from `o` along d hit the roof square |x|, |z| <= 0.5 at y = 1?
bool hitsRoof(const glm::dvec3& o, const glm::dvec3& d) {
  if (d.y <= 0) return false;
  const double t = (1.0 - o.y) / d.y;
  const glm::dvec3 p = o + t * d;
  return std::abs(p.x) <= 0.5 && std::abs(p.z) <= 0.5;
}

bake::WaveletBakeSettings settings(int n) {
  bake::WaveletBakeSettings s;
  s.cubeSize = n;
  s.bits = 0;
  s.keepTexelRows = true;
  s.heroObjects = {"ground"};
  return s;
}

TEST(TripleBake, OpenSkyIsOneAboveTheHorizon) {
  const int n = 8;
  auto r = bake::bakeTripleVisibility({ground(2)}, settings(n));
  ASSERT_TRUE(r) << r.status().message();
  const bake::TripleVisibility& v = (*r)[0];
  ASSERT_EQ(v.visibility.rows, 9u);
  const std::size_t m = core::cubeWaveletCount(n);
  std::vector<float> dense(m);
  for (std::uint32_t row = 0; row < 9; ++row) {
    core::viewOf(v.visibility).expandRow(row, dense.data());
    core::cubeHaarInverse(dense.data(), n);
    for (int f = 0; f < 6; ++f)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const glm::dvec3 d = core::cubeTexelDirection(static_cast<core::CubeFace>(f), n, i, j);
          const float expect = d.y > 0 ? 1.0f : 0.0f;
          ASSERT_NEAR(dense[std::size_t(f) * n * n + std::size_t(j) * n + i], expect, 1e-6)
              << row << " " << f << " " << i << " " << j;
        }
  }
}

TEST(TripleBake, ASquareOccluderBlocksTheTexelsItCovers) {
  const int n = 16;
  bake::WaveletBakeSettings s = settings(n);
  s.raysPerTexel = 4;
  auto r = bake::bakeTripleVisibility({ground(2), roof()}, s);
  ASSERT_TRUE(r) << r.status().message();
  const bake::TripleVisibility& v = (*r)[0];
  const std::size_t m = core::cubeWaveletCount(n);
  const glm::dvec3 o(0, 0, 0);  // the ground's centre vertex (row 4 of the 3×3 grid)
  const float* texels = v.texelRows.data() + 4 * m;
  int blocked = 0, open = 0;
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const float value = texels[std::size_t(f) * n * n + std::size_t(j) * n + i];
        const glm::dvec3 c = core::cubeTexelDirection(static_cast<core::CubeFace>(f), n, i, j);
        if (c.y <= 0) {
          ASSERT_EQ(value, 0.0f);
          continue;
        }
        int hits = 0, aboveHorizon = 0;
        for (int k = 0; k < 4; ++k) {
          const double u = 2.0 * (i + (k & 1)) / n - 1, w = 2.0 * (j + (k >> 1)) / n - 1;
          const glm::dvec3 d = core::cubeDirection(static_cast<core::CubeFace>(f), u, w);
          hits += hitsRoof(o, d);
          aboveHorizon += d.y > 0;
        }
        if (hits == 4) {
          EXPECT_EQ(value, 0.0f) << f << " " << i << " " << j;
          ++blocked;
        } else if (hits == 0 && aboveHorizon == 4 && !hitsRoof(o, c)) {
          EXPECT_EQ(value, 1.0f) << f << " " << i << " " << j;
          ++open;
        }
      }
  EXPECT_GT(blocked, 20);
  EXPECT_GT(open, 100);
  // The stored Haar rows are the texel rows' transform.
  std::vector<float> dense(m);
  core::viewOf(v.visibility).expandRow(4, dense.data());
  core::cubeHaarInverse(dense.data(), n);
  for (std::size_t t = 0; t < m; ++t) ASSERT_NEAR(dense[t], texels[t], 1e-5) << t;
}

TEST(TripleBake, ByteIdenticalAtAnyThreadCount) {
  std::vector<core::HaarRows> rows;
  for (int threads : {1, 2, 8}) {
    bake::WaveletBakeSettings s = settings(16);
    s.bits = 8;
    s.keepTexelRows = false;
    s.raysPerTexel = 2;
    s.maxTermsPerRow = 200;
    s.threads = threads;
    auto r = bake::bakeTripleVisibility({ground(20), roof()}, s);
    ASSERT_TRUE(r) << r.status().message();
    rows.push_back(std::move((*r)[0].visibility));
  }
  for (std::size_t k = 1; k < rows.size(); ++k) {
    EXPECT_EQ(rows[0].faceBegin, rows[k].faceBegin);
    EXPECT_EQ(rows[0].faceScale, rows[k].faceScale);
    EXPECT_EQ(rows[0].index, rows[k].index);
    EXPECT_EQ(rows[0].qvalue, rows[k].qvalue);
  }
  for (std::uint32_t r = 0; r < rows[0].rows; ++r)
    EXPECT_LE(core::viewOf(rows[0]).rowNonZeros(r), 200u);
}

TEST(TripleBake, LambertTripleProductEqualsTheDiffuseTransport) {
  const int n = 16;
  bake::WaveletBakeSettings s = settings(n);
  s.keepTexelRows = false;
  s.raysPerTexel = 2;
  const std::vector<bake::MeshObject> scene = {ground(6), roof()};
  auto vis = bake::bakeTripleVisibility(scene, s);
  auto diffuse = bake::bakeWaveletTransport(scene, s);
  ASSERT_TRUE(vis && diffuse);
  core::BrdfTableLayout layout;
  layout.faceSize = n;
  layout.normalFaceSize = 1;  // the +Y slot's centre is the ground's normal exactly
  core::BrdfLobe lambert;
  lambert.tint = glm::vec3(1.0f);
  core::HaarRowsOptions o;
  o.quantize = false;
  std::vector<core::BrdfTable> tables;
  tables.push_back(std::move(*core::buildBrdfTable(lambert, layout, o)));
  std::vector<glm::vec3> positions = scene[0].positions, normals = scene[0].normals;
  runtime::TripleRelighter triple(core::viewOf((*vis)[0].visibility),
                                  runtime::tripleMaterialOf(tables), positions, normals);
  const core::WaveletTransport& t = (*diffuse)[0].transport;
  runtime::WaveletRelighter dbl(t);
  // A sharp sky: one bright texel above the roof's edge and a dim gradient.
  core::EnvironmentMap sky;
  sky.kind = core::EnvironmentMap::Kind::kCube;
  for (int f = 0; f < 6; ++f) {
    sky.faces[f] = core::ImageRgb(n, n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) sky.faces[f].set(i, j, glm::vec3(0.2f + 0.01f * float(i + j)));
  }
  sky.faces[2].set(n / 2 + 3, n / 2 + 5, glm::vec3(500.0f, 400.0f, 300.0f));
  ASSERT_TRUE(triple.setLighting(sky) && dbl.setLighting(sky));
  std::vector<std::uint32_t> all(core::cubeWaveletCount(n));
  for (std::size_t j = 0; j < all.size(); ++j) all[j] = std::uint32_t(j);
  std::vector<float> a(3 * positions.size()), b(a.size());
  triple.relightTerms(all, glm::vec3(0, 3, 3), a.data());
  dbl.relightTerms(all, b.data());
  // The diffuse rows carry the albedo; divide it out.
  for (std::size_t v = 0; v < positions.size(); ++v)
    for (int c = 0; c < 3; ++c) {
      const float expect = b[3 * v + c] / t.albedo[3 * v + c];
      EXPECT_NEAR(a[3 * v + c], expect, 1e-5 * std::abs(expect) + 1e-7) << v << " " << c;
    }
}

}  // namespace
}  // namespace penumbra
