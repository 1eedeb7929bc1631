// Haar tripling coefficients against exact texel sums Σ_t Ψ_i Ψ_j Ψ_k of basis functions built in
// the test (every triple, N ≤ 16), and the linear-time product against the texel-domain product
// (inverse transforms, multiply texel by texel, forward transform, in double).
#include <penumbra/core/haar2d.h>
#include <penumbra/core/haar_triple.h>
#include <penumbra/core/wavelet_cube.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "haar_basis.h"

namespace {

using namespace penumbra::core;
using penumbra::test::haarBasis;

// Basis functions of one face as values at texels, and for each texel the functions non-zero there
// (1 + 3·log2 N of them), so that a slice C_i·· is summed over supp Ψ_i only.
struct FaceBasis {
  int n;
  std::vector<long double> value;        // N² functions × N² texels
  std::vector<std::vector<int>> liveAt;  // per texel
  explicit FaceBasis(int size) : n(size) {
    const int m = n * n;
    value.resize(std::size_t(m) * m);
    liveAt.resize(m);
    for (int k = 0; k < m; ++k)
      for (int t = 0; t < m; ++t) {
        const long double v = haarBasis(n, k, t % n, t / n);
        value[std::size_t(k) * m + t] = v;
        if (v != 0.0L) liveAt[t].push_back(k);
      }
  }
  long double at(int k, int t) const { return value[std::size_t(k) * n * n + t]; }
};

TEST(HaarTriple, EveryTripleEqualsTheTexelSum) {
  for (int n : {1, 2, 4, 8, 16}) {
    const FaceBasis basis(n);
    const int m = n * n;
    std::vector<long double> slice(std::size_t(m) * m);
    std::size_t nonZero = 0, checked = 0;
    double worst = 0;
    for (int i = 0; i < m; ++i) {
      std::fill(slice.begin(), slice.end(), 0.0L);
      for (int t = 0; t < m; ++t) {
        const long double vi = basis.at(i, t);
        if (vi == 0.0L) continue;
        for (int j : basis.liveAt[t])
          for (int k : basis.liveAt[t])
            slice[std::size_t(j) * m + k] += vi * basis.at(j, t) * basis.at(k, t);
      }
      for (int j = 0; j < m; ++j)
        for (int k = 0; k < m; ++k) {
          const double expect = double(slice[std::size_t(j) * m + k]);
          const double got = haarTripleCoefficient(n, i, j, k);
          worst = std::max(worst, std::abs(got - expect));
          if (std::abs(got - expect) > 1e-14) {
            ADD_FAILURE() << "N = " << n << " C(" << i << ", " << j << ", " << k << ") = " << got
                          << ", texel sum " << expect;
            return;
          }
          nonZero += expect != 0.0;
          ++checked;
        }
    }
    EXPECT_EQ(checked, std::size_t(m) * m * m);
    EXPECT_LT(worst, 1e-14) << n;
    // The theorem's count of non-zero ordered triples: rule 1 once; rule 2 three orders for every
    // wavelet with φ and with each wavelet of each strictly enclosing node; rule 3 six orders
    // per node.
    std::size_t expected = 1;
    for (int s = 1; s < n; s *= 2) {
      int depth = 0;
      for (int p = 1; p < s; p *= 2) ++depth;
      const std::size_t wavelets = 3 * std::size_t(s) * s;
      expected += wavelets * 3 * (1 + 3 * depth) + std::size_t(s) * s * 6;
    }
    EXPECT_EQ(nonZero, expected) << "N = " << n;
  }
}

TEST(HaarTriple, HandValues) {
  // N = 4: φ = 1/4; a level-1 wavelet (S = 4) is ±1/4; a level-2 wavelet (S = 2) is ±1/2.
  EXPECT_DOUBLE_EQ(haarTripleCoefficient(4, 0, 0, 0), 0.25);
  EXPECT_DOUBLE_EQ(haarTripleCoefficient(4, 1, 1, 0), 0.25);  // ψ_H ψ_H φ
  EXPECT_DOUBLE_EQ(haarTripleCoefficient(4, 1, 4, 5), 0.25);  // H V D of the root node
  // Level-2 H wavelet at (3, 0) (top-right quadrant) twice with the root's H (−1/4 on the right)
  // and V (+1/4 on top): its value on the quadrant.
  EXPECT_DOUBLE_EQ(haarTripleCoefficient(4, 3, 3, 1), -0.25);
  EXPECT_DOUBLE_EQ(haarTripleCoefficient(4, 3, 1, 3), -0.25);
  EXPECT_DOUBLE_EQ(haarTripleCoefficient(4, 3, 3, 4), 0.25);
  EXPECT_DOUBLE_EQ(haarTripleCoefficient(4, 3, 3, 3), 0.0);  // ∫ψ³
  EXPECT_DOUBLE_EQ(haarTripleCoefficient(4, 1, 3, 0), 0.0);  // two different wavelets and φ
  // A level-2 wavelet twice with another level-2 node's wavelet: supports disjoint.
  EXPECT_DOUBLE_EQ(haarTripleCoefficient(4, 3, 3, 2), 0.0);
}

TEST(HaarTriple, CubeTriplesOnlyWithinAFace) {
  for (int n : {1, 2, 4}) {
    const std::size_t m = cubeWaveletCount(n), f = std::size_t(n) * n;
    const FaceBasis basis(n);
    std::size_t nonZero = 0;
    for (std::size_t i = 0; i < m; ++i)
      for (std::size_t j = 0; j < m; ++j)
        for (std::size_t k = 0; k < m; ++k) {
          long double sum = 0;
          if (i / f == j / f && j / f == k / f)
            for (std::size_t t = 0; t < f; ++t)
              sum += basis.at(int(i % f), int(t)) * basis.at(int(j % f), int(t)) *
                     basis.at(int(k % f), int(t));
          const double got = cubeHaarTripleCoefficient(n, i, j, k);
          ASSERT_NEAR(got, double(sum), 1e-14) << n << ": " << i << " " << j << " " << k;
          nonZero += got != 0.0;
        }
    EXPECT_GT(nonZero, 0u);
  }
}

struct Sparse {
  std::vector<std::uint32_t> index;
  std::vector<float> value;  // rgb (a) or mono (b)
};

Sparse randomSparse(int n, std::size_t count, int channels, unsigned seed) {
  std::mt19937 rng(seed);
  const std::size_t m = cubeWaveletCount(n);
  std::vector<std::uint32_t> all(m);
  for (std::size_t j = 0; j < m; ++j) all[j] = std::uint32_t(j);
  std::shuffle(all.begin(), all.end(), rng);
  Sparse s;
  s.index.assign(all.begin(), all.begin() + std::min(count, m));
  std::uniform_real_distribution<float> u(-2.0f, 2.0f);
  for (std::size_t e = 0; e < s.index.size() * std::size_t(channels); ++e)
    s.value.push_back(u(rng));
  return s;
}

// Haar(inverse(a) ⊙ inverse(b)) in double, channel c of a.
std::vector<double> texelProduct(int n, const Sparse& a, int c, const Sparse& b) {
  const std::size_t m = cubeWaveletCount(n);
  std::vector<double> ta(m, 0.0), tb(m, 0.0);
  for (std::size_t e = 0; e < a.index.size(); ++e) ta[a.index[e]] = a.value[3 * e + c];
  for (std::size_t e = 0; e < b.index.size(); ++e) tb[b.index[e]] = b.value[e];
  cubeHaarInverse(ta.data(), n);
  cubeHaarInverse(tb.data(), n);
  for (std::size_t t = 0; t < m; ++t) ta[t] *= tb[t];
  cubeHaarForward(ta.data(), n);
  return ta;
}

TEST(HaarTriple, ProductEqualsTheTexelProduct) {
  for (int n : {1, 2, 4, 8, 16, 32}) {
    const std::size_t m = cubeWaveletCount(n);
    for (std::size_t ka : {std::size_t(1), std::size_t(7), std::size_t(60), m}) {
      const Sparse a = randomSparse(n, ka, 3, unsigned(n * 100 + ka));
      const Sparse b = randomSparse(n, m / 3 + 1, 1, unsigned(n * 7 + ka));
      HaarProduct product(n);
      product.setFirst(a.index.data(), a.value.data(), a.index.size());
      HaarProduct::Scratch scratch;
      std::vector<float> out(4 * m, 0.0f);
      const float tint[3] = {1.0f, 0.5f, -2.0f};
      product.accumulate(b.index.data(), b.value.data(), b.index.size(), tint, out.data(), scratch);
      for (int c = 0; c < 3; ++c) {
        const std::vector<double> expect = texelProduct(n, a, c, b);
        double scale = 0;
        for (double v : expect) scale = std::max(scale, std::abs(v));
        for (std::size_t j = 0; j < m; ++j)
          ASSERT_NEAR(out[4 * j + c], tint[c] * expect[j], 2e-6 * std::abs(tint[c]) * scale + 1e-30)
              << "N = " << n << " |a| = " << ka << " channel " << c << " coefficient " << j;
      }
      for (std::size_t j = 0; j < m; ++j) ASSERT_EQ(out[4 * j + 3], 0.0f);
      product.clear(out.data(), scratch);
      for (std::size_t j = 0; j < 4 * m; ++j) ASSERT_EQ(out[j], 0.0f) << "not cleared: " << j;
    }
  }
}

TEST(HaarTriple, ProductEqualsTheTriplingSum) {
  // c̃_j = Σ_ik C_ijk ã_i b̃_k with every coefficient from the rule function, N = 4 (96 wavelets).
  const int n = 4;
  const std::size_t m = cubeWaveletCount(n);
  const Sparse a = randomSparse(n, 40, 3, 11), b = randomSparse(n, 50, 1, 12);
  HaarProduct product(n);
  product.setFirst(a.index.data(), a.value.data(), a.index.size());
  HaarProduct::Scratch scratch;
  std::vector<float> out(4 * m, 0.0f);
  const float white[3] = {1, 1, 1};
  product.accumulate(b.index.data(), b.value.data(), b.index.size(), white, out.data(), scratch);
  for (std::size_t j = 0; j < m; ++j)
    for (int c = 0; c < 3; ++c) {
      double sum = 0;
      for (std::size_t ia = 0; ia < a.index.size(); ++ia)
        for (std::size_t ib = 0; ib < b.index.size(); ++ib)
          sum += cubeHaarTripleCoefficient(n, a.index[ia], j, b.index[ib]) *
                 double(a.value[3 * ia + c]) * double(b.value[ib]);
      EXPECT_NEAR(out[4 * j + c], sum, 1e-5 * (1 + std::abs(sum))) << j << " " << c;
    }
}

TEST(HaarTriple, ProductsSumUntilCleared) {
  const int n = 8;
  const std::size_t m = cubeWaveletCount(n);
  const Sparse a = randomSparse(n, 30, 3, 5);
  const Sparse b1 = randomSparse(n, 40, 1, 6), b2 = randomSparse(n, 70, 1, 7);
  HaarProduct product(n);
  product.setFirst(a.index.data(), a.value.data(), a.index.size());
  HaarProduct::Scratch scratch;
  std::vector<float> out(4 * m, 0.0f);
  const float t1[3] = {1.0f, 2.0f, 3.0f}, t2[3] = {-1.0f, 0.25f, 0.5f};
  product.accumulate(b1.index.data(), b1.value.data(), b1.index.size(), t1, out.data(), scratch);
  product.accumulate(b2.index.data(), b2.value.data(), b2.index.size(), t2, out.data(), scratch);
  for (int c = 0; c < 3; ++c) {
    const std::vector<double> e1 = texelProduct(n, a, c, b1), e2 = texelProduct(n, a, c, b2);
    for (std::size_t j = 0; j < m; ++j)
      ASSERT_NEAR(out[4 * j + c], t1[c] * e1[j] + t2[c] * e2[j], 1e-5) << j;
  }
  product.clear(out.data(), scratch);
  for (float v : out) ASSERT_EQ(v, 0.0f);
}

TEST(HaarTriple, ClosureIsTheWaveletsNodesAndTheirAncestors) {
  const int n = 32;
  HaarProduct product(n);
  // One level-8 wavelet (in-face x = 8 + 3, y = 5: H of node (8, 3, 5)): its node and the nodes
  // at levels 4, 2, 1 above it.
  const std::uint32_t one = std::uint32_t(2 * n * n + 5 * n + 11);
  const float rgb[3] = {1, 1, 1};
  product.setFirst(&one, rgb, 1);
  EXPECT_EQ(product.closureSize(), 4u);
  // Scaling coefficients only: no node.
  const std::uint32_t phis[2] = {0, std::uint32_t(n * n)};
  const float rgb2[6] = {1, 1, 1, 2, 2, 2};
  product.setFirst(phis, rgb2, 2);
  EXPECT_EQ(product.closureSize(), 0u);
  // Every coefficient: every node.
  std::vector<std::uint32_t> all(cubeWaveletCount(n));
  std::vector<float> values(3 * all.size(), 1.0f);
  for (std::size_t j = 0; j < all.size(); ++j) all[j] = std::uint32_t(j);
  product.setFirst(all.data(), values.data(), all.size());
  EXPECT_EQ(product.closureSize(), 6 * haarNodeCount(n));
}

}  // namespace
