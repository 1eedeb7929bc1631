// SH projection throughput (core::projectEnvironment) against the memory-read bound of the same
// machine: BM_StreamRead sums a buffer far larger than the caches; each projection reports
// bound_ms = bytes of radiance read / the best stream rate, the time a purely bandwidth-bound pass
// needs.
#include <penumbra/core/sh_projection.h>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

using namespace penumbra::core;

namespace {

double gBytesPerSecond = 1;  // measured in main() before any benchmark runs

void BM_StreamRead(benchmark::State& state) {
  const std::size_t bytes = std::size_t(512) << 20;  // 512 MiB: far beyond any cache
  std::vector<std::uint64_t> buf(bytes / sizeof(std::uint64_t));
  for (std::size_t i = 0; i < buf.size(); ++i) buf[i] = i * 0x9E3779B97F4A7C15ull;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    std::uint64_t s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    for (std::size_t i = 0; i < buf.size(); i += 4) {
      s0 += buf[i], s1 += buf[i + 1], s2 += buf[i + 2], s3 += buf[i + 3];
    }
    benchmark::DoNotOptimize(s0 + s1 + s2 + s3);
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // The bound is the best sustained rate seen in this process.
    gBytesPerSecond = std::max(gBytesPerSecond, double(bytes) / dt);
  }
  state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(bytes));
  state.counters["best_GB/s"] = gBytesPerSecond / 1e9;
}

void fill(ImageRgb& img, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(0.01f, 10.0f);
  for (float& v : img.rgb) v = u(rng);
}

const EnvironmentMap& cubeMap() {
  static const EnvironmentMap env = [] {
    EnvironmentMap e;
    e.kind = EnvironmentMap::Kind::kCube;
    std::mt19937 rng(1);
    for (auto& f : e.faces) {
      f = ImageRgb(512, 512);
      fill(f, rng);
    }
    return e;
  }();
  return env;
}

const EnvironmentMap& equirectMap() {
  static const EnvironmentMap env = [] {
    EnvironmentMap e;
    e.equirect = ImageRgb(2048, 1024);
    std::mt19937 rng(2);
    fill(e.equirect, rng);
    return e;
  }();
  return env;
}

void runProjection(benchmark::State& state, const EnvironmentMap& env) {
  const int order = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  for (auto _ : state) {
    auto coeffs = projectEnvironment(env, order, nullptr, threads);
    benchmark::DoNotOptimize(coeffs.data());
  }
  const double bytes = double(env.texels()) * 3 * sizeof(float);
  state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(bytes));
  state.counters["Mtexel/s"] = benchmark::Counter(
      double(env.texels()) * double(state.iterations()) / 1e6, benchmark::Counter::kIsRate);
  state.counters["bound_ms"] = 1e3 * bytes / gBytesPerSecond;
  state.counters["stream_GB/s"] = gBytesPerSecond / 1e9;
}

void BM_ProjectCube512(benchmark::State& state) { runProjection(state, cubeMap()); }
void BM_ProjectEquirect2048(benchmark::State& state) { runProjection(state, equirectMap()); }

// Stream bandwidth is measured once before the projections so bound_ms uses this run's figure.
void measureBandwidthOnce() {
  const std::size_t bytes = std::size_t(512) << 20;
  std::vector<std::uint64_t> buf(bytes / sizeof(std::uint64_t), 1);
  double best = 0;
  for (int rep = 0; rep < 3; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    std::uint64_t s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    for (std::size_t i = 0; i < buf.size(); i += 4) {
      s0 += buf[i], s1 += buf[i + 1], s2 += buf[i + 2], s3 += buf[i + 3];
    }
    benchmark::DoNotOptimize(s0 + s1 + s2 + s3);
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = std::max(best, double(bytes) / dt);
  }
  gBytesPerSecond = best;
}

}  // namespace

BENCHMARK(BM_StreamRead)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ProjectCube512)
    ->ArgNames({"order", "threads"})
    ->ArgsProduct({{3, 5, 8}, {1, 0}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_ProjectEquirect2048)
    ->ArgNames({"order", "threads"})
    ->ArgsProduct({{3, 5, 8}, {1, 0}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  // A first estimate in case BM_StreamRead is filtered out; BM_StreamRead (registered first, so it
  // runs before the projections) raises it to the best rate it sees.
  measureBandwidthOnce();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
