// Converters checked against the published shader formulas, written out here:
//  - Ramamoorthi & Hanrahan 2001, eq. 13 (quadratic form with c1..c5) on RH-convention radiance;
//  - Filament's Irradiance_SphericalHarmonics (shaders/src/light_indirect.fs) for 3 bands and the
//    table of IndirectLight::Builder::irradiance() (filament/include/filament/IndirectLight.h);
//  - Unity's ShadeSH9 (UnityCG.cginc: SHEvalLinearL0L1 + SHEvalLinearL2) at Unity's directions
//    (x negated);
//  - three.js SphericalHarmonics3.getAt / getIrradianceAt (src/math/SphericalHarmonics3.js, r187),
//    with its 6-digit constants;
// and the frames: transformSh against the function it should equal, each placement against the
// direction it must send a map's centre to. The engines' own tools check the same in
// tests/cli/export_*_test.cpp.
#include <penumbra/core/rotation.h>
#include <penumbra/core/sh.h>
#include <penumbra/core/sh_convert.h>
#include <penumbra/core/sh_irradiance.h>

#include <gtest/gtest.h>
#include <glm/mat3x3.hpp>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace pc = penumbra::core;

namespace {

constexpr pc::MapReading kReadings[] = {pc::MapReading::kEquirectThreeJs,
                                        pc::MapReading::kEquirectOpenExrLatLong,
                                        pc::MapReading::kCube, pc::MapReading::kOther};

std::vector<glm::dvec3> randomRadiance(std::mt19937_64& rng, int order = 3) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<glm::dvec3> L(pc::shCount(order));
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

glm::dvec3 reconstruct(int order, const std::vector<glm::dvec3>& c, const glm::dvec3& d) {
  std::vector<double> y(pc::shCount(order));
  pc::shEvaluate(order, d, y.data());
  glm::dvec3 s(0);
  for (std::size_t i = 0; i < y.size(); ++i) s += c[i] * y[i];
  return s;
}

// Filament's shader polynomial (light_indirect.fs, 3 bands).
glm::dvec3 filamentShader(const std::array<glm::dvec3, 9>& s, const glm::dvec3& n) {
  return s[0] + s[1] * n.y + s[2] * n.z + s[3] * n.x + s[4] * (n.y * n.x) + s[5] * (n.y * n.z) +
         s[6] * (3 * n.z * n.z - 1) + s[7] * (n.z * n.x) + s[8] * (n.x * n.x - n.y * n.y);
}

// UnityCG.cginc ShadeSH9 for a Unity-space normal.
glm::dvec3 shadeSH9(const pc::UnityShConstants& u, const glm::dvec3& n) {
  const glm::dvec4* sha[3] = {&u.shAr, &u.shAg, &u.shAb};
  const glm::dvec4* shb[3] = {&u.shBr, &u.shBg, &u.shBb};
  const glm::dvec4 n1(n, 1.0);
  const glm::dvec4 vB(n.x * n.y, n.y * n.z, n.z * n.z, n.z * n.x);  // n.xyzz * n.yzzx
  const double vC = n.x * n.x - n.y * n.y;
  glm::dvec3 out;
  for (int c = 0; c < 3; ++c) {
    const glm::dvec4& a = *sha[c];
    const glm::dvec4& b = *shb[c];
    const double x1 = a.x * n1.x + a.y * n1.y + a.z * n1.z + a.w * n1.w;
    const double x2 = b.x * vB.x + b.y * vB.y + b.z * vB.z + b.w * vB.w;
    out[c] = x1 + x2 + u.shC[c] * vC;
  }
  return out;
}

// three.js SphericalHarmonics3.getAt and getIrradianceAt, constants as published there.
glm::dvec3 threeGetAt(const std::array<glm::dvec3, 9>& c, const glm::dvec3& n) {
  const double x = n.x, y = n.y, z = n.z;
  return c[0] * 0.282095 + c[1] * (0.488603 * y) + c[2] * (0.488603 * z) + c[3] * (0.488603 * x) +
         c[4] * (1.092548 * x * y) + c[5] * (1.092548 * y * z) +
         c[6] * (0.315392 * (3.0 * z * z - 1.0)) + c[7] * (1.092548 * x * z) +
         c[8] * (0.546274 * (x * x - y * y));
}
glm::dvec3 threeGetIrradianceAt(const std::array<glm::dvec3, 9>& c, const glm::dvec3& n) {
  const double x = n.x, y = n.y, z = n.z;
  return c[0] * 0.886227 + c[1] * (2.0 * 0.511664 * y) + c[2] * (2.0 * 0.511664 * z) +
         c[3] * (2.0 * 0.511664 * x) + c[4] * (2.0 * 0.429043 * x * y) +
         c[5] * (2.0 * 0.429043 * y * z) + c[6] * (0.743125 * z * z - 0.247708) +
         c[7] * (2.0 * 0.429043 * x * z) + c[8] * (0.429043 * (x * x - y * y));
}

glm::dmat3 randomOrthogonal(std::mt19937_64& rng, bool reflect) {
  std::normal_distribution<double> g;
  glm::dvec3 a(g(rng), g(rng), g(rng)), b(g(rng), g(rng), g(rng));
  a = glm::normalize(a);
  b = glm::normalize(b - a * glm::dot(a, b));
  glm::dmat3 q(a, b, glm::cross(a, b));
  return reflect ? -q : q;
}

// cmgen's line format (tools/cmgen/src/cmgen.cpp outputSh: std::fixed, precision 15, width 18).
std::string cmgenText(const std::vector<glm::dvec3>& v, const char* suffix) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const int l = pc::shBand(int(i)), m = int(i) - l * (l + 1);
    char buf[160];
    std::snprintf(buf, sizeof buf, "(%18.15f, %18.15f, %18.15f); // L%d%d%s\n", v[i].x, v[i].y,
                  v[i].z, l, m, suffix);
    s += buf;
  }
  return s;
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

TEST(ShConvert, TransformShCarriesTheFunctionAlongQ) {
  // g(ω) = f(Qᵀω) for rotations and reflections, order 5 (bands where the parity sign matters).
  std::mt19937_64 rng(24);
  double worst = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const int order = 5;
    const auto f = randomRadiance(rng, order);
    const glm::dmat3 Q = randomOrthogonal(rng, trial % 2 == 1);
    const auto g = pc::transformSh(order, f, Q);
    for (const glm::dvec3& w : normals(rng, 50)) {
      const glm::dvec3 want = reconstruct(order, f, glm::transpose(Q) * w);
      const glm::dvec3 got = reconstruct(order, g, w);
      for (int c = 0; c < 3; ++c) worst = std::fmax(worst, std::fabs(want[c] - got[c]));
    }
  }
  std::printf("[measured] transformSh vs f(Q^T w), order 5: %.3e\n", worst);
  EXPECT_LT(worst, 1e-11);
}

TEST(ShConvert, PlacementsSendEachMapCentreWhereTheEngineShowsIt) {
  const auto near = [](const glm::dvec3& a, const glm::dvec3& b) {
    return glm::length(a - b) < 1e-12;
  };
  // cmgen: a three.js-mapped equirect's centre (+X) shows at +Z; its u = 0.75 column (+Z, to the
  // right of the centre) at −X, which is to the right for a viewer facing +Z.
  const glm::dmat3 c = pc::cmgenPlacement(pc::MapReading::kEquirectThreeJs);
  EXPECT_TRUE(near(c * glm::dvec3(1, 0, 0), glm::dvec3(0, 0, 1)));
  EXPECT_TRUE(near(c * glm::dvec3(0, 0, 1), glm::dvec3(-1, 0, 0)));
  EXPECT_TRUE(near(c * glm::dvec3(0, 1, 0), glm::dvec3(0, 1, 0)));
  EXPECT_TRUE(pc::isProperRotation(c));
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(near(c[k], pc::rotationAboutY(-90)[k]));
    EXPECT_TRUE(near(pc::threeJsPlacement(pc::MapReading::kEquirectOpenExrLatLong)[k],
                     pc::rotationAboutY(90)[k]));
  }
  EXPECT_TRUE(
      near(pc::cmgenPlacement(pc::MapReading::kEquirectOpenExrLatLong) * glm::dvec3(0.3, 0.4, 0.5),
           glm::dvec3(0.3, 0.4, 0.5)));
  // Cubes: x mirrored, so no rotation could stand in for it.
  const glm::dmat3 m = pc::cmgenPlacement(pc::MapReading::kCube);
  EXPECT_TRUE(near(m * glm::dvec3(1, 2, 3), glm::dvec3(-1, 2, 3)));
  EXPECT_LT(glm::determinant(m), 0);
  // three.js: an OpenEXR lat-long centre (+Z) shows at three.js's equirect centre +X.
  EXPECT_TRUE(
      near(pc::threeJsPlacement(pc::MapReading::kEquirectOpenExrLatLong) * glm::dvec3(0, 0, 1),
           glm::dvec3(1, 0, 0)));
  EXPECT_TRUE(near(pc::threeJsPlacement(pc::MapReading::kEquirectThreeJs) * glm::dvec3(1, 0, 0),
                   glm::dvec3(1, 0, 0)));
  EXPECT_TRUE(near(pc::threeJsPlacement(pc::MapReading::kCube) * glm::dvec3(1, 2, 3),
                   glm::dvec3(-1, 2, 3)));
  EXPECT_TRUE(near(pc::unityFromGltf() * glm::dvec3(1, 2, 3), glm::dvec3(-1, 2, 3)));
  EXPECT_STREQ(pc::mapReadingName(pc::MapReading::kEquirectThreeJs), "equirect-threejs");
  EXPECT_STREQ(pc::mapReadingName(pc::MapReading::kCube), "cube");
}

TEST(ShConvert, FilamentShaderGivesIrradianceOverPiAtThePlacedDirection) {
  std::mt19937_64 rng(22);
  double worst = 0;
  for (pc::MapReading reading : kReadings) {
    const glm::dmat3 Q = pc::cmgenPlacement(reading);
    for (int trial = 0; trial < 10; ++trial) {
      const auto E = irradiance(randomRadiance(rng));
      const auto s = pc::toFilamentIrradiance(E, reading);
      for (const glm::dvec3& n : normals(rng, 200)) {
        const glm::dvec3 f = filamentShader(s, Q * n);
        const glm::dvec3 want = pc::evaluateIrradiance(3, E, n) / M_PI;
        for (int c = 0; c < 3; ++c) worst = std::fmax(worst, std::fabs(f[c] - want[c]));
      }
    }
  }
  std::printf("[measured] Filament shader formula at Q·n vs E(n)/pi: %.3e\n", worst);
  EXPECT_LT(worst, 1e-13);
}

TEST(ShConvert, FilamentQuarterTurnIsTheDocumentedCoefficientMap) {
  // docs/CONVENTIONS.md: for a three.js-mapped equirect, cmgen's values are Penumbra's placement's
  // f with bands 1 and 2 exchanged and signs flipped:
  // f' = (f0, f1, f3, −f2, −f5, f4, (f8 − f6)/2, −f7, (3f6 + f8)/2).
  std::mt19937_64 rng(27);
  const auto E = irradiance(randomRadiance(rng));
  const auto f = pc::toFilamentIrradiance(E, pc::MapReading::kOther);
  const auto g = pc::toFilamentIrradiance(E, pc::MapReading::kEquirectThreeJs);
  const glm::dvec3 want[9] = {
      f[0], f[1], f[3], -f[2], -f[5], f[4], (f[8] - f[6]) / 2.0, -f[7], (3.0 * f[6] + f[8]) / 2.0};
  for (int i = 0; i < 9; ++i)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(g[i][c], want[i][c], 1e-14) << i;
}

TEST(ShConvert, FilamentMatchesIndirectLightTable) {
  // IndirectLight.h's last column, (1/π)·A_l^m·Ĉ_l, is f_i for radiance L_i = 1.
  const double table[9] = {0.282095,  -0.325735, 0.325735,  -0.325735, 0.273137,
                           -0.273137, 0.078848,  -0.273137, 0.136569};
  const auto f = pc::toFilamentIrradiance(irradiance(std::vector<glm::dvec3>(9, glm::dvec3(1))),
                                          pc::MapReading::kOther);
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(f[i].y, table[i], 1e-6) << i;
}

TEST(ShConvert, FilamentLightAboveBrightensUp) {
  // A sky brighter at +Y must give Filament's n.y coefficient a positive sign in every placement
  // (each keeps +Y).
  std::vector<double> y(9);
  pc::shEvaluate(3, glm::dvec3(0, 1, 0), y.data());
  std::vector<glm::dvec3> L(9);
  for (int i = 0; i < 9; ++i) L[i] = glm::dvec3(y[i]);
  for (pc::MapReading reading : kReadings)
    EXPECT_GT(pc::toFilamentIrradiance(irradiance(L), reading)[1].x, 0.0);
}

TEST(ShConvert, UnityShadeSH9AtMirroredDirectionsGivesIrradianceOverPi) {
  std::mt19937_64 rng(23);
  double worst = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const auto E = irradiance(randomRadiance(rng));
    const pc::UnityShConstants u = pc::toUnity(E);
    EXPECT_EQ(u.shC.w, 1.0);
    for (const glm::dvec3& n : normals(rng, 200)) {
      const glm::dvec3 nUnity(-n.x, n.y, n.z);
      const glm::dvec3 got = shadeSH9(u, nUnity);
      const glm::dvec3 want = pc::evaluateIrradiance(3, E, n) / M_PI;
      for (int c = 0; c < 3; ++c) worst = std::fmax(worst, std::fabs(got[c] - want[c]));
    }
  }
  std::printf("[measured] Unity ShadeSH9(-x, y, z) vs E(x, y, z)/pi: %.3e\n", worst);
  EXPECT_LT(worst, 1e-13);
}

TEST(ShConvert, UnityLightAtGltfPlusXIsAtUnityMinusX) {
  std::vector<double> y(9);
  pc::shEvaluate(3, glm::dvec3(1, 0, 0), y.data());
  std::vector<glm::dvec3> L(9);
  for (int i = 0; i < 9; ++i) L[i] = glm::dvec3(y[i]);
  const pc::UnityShConstants u = pc::toUnity(irradiance(L));
  EXPECT_LT(u.shAr.x, 0.0);  // SHA.x multiplies n_U.x: brighter towards Unity's −x
  EXPECT_GT(shadeSH9(u, {-1, 0, 0}).x, shadeSH9(u, {1, 0, 0}).x);
}

TEST(ShConvert, ThreeJsGetAtAndGetIrradianceAtAtThePlacedDirection) {
  std::mt19937_64 rng(25);
  double worstL = 0, worstE = 0;
  for (pc::MapReading reading : kReadings) {
    const glm::dmat3 Q = pc::threeJsPlacement(reading);
    for (int trial = 0; trial < 10; ++trial) {
      const auto L = randomRadiance(rng);
      const auto E = irradiance(L);
      const auto t = pc::toThreeJs(L, reading);
      for (const glm::dvec3& n : normals(rng, 200)) {
        const glm::dvec3 gotL = threeGetAt(t, Q * n), wantL = reconstruct(3, L, n);
        const glm::dvec3 gotE = threeGetIrradianceAt(t, Q * n);
        const glm::dvec3 wantE = pc::evaluateIrradiance(3, E, n);
        for (int c = 0; c < 3; ++c) {
          worstL = std::fmax(worstL, std::fabs(gotL[c] - wantL[c]) / L[0][c]);
          worstE = std::fmax(worstE, std::fabs(gotE[c] - wantE[c]) / E[0][c]);
        }
      }
    }
  }
  std::printf("[measured] three.js getAt / getIrradianceAt at Q·n vs L(n) / E(n): %.3e / %.3e\n",
              worstL, worstE);
  // three.js publishes its constants to 6 digits (relative rounding ≤ 1e-6 per term).
  EXPECT_LT(worstL, 2e-6);
  EXPECT_LT(worstE, 2e-6);
}

TEST(ShConvert, CmgenTextOfEachKindReadsBackAsTheRadiance) {
  std::mt19937_64 rng(26);
  const auto L = randomRadiance(rng);
  const auto E = irradiance(L);
  const auto f = pc::toFilamentIrradiance(E, pc::MapReading::kOther);
  struct Case {
    std::string text;
    pc::CmgenSh::Kind kind;
  };
  const Case cases[] = {
      {cmgenText(L, ""), pc::CmgenSh::Kind::kRadiance},
      {cmgenText(E, ", irradiance"), pc::CmgenSh::Kind::kIrradiance},
      {cmgenText({f.begin(), f.end()}, ", irradiance, pre-scaled base"),
       pc::CmgenSh::Kind::kPreScaled},
  };
  for (const Case& c : cases) {
    pc::Expected<pc::CmgenSh> sh = pc::parseCmgenSh(c.text, "sh.txt");
    ASSERT_TRUE(sh) << sh.status().message();
    EXPECT_EQ(sh->kind, c.kind);
    EXPECT_EQ(sh->order, 3);
    const auto back = pc::cmgenShRadiance(*sh);
    ASSERT_EQ(back.size(), 9u);
    for (int i = 0; i < 9; ++i)
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[i][k], L[i][k], 1e-11) << i;
  }
  // Irradiance of 4 bands: band 3 (A_3 = 0) comes back as zero radiance.
  std::vector<glm::dvec3> e4(16, glm::dvec3(0.0));
  e4[0] = glm::dvec3(3.0);
  pc::Expected<pc::CmgenSh> sh4 = pc::parseCmgenSh(cmgenText(e4, ", irradiance"), "sh.txt");
  ASSERT_TRUE(sh4) << sh4.status().message();
  EXPECT_EQ(sh4->order, 4);
  const auto l4 = pc::cmgenShRadiance(*sh4);
  EXPECT_NEAR(l4[0].x, 3.0 / M_PI, 1e-15);
  EXPECT_EQ(l4[10].x, 0.0);
}

TEST(ShConvert, CmgenTextWhatCmgenWrote) {
  // Lines as Debian's cmgen 1.9.25 writes them (royal_esplanade_1k.hdr, --sh-shader), CRLF and a
  // trailing blank line included.
  const std::string text =
      "( 0.962922990322113,  0.783101916313171,  0.692297756671906); // L00, irradiance, "
      "pre-scaled base\r\n"
      "( 1.202694177627563,  1.024225354194641,  0.796712875366211); // L1-1, irradiance, "
      "pre-scaled base\r\n"
      "(-0.119863405823708, -0.081885561347008, -0.005593544803560); // L10, irradiance, "
      "pre-scaled base\n"
      "( 0.063238508999348,  0.089337810873985,  0.201409369707108); // L11, irradiance, "
      "pre-scaled base\n"
      "(-0.009039449505508,  0.039526343345642,  0.150486573576927); // L2-2, irradiance, "
      "pre-scaled base\n"
      "(-0.208958044648170, -0.149400413036346, -0.024568920955062); // L2-1, irradiance, "
      "pre-scaled base\n"
      "(-0.185339450836182, -0.152780234813690, -0.098005607724190); // L20, irradiance, "
      "pre-scaled base\n"
      "(-0.013292782008648,  0.009257554076612,  0.082799702882767); // L21, irradiance, "
      "pre-scaled base\n"
      "(-0.534928441047668, -0.421697169542313, -0.223737195134163); // L22, irradiance, "
      "pre-scaled base\n\n";
  pc::Expected<pc::CmgenSh> sh = pc::parseCmgenSh(text, "sh.txt");
  ASSERT_TRUE(sh) << sh.status().message();
  EXPECT_EQ(sh->kind, pc::CmgenSh::Kind::kPreScaled);
  EXPECT_DOUBLE_EQ(sh->values[8].z, -0.223737195134163);
  // f_0 is the mean irradiance over π: L00 = f_0·π/(K_0·π) = f_0/K_0.
  EXPECT_NEAR(pc::cmgenShRadiance(*sh)[0].x, 0.962922990322113 / 0.28209479177387814, 1e-12);
}

TEST(ShConvert, CmgenTextErrorsNameTheLine) {
  const std::vector<glm::dvec3> nine(9, glm::dvec3(1.0));
  std::string swapped = cmgenText(nine, "");
  swapped.replace(swapped.find("L1-1"), 4, "L11 ");
  std::string mixed = cmgenText(nine, "");
  mixed.replace(mixed.find("L10"), 3, "L10, irradiance");
  struct Case {
    std::string text, message;
  };
  const Case cases[] = {
      {"", "0 coefficients"},
      {"hello\n", "line 1: expected '(r, g, b); // Llm'"},
      {"(1, 2); // L00\n", "line 1: expected three numbers"},
      {"(1, 2, x); // L00\n", "line 1: expected three numbers"},
      {"(1, 2, 3, 4); // L00\n", "line 1: expected three numbers"},
      {"(nan, 2, 3); // L00\n", "line 1: non-finite"},
      {"(1, 2, 3); // L01\n", "line 1: label 'L01' where cmgen writes 'L00'"},
      {"(1, 2, 3); // L00, radiance\n", "line 1: unknown label"},
      {swapped, "line 2: label 'L11' where cmgen writes 'L1-1'"},
      {mixed, "line 3: label 'L10, irradiance' mixes kinds"},
      {cmgenText(std::vector<glm::dvec3>(8, glm::dvec3(1)), ""), "8 coefficients"},
      {cmgenText(std::vector<glm::dvec3>(81, glm::dvec3(1)), ""), "81 coefficients"},
      {cmgenText(std::vector<glm::dvec3>(4, glm::dvec3(1)), ", irradiance, pre-scaled base"),
       "pre-scaled coefficients come in 3 bands"},
  };
  for (const Case& c : cases) {
    pc::Expected<pc::CmgenSh> sh = pc::parseCmgenSh(c.text, "env/sh.txt");
    ASSERT_FALSE(sh) << c.text;
    EXPECT_EQ(sh.status().errorClass(), pc::ErrorClass::kInvalidInput);
    EXPECT_NE(sh.status().message().find("env/sh.txt: "), std::string::npos)
        << sh.status().message();
    EXPECT_NE(sh.status().message().find(c.message), std::string::npos) << sh.status().message();
  }
}

TEST(ShConvert, CmgenTextMutationsParseOrFailCleanly) {
  // The reader takes files from anywhere (scene environments): every mutation of a valid file
  // either parses into a consistent set or fails as invalid input naming the file. (Run under
  // ASan by ./build.sh asan.)
  std::mt19937_64 rng(28);
  const std::string valid = cmgenText(randomRadiance(rng), ", irradiance");
  std::uniform_int_distribution<int> byte(0, 255);
  int parsed = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string t = valid;
    const int edits = 1 + trial % 4;
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = std::size_t(rng() % (t.size() + 1));
      switch (rng() % 3) {
        case 0:
          if (at < t.size()) t[at] = char(byte(rng));
          break;
        case 1:
          t.insert(at, 1, "(),;/-.e0123456789 \nL"[rng() % 22]);
          break;
        default:
          t.erase(at, std::size_t(rng() % 40));
      }
    }
    pc::Expected<pc::CmgenSh> sh = pc::parseCmgenSh(t, "m.txt");
    if (sh) {
      ++parsed;
      ASSERT_EQ(sh->values.size(), std::size_t(sh->order * sh->order));
      for (const glm::dvec3& v : sh->values) ASSERT_TRUE(std::isfinite(v.x + v.y + v.z));
      ASSERT_EQ(pc::cmgenShRadiance(*sh).size(), sh->values.size());
    } else {
      ASSERT_EQ(sh.status().errorClass(), pc::ErrorClass::kInvalidInput);
      ASSERT_EQ(sh.status().message().rfind("m.txt: ", 0), 0u) << sh.status().message();
    }
  }
  std::printf("[measured] %d of 3000 mutated files still parsed\n", parsed);
}
