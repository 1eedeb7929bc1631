// Wavelet transport bake (Ng, Ramamoorthi & Hanrahan 2003) throughput on the Stanford bunny: 64
// hero vertices (every 500th, the whole bunny occludes), cube N = 8, 16, 32, 64, one ray per
// texel; next to raw Embree rtcOccluded1M over the same origins and texel-centre directions above
// each horizon — the ceiling for the trace. Counters: seconds per vertex, rays per second. Both
// run at 1 and 2 threads (the raw rays split into the same contiguous vertex ranges), each case
// repeated; after the runs a summary prints the medians of the trace rates and the same-run
// bake / raw ratio at equal thread counts, the figure docs/PERFORMANCE.md quotes.
#include <penumbra/bake/import.h>
#include <penumbra/bake/ray_scene.h>
#include <penumbra/bake/wavelet_bake.h>
#include <penumbra/core/environment.h>

#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <map>
#include <thread>
#include <utility>
#include <vector>

namespace {

using namespace penumbra;

// Trace rates (rays per second) of every iteration by (cube, threads), for the summary.
std::map<std::pair<int, int>, std::vector<double>> gBakeRate, gRawRate;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Scene {
  std::vector<bake::MeshObject> objects;  // bunny, hero points
};

const Scene& scene() {
  static Scene s = [] {
    Scene out;
    auto imported =
        bake::importScene(std::string(PENUMBRA_DATA_DIR) + "/meshes/bun_zipper.ply", {});
    if (!imported) return out;
    out.objects.push_back(imported->objects[0]);
    bake::MeshObject hero;
    hero.name = "hero";
    const auto& b = imported->objects[0];
    for (std::size_t v = 0; v < b.positions.size() && hero.positions.size() < 64; v += 500) {
      hero.positions.push_back(b.positions[v]);
      hero.normals.push_back(b.normals[v]);
    }
    out.objects.push_back(hero);
    return out;
  }();
  return s;
}

void BM_WaveletBake(benchmark::State& state) {
  const Scene& s = scene();
  if (s.objects.empty()) {
    state.SkipWithError("bunny missing");
    return;
  }
  bake::WaveletBakeSettings settings;
  settings.cubeSize = int(state.range(0));
  settings.heroObjects = {"hero"};
  settings.threads = int(state.range(1));
  bake::WaveletBakeStats st;
  double trace = 0, total = 0;
  std::size_t rays = 0, rows = 0;
  for (auto _ : state) {
    auto r = bake::bakeWaveletTransport(s.objects, settings, &st);
    if (!r) {
      state.SkipWithError(r.status().message().c_str());
      return;
    }
    trace += st.secondsTrace;
    total += st.secondsTrace + st.secondsCompress;
    gBakeRate[{settings.cubeSize, settings.threads}].push_back(double(st.raysCast) /
                                                               st.secondsTrace);
    rays += st.raysCast;
    rows += st.rows;
    benchmark::DoNotOptimize(r->front().transport.nonZeros());
  }
  state.counters["s_per_vertex"] = total / double(rows);
  state.counters["rays_per_s"] = double(rays) / trace;
  state.counters["rays_per_vertex"] = double(rays) / double(rows);
  state.counters["nnz_per_vertex"] = double(st.nonZeros) / double(st.rows);
}
BENCHMARK(BM_WaveletBake)
    ->ArgsProduct({{8, 16, 32, 64}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_RawEmbreeOccluded1M(benchmark::State& state) {
  const Scene& s = scene();
  if (s.objects.empty()) {
    state.SkipWithError("bunny missing");
    return;
  }
  const int n = int(state.range(0));
  std::vector<bake::WorldMesh> world;
  for (const auto& o : s.objects) world.push_back(*bake::toWorld(o));
  auto rs = bake::RayScene::build(world);
  RTCScene native = static_cast<RTCScene>(rs->nativeScene());
  const bake::MeshObject& hero = s.objects[1];
  std::vector<std::vector<RTCRay>> batches;
  for (std::size_t v = 0; v < hero.positions.size(); ++v) {
    const glm::vec3 o = bake::offsetRayOrigin(hero.positions[v], hero.normals[v]);
    std::vector<RTCRay> rays;
    for (int f = 0; f < 6; ++f)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const glm::vec3 d(core::cubeTexelDirection(core::CubeFace(f), n, i, j));
          if (glm::dot(d, hero.normals[v]) <= 0.0f) continue;
          RTCRay r{};
          r.org_x = o.x, r.org_y = o.y, r.org_z = o.z;
          r.dir_x = d.x, r.dir_y = d.y, r.dir_z = d.z;
          r.tnear = 0.0f;
          r.tfar = std::numeric_limits<float>::infinity();
          r.mask = 0xFFFFFFFFu;
          rays.push_back(r);
        }
    batches.push_back(std::move(rays));
  }
  // The same rays on the same number of threads as the bake case: contiguous vertex ranges.
  const int threads = int(state.range(1));
  std::size_t perIteration = 0;
  for (const auto& b : batches) perIteration += b.size();
  std::vector<std::vector<RTCRay>> fresh = batches;
  std::size_t total = 0;
  for (auto _ : state) {
    state.PauseTiming();
    fresh = batches;  // tfar reset outside the timing
    state.ResumeTiming();
    const auto t0 = std::chrono::steady_clock::now();
    auto run = [&](int t) {
      const std::size_t a = fresh.size() * std::size_t(t) / std::size_t(threads);
      const std::size_t e = fresh.size() * std::size_t(t + 1) / std::size_t(threads);
      for (std::size_t v = a; v < e; ++v) {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
        rtcOccluded1M(native, &ctx, fresh[v].data(), unsigned(fresh[v].size()), sizeof(RTCRay));
      }
    };
    if (threads <= 1) {
      run(0);
    } else {
      std::vector<std::thread> pool;
      for (int t = 0; t < threads; ++t) pool.emplace_back(run, t);
      for (auto& th : pool) th.join();
    }
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    gRawRate[{n, threads}].push_back(double(perIteration) / dt);
    total += perIteration;
  }
  state.counters["rays_per_s"] = benchmark::Counter(double(total), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RawEmbreeOccluded1M)
    ->ArgsProduct({{8, 16, 32, 64}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void printSummary() {
  std::printf("\nSame-run trace rates (median of every iteration, Mrays/s):\n");
  std::printf(
      "| cube | threads | bake | raw rtcOccluded1M | bake / raw |\n|---|---:|---:|---:|---:|\n");
  for (const auto& [key, rates] : gBakeRate) {
    const double bake = median(rates);
    const auto it = gRawRate.find(key);
    const double raw = it == gRawRate.end() ? 0.0 : median(it->second);
    std::printf("| 6x%dx%d | %d | %.2f | %.2f | %.2f |\n", key.first, key.first, key.second,
                bake / 1e6, raw / 1e6, raw > 0 ? bake / raw : 0.0);
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  printSummary();
  benchmark::Shutdown();
  return 0;
}
