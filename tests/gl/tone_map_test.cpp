// CPU display encoding: sRGB transfer (IEC 61966-2-1 values), Narkowicz ACES fit, Reinhard.
#include <penumbra/gl/tone_map.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace penumbra {
namespace {

TEST(ToneMap, SrgbTransferKnownValues) {
  EXPECT_FLOAT_EQ(gl::srgbEncode(0.0f), 0.0f);
  EXPECT_FLOAT_EQ(gl::srgbEncode(1.0f), 1.0f);
  EXPECT_NEAR(gl::srgbEncode(0.002f), 0.02584f, 1e-6);        // linear segment 12.92·x
  EXPECT_NEAR(gl::srgbEncode(0.5f), 0.735357f, 2e-6);         // 1.055·0.5^(1/2.4) − 0.055
  EXPECT_NEAR(gl::srgbEncode(0.214041f), 0.5f, 2e-6);         // mid grey code value 128/255-ish
  EXPECT_NEAR(gl::srgbEncode(0.0031308f), 0.0404482f, 2e-6);  // the segments meet
}

TEST(ToneMap, CurvesKnownValues) {
  // ACES fit at 1: (2.51 + 0.03) / (2.43 + 0.59 + 0.14) = 2.54 / 3.16.
  EXPECT_NEAR(gl::applyToneCurve(gl::ToneCurve::kAces, 1.0f), 2.54 / 3.16, 1e-6);
  EXPECT_NEAR(gl::applyToneCurve(gl::ToneCurve::kAces, 0.18f),
              0.18 * (2.51 * 0.18 + 0.03) / (0.18 * (2.43 * 0.18 + 0.59) + 0.14), 1e-6);
  EXPECT_FLOAT_EQ(gl::applyToneCurve(gl::ToneCurve::kAces, 1e6f), 1.0f);
  EXPECT_FLOAT_EQ(gl::applyToneCurve(gl::ToneCurve::kReinhard, 1.0f), 0.5f);
  EXPECT_FLOAT_EQ(gl::applyToneCurve(gl::ToneCurve::kReinhard, 3.0f), 0.75f);
  EXPECT_FLOAT_EQ(gl::applyToneCurve(gl::ToneCurve::kClamp, 3.0f), 1.0f);
  EXPECT_FLOAT_EQ(gl::applyToneCurve(gl::ToneCurve::kAces, -2.0f), 0.0f);
  EXPECT_FLOAT_EQ(
      gl::applyToneCurve(gl::ToneCurve::kReinhard, std::numeric_limits<float>::quiet_NaN()), 0.0f);
}

TEST(ToneMap, ImageExposureAndLayout) {
  gl::RgbaImage img;
  img.width = 2;
  img.height = 1;
  img.rgba = {0.25f, 0.5f, 1.0f, 1.0f, -1.0f, 0.0f, 100.0f, 1.0f};
  // +1 EV doubles: 0.25 → 0.5 → Reinhard 1/3 → sRGB.
  const auto out = gl::toneMapToSrgb8(img, {1.0, gl::ToneCurve::kReinhard});
  ASSERT_EQ(out.size(), 6u);
  auto code = [](double lin) {
    const double s = lin <= 0.0031308 ? 12.92 * lin : 1.055 * std::pow(lin, 1 / 2.4) - 0.055;
    return int(std::lround(s * 255));
  };
  EXPECT_EQ(out[0], code(0.5 / 1.5));
  EXPECT_EQ(out[1], code(1.0 / 2.0));
  EXPECT_EQ(out[2], code(2.0 / 3.0));
  EXPECT_EQ(out[3], 0);  // negative radiance (ringing) is black
  EXPECT_EQ(out[4], 0);
  EXPECT_EQ(out[5], code(200.0 / 201.0));
}

}  // namespace
}  // namespace penumbra
