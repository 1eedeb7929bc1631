// Per object, per frame: SH PRT of some order or Haar wavelets with k terms (Ng, Ramamoorthi &
// Hanrahan 2003: wavelets win for small bright lights, gain little for smooth lighting), from the
// lighting's spectrum (runtime/lighting_spectrum.h), the object's data and screen size, and an
// error budget. docs/PATH_CHOICE.md gives the error model, the hysteresis rule and measurements.
//
// Errors are relative L2 errors of exit radiance over the object's vertices (RGB):
//   SH        LightingSpectrum::shDiffuseError(n)   (unshadowed diffuse model)
//   wavelets  with column norms c_j:  √( Σ_{j dropped} |L̃_j|² c_j² / Σ_j |L̃_j|² c_j² )
//             without:                LightingSpectrum::waveletLightingError(k) (pessimistic)
// Costs (milliseconds per frame):
//   SH        shMsPerMillionVertexCoefficients · vertices · n² / 10⁶     (GPU; ≈ free)
//   wavelets  waveletFixedMs + waveletMsPerMillionNonZeros · (non-zeros of the k terms) / 10⁶
//             (CPU: runtime::WaveletRelighter), or with waveletDevice = kGpu the same form with
//             waveletGpuFixedMs and waveletGpuMsPerMillionNonZeros (gl::WaveletComputeRelighter:
//             one compute dispatch, measured by penumbra-benchmark-wavelet-compute on the device)
//   glossy    glossyMsPerMillionMultiplyAdds · (matrix rows applied to the lighting: vertices, or
//             clusters·(N+1) with CPCA) · n⁴ · 3 / 10⁶  (CPU)  +  SH cost of vertices · n²·(N+2)
//             coefficients (GPU: reconstruction and the lobe at R)
// Glossy objects (runtime/glossy_transfer.h) take the glossy path whenever they are at least
// glossyMinPixels on screen: a diffuse path cannot show their view-dependent highlight, so the
// glossy path is chosen for what it draws, and its order is the baked one capped by screen size;
// its error model is the SH truncation error plus the bake's compression error. Smaller glossy
// objects fall back to SH (or wavelets) by the rules above.
//   triple    waveletFixedMs + tripleMsPerMillionNonZeros · (visibility non-zeros of every vertex
//             + entries · (BRDF non-zeros per entry + 2k)) / 10⁶, entries = min(vertices, table
//             entries): the per-vertex passes and the per-entry Haar products (runtime/
//             triple_relight.h); error LightingSpectrum::waveletLightingError(k) + the bake's
//             truncation error. Objects with triple product data (all-frequency glossy: shadows
//             and highlights at any frequency, Ng, Ramamoorthi & Hanrahan 2004) take it whenever
//             they are at least tripleMinPixels on screen, with the fewest terms within budget,
//             unless they also have glossy SH transfer that meets the budget more cheaply.
//
// Hysteresis: a change of path, SH order or term count is applied only after it has been wanted
// for `switchFrames` consecutive frames (same target path every frame); it is "wanted" only when
// the target beats the current choice by the factor `hysteresis` (budget × factor for errors,
// factor for costs, screen thresholds ÷ factor). Changes the object cannot avoid (the current
// order or terms are no longer baked) apply at once. State lives in PathState, owned by the
// caller (one per object); nothing is global, and a chooser may be shared by threads.
#pragma once

#include <penumbra/core/status.h>
#include <penumbra/core/wavelet_sparse.h>
#include <penumbra/runtime/lighting_spectrum.h>
#include <penumbra/runtime/triple_relight.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace penumbra::runtime {

enum class LightingPath { kSh, kWavelet, kGlossy, kTriple };
const char* lightingPathName(LightingPath p);  // "sh", "wavelet", "glossy", "triple"

// What an object's wavelet transport offers the chooser (describeWaveletTransport fills it).
struct WaveletObjectInfo {
  int faceSize = 0;
  std::uint32_t rows = 0;
  std::vector<float> columnNorm;             // per light ‖T̃_·j‖₂; empty = unknown
  std::vector<std::uint32_t> lightNonZeros;  // per light non-zeros stored; empty = unknown
  double density = 0;                        // non-zeros / (rows · lights), used when unknown
};
WaveletObjectInfo describeWaveletTransport(const core::WaveletTransportView& transport);
WaveletObjectInfo describeWaveletTransport(const core::WaveletTransport& transport);

// What an object's glossy transfer offers the chooser.
struct GlossyObjectInfo {
  int order = 0;                // baked glossy order n
  std::size_t rows = 0;         // matrix rows applied to the lighting per frame: vertices (whole
                                // matrices) or clusters·(vectors + 1) (CPCA)
  std::size_t vectors = 0;      // N (0 for whole matrices)
  double compressionError = 0;  // the bake's relative CPCA error
};

// What an object's triple product data offers the chooser (describeTripleProduct fills it).
struct TripleObjectInfo {
  int faceSize = 0;
  std::uint32_t rows = 0;
  double visibilityNonZeros = 0;  // over all rows
  std::size_t tableEntries = 0;   // normal slots × view slots of its material
  double entryNonZeros = 0;       // mean BRDF non-zeros per entry, summed over the lobes
  double truncationError = 0;     // the bake's relative error from kept terms (0: unknown)
};
TripleObjectInfo describeTripleProduct(const core::HaarRowsView& visibility,
                                       const TripleMaterialView& material);

struct ObjectCapabilities {
  int maxShOrder = 0;  // SH order baked (0 = no SH transfer)
  std::size_t vertices = 0;
  const WaveletObjectInfo* wavelet = nullptr;  // null = no wavelet data (not a hero)
  const GlossyObjectInfo* glossy = nullptr;    // null = no glossy transfer
  const TripleObjectInfo* triple = nullptr;    // null = no triple product data
  std::size_t waveletTermsAvailable = 0;       // 0 = all lights of the transport
};

struct Decision {
  LightingPath path = LightingPath::kSh;
  int shOrder = 0;             // kSh, kGlossy
  std::size_t terms = 0;       // kWavelet, kTriple
  double estimatedError = 0;   // relative L2 of exit radiance (model above)
  double estimatedCostMs = 0;  // per frame
  bool withinBudget = false;
  bool changed = false;   // differs from last frame's choice
  int pendingFrames = 0;  // frames a different choice has been wanted so far
  // The best of each path this frame (before hysteresis), for tools and logs.
  int shCandidateOrder = 0;
  double shCandidateError = 0, shCandidateCostMs = 0;
  std::size_t waveletCandidateTerms = 0;  // 0 when the wavelet path was not available
  double waveletCandidateError = 0, waveletCandidateCostMs = 0;
  std::string reason;
};

// Per-object state, owned by the caller; value-initialised = first frame.
struct PathState {
  bool initialized = false;
  LightingPath path = LightingPath::kSh;
  int shOrder = 0;
  std::size_t terms = 0;
  int pending = 0;
  LightingPath pendingPath = LightingPath::kSh;
  // Cache of the object's wavelet curves for one lighting (spectrum fingerprint).
  std::uint64_t cachedFingerprint = 0;
  const WaveletObjectInfo* cachedInfo = nullptr;
  std::vector<double> weightedResidual;  // k = 0..maxTerms: Σ_{dropped} |L̃|²c²
  std::vector<double> nonZerosPrefix;    // k = 0..maxTerms: non-zeros of the first k terms
  Decision last;
};

// Where the wavelet product runs, so the cost model charges the path that actually runs.
enum class WaveletProductDevice { kCpu, kGpu };
const char* waveletProductDeviceName(WaveletProductDevice d);  // "cpu", "gpu"

struct PathChooserConfig {
  double errorBudget = 0.01;  // relative L2 of exit radiance
  double shMsPerMillionVertexCoefficients = 0.02;
  double waveletMsPerMillionNonZeros = 1.0;  // measured CPU product speed (bench)
  double waveletFixedMs = 0.05;              // selection + upload per frame
  // The GPU path's costs, used when waveletDevice is kGpu. The defaults equal the CPU's, so that
  // naming the device alone changes no decision: set them from the benchmark on the game's GPU
  // (llvmpipe, a CPU running the shader, measured ~150 ms per million; docs/PERFORMANCE.md).
  WaveletProductDevice waveletDevice = WaveletProductDevice::kCpu;
  double waveletGpuMsPerMillionNonZeros = 1.0;
  double waveletGpuFixedMs = 0.05;  // selection + the terms' upload + the dispatch
  std::size_t maxTerms = 1000;
  double waveletMinPixels = 64;  // smaller (diameter on screen) never takes the wavelet path
  // SH order cap by screen size: below shOrderPixels[i] pixels the order is at most i+1
  // (ascending; orders beyond the list are uncapped up to 8).
  std::vector<double> shOrderPixels = {4, 12, 32, 64, 128, 192, 256};
  // Glossy path: CPU product speed (measured by penumbra-benchmark-glossy) and the smallest
  // diameter on screen whose highlight is worth the path.
  double glossyMsPerMillionMultiplyAdds = 1.0;
  double glossyMinPixels = 24;
  // Triple product path: CPU speed per non-zero read (penumbra-benchmark-triple) and the smallest
  // diameter on screen worth it.
  double tripleMsPerMillionNonZeros = 1.0;
  double tripleMinPixels = 64;
  double hysteresis = 1.25;  // factor (> 1 for a dead band; 1 = none)
  int switchFrames = 8;      // M >= 1
};

class PathChooser {
 public:
  class Builder {
   public:
    Builder& config(const PathChooserConfig& c);
    // Fails (invalid input) on a budget <= 0, negative costs, maxTerms 0, thresholds not
    // ascending or non-positive, hysteresis < 1 or switchFrames < 1.
    core::Expected<PathChooser> build() const;

   private:
    PathChooserConfig config_;
  };

  const PathChooserConfig& config() const { return config_; }

  // This frame's decision for one object; updates `state`. screenPixels: the object's projected
  // diameter in pixels. Asserts the object has SH transfer or wavelet data, and that its wavelet
  // face size equals the spectrum's.
  Decision choose(const ObjectCapabilities& object, double screenPixels,
                  const LightingSpectrum& spectrum, PathState* state) const;

  // The models, for tools and tests (same numbers choose() uses).
  double shError(const LightingSpectrum& s, int order) const;
  double shCostMs(std::size_t vertices, int order) const;
  int shOrderCap(double screenPixels) const;
  // Wavelet error and cost for k terms, refreshing the state's cache for this lighting.
  double waveletError(const ObjectCapabilities& object, const LightingSpectrum& s, std::size_t k,
                      PathState* state) const;
  double waveletCostMs(const ObjectCapabilities& object, const LightingSpectrum& s, std::size_t k,
                       PathState* state) const;
  double glossyError(const GlossyObjectInfo& object, const LightingSpectrum& s, int order) const;
  double glossyCostMs(const GlossyObjectInfo& object, std::size_t vertices, int order) const;
  double tripleError(const TripleObjectInfo& object, const LightingSpectrum& s,
                     std::size_t k) const;
  double tripleCostMs(const TripleObjectInfo& object, std::size_t k) const;

 private:
  explicit PathChooser(const PathChooserConfig& c) : config_(c) {}
  void refresh(const ObjectCapabilities& object, const LightingSpectrum& s, PathState* state) const;
  PathChooserConfig config_;
};

}  // namespace penumbra::runtime
