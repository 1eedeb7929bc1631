// The structured SH projection (core::projectEnvironment: separable equirect rows, one folded basis
// for the six cube faces) against the texel-by-texel reference (core::projectEnvironmentReference,
// itself tested against closed forms in projection_test.cpp), orders 1–8, on real maps read by the
// loader in every layout: three.js equirect (even and odd width), OpenEXR lat-long, cube faces, a
// horizontal cross and an angular probe (the last two written here from real maps).
#include <penumbra/bake/env_loader.h>
#include <penumbra/bake/exr_writer.h>
#include <penumbra/core/sh.h>
#include <penumbra/core/sh_projection.h>

#include <gtest/gtest.h>

#include "run_process.h"
#include "test_data.h"

#include <cmath>
#include <cstdio>
#include <string>

using namespace penumbra;
using core::EnvironmentMap;
using core::ImageRgb;

namespace {

constexpr double kPi = 3.14159265358979323846;

core::EnvironmentMap load(const std::string& path, bake::EnvLayout layout) {
  bake::EnvLoadOptions o;
  o.layout = layout;
  o.clampNegative = true;
  auto env = bake::loadEnvironment(path, o);
  EXPECT_TRUE(env) << env.status().message();
  return env ? std::move(*env) : core::EnvironmentMap();
}

// max_k |fast_k − ref_k| / ‖ref‖₂ per channel, the worst channel, orders 1–8: both paths are
// double, so 1e-12 (measured: below 4e-15 on every map here); 1e-6 is what a float path would be
// held to.
void expectAgreement(const EnvironmentMap& env, const char* what) {
  double worst = 0;
  for (int order = 1; order <= core::kMaxShOrder; ++order) {
    core::ShProjectionStats fs, rs;
    const auto fast = core::projectEnvironment(env, order, &fs);
    const auto ref = core::projectEnvironmentReference(env, order, &rs);
    ASSERT_EQ(fast.size(), std::size_t(order * order));
    ASSERT_EQ(ref.size(), fast.size());
    EXPECT_NEAR(fs.solidAngle, rs.solidAngle, 1e-12 * rs.solidAngle) << what;
    EXPECT_EQ(fs.texels, rs.texels);
    for (int c = 0; c < 3; ++c) {
      double norm = 0, err = 0;
      for (const glm::dvec3& r : ref) norm += r[c] * r[c];
      norm = std::sqrt(norm);
      for (std::size_t k = 0; k < ref.size(); ++k)
        err = std::max(err, std::abs(fast[k][c] - ref[k][c]));
      ASSERT_GT(norm, 0.0) << what;
      const double rel = err / norm;
      worst = std::max(worst, rel);
      EXPECT_LE(rel, 1e-12) << what << " order " << order << " channel " << c;
    }
  }
  std::printf("%s: worst relative error over orders 1-8 %.3g\n", what, worst);
}

// A D×D angular probe (env_loader.h's kProbe) sampled from `src`; outside the disc black.
ImageRgb angularProbe(const EnvironmentMap& src, int side) {
  ImageRgb img(side, side);
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      const double u = 2.0 * (x + 0.5) / side - 1.0, v = 1.0 - 2.0 * (y + 0.5) / side;
      const double rho = std::sqrt(u * u + v * v);
      if (rho > 1.0 || rho == 0.0) continue;
      const double t = kPi * rho;
      const glm::dvec3 d(std::sin(t) * u / rho, std::sin(t) * v / rho, -std::cos(t));
      img.set(x, y, glm::vec3(core::sampleEnvironment(src, d)));
    }
  return img;
}

// A 4N×3N horizontal cross (env_loader.h's kHCross) of a cube.
ImageRgb horizontalCross(const EnvironmentMap& cube) {
  const int n = cube.cubeSize();
  ImageRgb img(4 * n, 3 * n);
  // Block (column, row) of each OpenGL face: +X, −X, +Y, −Y, +Z, −Z.
  const int at[6][2] = {{2, 1}, {0, 1}, {1, 0}, {1, 2}, {1, 1}, {3, 1}};
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        img.set(at[f][0] * n + i, at[f][1] * n + j, cube.faces[f].at(i, j));
  return img;
}

}  // namespace

TEST(ProjectionFast, EquirectThreeJsEvenWidth) {
  PENUMBRA_REQUIRE_DATA(path, "envmaps/pedestrian_overpass_1k.hdr");
  const EnvironmentMap env = load(path, bake::EnvLayout::kEquirect);
  ASSERT_EQ(env.equirect.width % 2, 0);
  expectAgreement(env, "pedestrian_overpass 1024x512");
}

TEST(ProjectionFast, EquirectThreeJsOddWidth) {
  // The real map without its last column and row: odd W takes the unfolded rows.
  PENUMBRA_REQUIRE_DATA(path, "envmaps/royal_esplanade_1k.hdr");
  const EnvironmentMap full = load(path, bake::EnvLayout::kEquirect);
  EnvironmentMap env;
  env.equirect = ImageRgb(full.equirect.width - 1, full.equirect.height - 1);
  for (int j = 0; j < env.equirect.height; ++j)
    for (int i = 0; i < env.equirect.width; ++i) env.equirect.set(i, j, full.equirect.at(i, j));
  expectAgreement(env, "royal_esplanade 1023x511");
}

TEST(ProjectionFast, EquirectOpenExrLatLong) {
  PENUMBRA_REQUIRE_DATA(path, "envmaps/StageEnvLatLong.exr");
  const EnvironmentMap env = load(path, bake::EnvLayout::kEquirect);
  ASSERT_EQ(env.mapping, core::EquirectMapping::kOpenExrLatLong);
  expectAgreement(env, "StageEnvLatLong 1000x500 (envmap=latlong)");
}

TEST(ProjectionFast, CubeFaces) {
  PENUMBRA_REQUIRE_DATA(dir, "envmaps/pisa_cube");
  const EnvironmentMap env = load(dir, bake::EnvLayout::kFaces);
  ASSERT_EQ(env.cubeSize(), 256);
  expectAgreement(env, "pisa cube 6x256^2");
}

TEST(ProjectionFast, HorizontalCross) {
  PENUMBRA_REQUIRE_DATA(path, "envmaps/royal_esplanade_1k.hdr");
  const EnvironmentMap src = load(path, bake::EnvLayout::kEquirect);
  test::TempDir dir;
  const std::string cross = dir.file("cross.exr");
  ASSERT_TRUE(bake::writeExrRgb(cross, horizontalCross(core::equirectToCube(src, 48))));
  const EnvironmentMap env = load(cross, bake::EnvLayout::kHCross);
  ASSERT_EQ(env.cubeSize(), 48);
  expectAgreement(env, "royal_esplanade hcross 192x144");
}

TEST(ProjectionFast, AngularProbeOddFaceSize) {
  // D = 92 gives a 23-texel cube: odd faces, whose centre row and column mirror onto themselves.
  PENUMBRA_REQUIRE_DATA(path, "envmaps/pedestrian_overpass_1k.hdr");
  const EnvironmentMap src = load(path, bake::EnvLayout::kEquirect);
  test::TempDir dir;
  const std::string probe = dir.file("probe.exr");
  ASSERT_TRUE(bake::writeExrRgb(probe, angularProbe(src, 92)));
  const EnvironmentMap env = load(probe, bake::EnvLayout::kProbe);
  ASSERT_EQ(env.cubeSize(), 23);
  expectAgreement(env, "pedestrian_overpass probe 92x92 -> 6x23^2");
}

TEST(ProjectionFast, TinyMaps) {
  // 1×1 faces, a 1-texel-wide and a 2×1 equirect: the folds' edge cases.
  EnvironmentMap cube;
  cube.kind = EnvironmentMap::Kind::kCube;
  for (int f = 0; f < 6; ++f) {
    cube.faces[f] = ImageRgb(1, 1);
    cube.faces[f].set(0, 0, glm::vec3(1.0f + f, 2.0f * f + 0.5f, 7.0f - f));
  }
  expectAgreement(cube, "1x1 faces");
  for (int w : {1, 2, 3}) {
    EnvironmentMap e;
    e.equirect = ImageRgb(w, 3);
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < w; ++i) e.equirect.set(i, j, glm::vec3(1.0f + i + 3 * j, 2.0f, 1.0f + j));
    expectAgreement(e, "tiny equirect");
  }
}
