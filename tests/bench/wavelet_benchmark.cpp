// penumbra-benchmark-wavelet: relight time against terms on a synthetic shadowed-like transport of
// 140k vertices at 6×32² and 6×64² (Ng, Ramamoorthi & Hanrahan 2003), next to the streaming-read
// memory bound measured in the same run, Eigen's SparseMatrix doing the same product, and Ng's
// published rate.
#include <penumbra/core/environment.h>
#include <penumbra/core/wavelet_cube.h>
#include <penumbra/core/wavelet_select.h>
#include <penumbra/core/wavelet_sparse.h>
#include <penumbra/runtime/wavelet_relight.h>
#ifdef PENUMBRA_HAVE_ENV
#include <penumbra/bake/env_loader.h>
#endif

#include <benchmark/benchmark.h>
#include <Eigen/Sparse>
#include <glm/geometric.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <thread>
#include <vector>

#include "synthetic_transport.h"

namespace {

using namespace penumbra;
using bench::cubeTables;
using bench::dropThreshold;
using bench::kPoolRows;
using bench::makeRow;
using bench::SparseRow;

constexpr std::uint32_t kVertices = 140000;

core::EnvironmentMap lightingCube(int n) {
#ifdef PENUMBRA_HAVE_ENV
  auto eq = bake::loadEnvironment(
      std::string(PENUMBRA_DATA_DIR) + "/envmaps/pedestrian_overpass_1k.hdr", {});
  if (eq) return core::equirectToCube(*eq, n, 2);
  std::fprintf(stderr, "pedestrian_overpass_1k.hdr not loaded (%s); using a synthetic sky\n",
               eq.status().message().c_str());
#endif
  return bench::syntheticSky(n);
}

std::vector<glm::vec3> gDir;
std::vector<float> gOmega;

struct Fixture {
  int n = 0;
  core::WaveletTransport transport;
  std::unique_ptr<runtime::WaveletRelighter> relighter;
  Eigen::SparseMatrix<float, Eigen::ColMajor, int> eigen;
  double buildSeconds = 0;

  explicit Fixture(int faceSize) : n(faceSize) {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<glm::vec3> dir;
    std::vector<float> omega;
    cubeTables(n, dir, omega);
    const float threshold = dropThreshold(n);
    std::vector<SparseRow> pool(kPoolRows);
    const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
    std::vector<std::thread> workers;
    for (unsigned t = 0; t < threads; ++t)
      workers.emplace_back([&, t] {
        std::vector<float> scratch;
        for (std::size_t u = t; u < kPoolRows; u += threads)
          pool[u] = makeRow(n, u, dir, omega, threshold, scratch);
      });
    for (auto& w : workers) w.join();
    core::WaveletBuildOptions o;  // 8 bits, per-(light, block) scales, no dither
    core::WaveletTransportBuilder b(n, o);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> alb(0.3f, 0.9f);
    for (std::uint32_t v = 0; v < kVertices; ++v) {
      const SparseRow& r = pool[std::size_t(v) * kPoolRows / kVertices];
      b.addSparseHaarRow(r.index.data(), r.value.data(), r.index.size(),
                         glm::vec3(alb(rng), alb(rng), alb(rng)));
    }
    pool.clear();
    transport = std::move(b.build().value());
    relighter = std::make_unique<runtime::WaveletRelighter>(transport, 0);
    relighter->setLighting(lightingCube(n));
    buildSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    {
      std::vector<float> prio;
      const std::vector<float> area = core::cubeSupportTexels(n);
      core::waveletPriorities(relighter->lightingWavelets(), core::WaveletPriority::kArea,
                              area.data(), prio);
      for (std::size_t k : {30u, 200u, 1000u}) {
        std::uint64_t all = 0, full = 0;
        for (std::uint32_t j : core::selectWaveletTerms(prio, k))
          for (std::uint64_t h = transport.lightRunBegin[j]; h < transport.lightRunBegin[j + 1];
               ++h) {
            const std::uint64_t c = transport.runNnzBegin[h + 1] - transport.runNnzBegin[h];
            all += c;
            full += c == 256 ? c : 0;
          }
        std::printf("  %zu terms: %.1f%% of the non-zeros read are in full 256-row runs\n", k,
                    100.0 * full / all);
      }
    }
    std::printf("6x%dx%d: %u vertices, drop |T~| <= %.3g, ", n, n, transport.rows,
                double(threshold));
    std::printf(
        " %.2f%% non-zero after 8-bit quantization, %zu non-zeros, %zu runs, "
        "%.1f MB (built in %.1f s, %d product threads)\n",
        100.0 * transport.density(), transport.nonZeros(), transport.runs(),
        transport.matrixBytes() / 1e6, buildSeconds, relighter->threads());
  }

  // The same matrix (dequantized floats) as an Eigen column-major SparseMatrix, built in place.
  void buildEigen() {
    if (eigen.nonZeros() > 0) return;
    const core::WaveletTransport& t = transport;
    eigen.resize(int(t.rows), int(t.lights()));
    eigen.resizeNonZeros(Eigen::Index(t.nonZeros()));
    int* outer = eigen.outerIndexPtr();
    int* inner = eigen.innerIndexPtr();
    float* val = eigen.valuePtr();
    for (std::size_t j = 0; j < t.lights(); ++j) {
      outer[j] = int(t.runNnzBegin[t.lightRunBegin[j]]);
      for (std::uint64_t h = t.lightRunBegin[j]; h < t.lightRunBegin[j + 1]; ++h)
        for (std::uint64_t e = t.runNnzBegin[h]; e < t.runNnzBegin[h + 1]; ++e) {
          inner[e] = int(t.runBlock[h] * 256 + t.rowInBlock[e]);
          val[e] = float(t.qvalue[e]) * t.runScale[h];
        }
    }
    outer[t.lights()] = int(t.nonZeros());
  }
};

std::unique_ptr<Fixture> gFixture;
Fixture& fixture(int n) {
  if (!gFixture || gFixture->n != n) {
    gFixture.reset();
    gFixture = std::make_unique<Fixture>(n);
  }
  return *gFixture;
}

// Streaming read bandwidth with the relighter's thread count, best of 5 passes over 512 MiB.
double gBandwidth = 0;  // bytes per second
double gBandwidth1 = 0;
double measureBandwidth(unsigned threads) {
  const std::size_t words = (512u << 20) / 8;
  static std::vector<std::uint64_t> buf(words, 1);
  double best = 0;
  for (int pass = 0; pass < 5; ++pass) {
    std::vector<std::uint64_t> sums(threads * 8);
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<std::thread> ws;
    for (unsigned t = 0; t < threads; ++t)
      ws.emplace_back([&, t] {
        const std::size_t a = words * t / threads, b = words * (t + 1) / threads;
        std::uint64_t s0 = 0, s1 = 0, s2 = 0, s3 = 0;
        for (std::size_t i = a; i + 4 <= b; i += 4) {
          s0 += buf[i];
          s1 += buf[i + 1];
          s2 += buf[i + 2];
          s3 += buf[i + 3];
        }
        sums[t * 8] = s0 + s1 + s2 + s3;
      });
    for (auto& w : ws) w.join();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    benchmark::DoNotOptimize(sums.data());
    best = std::max(best, double(words * 8) / s);
  }
  return best;
}

void BM_StreamRead(benchmark::State& state) {
  const unsigned threads = unsigned(state.range(0));
  double bw = 0;
  for (auto _ : state) bw = measureBandwidth(threads);
  if (threads == 1)
    gBandwidth1 = bw;
  else
    gBandwidth = bw;
  state.counters["GB/s"] = bw / 1e9;
}

struct Row {
  double ms = 0, selectMs = 0, mb = 0, nnz = 0, boundMs = 0, eigenMs = 0, oneThreadMs = 0;
  double sse2Ms = 0, oneThreadSse2Ms = 0, boundOneMs = 0;
};

double medianOf(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
std::map<std::pair<int, int>, Row> gTable;

// range(2): 0 = the instruction set the relighter chose (AVX2 + FMA where the CPU has it), 1 =
// SSE2.
void BM_Relight(benchmark::State& state) {
  const int n = int(state.range(0));
  const std::size_t terms = std::size_t(state.range(1));
  const bool sse2 = state.range(2) == 1;
  Fixture& f = fixture(n);
  const runtime::WaveletProductIsa chosen = f.relighter->productIsa();
  if (sse2) f.relighter->setProductIsa(runtime::WaveletProductIsa::kSse2);
  std::vector<float> out(std::size_t(f.transport.rows) * 3);
  runtime::WaveletRelightOptions o;
  o.priority = core::WaveletPriority::kArea;
  o.terms = terms;
  runtime::WaveletFrameStats s;
  std::vector<double> ms, sel;
  for (auto _ : state) {
    s = f.relighter->relight(o, out.data());
    ms.push_back(s.milliseconds);
    sel.push_back(s.selectMilliseconds);
    benchmark::DoNotOptimize(out.data());
  }
  f.relighter->setProductIsa(chosen);
  state.SetLabel(sse2 ? "sse2" : chosen == runtime::WaveletProductIsa::kSse2 ? "sse2" : "avx2+fma");
  Row& r = gTable[{n, int(terms)}];
  if (sse2) {
    r.sse2Ms = medianOf(ms);
    return;
  }
  r.ms = medianOf(ms);
  r.selectMs = medianOf(sel);
  r.mb = s.bytesRead / 1e6;
  r.nnz = double(s.nonZerosTouched);
  r.boundMs = gBandwidth > 0 ? 1e3 * double(s.bytesRead + s.bytesWritten) / gBandwidth : 0;
  state.counters["nnz"] = double(s.nonZerosTouched);
  state.counters["MB"] = r.mb;
  state.counters["Hz"] = 1e3 / r.ms;
  state.counters["bound_ms"] = r.boundMs;
}

void BM_RelightOneThread(benchmark::State& state) {
  const int n = int(state.range(0));
  const std::size_t terms = std::size_t(state.range(1));
  const bool sse2 = state.range(2) == 1;
  Fixture& f = fixture(n);
  runtime::WaveletRelighter one(f.transport, 1);
  if (sse2) one.setProductIsa(runtime::WaveletProductIsa::kSse2);
  state.SetLabel(one.productIsa() == runtime::WaveletProductIsa::kSse2 ? "sse2" : "avx2+fma");
  one.setLightingWavelets(f.relighter->lightingWavelets());
  std::vector<float> out(std::size_t(f.transport.rows) * 3);
  runtime::WaveletRelightOptions o;
  o.terms = terms;
  std::vector<double> ms;
  runtime::WaveletFrameStats s;
  for (auto _ : state) {
    s = one.relight(o, out.data());
    ms.push_back(s.milliseconds);
  }
  Row& r = gTable[{n, int(terms)}];
  (sse2 ? r.oneThreadSse2Ms : r.oneThreadMs) = medianOf(ms);
  if (gBandwidth1 > 0) r.boundOneMs = 1e3 * double(s.bytesRead + s.bytesWritten) / gBandwidth1;
}

// The same selection, the product through Eigen: for each selected column, an InnerIterator
// walk adding value·L̃ (RGB) into a dense V×3 result, then the albedo; one thread.
void BM_EigenProduct(benchmark::State& state) {
  const int n = int(state.range(0));
  const std::size_t terms = std::size_t(state.range(1));
  Fixture& f = fixture(n);
  f.buildEigen();
  const core::CubeWaveletsRgb& l = f.relighter->lightingWavelets();
  const std::vector<float> area = core::cubeSupportTexels(n);
  std::vector<float> prio;
  core::waveletPriorities(l, core::WaveletPriority::kArea, area.data(), prio);
  const std::vector<std::uint32_t> sel = core::selectWaveletTerms(prio, terms);
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> y(f.transport.rows, 3);
  Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>> albedo(
      f.transport.albedo.data(), f.transport.rows, 3);
  std::vector<double> ms;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    y.setZero();
    for (std::uint32_t j : sel) {
      const Eigen::RowVector3f c(l.r[j], l.g[j], l.b[j]);
      for (Eigen::SparseMatrix<float, Eigen::ColMajor, int>::InnerIterator e(f.eigen, int(j)); e;
           ++e)
        y.row(e.index()) += e.value() * c;
    }
    y.array() *= albedo.array();
    benchmark::DoNotOptimize(y.data());
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  gTable[{n, int(terms)}].eigenMs = medianOf(ms);
}

const int kTerms[] = {10, 30, 100, 200, 300, 1000};

void registerAll() {
  benchmark::RegisterBenchmark("StreamRead/threads:1", BM_StreamRead)
      ->Arg(1)
      ->Iterations(1)
      ->Unit(benchmark::kMillisecond);
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  benchmark::RegisterBenchmark("StreamRead/threads:all", BM_StreamRead)
      ->Arg(hw)
      ->Iterations(1)
      ->Unit(benchmark::kMillisecond);
  for (int n : {32, 64}) {
    for (int k : kTerms)
      benchmark::RegisterBenchmark("Relight", BM_Relight)
          ->Args({n, k, 0})
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    benchmark::RegisterBenchmark("RelightSse2", BM_Relight)
        ->Args({n, 200, 1})
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    for (int isa : {0, 1})
      benchmark::RegisterBenchmark(isa ? "RelightOneThreadSse2" : "RelightOneThread",
                                   BM_RelightOneThread)
          ->Args({n, 200, isa})
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    for (int k : kTerms)
      benchmark::RegisterBenchmark("EigenProduct", BM_EigenProduct)
          ->Args({n, k})
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
  }
}

void printTable() {
  std::printf(
      "\nPer-frame relight, 140,000 vertices, RGB, area-weighted top-k (ms = selection + "
      "product)\n");
  std::printf("streaming read bandwidth: %.2f GB/s (%u threads), %.2f GB/s (1 thread)\n",
              gBandwidth / 1e9, std::max(1u, std::thread::hardware_concurrency()),
              gBandwidth1 / 1e9);
  std::printf(
      "| cube | terms | non-zeros | MB read | ms | Hz | memory bound ms | ms / bound | 1 thread ms "
      "| Eigen ms |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const auto& [key, r] : gTable) {
    if (r.ms == 0) continue;
    char one[32] = "";
    if (r.oneThreadMs > 0) std::snprintf(one, sizeof one, "%.2f", r.oneThreadMs);
    std::printf("| 6x%dx%d | %d | %.3gM | %.1f | %.2f | %.0f | %.2f | %.2f | %s | %.2f |\n",
                key.first, key.first, key.second, r.nnz / 1e6, r.mb, r.ms, 1e3 / r.ms, r.boundMs,
                r.boundMs > 0 ? r.ms / r.boundMs : 0.0, one, r.eigenMs);
  }
  std::printf(
      "\nSame-run instruction sets and ratios at 200 terms (medians; bound = bytes read and "
      "written "
      "/ streaming bandwidth of the same thread count):\n");
  std::printf(
      "| cube | 2 thr chosen ms | 2 thr SSE2 ms | ms / bound | 1 thr chosen ms | 1 thr SSE2 ms | "
      "1 thr / bound | Eigen ms | Eigen / 1 thr "
      "|\n|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const auto& [key, r] : gTable) {
    if (key.second != 200 || r.ms == 0) continue;
    std::printf("| 6x%dx%d | %.2f | %.2f | %.1f | %.2f | %.2f | %.1f | %.2f | %.2f |\n", key.first,
                key.first, r.ms, r.sse2Ms, r.boundMs > 0 ? r.ms / r.boundMs : 0.0, r.oneThreadMs,
                r.oneThreadSse2Ms, r.boundOneMs > 0 ? r.oneThreadMs / r.boundOneMs : 0.0, r.eigenMs,
                r.oneThreadMs > 0 ? r.eigenMs / r.oneThreadMs : 0.0);
  }
  std::printf(
      "\nNg, Ramamoorthi & Hanrahan 2003 (published): 200 terms, colour, 80k-vertex Buddha, "
      "6x64x64, "
      "314 MB at 3.8%% non-zero, 2.8 GHz Pentium 4: 3.5 Hz (286 ms).\n");
}

}  // namespace

int main(int argc, char** argv) {
  registerAll();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  printTable();
  gFixture.reset();
  return 0;
}
