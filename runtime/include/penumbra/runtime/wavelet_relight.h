// Per-frame all-frequency relighting (Ng, Ramamoorthi & Hanrahan 2003): Haar-transform the lighting
// cube once per lighting change, pick the top-k wavelet terms, and take the sparse product with the
// light-major transport (core/wavelet_sparse.h) into per-vertex RGB exit radiance.
//
//   B_c(v) = albedo_c(v) · Σ_{j selected} L̃_{j,c} · T̃_j(v)
// with L̃ the Haar transform of RAW texel radiance (no solid angle: ΔΩ is in T) — linear radiance
// in the lighting's units, out as diffuse exit radiance in the same units.
//
// Threads: the product is cut into `parts` contiguous ranges of 256-row blocks run as tasks of a
// core::JobSystem (the game's, or the one shared default pool: a relighter never starts threads);
// each part owns its rows and scratch, so nothing is shared or atomic. Per block, terms are taken
// in increasing light order; full runs (all 256 rows non-zero) are summed together in registers,
// partial runs are scattered through their row indices, and each vertex gets (full sum + partial
// sum)·albedo — an order fixed by the data, never by the partition, so the output is byte-identical
// at any thread count. A relighter is used from one thread at a time.
#pragma once

#include <penumbra/core/environment.h>
#include <penumbra/core/job_system.h>
#include <penumbra/core/status.h>
#include <penumbra/core/wavelet_cube.h>
#include <penumbra/core/wavelet_select.h>
#include <penumbra/core/wavelet_sparse.h>

#include <cstdint>
#include <memory>
#include <vector>

namespace penumbra::runtime {

class PackView;
// The wavelet transport of pack object `object` read in place (the pack must outlive the view):
// what WaveletRelighter takes, without copying the matrix. Empty (lights 0) when it has none.
core::WaveletTransportView waveletTransportView(const PackView& pack, std::size_t object);

struct WaveletRelightOptions {
  core::WaveletPriority priority = core::WaveletPriority::kArea;
  std::size_t terms = 200;
  float hysteresis = 0.0f;  // margin, see core::selectWaveletTerms; 0 = off
};

struct WaveletFrameStats {
  std::size_t terms = 0;              // used this frame
  std::uint64_t nonZerosTouched = 0;  // transport non-zeros read
  std::uint64_t bytesRead = 0;        // indices + values + run headers + albedo read by the product
  std::uint64_t bytesWritten = 0;     // the RGB output
  double selectMilliseconds = 0.0;    // priorities + nth_element
  double productMilliseconds = 0.0;   // sparse product incl. albedo and output write
  double milliseconds = 0.0;          // both
};

// The instruction set the product's inner loops use. A relighter picks the best the CPU has when
// it is made (cpuid: AVX2 + FMA where the processor and OS support them, else SSE2, the x86-64
// baseline this library is built for). Every choice gives byte-identical colours: each row sums
// the same products in the same order, and quantized products are exact (the per-run factor
// L̃_j·scale is rounded to 17 significant bits, so value·factor fits a float and a fused
// multiply-add rounds as a multiply and an add do; tests/unit/wavelet_product_test.cpp
// InstructionSetsGiveIdenticalBytes).
enum class WaveletProductIsa { kSse2, kAvx2Fma };
bool waveletProductIsaAvailable(WaveletProductIsa isa);

class WaveletRelighter {
 public:
  // Reads `transport` in place (e.g. a mapped pack: waveletTransportView); the arrays must outlive
  // the relighter. jobs: null = core::defaultJobSystem(). parts: 0 = the job system's concurrency
  // (results are byte-identical for any value).
  WaveletRelighter(const core::WaveletTransportView& transport, core::JobSystem* jobs = nullptr,
                   int parts = 0);
  // A view of `transport`, which must outlive the relighter, on the default pool.
  explicit WaveletRelighter(const core::WaveletTransport& transport, int parts = 0);
  ~WaveletRelighter();
  WaveletRelighter(const WaveletRelighter&) = delete;
  WaveletRelighter& operator=(const WaveletRelighter&) = delete;

  // New lighting: a kCube map whose face size equals the transport's N (invalid input otherwise).
  core::Status setLighting(const core::EnvironmentMap& cube);
  // Or coefficients already transformed (n must equal the transport's N).
  core::Status setLightingWavelets(core::CubeWaveletsRgb wavelets);
  const core::CubeWaveletsRgb& lightingWavelets() const;

  // Select terms (options) and write B into rgbOut (transport.rows · 3 floats, RGB per vertex).
  WaveletFrameStats relight(const WaveletRelightOptions& options, float* rgbOut);
  // The product for a given term set (light indices, increasing, unique); no selection.
  WaveletFrameStats relightTerms(const std::vector<std::uint32_t>& terms, float* rgbOut);

  // The terms used by the last relight() (increasing light index).
  const std::vector<std::uint32_t>& selection() const;
  // Another instruction set (tests, benchmarks); invalid input when it is not available.
  core::Status setProductIsa(WaveletProductIsa isa);
  WaveletProductIsa productIsa() const;
  int threads() const;  // parts the product is cut into

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace penumbra::runtime
