// Per-frame all-frequency relighting: top-k Haar lighting terms times light-major sparse transport
// (Ng, Ramamoorthi & Hanrahan, "All-Frequency Shadows Using Non-linear Wavelet Lighting
// Approximation", SIGGRAPH 2003, sections 5–6).
#include <penumbra/runtime/wavelet_relight.h>

#include "wavelet_pool.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <cassert>
#include <chrono>
#include <functional>
#include <string>

namespace penumbra::runtime {

namespace {
constexpr std::uint32_t kTileBlocks = 64;  // 16,384 rows: a 256 KiB RGBx accumulator stays in L2
constexpr std::size_t kRunHeaderBytes =
    sizeof(std::uint32_t) + sizeof(float) + sizeof(std::uint64_t);

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// acc (RGBx per row) += value · c over one run. Four lanes per row (the fourth is padding) make
// the body one 4-wide multiply-add, which SSE2 issues as mulps/addps on an unaligned load/store;
// the scatter through the row index is inherent to the sparse layout.
constexpr std::size_t kMaxRun = 256;

template <typename V>
inline void accumulateRun(float* __restrict acc, const std::uint8_t* __restrict rows,
                          const V* __restrict values, std::size_t count, const float c[4]) {
#if defined(__SSE2__)
  // Written with SSE2 intrinsics because GCC's SLP pass packs four scalar products for the int8
  // path instead of one broadcast and mulps. The values are first widened to float in a
  // vectorised pass over the run's bytes (runs hold at most 256 values).
  float f[kMaxRun];
  for (std::size_t e = 0; e < count; ++e) f[e] = float(values[e]);
  const __m128 cv = _mm_loadu_ps(c);
  for (std::size_t e = 0; e < count; ++e) {
    float* o = acc + std::size_t(rows[e]) * 4;
    const __m128 v = _mm_set1_ps(f[e]);
    _mm_storeu_ps(o, _mm_add_ps(_mm_loadu_ps(o), _mm_mul_ps(v, cv)));
  }
#else
  for (std::size_t e = 0; e < count; ++e) {
    float* o = acc + std::size_t(rows[e]) * 4;
    const float v = float(values[e]);
    for (int k = 0; k < 4; ++k) o[k] += v * c[k];
  }
#endif
}
}  // namespace

struct WaveletRelighter::Impl {
  const core::WaveletTransport& t;
  detail::WaveletPool pool;
  core::CubeWaveletsRgb lighting;
  std::vector<float> supportTexels;
  std::vector<float> priority;
  std::vector<std::uint32_t> selection;
  std::vector<std::vector<float>> acc;  // per thread: kTileBlocks · 256 · 4
  struct Counts {
    std::uint64_t nnz = 0, runs = 0;
    char pad[48];  // keep threads' counters on separate cache lines
  };
  std::vector<Counts> counts;

  Impl(const core::WaveletTransport& transport, int threads)
      : t(transport), pool(threads), supportTexels(core::cubeSupportTexels(transport.faceSize)) {
    acc.resize(std::size_t(pool.size()));
    for (auto& a : acc) a.resize(std::size_t(kTileBlocks) * core::kWaveletBlockRows * 4);
    counts.resize(std::size_t(pool.size()));
  }

  void productPart(int part, const std::vector<std::uint32_t>& terms, float* out) {
    const std::uint32_t blocks = t.blocks();
    const std::uint32_t parts = std::uint32_t(pool.size());
    const std::uint32_t first = std::uint32_t(std::uint64_t(blocks) * part / parts);
    const std::uint32_t last = std::uint32_t(std::uint64_t(blocks) * (part + 1) / parts);
    Counts& cnt = counts[std::size_t(part)];
    cnt.nnz = cnt.runs = 0;
    if (first == last) return;

    // Per term, a cursor on its first run at or after this part's first block.
    std::vector<std::uint64_t> cursor(terms.size()), end(terms.size());
    std::vector<float> coef(terms.size() * 3);
    for (std::size_t i = 0; i < terms.size(); ++i) {
      const std::uint32_t j = terms[i];
      const auto b = t.runBlock.begin() + std::ptrdiff_t(t.lightRunBegin[j]);
      const auto e = t.runBlock.begin() + std::ptrdiff_t(t.lightRunBegin[j + 1]);
      cursor[i] = std::uint64_t(std::lower_bound(b, e, first) - t.runBlock.begin());
      end[i] = t.lightRunBegin[j + 1];
      coef[3 * i] = lighting.r[j];
      coef[3 * i + 1] = lighting.g[j];
      coef[3 * i + 2] = lighting.b[j];
    }
    float* a = acc[std::size_t(part)].data();
    const std::uint8_t* rows = t.rowInBlock.data();
    for (std::uint32_t blockBegin = first; blockBegin < last; blockBegin += kTileBlocks) {
      const std::uint32_t blockEnd = std::min(last, blockBegin + kTileBlocks);
      std::fill(a, a + std::size_t(blockEnd - blockBegin) * core::kWaveletBlockRows * 4, 0.0f);
      for (std::size_t i = 0; i < terms.size(); ++i) {
        std::uint64_t h = cursor[i];
        for (; h < end[i] && t.runBlock[h] < blockEnd; ++h) {
          const std::uint64_t e0 = t.runNnzBegin[h], e1 = t.runNnzBegin[h + 1];
          float* base = a + std::size_t(t.runBlock[h] - blockBegin) * core::kWaveletBlockRows * 4;
          if (t.quantized) {
            const float s = t.runScale[h];
            const float c[4] = {coef[3 * i] * s, coef[3 * i + 1] * s, coef[3 * i + 2] * s, 0.0f};
            accumulateRun(base, rows + e0, t.qvalue.data() + e0, e1 - e0, c);
          } else {
            const float c[4] = {coef[3 * i], coef[3 * i + 1], coef[3 * i + 2], 0.0f};
            accumulateRun(base, rows + e0, t.fvalue.data() + e0, e1 - e0, c);
          }
          cnt.nnz += e1 - e0;
        }
        cnt.runs += h - cursor[i];
        cursor[i] = h;
      }
      const std::size_t row0 = std::size_t(blockBegin) * core::kWaveletBlockRows;
      const std::size_t row1 =
          std::min<std::size_t>(t.rows, std::size_t(blockEnd) * core::kWaveletBlockRows);
      const float* alb = t.albedo.data();
      for (std::size_t r = row0; r < row1; ++r) {
        const float* s = a + (r - row0) * 4;
        out[3 * r] = s[0] * alb[3 * r];
        out[3 * r + 1] = s[1] * alb[3 * r + 1];
        out[3 * r + 2] = s[2] * alb[3 * r + 2];
      }
    }
  }
};

WaveletRelighter::WaveletRelighter(const core::WaveletTransport& transport, int threads) {
  int n = threads > 0 ? threads : int(std::thread::hardware_concurrency());
  n = std::max(1, std::min<int>(n, int(std::max<std::uint32_t>(
                                       1, (transport.blocks() + kTileBlocks - 1) / kTileBlocks))));
  impl_ = std::make_unique<Impl>(transport, n);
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
                         : options.priority == core::WaveletPriority::kTransport
                             ? m.t.columnNorm.data()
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
  assert((terms.empty() || terms.back() < m.t.lights()) && "relightTerms(): light out of range");
  const auto t0 = std::chrono::steady_clock::now();
  const std::function<void(int)> job = [&](int part) { m.productPart(part, terms, rgbOut); };
  m.pool.run(job);
  WaveletFrameStats s;
  s.terms = terms.size();
  std::uint64_t runs = 0;
  for (const auto& c : m.counts) {
    s.nonZerosTouched += c.nnz;
    runs += c.runs;
  }
  s.bytesRead = s.nonZerosTouched * m.t.bytesPerNonZero() + runs * kRunHeaderBytes +
                std::uint64_t(m.t.rows) * 3 * sizeof(float);
  s.bytesWritten = std::uint64_t(m.t.rows) * 3 * sizeof(float);
  s.productMilliseconds = msSince(t0);
  s.milliseconds = s.productMilliseconds;
  return s;
}

const std::vector<std::uint32_t>& WaveletRelighter::selection() const { return impl_->selection; }
int WaveletRelighter::threads() const { return impl_->pool.size(); }

}  // namespace penumbra::runtime
