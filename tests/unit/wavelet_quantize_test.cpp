// Signed 6/7/8-bit quantization: the documented error bounds, exact end points, dither behaviour.
#include <penumbra/core/wavelet_quantize.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace {

using namespace penumbra::core;

TEST(WaveletQuantize, Levels) {
  EXPECT_EQ(quantizeLevels(6), 31);
  EXPECT_EQ(quantizeLevels(7), 63);
  EXPECT_EQ(quantizeLevels(8), 127);
  EXPECT_FLOAT_EQ(quantizeScale(127.0f, 8), 1.0f);
  EXPECT_EQ(quantizeScale(0.0f, 8), 0.0f);
}

TEST(WaveletQuantize, RoundingBoundAndSignedEndPoints) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-3.0f, 2.0f);
  for (int bits : {6, 7, 8}) {
    std::vector<float> x(256);
    for (float& v : x) v = u(rng);
    x[17] = -3.5f;  // the largest magnitude is negative
    std::vector<std::int8_t> q(x.size());
    QuantizeOptions o;
    o.bits = bits;
    const float scale = quantizeBlock(x.data(), x.size(), o, 0, q.data());
    const int levels = (1 << (bits - 1)) - 1;
    EXPECT_FLOAT_EQ(scale, 3.5f / levels);
    EXPECT_EQ(q[17], -levels);
    double worst = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      ASSERT_LE(std::abs(int(q[i])), levels);
      worst = std::max(worst, std::fabs(double(q[i]) * scale - x[i]));
    }
    EXPECT_LE(worst, scale * 0.5 * (1 + 1e-6)) << bits;
    EXPECT_GT(worst, scale * 0.4) << bits;  // the bound is tight, not vacuous
  }
}

TEST(WaveletQuantize, DitherBoundUnbiasedAndDeterministic) {
  QuantizeOptions o;
  o.dither = true;
  o.seed = 42;
  // 4096 copies of 0.3·scale plus one value fixing the scale: rounding maps them all to 0,
  // dither to 0 or 1 with mean 0.3.
  std::vector<float> x(4097, 0.3f);
  x[0] = 127.0f;
  std::vector<std::int8_t> q(x.size()), q2(x.size());
  const float s = quantizeBlock(x.data(), x.size(), o, 9, q.data());
  quantizeBlock(x.data(), x.size(), o, 9, q2.data());
  EXPECT_EQ(q, q2);
  EXPECT_FLOAT_EQ(s, 1.0f);
  double mean = 0;
  for (std::size_t i = 1; i < x.size(); ++i) {
    ASSERT_TRUE(q[i] == 0 || q[i] == 1);
    ASSERT_LT(std::fabs(q[i] * s - x[i]), s);
    mean += q[i];
  }
  mean /= 4096.0;
  EXPECT_NEAR(mean, 0.3, 0.03);
  o.dither = false;
  quantizeBlock(x.data(), x.size(), o, 9, q2.data());
  for (std::size_t i = 1; i < x.size(); ++i) ASSERT_EQ(q2[i], 0);
  o.dither = true;
  o.seed = 43;
  quantizeBlock(x.data(), x.size(), o, 9, q2.data());
  EXPECT_NE(q, q2);  // the seed matters
}

TEST(WaveletQuantize, AllZeroBlock) {
  std::vector<float> x(10, 0.0f);
  std::vector<std::int8_t> q(10, 5);
  EXPECT_EQ(quantizeBlock(x.data(), x.size(), {}, 0, q.data()), 0.0f);
  for (auto v : q) EXPECT_EQ(v, 0);
}

TEST(WaveletQuantize, TinyAndHugeBlocksKeepRelativeBound) {
  for (float m : {1e-8f, 1e-3f, 1.0f, 1e4f, 1e30f}) {
    std::vector<float> x = {m, -0.5f * m, 0.25f * m, 0.01f * m};
    std::vector<std::int8_t> q(x.size());
    const float s = quantizeBlock(x.data(), x.size(), {}, 0, q.data());
    ASSERT_TRUE(std::isfinite(s) && s > 0) << m;
    for (std::size_t i = 0; i < x.size(); ++i)
      EXPECT_LE(std::fabs(q[i] * double(s) - x[i]), m / 254.0 * (1 + 1e-5)) << m;
  }
}

}  // namespace
