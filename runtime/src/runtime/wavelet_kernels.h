// The inner loops of the wavelet product (wavelet_relight.cpp), one set per instruction set,
// chosen once per relighter at run time (cpuid through __builtin_cpu_supports): SSE2, the x86-64
// baseline every build targets, and AVX2 + FMA. Every set gives the same bytes: rows are summed
// over the same terms in the same order, and the quantized products are exact (c carries at most
// 17 significant bits, an int8 value 7, so value·c fits a float's 24 and a fused multiply-add
// rounds exactly as a multiply then an add). Float transport (the exact variant) is never fused.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace penumbra::runtime::detail {

constexpr std::size_t kProductRows = 256;  // core::kWaveletBlockRows

// A full run (all 256 rows of a block non-zero): its values and c = L̃_j·scale per channel.
struct FullRun {
  const void* values;
  float c[3];
};

struct ProductKernels {
  const char* name;
  // dense[ch·256 + r] = Σ_runs c_ch·value[r] (runs in order), channel-planar.
  void (*fullQuantized)(const std::vector<FullRun>& runs, float* dense);
  void (*fullFloat)(const std::vector<FullRun>& runs, float* dense);
  // acc[4·row + ch] += value·c[ch] for each (row, value) of a run; c[3] = 0.
  void (*sparseQuantized)(float* acc, const std::uint8_t* rows, const std::int8_t* values,
                          std::size_t count, const float c[4]);
  void (*sparseFloat)(float* acc, const std::uint8_t* rows, const float* values, std::size_t count,
                      const float c[4]);
};

const ProductKernels& sse2Kernels();
// Null when this build has no AVX2 code (not x86-64) or the CPU/OS lacks AVX2 or FMA.
const ProductKernels* avx2FmaKernels();

// c rounded to 17 significant bits (round half up on the 7 bits dropped); tiny values (below
// 2^-100, whose int8 multiples could be subnormal and inexact) become 0.
float exactProductScale(float c);

}  // namespace penumbra::runtime::detail
