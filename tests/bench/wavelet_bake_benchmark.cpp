// Wavelet transport bake (Ng, Ramamoorthi & Hanrahan 2003) throughput on the Stanford bunny: 64
// hero vertices (every 500th, the whole bunny occludes), cube N = 8, 16, 32, 64, one ray per
// texel; next to raw Embree rtcOccluded1M over the same origins and texel-centre directions above
// each horizon — the ceiling for the trace. Counters: seconds per vertex, rays per second.
#include <penumbra/bake/import.h>
#include <penumbra/bake/ray_scene.h>
#include <penumbra/bake/wavelet_bake.h>
#include <penumbra/core/environment.h>

#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>
#include <glm/geometric.hpp>

#include <limits>

namespace {

using namespace penumbra;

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
  std::size_t total = 0;
  for (auto _ : state) {
    for (auto& b : batches) {
      state.PauseTiming();
      for (auto& r : b) r.tfar = std::numeric_limits<float>::infinity();
      state.ResumeTiming();
      RTCIntersectContext ctx;
      rtcInitIntersectContext(&ctx);
      ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
      rtcOccluded1M(native, &ctx, b.data(), unsigned(b.size()), sizeof(RTCRay));
      total += b.size();
    }
  }
  state.counters["rays_per_s"] = benchmark::Counter(double(total), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RawEmbreeOccluded1M)->Arg(8)->Arg(16)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
