// Per-frame all-frequency relighting: top-k Haar lighting terms times light-major sparse transport
// (Ng, Ramamoorthi & Hanrahan, "All-Frequency Shadows Using Non-linear Wavelet Lighting
// Approximation", SIGGRAPH 2003, sections 5–6).
#include <penumbra/runtime/wavelet_relight.h>

#include "wavelet_kernels.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#include <xmmintrin.h>
#endif

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cstdint>
#include <string>

namespace penumbra::runtime {

namespace {
constexpr std::size_t kRows = core::kWaveletBlockRows;
static_assert(detail::kProductRows == kRows, "the kernels assume 256-row blocks");
constexpr std::size_t kRunHeaderBytes =
    sizeof(std::uint32_t) + sizeof(float) + sizeof(std::uint64_t);

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

struct WaveletRelighter::Impl {
  core::WaveletTransportView t;
  core::JobSystem* jobs;  // null: the default pool
  int parts;
  core::CubeWaveletsRgb lighting;
  const detail::ProductKernels* kernels = &detail::sse2Kernels();
  std::vector<float> supportTexels;
  std::vector<float> priority;
  std::vector<std::uint32_t> selection;
  struct Scratch {
    std::vector<float> sparse = std::vector<float>(kRows * 4);  // RGBx per row
    std::vector<float> dense = std::vector<float>(kRows * 3);   // channel-planar
    std::vector<detail::FullRun> full;
    std::vector<std::uint64_t> cursor, end;
    std::vector<float> coef;
    std::uint64_t nnz = 0, runs = 0, fullNnz = 0;
  };
  std::vector<Scratch> scratch;  // one per thread: nothing shared while the product runs

  Impl(const core::WaveletTransportView& transport, core::JobSystem* j, int p)
      : t(transport),
        jobs(j),
        parts(p),
        supportTexels(core::cubeSupportTexels(transport.faceSize)) {
    scratch.resize(std::size_t(parts));
  }

  void productPart(int part, const std::vector<std::uint32_t>& terms, float* out) {
    const std::uint32_t blocks = t.blocks();
    const std::uint32_t first = std::uint32_t(std::uint64_t(blocks) * part / std::uint32_t(parts));
    const std::uint32_t last =
        std::uint32_t(std::uint64_t(blocks) * (part + 1) / std::uint32_t(parts));
    Scratch& s = scratch[std::size_t(part)];
    s.nnz = s.runs = s.fullNnz = 0;
    if (first == last) return;

    // Per term, a cursor on its first run at or after this part's first block.
    const std::size_t k = terms.size();
    s.cursor.resize(k);
    s.end.resize(k);
    s.coef.resize(3 * k);
    for (std::size_t i = 0; i < k; ++i) {
      const std::uint32_t j = terms[i];
      const std::uint32_t* b = t.runBlock + t.lightRunBegin[j];
      const std::uint32_t* e = t.runBlock + t.lightRunBegin[j + 1];
      s.cursor[i] = std::uint64_t(std::lower_bound(b, e, first) - t.runBlock);
      s.end[i] = t.lightRunBegin[j + 1];
      s.coef[3 * i] = lighting.r[j];
      s.coef[3 * i + 1] = lighting.g[j];
      s.coef[3 * i + 2] = lighting.b[j];
    }
    float* sparse = s.sparse.data();
    float* dense = s.dense.data();
    const std::uint8_t* rows = t.rowInBlock;
    const float* alb = t.albedo;
    for (std::uint32_t block = first; block < last; ++block) {
      std::fill(sparse, sparse + kRows * 4, 0.0f);
      s.full.clear();
      for (std::size_t i = 0; i < k; ++i) {
        const std::uint64_t h = s.cursor[i];
        if (h == s.end[i] || t.runBlock[h] != block) continue;
        s.cursor[i] = h + 1;
        ++s.runs;
        const std::uint64_t e0 = t.runNnzBegin[h], e1 = t.runNnzBegin[h + 1];
        // Quantized runs take c with 17 significant bits: every int8 product is then exact and
        // each instruction set's kernels give the same bytes (wavelet_kernels.h).
        float c[4] = {0.0f, 0.0f, 0.0f, 0.0f};
        if (t.quantized) {
          const float scale = t.runScale[h];
          for (int ch = 0; ch < 3; ++ch)
            c[ch] = detail::exactProductScale(s.coef[3 * i + ch] * scale);
        } else {
          for (int ch = 0; ch < 3; ++ch) c[ch] = s.coef[3 * i + ch];
        }
        s.nnz += e1 - e0;
#if defined(__SSE2__)
        // The term's next run follows this one in memory; with a couple of hundred terms there
        // are too many streams for the hardware prefetchers, so ask for the next block's bytes.
        // (Integer addresses: a prefetch hint never faults, and no pointer leaves its array.)
        if (h + 1 < s.end[i]) {
          const std::uintptr_t nv =
              t.quantized ? reinterpret_cast<std::uintptr_t>(t.qvalue) + e1
                          : reinterpret_cast<std::uintptr_t>(t.fvalue) + e1 * sizeof(float);
          const std::uintptr_t ni = reinterpret_cast<std::uintptr_t>(rows) + e1;
          for (std::uintptr_t line = 0; line < 4; ++line) {
            _mm_prefetch(reinterpret_cast<const char*>(nv + 64 * line), _MM_HINT_T0);
            _mm_prefetch(reinterpret_cast<const char*>(ni + 64 * line), _MM_HINT_T0);
          }
        }
#endif
        if (e1 - e0 == kRows) {
          s.fullNnz += kRows;
          s.full.push_back({t.quantized ? static_cast<const void*>(t.qvalue + e0)
                                        : static_cast<const void*>(t.fvalue + e0),
                            {c[0], c[1], c[2]}});
        } else {
          if (t.quantized)
            kernels->sparseQuantized(sparse, rows + e0, t.qvalue + e0, e1 - e0, c);
          else
            kernels->sparseFloat(sparse, rows + e0, t.fvalue + e0, e1 - e0, c);
        }
      }
      const std::size_t row0 = std::size_t(block) * kRows;
      const std::size_t count = std::min<std::size_t>(kRows, t.rows - row0);
      if (!s.full.empty()) {
        if (t.quantized)
          kernels->fullQuantized(s.full, dense);
        else
          kernels->fullFloat(s.full, dense);
      } else {
        std::fill(dense, dense + 3 * kRows, 0.0f);
      }
      // Each vertex: (its full-run sum + its sparse-run sum) · albedo — a fixed order per vertex.
      for (std::size_t r = 0; r < count; ++r) {
        const std::size_t v = row0 + r;
        out[3 * v] = (dense[r] + sparse[4 * r]) * alb[3 * v];
        out[3 * v + 1] = (dense[kRows + r] + sparse[4 * r + 1]) * alb[3 * v + 1];
        out[3 * v + 2] = (dense[2 * kRows + r] + sparse[4 * r + 2]) * alb[3 * v + 2];
      }
    }
  }
};

WaveletRelighter::WaveletRelighter(const core::WaveletTransport& transport, int parts)
    : WaveletRelighter(core::viewOf(transport), nullptr, parts) {}

WaveletRelighter::WaveletRelighter(const core::WaveletTransportView& transport,
                                   core::JobSystem* jobs, int parts) {
  int n = parts > 0 ? parts : (jobs ? *jobs : core::defaultJobSystem()).concurrency();
  // Each part owns at least one block.
  n = std::max(1, std::min<int>(n, int(std::max<std::uint32_t>(1, transport.blocks()))));
  impl_ = std::make_unique<Impl>(transport, jobs, n);
  if (const detail::ProductKernels* k = detail::avx2FmaKernels()) impl_->kernels = k;
  impl_->lighting.n = transport.faceSize;
  const std::size_t lights = core::cubeWaveletCount(transport.faceSize);
  impl_->lighting.r.assign(lights, 0.0f);
  impl_->lighting.g.assign(lights, 0.0f);
  impl_->lighting.b.assign(lights, 0.0f);
}

WaveletRelighter::~WaveletRelighter() = default;

core::Status WaveletRelighter::setLighting(const core::EnvironmentMap& cube) {
  core::Expected<core::CubeWaveletsRgb> w = core::cubeHaarForwardRgb(cube);
  if (!w) return w.status();
  return setLightingWavelets(std::move(w.value()));
}

core::Status WaveletRelighter::setLightingWavelets(core::CubeWaveletsRgb wavelets) {
  const std::size_t lights = core::cubeWaveletCount(impl_->t.faceSize);
  if (wavelets.n != impl_->t.faceSize || wavelets.r.size() != lights ||
      wavelets.g.size() != lights || wavelets.b.size() != lights)
    return core::Status::invalid("lighting cube has " + std::to_string(wavelets.n) +
                                 "-texel faces but the wavelet transport was baked at " +
                                 std::to_string(impl_->t.faceSize) + "; resample the lighting");
  impl_->lighting = std::move(wavelets);
  return core::Status::ok();
}

const core::CubeWaveletsRgb& WaveletRelighter::lightingWavelets() const { return impl_->lighting; }

WaveletFrameStats WaveletRelighter::relight(const WaveletRelightOptions& options, float* rgbOut) {
  const auto t0 = std::chrono::steady_clock::now();
  Impl& m = *impl_;
  const float* weights = options.priority == core::WaveletPriority::kArea ? m.supportTexels.data()
                         : options.priority == core::WaveletPriority::kTransport ? m.t.columnNorm
                                                                                 : nullptr;
  core::waveletPriorities(m.lighting, options.priority, weights, m.priority);
  m.selection =
      core::selectWaveletTerms(m.priority, options.terms, m.selection, options.hysteresis);
  const double selectMs = msSince(t0);
  WaveletFrameStats s = relightTerms(m.selection, rgbOut);
  s.selectMilliseconds = selectMs;
  s.milliseconds = selectMs + s.productMilliseconds;
  return s;
}

WaveletFrameStats WaveletRelighter::relightTerms(const std::vector<std::uint32_t>& terms,
                                                 float* rgbOut) {
  Impl& m = *impl_;
  assert(std::is_sorted(terms.begin(), terms.end()) && "relightTerms(): terms must be increasing");
  assert((terms.empty() || terms.back() < m.t.lights) && "relightTerms(): light out of range");
  const auto t0 = std::chrono::steady_clock::now();
  core::parallelFor(m.jobs, m.parts, [&](int part) { m.productPart(part, terms, rgbOut); });
  WaveletFrameStats s;
  s.terms = terms.size();
  std::uint64_t runs = 0, fullNnz = 0;
  for (const auto& c : m.scratch) {
    s.nonZerosTouched += c.nnz;
    runs += c.runs;
    fullNnz += c.fullNnz;
  }
  // Full runs skip their row indices.
  s.bytesRead = s.nonZerosTouched * m.t.bytesPerNonZero() - fullNnz + runs * kRunHeaderBytes +
                std::uint64_t(m.t.rows) * 3 * sizeof(float);
  s.bytesWritten = std::uint64_t(m.t.rows) * 3 * sizeof(float);
  s.productMilliseconds = msSince(t0);
  s.milliseconds = s.productMilliseconds;
  return s;
}

const std::vector<std::uint32_t>& WaveletRelighter::selection() const { return impl_->selection; }

bool waveletProductIsaAvailable(WaveletProductIsa isa) {
  return isa == WaveletProductIsa::kSse2 || detail::avx2FmaKernels() != nullptr;
}

core::Status WaveletRelighter::setProductIsa(WaveletProductIsa isa) {
  if (!waveletProductIsaAvailable(isa))
    return core::Status::invalid("setProductIsa(): this CPU or build has no AVX2 + FMA");
  impl_->kernels =
      isa == WaveletProductIsa::kSse2 ? &detail::sse2Kernels() : detail::avx2FmaKernels();
  return core::Status::ok();
}

WaveletProductIsa WaveletRelighter::productIsa() const {
  return impl_->kernels == &detail::sse2Kernels() ? WaveletProductIsa::kSse2
                                                  : WaveletProductIsa::kAvx2Fma;
}
int WaveletRelighter::threads() const { return impl_->parts; }

}  // namespace penumbra::runtime
