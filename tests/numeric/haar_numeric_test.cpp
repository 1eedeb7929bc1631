// Hard cases for the wavelet path, with stated tolerances: the N = 1 cube (six texels, Haar is the
// identity), N = 256 and N = 1024 round trips, and quantization of a column spanning 1e-8…1e4.
#include <penumbra/core/environment.h>
#include <penumbra/core/haar2d.h>
#include <penumbra/core/wavelet_cube.h>
#include <penumbra/core/wavelet_sparse.h>
#include <penumbra/runtime/wavelet_relight.h>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <cmath>
#include <random>
#include <vector>

namespace {

using namespace penumbra;

TEST(HaarNumeric, CubeOfSizeOne) {
  // Six texels, each a whole face: solid angle 4π/6 each, Haar the identity.
  const std::vector<double> omega = core::cubeSupportSolidAngles(1);
  for (double w : omega) EXPECT_NEAR(w, 4.0 * M_PI / 6.0, 1e-14);
  float f[1] = {3.5f};
  core::haarForward2d(f, 1);
  EXPECT_EQ(f[0], 3.5f);
  // Unshadowed transport of normal +Y over the six face-texels: only +Y's centre (and nothing
  // else, cos = 0 at the four side centres) counts: T = cos(0)·(4π/6)/π = 2/3.
  std::vector<float> row(6);
  for (int face = 0; face < 6; ++face)
    row[face] = float(std::max(0.0, core::cubeTexelDirection(core::CubeFace(face), 1, 0, 0).y) *
                      core::cubeTexelSolidAngle(1, 0, 0) / M_PI);
  core::WaveletBuildOptions o;
  o.quantize = false;
  auto t = core::buildWaveletTransport(row.data(), 1, 1, o);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->nonZeros(), 1u);
  runtime::WaveletRelighter r(*t, 1);
  core::CubeWaveletsRgb l;
  l.n = 1;
  l.r = {1, 1, 7, 1, 1, 1};
  l.g = {0, 0, 2, 0, 0, 0};
  l.b = {0, 0, -1, 0, 0, 0};
  ASSERT_TRUE(r.setLightingWavelets(l));
  float out[3];
  r.relightTerms({0, 1, 2, 3, 4, 5}, out);
  EXPECT_NEAR(out[0], 7.0 * 2.0 / 3.0, 1e-6);
  EXPECT_NEAR(out[1], 2.0 * 2.0 / 3.0, 1e-6);
  EXPECT_NEAR(out[2], -1.0 * 2.0 / 3.0, 1e-6);
}

TEST(HaarNumeric, Cube256RoundTripAndParseval) {
  const int n = 256;
  const std::size_t count = core::cubeWaveletCount(n);
  std::mt19937 rng(1);
  // HDR-like: log-uniform over 8 decades, so small values sit next to a sun.
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  std::vector<double> x(count);
  for (double& v : x) v = std::pow(10.0, u(rng));
  long double e = 0;
  for (double v : x) e += (long double)v * v;
  std::vector<double> d = x;
  std::vector<float> f(x.begin(), x.end());
  core::cubeHaarForward(d.data(), n);
  core::cubeHaarForward(f.data(), n);
  long double ed = 0, ef = 0;
  for (std::size_t k = 0; k < count; ++k) {
    ed += (long double)d[k] * d[k];
    ef += (long double)f[k] * f[k];
  }
  EXPECT_NEAR(double(ed / e), 1.0, 1e-12);
  EXPECT_NEAR(double(ef / e), 1.0, 1e-6);
  core::cubeHaarInverse(d.data(), n);
  core::cubeHaarInverse(f.data(), n);
  // Relative to the face's largest value: the float transform mixes 256² values per coefficient.
  double worstD = 0, worstF = 0;
  for (std::size_t k = 0; k < count; ++k) {
    worstD = std::max(worstD, std::fabs(d[k] - x[k]) / 1e4);
    worstF = std::max(worstF, std::fabs(f[k] - float(x[k])) / 1e4);
  }
  EXPECT_LT(worstD, 1e-14);
  EXPECT_LT(worstF, 1e-6);
  std::printf("N=256 cube round trip: max error / max value: double %.3g, float %.3g\n", worstD,
              worstF);
}

TEST(HaarNumeric, Face1024RoundTrip) {
  const int n = 1024;
  std::vector<float> f(std::size_t(n) * n);
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (float& v : f) v = u(rng);
  const std::vector<float> x = f;
  core::haarForward2d(f.data(), n);
  EXPECT_NEAR(
      f[0],
      [&] {
        double s = 0;
        for (float v : x) s += v;
        return s / n;
      }(),
      1e-3);
  core::haarInverse2d(f.data(), n);
  for (std::size_t k = 0; k < f.size(); ++k) ASSERT_NEAR(f[k], x[k], 1e-6) << k;
}

// One light whose column spans 1e-8…1e4 across 1024 rows (4 blocks, 3 decades each), alternating
// in sign; every other light zero. Per-block scales must keep each block's values within
// max|x|_block/(2Q), without overflow, for 6, 7 and 8 bits.
TEST(HaarNumeric, ColumnSpanningTwelveDecades) {
  const std::size_t rows = 1024;
  for (int bits : {6, 7, 8}) {
    core::WaveletBuildOptions o;
    o.quantization.bits = bits;
    core::WaveletTransportBuilder b(1, o);
    std::vector<double> x(rows);
    for (std::size_t r = 0; r < rows; ++r) {
      x[r] = (r % 2 ? -1.0 : 1.0) * std::pow(10.0, -8.0 + 12.0 * double(r) / double(rows - 1));
      float row[6] = {0, float(x[r]), 0, 0, 0, 0};
      b.addHaarRow(row);
    }
    auto t = b.build();
    ASSERT_TRUE(t);
    const int levels = (1 << (bits - 1)) - 1;
    std::vector<double> decoded(rows, 0.0);
    const std::uint32_t light = 1;
    ASSERT_EQ(t->lightRunBegin[light + 1] - t->lightRunBegin[light], 4u);
    for (std::uint64_t h = t->lightRunBegin[light]; h < t->lightRunBegin[light + 1]; ++h) {
      ASSERT_TRUE(std::isfinite(t->runScale[h]) && t->runScale[h] > 0);
      for (std::uint64_t e = t->runNnzBegin[h]; e < t->runNnzBegin[h + 1]; ++e)
        decoded[t->runBlock[h] * 256 + t->rowInBlock[e]] = double(t->qvalue[e]) * t->runScale[h];
    }
    for (std::size_t blk = 0; blk < 4; ++blk) {
      double maxAbs = 0;
      for (std::size_t r = blk * 256; r < blk * 256 + 256; ++r)
        maxAbs = std::max(maxAbs, std::fabs(x[r]));
      const double bound = maxAbs / (2.0 * levels) * (1 + 1e-5);
      for (std::size_t r = blk * 256; r < blk * 256 + 256; ++r) {
        ASSERT_LE(std::fabs(decoded[r] - x[r]), bound) << "bits " << bits << " row " << r;
        ASSERT_TRUE(std::isfinite(decoded[r]));
      }
      // The block's largest value is exact to float precision (it maps to ±Q).
      EXPECT_NEAR(std::fabs(decoded[blk * 256 + 255]), maxAbs, maxAbs * 1e-6);
    }
    // The bottom block (max ≈ 9.8e-6) keeps its largest values; one per-column scale (1e4/Q) would
    // have zeroed every value below ~1e4/(2Q) ≈ 39, i.e. three whole blocks.
    EXPECT_GT(std::fabs(decoded[255]), 9e-6);
    EXPECT_NE(decoded[254], 0.0);
  }
}

}  // namespace
