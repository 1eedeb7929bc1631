// BRDF lobes against formulas written independently here (GGX through Heitz's Λ form of the
// height-correlated Smith term), reciprocity and energy by quadrature; BRDF tables against texel
// values computed here; the row-major sparse store: round trip, quantization bound, top-k, zeros.
#include <penumbra/core/brdf_table.h>
#include <penumbra/core/environment.h>
#include <penumbra/core/glossy_brdf.h>
#include <penumbra/core/haar_rows.h>
#include <penumbra/core/wavelet_cube.h>
#include <penumbra/core/wavelet_quantize.h>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <vector>

namespace {

using namespace penumbra::core;
constexpr double kPi = 3.14159265358979323846;

glm::dvec3 randomUnit(std::mt19937& rng) {
  std::normal_distribution<double> g;
  return glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
}

// ∫ f(l → v) (n·l) dl over the hemisphere of n = +Z, by a 400×800 midpoint rule in (θ, φ).
double directionalAlbedo(const BrdfLobe& lobe, const glm::dvec3& v) {
  const int nt = 400, np = 800;
  double sum = 0;
  for (int a = 0; a < nt; ++a) {
    const double t = (a + 0.5) * (kPi / 2) / nt;
    for (int b = 0; b < np; ++b) {
      const double p = (b + 0.5) * 2 * kPi / np;
      const glm::dvec3 l(std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t));
      sum += evaluateBrdf(lobe, glm::dvec3(0, 0, 1), l, v) * std::cos(t) * std::sin(t);
    }
  }
  return sum * (kPi / 2 / nt) * (2 * kPi / np);
}

TEST(GlossyBrdf, LambertIsOneOverPiAndConservesEnergy) {
  BrdfLobe l;
  EXPECT_DOUBLE_EQ(evaluateBrdf(l, {0, 0, 1}, glm::normalize(glm::dvec3(1, 0, 1)), {0, 0, 1}),
                   1 / kPi);
  EXPECT_EQ(evaluateBrdf(l, {0, 0, 1}, {0, 0, -1}, {0, 0, 1}), 0.0);
  EXPECT_NEAR(directionalAlbedo(l, {0, 0, 1}), 1.0, 1e-5);
}

TEST(GlossyBrdf, BlinnPhongPeakAndNormalisation) {
  BrdfLobe l;
  l.model = BrdfModel::kBlinnPhong;
  l.exponent = 64;
  // h = n: the peak (e + 8)/(8π).
  const glm::dvec3 v = glm::normalize(glm::dvec3(0.3, 0, 1)), r(-v.x, -v.y, v.z);
  EXPECT_NEAR(evaluateBrdf(l, {0, 0, 1}, r, v), 72 / (8 * kPi), 1e-12);
  // The (e + 8)/(8π) factor keeps the normal-incidence albedo near 1 (a known approximation:
  // it is exact for neither, within 10% for e >= 8).
  EXPECT_NEAR(directionalAlbedo(l, {0, 0, 1}), 1.0, 0.1);
}

// GGX with G2 = 1/(1 + Λ(l) + Λ(v)), Λ(x) = (−1 + √(1 + α² tan²θ_x))/2 (Heitz 2014, eq. 99),
// f = D·G2·F/(4 n·l n·v).
double ggxReference(double roughness, double f0, const glm::dvec3& n, const glm::dvec3& l,
                    const glm::dvec3& v) {
  const double a = roughness * roughness;
  const glm::dvec3 h = glm::normalize(l + v);
  const double nh = glm::dot(n, h), nl = glm::dot(n, l), nv = glm::dot(n, v);
  const double cos2 = nh * nh, tan2h = (1 - cos2) / cos2;
  const double d = 1.0 / (kPi * a * a * cos2 * cos2 * std::pow(1 + tan2h / (a * a), 2));
  auto lambda = [&](double c) { return (-1 + std::sqrt(1 + a * a * (1 - c * c) / (c * c))) / 2; };
  const double g2 = 1 / (1 + lambda(nl) + lambda(nv));
  const double f = f0 + (1 - f0) * std::pow(1 - glm::dot(v, h), 5);
  return d * g2 * f / (4 * nl * nv);
}

TEST(GlossyBrdf, GgxEqualsTheLambdaForm) {
  std::mt19937 rng(3);
  const glm::dvec3 n(0, 1, 0);
  double previousAlbedo = 1.0;
  for (float rough : {0.05f, 0.2f, 0.5f, 1.0f}) {
    BrdfLobe g;
    g.model = BrdfModel::kGgx;
    g.roughness = rough;
    g.f0 = 0.3f;
    for (int k = 0; k < 200; ++k) {
      glm::dvec3 l = randomUnit(rng), v = randomUnit(rng);
      if (glm::dot(l, n) < 0.05) l = glm::reflect(l, n);
      if (glm::dot(v, n) < 0.05) v = glm::reflect(v, n);
      if (glm::dot(l, n) < 0.05 || glm::dot(v, n) < 0.05) continue;
      const double ref = ggxReference(rough, double(g.f0), n, l, v);
      EXPECT_NEAR(evaluateBrdf(g, n, l, v), ref, 1e-9 * ref + 1e-12) << rough;
      // Reciprocity.
      EXPECT_NEAR(evaluateBrdf(g, n, l, v), evaluateBrdf(g, n, v, l), 1e-9 * ref + 1e-12);
    }
    // Smith shadowing loses energy but never adds it (F = 1), and loses more the rougher the
    // surface (single scattering, Kulla & Conty 2017). 0.05 is too sharp for this quadrature.
    if (rough < 0.2f) continue;
    g.f0 = 1.0f;
    const double albedo = directionalAlbedo(g, glm::normalize(glm::dvec3(0.5, 0, 1)));
    EXPECT_LT(albedo, previousAlbedo) << rough;
    previousAlbedo = albedo;
    std::cout << "GGX roughness " << rough << ": directional albedo " << albedo << "\n";
  }
}

TEST(GlossyBrdf, LobesAreValidated) {
  BrdfLobe g;
  g.model = BrdfModel::kGgx;
  g.roughness = 0.01f;
  EXPECT_NE(validateBrdfLobe(g).message().find("roughness"), std::string::npos);
  g.roughness = 0.5f;
  g.tint = glm::vec3(1.5f, 0, 0);
  EXPECT_NE(validateBrdfLobe(g).message().find("tint"), std::string::npos);
  g.tint = glm::vec3(std::numeric_limits<float>::quiet_NaN());
  EXPECT_FALSE(validateBrdfLobe(g));
  BrdfLobe p;
  p.model = BrdfModel::kBlinnPhong;
  p.exponent = -1;
  EXPECT_NE(validateBrdfLobe(p).message().find("exponent"), std::string::npos);
  p.model = static_cast<BrdfModel>(7);
  EXPECT_NE(validateBrdfLobe(p).message().find("model 7"), std::string::npos);
}

TEST(BrdfTable, SlotsRoundTripAndFollowTheFaceTable) {
  for (int m : {1, 2, 4, 8}) {
    for (std::uint32_t s = 0; s < 6u * m * m; ++s)
      EXPECT_EQ(cubeSlotOf(cubeSlotDirection(s, m), m), s) << m;
  }
  // +X face, u = −z: a direction just towards −Z of +X is in the right half (i = 1 at m = 2).
  EXPECT_EQ(cubeSlotOf(glm::normalize(glm::dvec3(1, 0.1, -0.2)), 2), 1u);
  EXPECT_EQ(cubeSlotOf(glm::dvec3(0, -1, 0), 1), 3u);  // −Y
}

TEST(BrdfTable, EntriesAreTheCosineWeightedBrdfInTexels) {
  BrdfTableLayout layout;
  layout.faceSize = 8;
  layout.normalFaceSize = 2;
  layout.viewFaceSize = 1;
  BrdfLobe g;
  g.model = BrdfModel::kGgx;
  g.roughness = 0.4f;
  HaarRowsOptions o;
  o.quantize = false;
  Expected<BrdfTable> t = buildBrdfTable(g, layout, o);
  ASSERT_TRUE(t) << t.status().message();
  ASSERT_EQ(t->rows.rows, 24u * 6u);
  const HaarRowsView view = viewOf(t->rows);
  std::vector<float> dense(cubeWaveletCount(8));
  for (std::uint32_t e = 0; e < t->rows.rows; ++e) {
    view.expandRow(e, dense.data());
    cubeHaarInverse(dense.data(), 8);
    const glm::dvec3 n = cubeSlotDirection(e / 6, 2), v = cubeSlotDirection(e % 6, 1);
    double sum = 0;
    for (int f = 0; f < 6; ++f)
      for (int j = 0; j < 8; ++j)
        for (int i = 0; i < 8; ++i) {
          const glm::dvec3 w = cubeTexelDirection(static_cast<CubeFace>(f), 8, i, j);
          const double c = std::max(0.0, glm::dot(n, w));
          const double expect =
              c > 0 ? evaluateBrdf(g, n, w, v) * c * cubeTexelSolidAngle(8, i, j) : 0;
          ASSERT_NEAR(dense[f * 64 + j * 8 + i], expect, 1e-6 * (1 + expect)) << e;
          sum += expect;
        }
    EXPECT_GE(sum, 0.0);
  }
  // A Lambert table has one view slot; its entries integrate to about the albedo 1.
  BrdfLobe lam;
  t = buildBrdfTable(lam, layout, o);
  ASSERT_TRUE(t);
  ASSERT_EQ(t->rows.rows, 24u);
  for (std::uint32_t e = 0; e < 24; ++e) {
    viewOf(t->rows).expandRow(e, dense.data());
    double phiSum = 0;  // Σ texels = Σ_faces φ coefficient · N
    for (int f = 0; f < 6; ++f) phiSum += dense[f * 64] * 8.0;
    EXPECT_NEAR(phiSum, 1.0, 0.02) << e;  // texel-centre cosine quadrature at N = 8
  }
}

TEST(BrdfTable, ByteIdenticalAtAnyThreadCount) {
  BrdfTableLayout layout;
  layout.faceSize = 8;
  layout.normalFaceSize = 2;
  layout.viewFaceSize = 2;
  BrdfLobe g;
  g.model = BrdfModel::kBlinnPhong;
  g.exponent = 20;
  HaarRowsOptions o;
  o.maxTerms = 50;
  Expected<BrdfTable> a = buildBrdfTable(g, layout, o, &serialJobSystem());
  Expected<BrdfTable> b = buildBrdfTable(g, layout, o, &defaultJobSystem());
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->rows.index, b->rows.index);
  EXPECT_EQ(a->rows.qvalue, b->rows.qvalue);
  EXPECT_EQ(a->rows.faceScale, b->rows.faceScale);
  EXPECT_EQ(a->rows.faceBegin, b->rows.faceBegin);
  for (std::uint32_t e = 0; e < a->rows.rows; ++e) EXPECT_LE(viewOf(a->rows).rowNonZeros(e), 50u);
}

TEST(BrdfTable, BadLayoutsAreUsageErrors) {
  BrdfLobe l;
  HaarRowsOptions o;
  BrdfTableLayout bad;
  bad.faceSize = 12;
  EXPECT_EQ(buildBrdfTable(l, bad, o).status().errorClass(), ErrorClass::kUsage);
  bad.faceSize = 8;
  bad.normalFaceSize = 0;
  EXPECT_NE(buildBrdfTable(l, bad, o).status().message().find("normal"), std::string::npos);
  bad.normalFaceSize = 2;
  bad.viewFaceSize = 65;
  EXPECT_NE(buildBrdfTable(l, bad, o).status().message().find("view"), std::string::npos);
}

TEST(HaarRows, RoundTripAndLayout) {
  const int n = 8;
  const std::size_t m = cubeWaveletCount(n);
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-1, 1);
  HaarRowsOptions o;
  o.quantize = false;
  HaarRowsBuilder b(n, o);
  std::vector<std::vector<float>> rows;
  for (int r = 0; r < 30; ++r) {
    std::vector<float> row(m, 0.0f);
    for (std::size_t j = 0; j < m; ++j)
      if (rng() % 5 == 0) row[j] = u(rng);
    if (r == 4) std::fill(row.begin(), row.end(), 0.0f);  // an empty row
    rows.push_back(row);
    b.addHaarRow(row.data());
  }
  Expected<HaarRows> h = b.build();
  ASSERT_TRUE(h);
  EXPECT_EQ(h->rows, 30u);
  EXPECT_EQ(h->faceBegin.size(), 30u * 6 + 1);
  const HaarRowsView v = viewOf(*h);
  std::vector<float> dense(m);
  for (std::uint32_t r = 0; r < 30; ++r) {
    v.expandRow(r, dense.data());
    EXPECT_EQ(dense, rows[r]);
    for (int f = 0; f < 6; ++f)
      for (std::uint64_t e = h->faceBegin[6 * r + f] + 1; e < h->faceBegin[6 * r + f + 1]; ++e)
        EXPECT_LT(h->index[e - 1], h->index[e]);
  }
  EXPECT_EQ(v.rowNonZeros(4), 0u);
  EXPECT_EQ(h->bytes(), h->nonZeros() * 6 + h->faceBegin.size() * 8);
}

TEST(HaarRows, QuantizationWithinHalfAStepPerFace) {
  const int n = 16;
  const std::size_t m = cubeWaveletCount(n), faceN = 256;
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(-1, 1);
  for (int bits : {6, 8}) {
    HaarRowsOptions o;
    o.quantization.bits = bits;
    HaarRowsBuilder b(n, o);
    std::vector<float> row(m);
    for (std::size_t j = 0; j < m; ++j)
      row[j] = u(rng) * float(std::pow(10.0, double(j / faceN) - 3));
    b.addHaarRow(row.data());
    HaarRows h = std::move(*b.build());
    std::vector<float> dense(m);
    viewOf(h).expandRow(0, dense.data());
    for (int f = 0; f < 6; ++f) {
      float maxAbs = 0;
      for (std::size_t k = 0; k < faceN; ++k)
        maxAbs = std::max(maxAbs, std::abs(row[f * faceN + k]));
      const float step = maxAbs / float(quantizeLevels(bits));
      EXPECT_FLOAT_EQ(h.faceScale[f], step);
      for (std::size_t k = 0; k < faceN; ++k)
        EXPECT_LE(std::abs(dense[f * faceN + k] - row[f * faceN + k]), step * 0.5f * 1.0001f);
    }
    for (std::int8_t q : h.qvalue) {
      EXPECT_NE(q, 0);
      EXPECT_LE(std::abs(int(q)), quantizeLevels(bits));
    }
  }
}

TEST(HaarRows, TopTermsAndThreshold) {
  const int n = 4;
  const std::size_t m = cubeWaveletCount(n);
  std::vector<float> row(m);
  for (std::size_t j = 0; j < m; ++j) row[j] = (j % 2 ? -1.0f : 1.0f) * float(j % 10);
  HaarRowsOptions o;
  o.quantize = false;
  o.maxTerms = 12;
  o.dropThreshold = 0.5f;
  HaarRowsBuilder b(n, o);
  b.addHaarRow(row.data());
  HaarRows h = std::move(*b.build());
  ASSERT_EQ(h.nonZeros(), 12u);
  // The twelve largest |x| are the 9s and the 8s (ties toward the lower index): 10 entries of |9|
  // or |8|... |9| at j ≡ 9 (mod 10): 9 of them; then |8| at j = 8, 18, 28.
  std::vector<float> dense(m);
  viewOf(h).expandRow(0, dense.data());
  int nines = 0, eights = 0;
  for (std::size_t j = 0; j < m; ++j) {
    if (dense[j] == 0.0f) continue;
    EXPECT_EQ(dense[j], row[j]);
    nines += std::abs(dense[j]) == 9.0f;
    eights += std::abs(dense[j]) == 8.0f;
    if (std::abs(dense[j]) == 8.0f) {
      EXPECT_LE(j, 28u);
    }
  }
  EXPECT_EQ(nines, 9);
  EXPECT_EQ(eights, 3);
}

TEST(HaarRows, NonFiniteValuesNameTheRow) {
  HaarRowsOptions o;
  HaarRowsBuilder b(2, o);
  std::vector<float> row(24, 1.0f);
  b.addHaarRow(row.data());
  row[5] = std::numeric_limits<float>::infinity();
  b.addHaarRow(row.data());
  Expected<HaarRows> h = b.build();
  ASSERT_FALSE(h);
  EXPECT_NE(h.status().message().find("row 1"), std::string::npos) << h.status().message();
}

}  // namespace
