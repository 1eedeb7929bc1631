// Per-frame all-frequency relighting: top-k Haar lighting terms times light-major sparse transport
// (Ng, Ramamoorthi & Hanrahan, "All-Frequency Shadows Using Non-linear Wavelet Lighting
// Approximation", SIGGRAPH 2003, sections 5–6).
#include <penumbra/runtime/wavelet_relight.h>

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
constexpr std::size_t kRunHeaderBytes =
    sizeof(std::uint32_t) + sizeof(float) + sizeof(std::uint64_t);

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Sparse runs: acc (RGBx per row) += value · c. The values are first widened to float in a pass
// over the run's bytes that GCC vectorises at SSE2 (cvtdq2ps); then each non-zero is one broadcast
// and a 4-wide multiply-add on its row (the fourth lane is padding). Intrinsics because GCC's SLP
// pass otherwise packs four scalar products.
template <typename V>
inline void accumulateSparse(float* __restrict acc, const std::uint8_t* __restrict rows,
                             const V* __restrict values, std::size_t count, const float c[4]) {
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

// A full run (all 256 rows of a block non-zero, the common case for the coarse wavelets that
// area-weighting picks): its row indices are 0..255 and are not read. All full runs of a block are
// summed together, 8 rows at a time with the 8×3 partial sums in registers, terms in index order.
struct FullRun {
  const void* values;
  float c[3];
};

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

// dense[c·256 + r] = Σ_runs c_c · value[r], channel-planar.
template <typename V>
void accumulateFull(const std::vector<FullRun>& runs, float* __restrict dense) {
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

struct WaveletRelighter::Impl {
  core::WaveletTransportView t;
  core::JobSystem* jobs;  // null: the default pool
  int parts;
  core::CubeWaveletsRgb lighting;
  std::vector<float> supportTexels;
  std::vector<float> priority;
  std::vector<std::uint32_t> selection;
  struct Scratch {
    std::vector<float> sparse = std::vector<float>(kRows * 4);  // RGBx per row
    std::vector<float> dense = std::vector<float>(kRows * 3);   // channel-planar
    std::vector<FullRun> full;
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
        const float scale = t.quantized ? t.runScale[h] : 1.0f;
        const float c[4] = {s.coef[3 * i] * scale, s.coef[3 * i + 1] * scale,
                            s.coef[3 * i + 2] * scale, 0.0f};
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
            accumulateSparse(sparse, rows + e0, t.qvalue + e0, e1 - e0, c);
          else
            accumulateSparse(sparse, rows + e0, t.fvalue + e0, e1 - e0, c);
        }
      }
      const std::size_t row0 = std::size_t(block) * kRows;
      const std::size_t count = std::min<std::size_t>(kRows, t.rows - row0);
      if (!s.full.empty()) {
        if (t.quantized)
          accumulateFull<std::int8_t>(s.full, dense);
        else
          accumulateFull<float>(s.full, dense);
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
int WaveletRelighter::threads() const { return impl_->parts; }

}  // namespace penumbra::runtime
