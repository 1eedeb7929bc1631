// Signed uniform quantization of Haar transport coefficients to 6, 7 or 8 bits (Ng 2003 stores
// 6–8 bit values). Haar details are signed even though transport is not, so the code is signed:
// q in [−Q, Q] with Q = 2^(bits−1) − 1 (31, 63, 127), stored in one int8 byte whatever `bits`.
//
// Scales are per (light, block of 256 rows): scale = max|x| over the block's values of that light,
// divided by Q, so the block's largest value maps to ±Q exactly and nothing overflows however the
// column's magnitudes spread across blocks (1e-8 in one block, 1e4 in another).
// Error bound, per value:  rounding |q·scale − x| <= scale/2 = max|x|_block / (2Q);
//                          dither   |q·scale − x| <  scale.
// Dither (off by default): q = floor(x/scale + u) with u in [0, 1) from a hash of (seed, key,
// in-block row), so it is deterministic and thread-count independent; it removes the bias of small
// values always rounding to zero, at twice the worst-case error. Values that quantize to 0 are
// dropped by the sparse builder (wavelet_sparse.h).
#pragma once

#include <cstddef>
#include <cstdint>

namespace penumbra::core {

struct QuantizeOptions {
  int bits = 8;            // 6, 7 or 8
  bool dither = false;     // default: round to nearest
  std::uint32_t seed = 0;  // dither seed
};

// Q = 2^(bits−1) − 1.
int quantizeLevels(int bits);

// scale = maxAbs / Q; 0 when maxAbs is 0 (the whole block then quantizes to 0).
float quantizeScale(float maxAbs, int bits);

// Quantizes `count` values x with one shared scale (chosen from their max |x|, returned), writing
// q[i]. `key` identifies the (light, block) for the dither sequence; value i uses (seed, key,
// rows[i]), or (seed, key, i) when rows is null.
float quantizeBlock(const float* x, std::size_t count, const QuantizeOptions& options,
                    std::uint64_t key, std::int8_t* q, const std::uint8_t* rows = nullptr);

// The dither offset u in [0, 1) for (seed, key, row).
float quantizeDither(std::uint32_t seed, std::uint64_t key, std::uint32_t row);

}  // namespace penumbra::core
