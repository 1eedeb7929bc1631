// Top-k term selection: against a full sort done here, signed values by magnitude, the three
// priorities, hysteresis and deterministic ties.
#include <penumbra/core/wavelet_select.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace {

using namespace penumbra::core;

CubeWaveletsRgb lightingOf(int n, const std::vector<float>& grey) {
  CubeWaveletsRgb w;
  w.n = n;
  w.r = w.g = w.b = grey;
  return w;
}

TEST(WaveletSelect, MatchesFullSort) {
  std::mt19937 rng(3);
  std::normal_distribution<float> g(0.0f, 1.0f);
  std::vector<float> p(6 * 32 * 32);
  for (float& v : p) v = std::fabs(g(rng));
  for (std::size_t k : {1u, 10u, 100u, 1000u}) {
    const auto sel = selectWaveletTerms(p, k);
    std::vector<std::uint32_t> order(p.size());
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](auto a, auto b) { return p[a] > p[b]; });
    std::vector<std::uint32_t> ref(order.begin(), order.begin() + std::ptrdiff_t(k));
    std::sort(ref.begin(), ref.end());
    EXPECT_EQ(sel, ref) << k;
  }
}

TEST(WaveletSelect, LargestNegativeCoefficientIsSelected) {
  const int n = 2;
  std::vector<float> grey(24, 0.0f);
  grey[3] = 0.5f;
  grey[7] = -9.0f;  // the biggest coefficient is negative
  grey[11] = 1.0f;
  grey[20] = -0.1f;
  const CubeWaveletsRgb w = lightingOf(n, grey);
  std::vector<float> p;
  waveletPriorities(w, WaveletPriority::kUnweighted, nullptr, p);
  EXPECT_EQ(selectWaveletTerms(p, 1), std::vector<std::uint32_t>{7});
  EXPECT_EQ(selectWaveletTerms(p, 2), (std::vector<std::uint32_t>{7, 11}));
  // Fewer non-zeros than k: all of them, never a zero term.
  EXPECT_EQ(selectWaveletTerms(p, 10), (std::vector<std::uint32_t>{3, 7, 11, 20}));
}

TEST(WaveletSelect, PriorityWeights) {
  const int n = 4;  // per face: k = 0 scaling (16 texels), k = 15 finest diagonal (4 texels)
  std::vector<float> grey(6 * 16, 0.0f);
  grey[0] = 1.0f;   // area 16 → 16
  grey[15] = 3.0f;  // area 4 → 12
  CubeWaveletsRgb w = lightingOf(n, grey);
  w.r[15] = 0.0f;  // |L̃| is the RGB length: √(0 + 9 + 9)
  const std::vector<float> area = cubeSupportTexels(n);
  std::vector<float> p;
  waveletPriorities(w, WaveletPriority::kUnweighted, nullptr, p);
  EXPECT_FLOAT_EQ(p[15], std::sqrt(18.0f));
  EXPECT_EQ(selectWaveletTerms(p, 1), std::vector<std::uint32_t>{15});
  waveletPriorities(w, WaveletPriority::kArea, area.data(), p);
  EXPECT_FLOAT_EQ(p[0], std::sqrt(3.0f) * 16.0f);
  EXPECT_EQ(selectWaveletTerms(p, 1), std::vector<std::uint32_t>{0});
  std::vector<float> norms(96, 1.0f);
  norms[15] = 100.0f;
  waveletPriorities(w, WaveletPriority::kTransport, norms.data(), p);
  EXPECT_EQ(selectWaveletTerms(p, 1), std::vector<std::uint32_t>{15});
}

TEST(WaveletSelect, HysteresisKeepsPreviousWithinMargin) {
  std::vector<float> p = {1.0f, 1.05f, 0.5f, 2.0f};
  EXPECT_EQ(selectWaveletTerms(p, 2), (std::vector<std::uint32_t>{1, 3}));
  // Last frame used {0, 3}: 1.05 is within 10% of 1.0, so 0 stays.
  EXPECT_EQ(selectWaveletTerms(p, 2, {0, 3}, 0.1f), (std::vector<std::uint32_t>{0, 3}));
  // 1.2 is more than 10% brighter: it replaces 0.
  p[1] = 1.2f;
  EXPECT_EQ(selectWaveletTerms(p, 2, {0, 3}, 0.1f), (std::vector<std::uint32_t>{1, 3}));
}

TEST(WaveletSelect, TiesAreDeterministic) {
  std::vector<float> p(50, 1.0f);
  EXPECT_EQ(selectWaveletTerms(p, 3), (std::vector<std::uint32_t>{0, 1, 2}));
}

}  // namespace

// The radix order against std::stable_sort by decreasing priority (ties keep the increasing
// index): many ties, zeros, denormals and a wide range of magnitudes; its first k are
// selectWaveletTerms' k-set.
TEST(WaveletSelect, OrderMatchesStableSortAndSelection) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> p(24576);
  for (std::size_t j = 0; j < p.size(); ++j) {
    const float r = u(rng);
    p[j] = r < 0.2f    ? 0.0f
           : r < 0.4f  ? float(int(8 * u(rng))) * 0.25f  // ties
           : r < 0.45f ? 1e-40f * u(rng)                 // subnormal
                       : std::ldexp(u(rng), int(60 * u(rng)) - 30);
  }
  std::vector<std::uint32_t> want(p.size());
  std::iota(want.begin(), want.end(), 0u);
  std::stable_sort(want.begin(), want.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return p[a] > p[b]; });
  std::vector<std::uint32_t> got;
  orderWaveletTerms(p, got);
  ASSERT_EQ(got, want);
  for (std::size_t k : {std::size_t(1), std::size_t(200), std::size_t(5000)}) {
    std::vector<std::uint32_t> first(got.begin(), got.begin() + std::ptrdiff_t(k));
    std::sort(first.begin(), first.end());
    EXPECT_EQ(first, selectWaveletTerms(p, k)) << "k " << k;
  }
}
