// The wavelet product's inner loops at SSE2, the x86-64 baseline (scalar elsewhere), in the row
// and term order wavelet_kernels.h fixes (Ng, Ramamoorthi & Hanrahan 2003, section 5).
#include "wavelet_kernels.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#include <xmmintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstring>

namespace penumbra::runtime::detail {
namespace {

constexpr std::size_t kRows = kProductRows;

// Sparse runs: the values are first widened to float in a pass over the run's bytes that GCC
// vectorises (cvtdq2ps); then each non-zero is one broadcast and a 4-wide multiply-add on its row
// (the fourth lane is padding). Intrinsics because GCC's SLP pass otherwise packs four scalar
// products.
template <typename V>
void sparse(float* __restrict acc, const std::uint8_t* __restrict rows, const V* __restrict values,
            std::size_t count, const float c[4]) {
  float f[kRows];
  for (std::size_t e = 0; e < count; ++e) f[e] = float(values[e]);
#if defined(__SSE2__)
  const __m128 cv = _mm_loadu_ps(c);
  for (std::size_t e = 0; e < count; ++e) {
    float* o = acc + std::size_t(rows[e]) * 4;
    _mm_storeu_ps(o, _mm_add_ps(_mm_loadu_ps(o), _mm_mul_ps(_mm_set1_ps(f[e]), cv)));
  }
#else
  for (std::size_t e = 0; e < count; ++e) {
    float* o = acc + std::size_t(rows[e]) * 4;
    for (int k = 0; k < 4; ++k) o[k] += f[e] * c[k];
  }
#endif
}

#if defined(__SSE2__)
inline void load8(const std::int8_t* q, __m128* lo, __m128* hi) {
  // Sign-extend 8 bytes to int32 by unpacking each byte into the top of a lane and shifting.
  const __m128i b = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(q));
  const __m128i w = _mm_unpacklo_epi8(b, b);
  *lo = _mm_cvtepi32_ps(_mm_srai_epi32(_mm_unpacklo_epi16(w, w), 24));
  *hi = _mm_cvtepi32_ps(_mm_srai_epi32(_mm_unpackhi_epi16(w, w), 24));
}
inline void load8(const float* f, __m128* lo, __m128* hi) {
  *lo = _mm_loadu_ps(f);
  *hi = _mm_loadu_ps(f + 4);
}
#endif

// All full runs of a block summed together, 8 rows at a time with the 8×3 partial sums in
// registers, terms in index order.
template <typename V>
void full(const std::vector<FullRun>& runs, float* __restrict dense) {
#if defined(__SSE2__)
  for (std::size_t e = 0; e < kRows; e += 8) {
    __m128 r0 = _mm_setzero_ps(), r1 = r0, g0 = r0, g1 = r0, b0 = r0, b1 = r0;
    for (const FullRun& run : runs) {
      __m128 lo, hi;
      load8(static_cast<const V*>(run.values) + e, &lo, &hi);
      const __m128 cr = _mm_set1_ps(run.c[0]), cg = _mm_set1_ps(run.c[1]),
                   cb = _mm_set1_ps(run.c[2]);
      r0 = _mm_add_ps(r0, _mm_mul_ps(lo, cr));
      r1 = _mm_add_ps(r1, _mm_mul_ps(hi, cr));
      g0 = _mm_add_ps(g0, _mm_mul_ps(lo, cg));
      g1 = _mm_add_ps(g1, _mm_mul_ps(hi, cg));
      b0 = _mm_add_ps(b0, _mm_mul_ps(lo, cb));
      b1 = _mm_add_ps(b1, _mm_mul_ps(hi, cb));
    }
    _mm_storeu_ps(dense + e, r0);
    _mm_storeu_ps(dense + e + 4, r1);
    _mm_storeu_ps(dense + kRows + e, g0);
    _mm_storeu_ps(dense + kRows + e + 4, g1);
    _mm_storeu_ps(dense + 2 * kRows + e, b0);
    _mm_storeu_ps(dense + 2 * kRows + e + 4, b1);
  }
#else
  std::fill(dense, dense + 3 * kRows, 0.0f);
  for (const FullRun& run : runs) {
    const V* v = static_cast<const V*>(run.values);
    for (std::size_t r = 0; r < kRows; ++r)
      for (int c = 0; c < 3; ++c) dense[c * kRows + r] += run.c[c] * float(v[r]);
  }
#endif
}

}  // namespace

const ProductKernels& sse2Kernels() {
  static const ProductKernels k = {"sse2", full<std::int8_t>, full<float>, sparse<std::int8_t>,
                                   sparse<float>};
  return k;
}

float exactProductScale(float c) {
  if (!(std::abs(c) >= 0x1p-100f)) return 0.0f;
  std::uint32_t bits;
  std::memcpy(&bits, &c, sizeof bits);
  bits = (bits + 0x40u) & ~0x7Fu;  // 16 stored + 1 implicit bits; a carry rounds up a binade
  std::memcpy(&c, &bits, sizeof bits);
  return c;
}

}  // namespace penumbra::runtime::detail
