// SH projection throughput (core::projectEnvironment, the structured path, and
// core::projectEnvironmentReference, texel by texel) against the memory-read bound of the same
// machine: BM_StreamRead sums a buffer far larger than the caches; each projection reports
// bound_ms = bytes of radiance read / the best stream rate, the time a purely bandwidth-bound pass
// needs. Built with PENUMBRA_GOOGLE_SH_SOURCE, google/spherical-harmonics' ProjectEnvironment runs
// on the same equirect map (its order = bands − 1). After the runs a summary prints the median of
// every case's iterations and the same-run ratios.
#include <penumbra/core/sh_projection.h>

#include <benchmark/benchmark.h>

#if defined(PENUMBRA_HAVE_GOOGLE_SH)
#include "sh/image.h"
#include "sh/spherical_harmonics.h"
#endif

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <map>
#include <random>
#include <string>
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

// Seconds of every iteration by case ("equirect/structured/order 3/threads 1"), for the summary.
std::map<std::string, std::vector<double>> gTimes;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string key(const char* map, const char* method, int order, int threads) {
  return std::string(map) + "/" + method + "/order " + std::to_string(order) + "/threads " +
         std::to_string(threads);
}

template <typename Fn>
void timed(benchmark::State& state, const std::string& name, Fn&& fn) {
  std::vector<double>& times = gTimes[name];
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    fn();
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
}

void runProjection(benchmark::State& state, const EnvironmentMap& env, bool reference) {
  const int order = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const char* map = env.kind == EnvironmentMap::Kind::kCube ? "cube" : "equirect";
  timed(state, key(map, reference ? "reference" : "structured", order, threads), [&] {
    auto coeffs = reference ? projectEnvironmentReference(env, order, nullptr, threads)
                            : projectEnvironment(env, order, nullptr, threads);
    benchmark::DoNotOptimize(coeffs.data());
  });
  const double bytes = double(env.texels()) * 3 * sizeof(float);
  state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(bytes));
  state.counters["Mtexel/s"] = benchmark::Counter(
      double(env.texels()) * double(state.iterations()) / 1e6, benchmark::Counter::kIsRate);
  state.counters["bound_ms"] = 1e3 * bytes / gBytesPerSecond;
  state.counters["stream_GB/s"] = gBytesPerSecond / 1e9;
}

void BM_ProjectCube512(benchmark::State& state) { runProjection(state, cubeMap(), false); }
void BM_ProjectEquirect2048(benchmark::State& state) { runProjection(state, equirectMap(), false); }
void BM_ReferenceCube512(benchmark::State& state) { runProjection(state, cubeMap(), true); }
void BM_ReferenceEquirect2048(benchmark::State& state) {
  runProjection(state, equirectMap(), true);
}

#if defined(PENUMBRA_HAVE_GOOGLE_SH)
// The map as google/spherical-harmonics reads it: its sh::Image interface over our texels (no
// copy, one virtual call per texel, as its own DefaultImage costs).
class MapImage : public sh::Image {
 public:
  explicit MapImage(const ImageRgb& img) : img_(img) {}
  int width() const override { return img_.width; }
  int height() const override { return img_.height; }
  Eigen::Array3f GetPixel(int x, int y) const override {
    const float* p = &img_.rgb[(std::size_t(y) * img_.width + x) * 3];
    return Eigen::Array3f(p[0], p[1], p[2]);
  }
  void SetPixel(int, int, const Eigen::Array3f&) override {}

 private:
  const ImageRgb& img_;
};

void BM_GoogleShEquirect2048(benchmark::State& state) {
  const int order = static_cast<int>(state.range(0));
  const MapImage image(equirectMap().equirect);
  timed(state, key("equirect", "google", order, 1), [&] {
    auto coeffs = sh::ProjectEnvironment(order - 1, image);
    benchmark::DoNotOptimize(coeffs->data());
  });
  state.counters["bound_ms"] = 1e3 * double(equirectMap().texels()) * 12 / gBytesPerSecond;
}
#endif

// Medians of this run's iterations and their ratios: the figures docs/PERFORMANCE.md quotes.
void printSummary() {
  if (gTimes.empty()) return;
  std::printf("\nSame-run summary (median of every iteration; stream %.1f GB/s):\n",
              gBytesPerSecond / 1e9);
  std::printf("%-9s %5s %7s %12s %12s %12s %10s %10s %10s\n", "map", "order", "threads",
              "struct ms", "ref ms", "google ms", "ref/str", "google/str", "str/bound");
  for (const char* map : {"equirect", "cube"}) {
    const double bytes = double(map[0] == 'c' ? cubeMap().texels() : equirectMap().texels()) * 12;
    const double boundMs = 1e3 * bytes / gBytesPerSecond;
    for (int order : {3, 5, 8})
      for (int threads : {1, 0}) {
        auto get = [&](const char* method, int t) {
          auto it = gTimes.find(key(map, method, order, t));
          return it == gTimes.end() ? 0.0 : 1e3 * median(it->second);
        };
        const double fast = get("structured", threads), ref = get("reference", threads),
                     google = threads == 1 ? get("google", 1) : 0.0;
        if (fast == 0 && ref == 0 && google == 0) continue;
        auto ratio = [](double a, double b) { return a > 0 && b > 0 ? a / b : 0.0; };
        std::printf("%-9s %5d %7d %12.3f %12.3f %12.3f %10.1f %10.1f %10.1f\n", map, order, threads,
                    fast, ref, google, ratio(ref, fast), ratio(google, fast), ratio(fast, boundMs));
      }
  }
}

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
BENCHMARK(BM_ReferenceCube512)
    ->ArgNames({"order", "threads"})
    ->ArgsProduct({{3, 5, 8}, {1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_ReferenceEquirect2048)
    ->ArgNames({"order", "threads"})
    ->ArgsProduct({{3, 5, 8}, {1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
#if defined(PENUMBRA_HAVE_GOOGLE_SH)
BENCHMARK(BM_GoogleShEquirect2048)
    ->ArgNames({"order"})
    ->Args({3})
    ->Args({5})
    ->Args({8})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
#endif

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  // A first estimate in case BM_StreamRead is filtered out; BM_StreamRead (registered first, so it
  // runs before the projections) raises it to the best rate it sees.
  measureBandwidthOnce();
  benchmark::RunSpecifiedBenchmarks();
  printSummary();
  benchmark::Shutdown();
  return 0;
}
