// ShRotation to l = 20: orthogonality and composition, including the gimbal-lock cases.
#include <penumbra/core/sh_rotation.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace pc = penumbra::core;

namespace {

constexpr int kOrder = 21;  // l = 0..20

glm::dmat3 axisAngle(glm::dvec3 a, double t) {
  a /= std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
  const double c = std::cos(t), s = std::sin(t), k = 1 - c;
  glm::dmat3 r;  // Rodrigues, r[col][row]
  r[0][0] = c + a.x * a.x * k, r[1][0] = a.x * a.y * k - a.z * s, r[2][0] = a.x * a.z * k + a.y * s;
  r[0][1] = a.y * a.x * k + a.z * s, r[1][1] = c + a.y * a.y * k, r[2][1] = a.y * a.z * k - a.x * s;
  r[0][2] = a.z * a.x * k - a.y * s, r[1][2] = a.z * a.y * k + a.x * s, r[2][2] = c + a.z * a.z * k;
  return r;
}

glm::dmat3 zyz(double alpha, double beta, double gamma) {
  return axisAngle({0, 0, 1}, alpha) * axisAngle({0, 1, 0}, beta) * axisAngle({0, 0, 1}, gamma);
}

std::vector<glm::dmat3> cases() {
  std::vector<glm::dmat3> out = {
      glm::dmat3(1.0),
      axisAngle({1, 0, 0}, M_PI / 2),
      axisAngle({1, 0, 0}, -M_PI / 2),
      axisAngle({0, 1, 0}, M_PI / 2),
      zyz(0.4, 0.0, 1.1),   // β = 0: α and γ about the same axis
      zyz(0.4, M_PI, 1.1),  // β = π
      zyz(-2.0, M_PI, 0.0),
      axisAngle({1, 1, 1}, 2 * M_PI / 3),  // cyclic permutation of the axes
      axisAngle({0, 0, 1}, M_PI),
  };
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  for (int i = 0; i < 6; ++i) out.push_back(axisAngle({u(rng), u(rng), u(rng)}, u(rng)));
  return out;
}

// max |BᵀB − I| over entries of band l's block.
double orthogonality(const pc::ShRotation& r, int l) {
  const int n = 2 * l + 1;
  const double* b = r.block(l);
  double worst = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      double s = 0;
      for (int k = 0; k < n; ++k) s += b[k * n + i] * b[k * n + j];
      worst = std::fmax(worst, std::fabs(s - (i == j)));
    }
  return worst;
}

}  // namespace

TEST(ShRotationNumeric, BlocksStayOrthogonalToBand20) {
  constexpr double kTol = 1e-10;  // per band, max entry of BᵀB − I
  double worst = 0;
  for (const glm::dmat3& R : cases()) {
    const pc::ShRotation rot(kOrder, R);
    for (int l = 0; l < kOrder; ++l) {
      const double e = orthogonality(rot, l);
      EXPECT_LT(e, kTol) << "l = " << l;
      if (!(e <= worst)) worst = e;
    }
  }
  std::printf("[measured] max |B^T B - I| to l=20: %.3e\n", worst);
}

TEST(ShRotationNumeric, ComposesToBand20) {
  constexpr double kTol = 1e-10;  // max entry of R(a)·R(b) − R(ab), per band
  const auto cs = cases();
  double worst = 0;
  for (std::size_t i = 0; i < cs.size(); ++i) {
    for (std::size_t j = 0; j < cs.size(); j += 2) {
      const pc::ShRotation a(kOrder, cs[i]), b(kOrder, cs[j]), ab(kOrder, cs[i] * cs[j]);
      for (int l = 0; l < kOrder; ++l) {
        const int n = 2 * l + 1;
        const double *pa = a.block(l), *pb = b.block(l), *pab = ab.block(l);
        for (int r = 0; r < n; ++r)
          for (int c = 0; c < n; ++c) {
            double s = 0;
            for (int k = 0; k < n; ++k) s += pa[r * n + k] * pb[k * n + c];
            const double e = std::fabs(s - pab[r * n + c]);
            if (!(e <= worst)) worst = e;
          }
      }
    }
  }
  std::printf("[measured] max |R(a)R(b) - R(ab)| to l=20: %.3e\n", worst);
  EXPECT_LT(worst, kTol);
}

TEST(ShRotationNumeric, IdentityIsIdentity) {
  const pc::ShRotation rot(kOrder, glm::dmat3(1.0));
  for (int l = 0; l < kOrder; ++l) {
    const int n = 2 * l + 1;
    for (int i = 0; i < n * n; ++i)
      EXPECT_NEAR(rot.block(l)[i], (i / n == i % n) ? 1.0 : 0.0, 1e-14) << "l = " << l;
  }
}

// Rotation by π about z multiplies Y_lm by (−1)^m: a closed form at every band.
TEST(ShRotationNumeric, HalfTurnAboutZ) {
  const pc::ShRotation rot(kOrder, glm::dmat3(-1, 0, 0, 0, -1, 0, 0, 0, 1));
  for (int l = 0; l < kOrder; ++l) {
    const int n = 2 * l + 1;
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) {
        const double want = a == b ? (((a - l) & 1) ? -1.0 : 1.0) : 0.0;
        EXPECT_NEAR(rot.block(l)[a * n + b], want, 1e-12) << "l = " << l;
      }
  }
}
