// Equirect geometry: solid angles against brute-force integration of cos(e) de da (long double);
// OpenEXR lat-long directions against Imf::LatLongMap; resampling round trips and a light at a
// known direction on each cube face against the OpenGL face table.
#include <penumbra/core/environment.h>

#include <ImathBox.h>
#include <ImfEnvmap.h>
#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

using namespace penumbra::core;

namespace {
constexpr long double kPiL = 3.141592653589793238462643383279502884L;

// ∫∫ cos e de da over [eBottom, eTop] × [0, dA] by a midpoint rule with k cells.
long double bruteBand(long double eTop, long double eBottom, long double dA, int k) {
  long double s = 0;
  const long double h = (eTop - eBottom) / k;
  for (int m = 0; m < k; ++m) s += std::cos(eBottom + (m + 0.5L) * h) * h;
  return s * dA;
}
}  // namespace

TEST(EquirectGeometry, ThreeJsSolidAnglesMatchBruteForceAndSumTo4Pi) {
  const int w = 64, h = 32;
  long double sum = 0;
  for (int j = 0; j < h; ++j) {
    const long double eTop = kPiL * (0.5L - (long double)j / h);
    const long double eBottom = kPiL * (0.5L - (long double)(j + 1) / h);
    const long double ref = bruteBand(eTop, eBottom, 2 * kPiL / w, 4096);
    for (int i = 0; i < w; ++i) {
      const double got = equirectTexelSolidAngle(EquirectMapping::kThreeJs, w, h, i, j);
      EXPECT_NEAR(got, double(ref), 1e-9 * double(ref)) << i << "," << j;
      sum += got;
    }
  }
  EXPECT_NEAR(double(sum), double(4 * kPiL), 1e-12);
}

TEST(EquirectGeometry, OpenExrSolidAnglesMatchBruteForceAndSumTo4Pi) {
  const int w = 41, h = 21;
  long double sum = 0;
  for (int j = 0; j < h; ++j) {
    // The cell around sample row j spans latitudes of rows j ± 1/2, clipped at the poles.
    const long double top = std::min(kPiL / 2, -kPiL * ((j - 0.5L) / (h - 1) - 0.5L));
    const long double bottom = std::max(-kPiL / 2, -kPiL * ((j + 0.5L) / (h - 1) - 0.5L));
    for (int i = 0; i < w; ++i) {
      const long double dLon = (i == 0 || i == w - 1 ? 0.5L : 1.0L) * 2 * kPiL / (w - 1);
      const long double ref = bruteBand(top, bottom, dLon, 4096);
      const double got = equirectTexelSolidAngle(EquirectMapping::kOpenExrLatLong, w, h, i, j);
      EXPECT_NEAR(got, double(ref), 1e-9 * double(ref)) << i << "," << j;
      sum += got;
    }
  }
  EXPECT_NEAR(double(sum), double(4 * kPiL), 1e-12);
}

TEST(EquirectGeometry, ThreeJsDirectionsFollowTheDesignFormula) {
  const int w = 16, h = 8;
  // Image centre looks along +X, top row is +Y, and a quarter turn to the right of centre is +Z.
  EXPECT_GT(equirectTexelDirection(EquirectMapping::kThreeJs, w, h, w / 2, h / 2).x, 0.9);
  EXPECT_GT(equirectTexelDirection(EquirectMapping::kThreeJs, w, h, 3, 0).y, 0.98);
  const glm::dvec3 q = equirectTexelDirection(EquirectMapping::kThreeJs, w, h, 3 * w / 4, h / 2);
  EXPECT_GT(q.z, 0.9);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const glm::dvec3 d = equirectTexelDirection(EquirectMapping::kThreeJs, w, h, i, j);
      const glm::dvec2 p = equirectPixelOf(EquirectMapping::kThreeJs, w, h, d);
      EXPECT_NEAR(p.x, i + 0.5, 1e-9);
      EXPECT_NEAR(p.y, j + 0.5, 1e-9);
    }
  }
}

TEST(EquirectGeometry, OpenExrLatLongEqualsImfLatLongMap) {
  const int w = 100, h = 50;
  const Imath::Box2i dw(Imath::V2i(0, 0), Imath::V2i(w - 1, h - 1));
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const Imath::V3f ref = Imf::LatLongMap::direction(dw, Imath::V2f(float(i), float(j)));
      const glm::dvec3 d = equirectTexelDirection(EquirectMapping::kOpenExrLatLong, w, h, i, j);
      EXPECT_NEAR(d.x, ref.x, 2e-6);
      EXPECT_NEAR(d.y, ref.y, 2e-6);
      EXPECT_NEAR(d.z, ref.z, 2e-6);
      if (j > 0 && j < h - 1 && i > 0 && i < w - 1) {
        const Imath::V2f pref = Imf::LatLongMap::pixelPosition(dw, ref);
        const glm::dvec2 p = equirectPixelOf(EquirectMapping::kOpenExrLatLong, w, h, d);
        EXPECT_NEAR(p.x, pref.x, 1e-3);
        EXPECT_NEAR(p.y, pref.y, 1e-3);
      }
    }
  }
}

namespace {
// The three.js texel of direction d, computed from the design formula (not equirectPixelOf).
void threeJsTexel(const glm::dvec3& d, int w, int h, int* i, int* j) {
  const double a = std::atan2(d.z, d.x), e = std::asin(d.y);
  *i = std::min(w - 1, int(std::floor((a / (2 * M_PI) + 0.5) * w)));
  *j = std::min(h - 1, int(std::floor((0.5 - e / M_PI) * h)));
}
}  // namespace

TEST(EnvironmentResample, LightOnEachFaceLandsOnTheOpenGlTexel) {
  const int w = 512, h = 256, n = 32;
  // One direction per face, off-centre so that a flipped axis would move the texel.
  const glm::dvec3 dirs[6] = {{1, 0.3, -0.5},   {-1, -0.4, 0.2}, {0.35, 1, -0.25},
                              {-0.3, -1, 0.45}, {0.2, 0.4, 1},   {-0.45, -0.3, -1}};
  for (int f = 0; f < 6; ++f) {
    const glm::dvec3 d = glm::normalize(dirs[f]);
    EnvironmentMap env;
    env.equirect = ImageRgb(w, h);
    int i, j;
    threeJsTexel(d, w, h, &i, &j);
    env.equirect.set(i, j, glm::vec3(1000.0f));
    const EnvironmentMap cube = equirectToCube(env, n, 4);
    // OpenGL table: +X: (sc, tc) = (−z, −y); −X: (z, −y); +Y: (x, z); −Y: (x, −z); +Z: (x, −y); −Z:
    // (−x, −y).
    const double sc[6] = {-d.z, d.z, d.x, d.x, d.x, -d.x};
    const double tc[6] = {-d.y, -d.y, d.z, -d.z, -d.y, -d.y};
    const double ma[6] = {d.x, -d.x, d.y, -d.y, d.z, -d.z};
    const int ei = int(std::floor((sc[f] / ma[f] + 1) / 2 * n));
    const int ej = int(std::floor((tc[f] / ma[f] + 1) / 2 * n));
    int bf = -1, bi = -1, bj = -1;
    float best = 0;
    for (int g = 0; g < 6; ++g)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x)
          if (cube.faces[g].at(x, y).x > best) {
            best = cube.faces[g].at(x, y).x;
            bf = g, bi = x, bj = y;
          }
    EXPECT_EQ(bf, f);
    EXPECT_NEAR(bi, ei, 1) << "face " << f;
    EXPECT_NEAR(bj, ej, 1) << "face " << f;
  }
}

TEST(EnvironmentResample, EquirectCubeEquirectRoundTrip) {
  // A smooth map (a few low-order terms of direction) survives equirect → cube → equirect.
  const int w = 256, h = 128;
  EnvironmentMap env;
  env.equirect = ImageRgb(w, h);
  auto f = [](const glm::dvec3& d) {
    return glm::dvec3(2.0 + d.x + 0.5 * d.y * d.z, 1.5 + 0.7 * d.y - 0.3 * d.x * d.x,
                      1.0 + 0.2 * d.z);
  };
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      env.equirect.set(i, j,
                       glm::vec3(f(equirectTexelDirection(EquirectMapping::kThreeJs, w, h, i, j))));
  const EnvironmentMap cube = equirectToCube(env, 64, 2);
  const EnvironmentMap back = cubeToEquirect(cube, w, h, 2);
  double maxErr = 0, sumErr = 0;
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const glm::dvec3 e = glm::dvec3(back.equirect.at(i, j)) - glm::dvec3(env.equirect.at(i, j));
      const double err = std::max({std::abs(e.x), std::abs(e.y), std::abs(e.z)});
      maxErr = std::max(maxErr, err);
      sumErr += err;
    }
  }
  EXPECT_LT(maxErr, 0.02);
  EXPECT_LT(sumErr / (w * h), 2e-3);
  // Direct lookups in the cube match the analytic function at texel centres.
  for (int k = 0; k < 6; ++k) {
    const glm::dvec3 d = cubeTexelDirection(static_cast<CubeFace>(k), 64, 10, 50);
    EXPECT_NEAR(glm::length(sampleEnvironment(cube, d) - f(d)), 0.0, 0.01);
  }
}
