// Exposure, filmic tone curve (Narkowicz 2015 ACES fit, or Reinhard 2002) and sRGB encoding.
#include <penumbra/gl/tone_map.h>

#include <algorithm>
#include <cmath>

namespace penumbra::gl {

float applyToneCurve(ToneCurve curve, float x) {
  if (!(x > 0.0f)) return 0.0f;  // also NaN
  switch (curve) {
    case ToneCurve::kAces: {
      const float y = (x * (2.51f * x + 0.03f)) / (x * (2.43f * x + 0.59f) + 0.14f);
      return std::clamp(y, 0.0f, 1.0f);
    }
    case ToneCurve::kReinhard:
      return std::isinf(x) ? 1.0f : x / (1.0f + x);
    case ToneCurve::kClamp:
      return std::min(x, 1.0f);
  }
  return 0.0f;
}

float srgbEncode(float linear) {
  const float c = std::clamp(linear, 0.0f, 1.0f);
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

std::vector<std::uint8_t> toneMapToSrgb8(const RgbaImage& linear, const ToneMapSettings& settings) {
  const float scale = float(std::exp2(settings.exposureEv));
  const std::size_t n = std::size_t(linear.width) * std::size_t(linear.height);
  std::vector<std::uint8_t> out(n * 3);
  for (std::size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      const float v = srgbEncode(applyToneCurve(settings.curve, scale * linear.rgba[i * 4 + c]));
      out[i * 3 + std::size_t(c)] = std::uint8_t(std::lround(v * 255.0f));
    }
  }
  return out;
}

}  // namespace penumbra::gl
