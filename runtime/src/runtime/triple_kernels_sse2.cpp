// The triple product's per-vertex gather at SSE2, the x86-64 baseline (scalar elsewhere), in the
// order triple_kernels.h fixes (Ng, Ramamoorthi & Hanrahan 2004).
#include "triple_kernels.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#include <xmmintrin.h>
#endif

namespace penumbra::runtime::detail {
namespace {

#if defined(__SSE2__)
template <typename V>
inline __m128 faceSum(const std::uint16_t* __restrict index, const V* __restrict v, std::uint64_t e,
                      std::uint64_t end, const float* __restrict pf) {
  __m128 s[4] = {_mm_setzero_ps(), _mm_setzero_ps(), _mm_setzero_ps(), _mm_setzero_ps()};
  const std::uint64_t first = e;
  for (; e + 4 <= end; e += 4)
    for (int k = 0; k < 4; ++k)
      s[k] = _mm_add_ps(s[k], _mm_mul_ps(_mm_set1_ps(float(v[e + k])),
                                         _mm_loadu_ps(pf + 4 * std::size_t(index[e + k]))));
  for (; e < end; ++e) {
    const int k = int((e - first) & 3);
    s[k] = _mm_add_ps(
        s[k], _mm_mul_ps(_mm_set1_ps(float(v[e])), _mm_loadu_ps(pf + 4 * std::size_t(index[e]))));
  }
  return _mm_add_ps(_mm_add_ps(s[0], s[1]), _mm_add_ps(s[2], s[3]));
}

template <typename V>
void gather(const std::uint64_t* faceBegin, const std::uint16_t* index, const V* v,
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
#else
template <typename V>
void gather(const std::uint64_t* faceBegin, const std::uint16_t* index, const V* v,
            const float* scale, const float* p, std::size_t faceN, float* rgb) {
  float acc[3] = {0, 0, 0};
  for (int f = 0; f < 6; ++f) {
    if (faceBegin[f] == faceBegin[f + 1]) continue;
    const float* pf = p + 4 * f * faceN;
    float s[4][3] = {};
    for (std::uint64_t e = faceBegin[f]; e < faceBegin[f + 1]; ++e) {
      const int k = int((e - faceBegin[f]) & 3);
      for (int c = 0; c < 3; ++c) s[k][c] += float(v[e]) * pf[4 * std::size_t(index[e]) + c];
    }
    for (int c = 0; c < 3; ++c) {
      const float t = (s[0][c] + s[1][c]) + (s[2][c] + s[3][c]);
      acc[c] += scale ? scale[f] * t : t;
    }
  }
  for (int c = 0; c < 3; ++c) rgb[c] = acc[c];
}
#endif

void gatherQuantized(const std::uint64_t* faceBegin, const std::uint16_t* index,
                     const std::int8_t* q, const float* scale, const float* p, std::size_t faceN,
                     float* rgb) {
  gather(faceBegin, index, q, scale, p, faceN, rgb);
}
void gatherFloat(const std::uint64_t* faceBegin, const std::uint16_t* index, const float* value,
                 const float* p, std::size_t faceN, float* rgb) {
  gather(faceBegin, index, value, static_cast<const float*>(nullptr), p, faceN, rgb);
}

}  // namespace

const TripleKernels& tripleSse2Kernels() {
  static const TripleKernels k = {"sse2", gatherQuantized, gatherFloat};
  return k;
}

}  // namespace penumbra::runtime::detail
