// The wavelet product's inner loops at AVX2 + FMA (x86-64 only, compiled for that target per
// function and chosen at run time): 16 rows per step with the int8 values sign-extended by
// vpmovsxbd, in the row and term order of wavelet_kernels.h, so the bytes equal the SSE2 set's.
#include "wavelet_kernels.h"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>

namespace penumbra::runtime::detail {
namespace {

constexpr std::size_t kRows = kProductRows;

#define PENUMBRA_AVX2 __attribute__((target("avx2,fma")))

PENUMBRA_AVX2 inline __m256 widen8(const std::int8_t* q) {
  const __m128i b = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(q));
  return _mm256_cvtepi32_ps(_mm256_cvtepi8_epi32(b));
}

// Quantized: value·c is exact, so the fused form rounds as mul-then-add does.
PENUMBRA_AVX2 void fullQuantized(const std::vector<FullRun>& runs, float* __restrict dense) {
  for (std::size_t e = 0; e < kRows; e += 16) {
    __m256 r0 = _mm256_setzero_ps(), r1 = r0, g0 = r0, g1 = r0, b0 = r0, b1 = r0;
    for (const FullRun& run : runs) {
      const std::int8_t* q = static_cast<const std::int8_t*>(run.values) + e;
      const __m256 lo = widen8(q), hi = widen8(q + 8);
      const __m256 cr = _mm256_broadcast_ss(&run.c[0]), cg = _mm256_broadcast_ss(&run.c[1]),
                   cb = _mm256_broadcast_ss(&run.c[2]);
      r0 = _mm256_fmadd_ps(lo, cr, r0);
      r1 = _mm256_fmadd_ps(hi, cr, r1);
      g0 = _mm256_fmadd_ps(lo, cg, g0);
      g1 = _mm256_fmadd_ps(hi, cg, g1);
      b0 = _mm256_fmadd_ps(lo, cb, b0);
      b1 = _mm256_fmadd_ps(hi, cb, b1);
    }
    _mm256_storeu_ps(dense + e, r0);
    _mm256_storeu_ps(dense + e + 8, r1);
    _mm256_storeu_ps(dense + kRows + e, g0);
    _mm256_storeu_ps(dense + kRows + e + 8, g1);
    _mm256_storeu_ps(dense + 2 * kRows + e, b0);
    _mm256_storeu_ps(dense + 2 * kRows + e + 8, b1);
  }
}

// Float values: products are not exact, so multiply then add, as the SSE2 set does.
PENUMBRA_AVX2 void fullFloat(const std::vector<FullRun>& runs, float* __restrict dense) {
  for (std::size_t e = 0; e < kRows; e += 16) {
    __m256 r0 = _mm256_setzero_ps(), r1 = r0, g0 = r0, g1 = r0, b0 = r0, b1 = r0;
    for (const FullRun& run : runs) {
      const float* f = static_cast<const float*>(run.values) + e;
      const __m256 lo = _mm256_loadu_ps(f), hi = _mm256_loadu_ps(f + 8);
      const __m256 cr = _mm256_broadcast_ss(&run.c[0]), cg = _mm256_broadcast_ss(&run.c[1]),
                   cb = _mm256_broadcast_ss(&run.c[2]);
      r0 = _mm256_add_ps(r0, _mm256_mul_ps(lo, cr));
      r1 = _mm256_add_ps(r1, _mm256_mul_ps(hi, cr));
      g0 = _mm256_add_ps(g0, _mm256_mul_ps(lo, cg));
      g1 = _mm256_add_ps(g1, _mm256_mul_ps(hi, cg));
      b0 = _mm256_add_ps(b0, _mm256_mul_ps(lo, cb));
      b1 = _mm256_add_ps(b1, _mm256_mul_ps(hi, cb));
    }
    _mm256_storeu_ps(dense + e, r0);
    _mm256_storeu_ps(dense + e + 8, r1);
    _mm256_storeu_ps(dense + kRows + e, g0);
    _mm256_storeu_ps(dense + kRows + e + 8, g1);
    _mm256_storeu_ps(dense + 2 * kRows + e, b0);
    _mm256_storeu_ps(dense + 2 * kRows + e + 8, b1);
  }
}

// Sparse runs: one 4-wide fused multiply-add per non-zero on its row's RGBx.
PENUMBRA_AVX2 void sparseQuantized(float* __restrict acc, const std::uint8_t* __restrict rows,
                                   const std::int8_t* __restrict values, std::size_t count,
                                   const float c[4]) {
  const __m128 cv = _mm_loadu_ps(c);
  std::size_t e = 0;
  for (; e + 8 <= count; e += 8) {
    alignas(32) float f[8];
    _mm256_store_ps(f, widen8(values + e));
    for (int k = 0; k < 8; ++k) {
      float* o = acc + std::size_t(rows[e + k]) * 4;
      _mm_storeu_ps(o, _mm_fmadd_ps(_mm_set1_ps(f[k]), cv, _mm_loadu_ps(o)));
    }
  }
  for (; e < count; ++e) {
    float* o = acc + std::size_t(rows[e]) * 4;
    _mm_storeu_ps(o, _mm_fmadd_ps(_mm_set1_ps(float(values[e])), cv, _mm_loadu_ps(o)));
  }
}

PENUMBRA_AVX2 void sparseFloat(float* __restrict acc, const std::uint8_t* __restrict rows,
                               const float* __restrict values, std::size_t count,
                               const float c[4]) {
  const __m128 cv = _mm_loadu_ps(c);
  for (std::size_t e = 0; e < count; ++e) {
    float* o = acc + std::size_t(rows[e]) * 4;
    _mm_storeu_ps(o, _mm_add_ps(_mm_loadu_ps(o), _mm_mul_ps(_mm_set1_ps(values[e]), cv)));
  }
}

}  // namespace

const ProductKernels* avx2FmaKernels() {
  static const bool ok = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  static const ProductKernels k = {"avx2+fma", fullQuantized, fullFloat, sparseQuantized,
                                   sparseFloat};
  return ok ? &k : nullptr;
}

}  // namespace penumbra::runtime::detail

#else

namespace penumbra::runtime::detail {
const ProductKernels* avx2FmaKernels() { return nullptr; }
}  // namespace penumbra::runtime::detail

#endif
