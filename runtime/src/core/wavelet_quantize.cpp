// Signed 6–8 bit quantization with per-(light, block) scales for sparse wavelet transport
// (Ng, Ramamoorthi & Hanrahan 2003, implementation notes); optional hashed dither.
#include <penumbra/core/wavelet_quantize.h>

#include <algorithm>
#include <cassert>
#include <cmath>

namespace penumbra::core {

int quantizeLevels(int bits) {
  assert(bits >= 6 && bits <= 8 && "quantizeLevels(): bits must be 6, 7 or 8");
  return (1 << (bits - 1)) - 1;
}

float quantizeScale(float maxAbs, int bits) {
  return maxAbs > 0.0f ? maxAbs / float(quantizeLevels(bits)) : 0.0f;
}

float quantizeDither(std::uint32_t seed, std::uint64_t key, std::uint32_t row) {
  // splitmix64 finaliser: a counter-based hash, so any (key, row) gets its value in O(1).
  std::uint64_t z = key * 0x9E3779B97F4A7C15ull ^ (std::uint64_t(seed) << 32 | row);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return float(z >> 40) * (1.0f / 16777216.0f);  // 24 bits: exactly representable, < 1
}

float quantizeBlock(const float* x, std::size_t count, const QuantizeOptions& options,
                    std::uint64_t key, std::int8_t* q, const std::uint8_t* rows) {
  const int levels = quantizeLevels(options.bits);
  float maxAbs = 0.0f;
  for (std::size_t i = 0; i < count; ++i) maxAbs = std::max(maxAbs, std::abs(x[i]));
  const float scale = quantizeScale(maxAbs, options.bits);
  if (scale == 0.0f) {
    std::fill(q, q + count, std::int8_t(0));
    return 0.0f;
  }
  // Divide rather than multiply by 1/scale so that x = ±maxAbs lands on ±Q exactly.
  for (std::size_t i = 0; i < count; ++i) {
    const float t = x[i] / scale;
    float r =
        options.dither
            ? std::floor(t + quantizeDither(options.seed, key, rows ? rows[i] : std::uint32_t(i)))
            : std::nearbyint(t);
    r = std::min(std::max(r, float(-levels)), float(levels));
    q[i] = std::int8_t(r);
  }
  return scale;
}

}  // namespace penumbra::core
