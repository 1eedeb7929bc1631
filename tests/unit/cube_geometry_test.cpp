// Cube geometry against independent references: texel solid angles by brute-force subdivision of
// the differential dΩ = du dv / (1 + u² + v²)^{3/2} in long double; face selection and (s, t)
// against the OpenGL specification's (sc, tc, ma) table written out here.
#include <penumbra/core/environment.h>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <random>

using namespace penumbra::core;

namespace {

constexpr long double kPiL = 3.141592653589793238462643383279502884L;

long double midpointTexelSolidAngle(int n, int i, int j, int k) {
  long double sum = 0;
  const long double h = 2.0L / n / k;
  for (int b = 0; b < k; ++b) {
    for (int a = 0; a < k; ++a) {
      const long double u = -1.0L + 2.0L * i / n + (a + 0.5L) * h;
      const long double v = -1.0L + 2.0L * j / n + (b + 0.5L) * h;
      const long double q = 1.0L + u * u + v * v;
      sum += h * h / (q * std::sqrt(q));
    }
  }
  return sum;
}

// Midpoint rule on k×k and 2k×2k sub-squares, Richardson-extrapolated (error O(k⁻⁴)).
long double bruteTexelSolidAngle(int n, int i, int j) {
  const int k = 64;
  return (4 * midpointTexelSolidAngle(n, i, j, 2 * k) - midpointTexelSolidAngle(n, i, j, k)) / 3;
}

// OpenGL 4.6 core, table 8.19: face, sc, tc, ma; s = (sc/|ma| + 1)/2, t = (tc/|ma| + 1)/2.
int glFace(const glm::dvec3& r, double* s, double* t) {
  const double ax = std::abs(r.x), ay = std::abs(r.y), az = std::abs(r.z);
  double sc, tc, ma;
  int face;
  if (ax >= ay && ax >= az) {
    if (r.x > 0) {
      face = 0;
      sc = -r.z;
      tc = -r.y;
    } else {
      face = 1;
      sc = r.z;
      tc = -r.y;
    }
    ma = ax;
  } else if (ay >= az) {
    if (r.y > 0) {
      face = 2;
      sc = r.x;
      tc = r.z;
    } else {
      face = 3;
      sc = r.x;
      tc = -r.z;
    }
    ma = ay;
  } else {
    if (r.z > 0) {
      face = 4;
      sc = r.x;
      tc = -r.y;
    } else {
      face = 5;
      sc = -r.x;
      tc = -r.y;
    }
    ma = az;
  }
  *s = 0.5 * (sc / ma + 1.0);
  *t = 0.5 * (tc / ma + 1.0);
  return face;
}

}  // namespace

TEST(CubeGeometry, TexelSolidAnglesMatchBruteForceSubdivision) {
  for (int n : {1, 2, 7, 32}) {
    for (int j = 0; j < n; j += std::max(1, n / 5)) {
      for (int i = 0; i < n; i += std::max(1, n / 7)) {
        const long double ref = bruteTexelSolidAngle(n, i, j);
        EXPECT_NEAR(cubeTexelSolidAngle(n, i, j), double(ref), 1e-9 * double(ref))
            << "n=" << n << " texel " << i << "," << j;
      }
    }
  }
}

TEST(CubeGeometry, TexelSolidAnglesSumTo4PiAndCentreCornerRatio) {
  for (int n : {1, 3, 64, 256}) {
    long double sum = 0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) sum += cubeTexelSolidAngle(n, i, j);
    EXPECT_NEAR(double(6 * sum), double(4 * kPiL), 1e-12) << "n=" << n;
  }
  // Centre texel ≈ (2/N)², corner ≈ (2/N)²/3^{3/2}: ratio → 3^{3/2} = 5.196 (PITFALLS.md).
  const int n = 256;
  const double ratio = cubeTexelSolidAngle(n, n / 2, n / 2) / cubeTexelSolidAngle(n, 0, 0);
  const double refRatio =
      double(bruteTexelSolidAngle(n, n / 2, n / 2) / bruteTexelSolidAngle(n, 0, 0));
  EXPECT_NEAR(ratio, refRatio, 1e-8);
  EXPECT_NEAR(ratio, std::pow(3.0, 1.5), 0.01 * std::pow(3.0, 1.5));
  EXPECT_GT(ratio, 5.1);
}

TEST(CubeGeometry, FaceSelectionMatchesOpenGlTable) {
  std::mt19937_64 rng(12345);
  std::normal_distribution<double> g;
  const int n = 64;
  for (int k = 0; k < 20000; ++k) {
    const glm::dvec3 d(g(rng), g(rng), g(rng));
    double s, t, u, v;
    const int face = glFace(d, &s, &t);
    const CubeFace ours = cubeFaceOf(d, &u, &v);
    ASSERT_EQ(static_cast<int>(ours), face);
    EXPECT_NEAR((u + 1) / 2, s, 1e-14);
    EXPECT_NEAR((v + 1) / 2, t, 1e-14);
  }
  // Every texel centre of every face goes back to its own texel (cubeFaceOf inverts cubeDirection).
  for (int f = 0; f < 6; ++f) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const glm::dvec3 d = cubeTexelDirection(static_cast<CubeFace>(f), n, i, j);
        EXPECT_NEAR(glm::length(d), 1.0, 1e-14);
        double s, t;
        ASSERT_EQ(glFace(d, &s, &t), f);
        ASSERT_EQ(int(std::floor(s * n)), i);
        ASSERT_EQ(int(std::floor(t * n)), j);
        double u, v;
        ASSERT_EQ(static_cast<int>(cubeFaceOf(d, &u, &v)), f);
        EXPECT_NEAR(u, 2.0 * (i + 0.5) / n - 1.0, 1e-13);
        EXPECT_NEAR(v, 2.0 * (j + 0.5) / n - 1.0, 1e-13);
      }
    }
  }
}

TEST(CubeGeometry, AxisDirectionsHitFaceCentres) {
  // The centre of each face looks along its axis; +X's image right edge (u = 1) is −Z (OpenGL).
  const glm::dvec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int f = 0; f < 6; ++f) {
    const glm::dvec3 c = cubeDirection(static_cast<CubeFace>(f), 0, 0);
    EXPECT_NEAR(glm::length(c - axes[f]), 0.0, 1e-15) << "face " << f;
  }
  EXPECT_LT(cubeDirection(CubeFace::kPosX, 1, 0).z, 0);
  EXPECT_LT(cubeDirection(CubeFace::kPosX, 0, 1).y, 0);  // row 0 at t = 0 is the top (+Y) side
  EXPECT_GT(cubeDirection(CubeFace::kPosY, 0, 1).z, 0);
}

// The shared per-size table is the formula texel by texel, bit for bit, at powers of two (cached)
// and other sizes (made per call), and the same table object is handed out twice.
TEST(CubeGeometry, FaceSolidAngleTableIsTheFormula) {
  for (int n : {1, 3, 16, 64, 100}) {
    const auto t = cubeFaceSolidAngles(n);
    ASSERT_EQ(t->size(), std::size_t(n) * n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        ASSERT_EQ((*t)[std::size_t(j) * n + i], cubeTexelSolidAngle(n, i, j)) << n;
  }
  EXPECT_EQ(cubeFaceSolidAngles(64).get(), cubeFaceSolidAngles(64).get());
}
