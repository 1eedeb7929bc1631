// penumbra-benchmark-wavelet-compute: per-frame wavelet relighting on the GPU (one compute dispatch
// over the light-major transport in storage buffers, gl/wavelet_compute.h) next to the CPU
// relighter on the same matrix and terms, same run. The transport is penumbra-benchmark-wavelet's
// synthetic shadowed-like one (rows ρ/π·max(n·ω,0)·ΔΩ with random occluders, ~4% non-zero at
// 6×64²), at a vertex count given by --vertices (default 140,000). It runs on any device the
// headless context finds and names it (GL_RENDERER): on llvmpipe the "GPU" is the CPU's own cores
// running the shader, so the ratio says what the path costs there, not what a GPU would do.
//
// Times (medians over the iterations): GPU wall = terms upload + dispatch + glFinish, measured on
// the CPU clock; GPU time = a GL_TIME_ELAPSED query around the dispatch; CPU = relightTerms (the
// product alone, the relighter's default threads). The selection is the same and not timed.
#include <penumbra/core/wavelet_cube.h>
#include <penumbra/core/wavelet_select.h>
#include <penumbra/core/wavelet_sparse.h>
#include <penumbra/gl/wavelet_compute.h>
#include <penumbra/gl_headless/headless_context.h>
#include <penumbra/runtime/wavelet_relight.h>

#include <benchmark/benchmark.h>
#include <epoxy/gl.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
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

std::uint32_t gVertices = 140000;

// A bright synthetic sky (one very bright texel: a sun), Haar-transformed.
core::CubeWaveletsRgb lighting(int n) {
  return core::cubeHaarForwardRgb(bench::syntheticSky(n)).value();
}

std::optional<gl::HeadlessContext> gContext;
std::string gRenderer = "(no context)";

struct Fixture {
  int n = 0;
  core::WaveletTransport transport;
  core::CubeWaveletsRgb light;
  std::unique_ptr<runtime::WaveletRelighter> cpu;
  std::optional<gl::WaveletComputeRelighter> gpu;
  std::string gpuError;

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
    core::WaveletTransportBuilder b(n, core::WaveletBuildOptions{});
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> alb(0.3f, 0.9f);
    for (std::uint32_t v = 0; v < gVertices; ++v) {
      const SparseRow& r = pool[std::size_t(v) * kPoolRows / gVertices];
      b.addSparseHaarRow(r.index.data(), r.value.data(), r.index.size(),
                         glm::vec3(alb(rng), alb(rng), alb(rng)));
    }
    pool.clear();
    transport = std::move(b.build().value());
    light = lighting(n);
    cpu = std::make_unique<runtime::WaveletRelighter>(transport, 0);
    cpu->setLightingWavelets(light);
    const double built =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto t1 = std::chrono::steady_clock::now();
    auto g = gl::WaveletComputeRelighter::create(transport);
    if (g) {
      gpu.emplace(std::move(g.value()));
      glFinish();
    } else {
      gpuError = g.status().message();
    }
    const double uploaded =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    std::printf(
        "6x%dx%d: %u vertices, %.2f%% non-zero, %zu non-zeros, %zu runs, %.1f MB (built in "
        "%.1f s; GPU upload %.2f s, %.1f MB on the device%s%s; %d CPU product threads)\n",
        n, n, transport.rows, 100.0 * transport.density(), transport.nonZeros(), transport.runs(),
        transport.matrixBytes() / 1e6, built, uploaded, gpu ? gpu->deviceBytes() / 1e6 : 0.0,
        gpu ? "" : "; GPU refused: ", gpuError.c_str(), cpu->threads());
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

double medianOf(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Row {
  double gpuWallMs = 0, gpuMs = 0, cpuMs = 0, nnz = 0;
};
std::map<std::pair<int, int>, Row> gTable;

std::vector<std::uint32_t> terms(const Fixture& f, std::size_t k) {
  std::vector<float> prio;
  const std::vector<float> area = core::cubeSupportTexels(f.n);
  core::waveletPriorities(f.light, core::WaveletPriority::kArea, area.data(), prio);
  return core::selectWaveletTerms(prio, k);
}

void BM_GpuRelight(benchmark::State& state) {
  const int n = int(state.range(0));
  const std::size_t k = std::size_t(state.range(1));
  Fixture& f = fixture(n);
  if (!f.gpu) {
    state.SkipWithError(("no GPU path: " + f.gpuError).c_str());
    return;
  }
  const std::vector<std::uint32_t> sel = terms(f, k);
  std::vector<float> rgb(sel.size() * 3);
  for (std::size_t i = 0; i < sel.size(); ++i) {
    rgb[3 * i] = f.light.r[sel[i]];
    rgb[3 * i + 1] = f.light.g[sel[i]];
    rgb[3 * i + 2] = f.light.b[sel[i]];
  }
  GLuint query = 0;
  glGenQueries(1, &query);
  std::vector<double> wall, gpu;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    glBeginQuery(GL_TIME_ELAPSED, query);
    const core::Status s = f.gpu->relightTerms(sel.data(), rgb.data(), sel.size());
    glEndQuery(GL_TIME_ELAPSED);
    glFinish();
    wall.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    GLuint64 ns = 0;
    glGetQueryObjectui64v(query, GL_QUERY_RESULT, &ns);
    gpu.push_back(double(ns) / 1e6);
    if (!s) state.SkipWithError(s.message().c_str());
  }
  glDeleteQueries(1, &query);
  Row& r = gTable[{n, int(k)}];
  r.gpuWallMs = medianOf(wall);
  r.gpuMs = medianOf(gpu);
  state.counters["gpu_ms"] = r.gpuMs;
  state.SetLabel(gRenderer);
}

void BM_CpuRelight(benchmark::State& state) {
  const int n = int(state.range(0));
  const std::size_t k = std::size_t(state.range(1));
  Fixture& f = fixture(n);
  const std::vector<std::uint32_t> sel = terms(f, k);
  std::vector<float> out(std::size_t(f.transport.rows) * 3);
  std::vector<double> ms;
  runtime::WaveletFrameStats s;
  for (auto _ : state) {
    s = f.cpu->relightTerms(sel, out.data());
    ms.push_back(s.productMilliseconds);
    benchmark::DoNotOptimize(out.data());
  }
  Row& r = gTable[{n, int(k)}];
  r.cpuMs = medianOf(ms);
  r.nnz = double(s.nonZerosTouched);
  state.counters["nnz"] = r.nnz;
}

const int kTerms[] = {30, 200, 1000};

void registerAll() {
  for (int n : {32, 64})
    for (int k : kTerms) {
      benchmark::RegisterBenchmark("GpuRelight", BM_GpuRelight)
          ->Args({n, k})
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime()
          ->MinTime(0.5);
      benchmark::RegisterBenchmark("CpuRelight", BM_CpuRelight)
          ->Args({n, k})
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime()
          ->MinTime(0.5);
    }
}

void printTable() {
  std::printf("\nGPU relight path on %s, %u vertices, RGB, area-weighted top-k (medians, ms)\n",
              gRenderer.c_str(), gVertices);
  std::printf(
      "| cube | terms | non-zeros | GPU wall ms (upload + dispatch + glFinish) | GPU time ms "
      "(GL_TIME_ELAPSED) | GPU ms per 10^6 non-zeros | CPU product ms | GPU wall / CPU "
      "|\n|---|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const auto& [key, r] : gTable) {
    char wall[32] = "refused", gpu[32] = "n/a", per[32] = "", ratio[32] = "";
    if (r.gpuWallMs > 0) {
      std::snprintf(wall, sizeof wall, "%.2f", r.gpuWallMs);
      if (r.nnz > 0) std::snprintf(per, sizeof per, "%.1f", r.gpuWallMs / (r.nnz * 1e-6));
      if (r.cpuMs > 0) std::snprintf(ratio, sizeof ratio, "%.0f", r.gpuWallMs / r.cpuMs);
    }
    // llvmpipe answers time-elapsed queries around a dispatch with ~0: no GPU clock to read.
    if (r.gpuMs > 0.01) std::snprintf(gpu, sizeof gpu, "%.2f", r.gpuMs);
    std::printf("| 6x%dx%d | %d | %.3gM | %s | %s | %s | %.2f | %s |\n", key.first, key.first,
                key.second, r.nnz / 1e6, wall, gpu, per, r.cpuMs, ratio);
  }
}

}  // namespace

int main(int argc, char** argv) {
  // --vertices=N before Google Benchmark sees the arguments.
  for (int i = 1; i < argc; ++i)
    if (std::strncmp(argv[i], "--vertices=", 11) == 0) {
      gVertices = std::uint32_t(std::max(1L, std::atol(argv[i] + 11)));
      for (int j = i; j + 1 < argc; ++j) argv[j] = argv[j + 1];
      --argc;
      --i;
    }
  auto ctx = gl::HeadlessContext::create({4, 3});
  if (ctx) {
    gContext.emplace(std::move(ctx.value()));
    gRenderer = gContext->renderer();
    std::printf("device: %s (GL_RENDERER \"%s\")\n", gContext->describe().c_str(),
                reinterpret_cast<const char*>(glGetString(GL_RENDERER)));
    GLint64 maxBlock = 0;
    glGetInteger64v(GL_MAX_SHADER_STORAGE_BLOCK_SIZE, &maxBlock);
    std::printf("GL_MAX_SHADER_STORAGE_BLOCK_SIZE: %.0f MB\n", double(maxBlock) / 1e6);
  } else {
    std::printf("no OpenGL 4.3 context (%s): only the CPU rows run\n",
                ctx.status().message().c_str());
  }
  benchmark::AddCustomContext("gl_renderer", gRenderer);
  registerAll();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  printTable();
  gFixture.reset();
  gContext.reset();
  return 0;
}
