// The per-vertex inner loop of the triple product (triple_relight.cpp): a vertex's visibility
// non-zeros against its BRDF entry's lighting × BRDF product P̃ (RGBx per cube coefficient), one
// set per instruction set, chosen at run time by the wavelet product's mechanism
// (wavelet_kernels.h: cpuid through __builtin_cpu_supports, WaveletProductIsa). Every set gives the
// same bytes: per face, non-zero e goes to partial sum e mod 4, each a multiply then an add (never
// fused: q·P̃ is not exact), the four sums are added as (s0 + s1) + (s2 + s3), scaled by the
// face's scale and added to the vertex's sum in face order.
#pragma once

#include <cstddef>
#include <cstdint>

namespace penumbra::runtime::detail {

struct TripleKernels {
  const char* name;
  // rgb = Σ_f scale[f] · Σ_{e in face f} q[e] · p[4·(f·faceN + index[e])], faces f = 0..5 of one
  // row (faceBegin[0..6]); scale null and q replaced by fvalue for float rows.
  void (*gatherQuantized)(const std::uint64_t* faceBegin, const std::uint16_t* index,
                          const std::int8_t* q, const float* scale, const float* p,
                          std::size_t faceN, float* rgb);
  void (*gatherFloat)(const std::uint64_t* faceBegin, const std::uint16_t* index,
                      const float* value, const float* p, std::size_t faceN, float* rgb);
};

const TripleKernels& tripleSse2Kernels();
// Null when this build has no AVX2 code or the CPU lacks AVX2.
const TripleKernels* tripleAvx2Kernels();

}  // namespace penumbra::runtime::detail
