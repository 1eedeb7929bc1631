// The triple product's per-vertex gather at AVX2 (x86-64 only, compiled for that target per
// function and chosen at run time): two non-zeros per 256-bit register (partial sums e mod 4 as
// lanes [0 | 1] and [2 | 3]), int8 values widened four at a time by vpmovsxbd, multiply then add,
// so the bytes equal the SSE2 set's (triple_kernels.h).
#include "triple_kernels.h"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>

#include <cstring>

namespace penumbra::runtime::detail {
namespace {

#define PENUMBRA_AVX2 __attribute__((target("avx2")))

PENUMBRA_AVX2 inline __m256 pair(const float* pf, std::uint16_t a, std::uint16_t b) {
  return _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(pf + 4 * std::size_t(a))),
                              _mm_loadu_ps(pf + 4 * std::size_t(b)), 1);
}

// Four values as floats, each broadcast over its RGBx half: (v0 v0 v0 v0 | v1 v1 v1 v1) and
// (v2 … | v3 …).
PENUMBRA_AVX2 inline void widen4(const std::int8_t* q, __m256* lo, __m256* hi) {
  std::int32_t bytes;
  std::memcpy(&bytes, q, 4);
  const __m256 f =
      _mm256_castps128_ps256(_mm_cvtepi32_ps(_mm_cvtepi8_epi32(_mm_cvtsi32_si128(bytes))));
  *lo = _mm256_permutevar8x32_ps(f, _mm256_setr_epi32(0, 0, 0, 0, 1, 1, 1, 1));
  *hi = _mm256_permutevar8x32_ps(f, _mm256_setr_epi32(2, 2, 2, 2, 3, 3, 3, 3));
}
PENUMBRA_AVX2 inline void widen4(const float* v, __m256* lo, __m256* hi) {
  const __m256 f = _mm256_castps128_ps256(_mm_loadu_ps(v));
  *lo = _mm256_permutevar8x32_ps(f, _mm256_setr_epi32(0, 0, 0, 0, 1, 1, 1, 1));
  *hi = _mm256_permutevar8x32_ps(f, _mm256_setr_epi32(2, 2, 2, 2, 3, 3, 3, 3));
}

template <typename V>
PENUMBRA_AVX2 inline __m128 faceSum(const std::uint16_t* __restrict index, const V* __restrict v,
                                    std::uint64_t e, std::uint64_t end,
                                    const float* __restrict pf) {
  __m256 s01 = _mm256_setzero_ps(), s23 = _mm256_setzero_ps();
  const std::uint64_t first = e;
  for (; e + 4 <= end; e += 4) {
    __m256 lo, hi;
    widen4(v + e, &lo, &hi);
    s01 = _mm256_add_ps(s01, _mm256_mul_ps(lo, pair(pf, index[e], index[e + 1])));
    s23 = _mm256_add_ps(s23, _mm256_mul_ps(hi, pair(pf, index[e + 2], index[e + 3])));
  }
  __m128 s[4] = {_mm256_castps256_ps128(s01), _mm256_extractf128_ps(s01, 1),
                 _mm256_castps256_ps128(s23), _mm256_extractf128_ps(s23, 1)};
  for (; e < end; ++e) {
    const int k = int((e - first) & 3);
    s[k] = _mm_add_ps(
        s[k], _mm_mul_ps(_mm_set1_ps(float(v[e])), _mm_loadu_ps(pf + 4 * std::size_t(index[e]))));
  }
  return _mm_add_ps(_mm_add_ps(s[0], s[1]), _mm_add_ps(s[2], s[3]));
}

template <typename V>
PENUMBRA_AVX2 void gather(const std::uint64_t* faceBegin, const std::uint16_t* index, const V* v,
                          const float* scale, const float* p, std::size_t faceN, float* rgb) {
  __m128 acc = _mm_setzero_ps();
  for (int f = 0; f < 6; ++f) {
    if (faceBegin[f] == faceBegin[f + 1]) continue;
    const __m128 s = faceSum(index, v, faceBegin[f], faceBegin[f + 1], p + 4 * f * faceN);
    acc = _mm_add_ps(acc, scale ? _mm_mul_ps(_mm_set1_ps(scale[f]), s) : s);
  }
  alignas(16) float out[4];
  _mm_store_ps(out, acc);
  rgb[0] = out[0];
  rgb[1] = out[1];
  rgb[2] = out[2];
}

PENUMBRA_AVX2 void gatherQuantized(const std::uint64_t* faceBegin, const std::uint16_t* index,
                                   const std::int8_t* q, const float* scale, const float* p,
                                   std::size_t faceN, float* rgb) {
  gather(faceBegin, index, q, scale, p, faceN, rgb);
}
PENUMBRA_AVX2 void gatherFloat(const std::uint64_t* faceBegin, const std::uint16_t* index,
                               const float* value, const float* p, std::size_t faceN, float* rgb) {
  gather(faceBegin, index, value, static_cast<const float*>(nullptr), p, faceN, rgb);
}

}  // namespace

const TripleKernels* tripleAvx2Kernels() {
  static const bool ok = __builtin_cpu_supports("avx2");
  static const TripleKernels k = {"avx2", gatherQuantized, gatherFloat};
  return ok ? &k : nullptr;
}

}  // namespace penumbra::runtime::detail

#else

namespace penumbra::runtime::detail {
const TripleKernels* tripleAvx2Kernels() { return nullptr; }
}  // namespace penumbra::runtime::detail

#endif
