// Display encoding of linear radiance read back from a Framebuffer, on the CPU:
//   c = 2^exposureEv · L  →  tone curve per channel  →  sRGB transfer (IEC 61966-2-1)  →  8 bit.
// Curves: kAces — Narkowicz's fit of the ACES filmic RRT+ODT,
//   f(x) = x(2.51x + 0.03) / (x(2.43x + 0.59) + 0.14), clamped to [0, 1], applied to c as it is
//   (no 0.6 pre-scale); kReinhard — x / (1 + x); kClamp — min(x, 1). Negative values (SH ringing)
//   and NaN become 0.
#pragma once

#include <penumbra/gl/framebuffer.h>

#include <cstdint>
#include <vector>

namespace penumbra::gl {

enum class ToneCurve { kAces, kReinhard, kClamp };

struct ToneMapSettings {
  double exposureEv = 0.0;
  ToneCurve curve = ToneCurve::kAces;
};

// One value through the curve (x >= 0).
float applyToneCurve(ToneCurve curve, float x);
// Linear [0, 1] → sRGB-encoded [0, 1].
float srgbEncode(float linear);
// Row-major 8-bit RGB, row 0 the top row (RgbaImage's order), width·height·3 bytes; alpha dropped.
std::vector<std::uint8_t> toneMapToSrgb8(const RgbaImage& linear, const ToneMapSettings& settings);

}  // namespace penumbra::gl
