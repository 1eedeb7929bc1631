// Converters checked against the published shader formulas, written out here:
//  - Ramamoorthi & Hanrahan 2001, eq. 13 (quadratic form with c1..c5) on RH-convention radiance;
//  - Filament's Irradiance_SphericalHarmonics (shaders/src/light_indirect.fs) for 3 bands;
//  - Unity's ShadeSH9 (UnityCG.cginc: SHEvalLinearL0L1 + SHEvalLinearL2).
#include <penumbra/core/sh.h>
#include <penumbra/core/sh_convert.h>
#include <penumbra/core/sh_irradiance.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace pc = penumbra::core;

namespace {

std::vector<glm::dvec3> randomRadiance(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<glm::dvec3> L(9);
  for (auto& v : L) v = glm::dvec3(u(rng), u(rng), u(rng));
  L[0] += glm::dvec3(4.0);
  return L;
}

std::vector<glm::dvec3> irradiance(const std::vector<glm::dvec3>& L) {
  return pc::irradianceFromRadiance(3, L, pc::shWindowFactors(pc::ShWindow::kNone, 3, 0));
}

std::vector<glm::dvec3> normals(std::mt19937_64& rng, int count) {
  std::normal_distribution<double> g;
  std::vector<glm::dvec3> out = {{1, 0, 0},  {0, 1, 0},  {0, 0, 1},
                                 {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
  for (int i = 0; i < count; ++i) {
    glm::dvec3 n(g(rng), g(rng), g(rng));
    out.push_back(n / std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z));
  }
  return out;
}

}  // namespace

TEST(ShConvert, RamamoorthiHanrahanQuadraticForm) {
  const double c1 = 0.429043, c2 = 0.511664, c3 = 0.743125, c4 = 0.886227, c5 = 0.247708;
  std::mt19937_64 rng(21);
  double worst = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const auto L = randomRadiance(rng);
    const auto r = pc::toRamamoorthiHanrahan(L);
    ASSERT_EQ(r.size(), 9u);
    const auto E = irradiance(L);
    // RH01 index names: L00, L1-1, L10, L11, L2-2, L2-1, L20, L21, L22 = r[0..8].
    for (const glm::dvec3& n : normals(rng, 200)) {
      const double x = n.x, y = n.y, z = n.z;
      const glm::dvec3 rh = c1 * r[8] * (x * x - y * y) + c3 * r[6] * z * z + c4 * r[0] -
                            c5 * r[6] + 2 * c1 * (r[4] * x * y + r[7] * x * z + r[5] * y * z) +
                            2 * c2 * (r[3] * x + r[1] * y + r[2] * z);
      const glm::dvec3 ours = pc::evaluateIrradiance(3, E, n);
      for (int c = 0; c < 3; ++c)
        worst = std::fmax(worst, std::fabs(rh[c] - ours[c]) / std::fabs(L[0][c]));
    }
  }
  std::printf("[measured] RH01 quadratic form vs evaluateIrradiance (relative to L00): %.3e\n",
              worst);
  EXPECT_LT(worst, 5e-6);  // c1..c5 are published to 6 digits
}

TEST(ShConvert, RamamoorthiHanrahanNegatesOddM) {
  std::vector<glm::dvec3> c(25);
  for (int i = 0; i < 25; ++i) c[i] = glm::dvec3(i + 1.0);
  const auto r = pc::toRamamoorthiHanrahan(c);
  for (int l = 0; l < 5; ++l)
    for (int m = -l; m <= l; ++m) {
      const int i = pc::shIndex(l, m);
      EXPECT_EQ(r[i].x, (m % 2 != 0 ? -1.0 : 1.0) * c[i].x) << l << "," << m;
    }
  // A light at +x: in RH's basis (no phase) Y_11 = +0.488603·x, so L11 > 0.
  std::vector<double> y(9);
  pc::shEvaluate(3, glm::dvec3(1, 0, 0), y.data());
  std::vector<glm::dvec3> L(9);
  for (int i = 0; i < 9; ++i) L[i] = glm::dvec3(y[i]);
  EXPECT_NEAR(pc::toRamamoorthiHanrahan(L)[3].x, 0.488603, 1e-6);
}

TEST(ShConvert, FilamentShaderGivesIrradianceOverPi) {
  std::mt19937_64 rng(22);
  double worst = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const auto E = irradiance(randomRadiance(rng));
    const auto s = pc::toFilamentIrradiance(E);
    for (const glm::dvec3& n : normals(rng, 200)) {
      const glm::dvec3 f = s[0] + s[1] * n.y + s[2] * n.z + s[3] * n.x + s[4] * (n.y * n.x) +
                           s[5] * (n.y * n.z) + s[6] * (3 * n.z * n.z - 1) + s[7] * (n.z * n.x) +
                           s[8] * (n.x * n.x - n.y * n.y);
      const glm::dvec3 want = pc::evaluateIrradiance(3, E, n) / M_PI;
      for (int c = 0; c < 3; ++c) worst = std::fmax(worst, std::fabs(f[c] - want[c]));
    }
  }
  std::printf("[measured] Filament shader formula vs E/pi: %.3e\n", worst);
  EXPECT_LT(worst, 1e-13);
}

TEST(ShConvert, FilamentLightAboveBrightensUp) {
  // A sky brighter at +Y must give Filament's n.y coefficient a positive sign.
  std::vector<double> y(9);
  pc::shEvaluate(3, glm::dvec3(0, 1, 0), y.data());
  std::vector<glm::dvec3> L(9);
  for (int i = 0; i < 9; ++i) L[i] = glm::dvec3(y[i]);
  EXPECT_GT(pc::toFilamentIrradiance(irradiance(L))[1].x, 0.0);
}

TEST(ShConvert, UnityShadeSH9GivesIrradianceOverPi) {
  std::mt19937_64 rng(23);
  double worst = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const auto E = irradiance(randomRadiance(rng));
    const pc::UnityShConstants u = pc::toUnity(E);
    const glm::dvec4* sha[3] = {&u.shAr, &u.shAg, &u.shAb};
    const glm::dvec4* shb[3] = {&u.shBr, &u.shBg, &u.shBb};
    for (const glm::dvec3& n : normals(rng, 200)) {
      const glm::dvec4 n1(n, 1.0);
      const glm::dvec4 vB(n.x * n.y, n.y * n.z, n.z * n.z, n.z * n.x);  // n.xyzz * n.yzzx
      const double vC = n.x * n.x - n.y * n.y;
      const glm::dvec3 want = pc::evaluateIrradiance(3, E, n) / M_PI;
      for (int c = 0; c < 3; ++c) {
        const glm::dvec4& a = *sha[c];
        const glm::dvec4& b = *shb[c];
        const double x1 = a.x * n1.x + a.y * n1.y + a.z * n1.z + a.w * n1.w;
        const double x2 = b.x * vB.x + b.y * vB.y + b.z * vB.z + b.w * vB.w;
        const double x3 = u.shC[c] * vC;
        worst = std::fmax(worst, std::fabs(x1 + x2 + x3 - want[c]));
      }
    }
  }
  std::printf("[measured] Unity ShadeSH9 vs E/pi: %.3e\n", worst);
  EXPECT_LT(worst, 1e-13);
}
