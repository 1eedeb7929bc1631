// The per-face Haar transform against basis functions built in this test from the documented
// layout (inner products in long double), a hand-computed example, Parseval and round trips.
#include <penumbra/core/environment.h>
#include <penumbra/core/haar2d.h>
#include <penumbra/core/wavelet_cube.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace {

using namespace penumbra::core;

// ψ_k(i, j) from haar2d.h's layout description, written independently of haarSupport().
long double basis(int n, int k, int i, int j) {
  const int x = k % n, y = k / n;
  if (x == 0 && y == 0) return 1.0L / n;
  int s = 1;
  while (2 * s <= std::max(x, y)) s *= 2;
  const int size = n / s;
  const int a = x % s, b = y % s;
  const int x0 = a * size, y0 = b * size;
  if (i < x0 || i >= x0 + size || j < y0 || j >= y0 + size) return 0.0L;
  const bool right = i >= x0 + size / 2, bottom = j >= y0 + size / 2;
  const bool horizontal = x >= s && y < s, vertical = x < s && y >= s;
  int sign;
  if (horizontal)
    sign = right ? -1 : 1;
  else if (vertical)
    sign = bottom ? -1 : 1;
  else
    sign = (right != bottom) ? -1 : 1;
  return sign / static_cast<long double>(size);
}

std::vector<double> randomFace(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 3.0);
  std::vector<double> f(std::size_t(n) * n);
  for (double& v : f) v = u(rng);
  return f;
}

TEST(HaarTransform, PowerOfTwoSizes) {
  for (int n : {1, 2, 4, 64, 1024}) EXPECT_TRUE(isHaarSize(n)) << n;
  for (int n : {0, -2, 3, 6, 100, 2048}) EXPECT_FALSE(isHaarSize(n)) << n;
}

TEST(HaarTransform, HandExample2x2) {
  // Rows (1 2 / 3 4): average (1+2+3+4)/2 = 5, horizontal (1−2+3−4)/2 = −1,
  // vertical (1+2−3−4)/2 = −2, diagonal (1−2−3+4)/2 = 0.
  float f[4] = {1, 2, 3, 4};
  haarForward2d(f, 2);
  EXPECT_FLOAT_EQ(f[0], 5.0f);
  EXPECT_FLOAT_EQ(f[1], -1.0f);
  EXPECT_FLOAT_EQ(f[2], -2.0f);
  EXPECT_FLOAT_EQ(f[3], 0.0f);
}

TEST(HaarTransform, HandExampleImpulse4x4) {
  // Value 4 at texel (i, j) = (3, 0), top-right corner. By hand: scaling 4/4 = 1; level 1 (support
  // the whole face, amplitude 1/4): horizontal −1 (right half), vertical +1 (top), diagonal −1;
  // level 2, the 2×2 block with corner (2, 0) (amplitude 1/2): horizontal at (3, 0) −2,
  // vertical at (1, 2) +2, diagonal at (3, 2) −2. Everything else 0. Σ squares = 16 = 4².
  double f[16] = {};
  f[0 * 4 + 3] = 4.0;
  haarForward2d(f, 4);
  double expect[16] = {};
  expect[0] = 1;
  expect[1] = -1;          // (1, 0)
  expect[4] = 1;           // (0, 1)
  expect[5] = -1;          // (1, 1)
  expect[3] = -2;          // (3, 0)
  expect[2 * 4 + 1] = 2;   // (1, 2)
  expect[2 * 4 + 3] = -2;  // (3, 2)
  for (int k = 0; k < 16; ++k) EXPECT_NEAR(f[k], expect[k], 1e-15) << "k = " << k;
}

TEST(HaarTransform, MatchesExplicitBasisInnerProducts) {
  for (int n : {1, 2, 8, 64}) {
    const std::vector<double> face = randomFace(n, 7u + unsigned(n));
    std::vector<double> d = face;
    haarForward2d(d.data(), n);
    std::vector<float> f(face.begin(), face.end());
    haarForward2d(f.data(), n);
    for (int k = 0; k < n * n; ++k) {
      long double ref = 0;
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) ref += basis(n, k, i, j) * face[std::size_t(j) * n + i];
      const double scale = std::max(1.0, std::fabs(double(ref)));
      ASSERT_NEAR(d[k], double(ref), 1e-12 * scale * n) << "n " << n << " k " << k;
      ASSERT_NEAR(f[k], double(ref), 1e-5 * scale * n) << "n " << n << " k " << k;
    }
  }
}

TEST(HaarTransform, SampledBasisAt256) {
  const int n = 256;
  const std::vector<double> face = randomFace(n, 3);
  std::vector<double> d = face;
  haarForward2d(d.data(), n);
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> pick(0, n * n - 1);
  for (int t = 0; t < 300; ++t) {
    const int k = t < 4 ? t : pick(rng);
    long double ref = 0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) ref += basis(n, k, i, j) * face[std::size_t(j) * n + i];
    ASSERT_NEAR(d[k], double(ref), 1e-10 * std::max(1.0L, std::fabs(ref))) << "k " << k;
  }
}

TEST(HaarTransform, RoundTripAndParseval) {
  for (int n : {1, 2, 8, 64, 256}) {
    const std::vector<double> face = randomFace(n, 100u + unsigned(n));
    long double energy = 0;
    for (double v : face) energy += (long double)v * v;
    std::vector<double> d = face;
    std::vector<float> f(face.begin(), face.end());
    haarForward2d(d.data(), n);
    haarForward2d(f.data(), n);
    long double ed = 0, ef = 0;
    for (std::size_t k = 0; k < d.size(); ++k) {
      ed += (long double)d[k] * d[k];
      ef += (long double)f[k] * f[k];
    }
    EXPECT_NEAR(double(ed / energy), 1.0, 1e-13) << n;
    EXPECT_NEAR(double(ef / energy), 1.0, 1e-6) << n;
    haarInverse2d(d.data(), n);
    haarInverse2d(f.data(), n);
    double maxAbs = 0;
    for (double v : face) maxAbs = std::max(maxAbs, std::fabs(v));
    for (std::size_t k = 0; k < d.size(); ++k) {
      ASSERT_NEAR(d[k], face[k], 1e-12 * maxAbs) << n;
      ASSERT_NEAR(f[k], face[k], 1e-6 * maxAbs) << n;
    }
  }
}

TEST(HaarTransform, OrthonormalBasisVectors) {
  // The inverse of each unit coefficient vector is a basis function: check unit norm and mutual
  // orthogonality directly at N = 8.
  const int n = 8, m = n * n;
  std::vector<std::vector<double>> psi(m, std::vector<double>(m, 0.0));
  for (int k = 0; k < m; ++k) {
    psi[k][k] = 1.0;
    haarInverse2d(psi[k].data(), n);
  }
  for (int a = 0; a < m; ++a)
    for (int b = a; b < m; ++b) {
      double dot = 0;
      for (int t = 0; t < m; ++t) dot += psi[a][t] * psi[b][t];
      ASSERT_NEAR(dot, a == b ? 1.0 : 0.0, 1e-14) << a << " " << b;
    }
}

TEST(HaarTransform, SupportAreas) {
  EXPECT_EQ(haarSupportTexels(1, 0), 1u);
  EXPECT_EQ(haarSupportTexels(64, 0), 64u * 64u);     // scaling
  EXPECT_EQ(haarSupportTexels(64, 1), 64u * 64u);     // level-1 horizontal
  EXPECT_EQ(haarSupportTexels(64, 64 * 64 - 1), 4u);  // finest diagonal: 2×2 texels
  const HaarSupport s = haarSupport(8, 5 * 8 + 6);    // (x, y) = (6, 5): s = 4, diagonal
  EXPECT_EQ(s.size, 2);
  EXPECT_EQ(s.x0, 4);
  EXPECT_EQ(s.y0, 2);
  // Support area against the explicit basis: the number of texels where ψ_k ≠ 0.
  for (int n : {2, 8, 32})
    for (int k = 0; k < n * n; ++k) {
      unsigned count = 0;
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) count += basis(n, k, i, j) != 0.0L;
      ASSERT_EQ(haarSupportTexels(n, k), count) << n << " " << k;
    }
}

TEST(CubeWavelets, SupportSolidAnglesAreExactSums) {
  const int n = 16;
  const std::vector<double> omega = cubeSupportSolidAngles(n);
  const std::vector<float> texels = cubeSupportTexels(n);
  ASSERT_EQ(omega.size(), cubeWaveletCount(n));
  long double scalingSum = 0;
  for (int f = 0; f < 6; ++f) scalingSum += omega[std::size_t(f) * n * n];
  EXPECT_NEAR(double(scalingSum), 4.0 * M_PI, 1e-12);
  for (int k = 0; k < n * n; ++k) {
    long double sum = 0;
    unsigned count = 0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        if (basis(n, k, i, j) != 0.0L) {
          sum += cubeTexelSolidAngle(n, i, j);
          ++count;
        }
    for (int f = 0; f < 6; ++f) {
      ASSERT_NEAR(omega[std::size_t(f) * n * n + k], double(sum), 1e-14) << k;
      ASSERT_EQ(texels[std::size_t(f) * n * n + k], float(count));
    }
  }
}

TEST(CubeWavelets, FacesAreSeparateTrees) {
  // An impulse on face 2 touches only face 2's coefficients; its neighbours across every edge
  // of that face stay exactly zero.
  const int n = 8;
  std::vector<double> cube(cubeWaveletCount(n), 0.0);
  cube[2 * n * n + 0 * n + 7] = 1.0;  // an edge texel of +Y
  cubeHaarForward(cube.data(), n);
  for (int f = 0; f < 6; ++f) {
    double e = 0;
    for (int k = 0; k < n * n; ++k)
      e += cube[std::size_t(f) * n * n + k] * cube[std::size_t(f) * n * n + k];
    EXPECT_NEAR(e, f == 2 ? 1.0 : 0.0, 1e-15) << "face " << f;
  }
}

TEST(CubeWavelets, RgbTransformOfConstantCube) {
  const int n = 4;
  EnvironmentMap cube;
  cube.kind = EnvironmentMap::Kind::kCube;
  for (auto& f : cube.faces) {
    f = ImageRgb(n, n);
    for (std::size_t t = 0; t < f.texels(); ++t) {
      f.rgb[3 * t] = 2.0f;
      f.rgb[3 * t + 1] = 3.0f;
      f.rgb[3 * t + 2] = -1.0f;
    }
  }
  auto w = cubeHaarForwardRgb(cube);
  ASSERT_TRUE(w) << w.status().message();
  for (std::size_t j = 0; j < w->count(); ++j) {
    const bool scaling = j % (n * n) == 0;
    EXPECT_FLOAT_EQ(w->r[j], scaling ? 2.0f * n : 0.0f);
    EXPECT_FLOAT_EQ(w->g[j], scaling ? 3.0f * n : 0.0f);
    EXPECT_FLOAT_EQ(w->b[j], scaling ? -1.0f * n : 0.0f);
  }
}

TEST(CubeWavelets, RejectsBadLighting) {
  EnvironmentMap eq;
  eq.equirect = ImageRgb(8, 4);
  eq.source = "sky.hdr";
  auto a = cubeHaarForwardRgb(eq);
  ASSERT_FALSE(a);
  EXPECT_EQ(a.status().errorClass(), ErrorClass::kInvalidInput);
  EXPECT_NE(a.status().message().find("sky.hdr"), std::string::npos);
  EnvironmentMap cube;
  cube.kind = EnvironmentMap::Kind::kCube;
  for (auto& f : cube.faces) f = ImageRgb(6, 6);
  auto b = cubeHaarForwardRgb(cube);
  ASSERT_FALSE(b);
  EXPECT_NE(b.status().message().find("power of two"), std::string::npos);
}

}  // namespace
