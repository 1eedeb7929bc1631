// PRT bake throughput (bake/transfer) on the Stanford bunny, against raw Embree occlusion of the
// very same rays: the ceiling for the shadowed pass on this machine. The bunny is read by a tiny
// ASCII PLY reader below (x y z of each vertex, triangle faces).
#include <penumbra/bake/prt_bake.h>
#include <penumbra/bake/ray_scene.h>
#include <penumbra/bake/sample_directions.h>

#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <ctime>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

namespace {

using namespace penumbra;
using namespace penumbra::bake;

// ASCII PLY: the first three vertex properties are x y z; faces are "n i0 i1 … " fans.
bool readAsciiPly(const std::string& path, MeshObject& out) {
  std::ifstream in(path);
  std::string line, word;
  std::size_t vertices = 0, faces = 0;
  int vertexProps = 0;
  bool inVertex = false;
  if (!std::getline(in, line) || line.rfind("ply", 0) != 0) return false;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    ls >> word;
    if (word == "format" && line.find("ascii") == std::string::npos) return false;
    if (word == "element") {
      std::string what;
      std::size_t n;
      ls >> what >> n;
      inVertex = what == "vertex";
      (inVertex ? vertices : faces) = n;
    } else if (word == "property" && inVertex) {
      ++vertexProps;
    } else if (word == "end_header") {
      break;
    }
  }
  out.positions.resize(vertices);
  for (std::size_t v = 0; v < vertices && std::getline(in, line); ++v) {
    std::istringstream ls(line);
    ls >> out.positions[v].x >> out.positions[v].y >> out.positions[v].z;
  }
  for (std::size_t f = 0; f < faces && std::getline(in, line); ++f) {
    std::istringstream ls(line);
    std::size_t n;
    ls >> n;
    std::vector<std::uint32_t> idx(n);
    for (auto& i : idx) ls >> i;
    for (std::size_t k = 2; k < n; ++k)
      out.indices.insert(out.indices.end(), {idx[0], idx[k - 1], idx[k]});
  }
  for (std::uint32_t i : out.indices)
    if (i >= vertices) return false;
  // Area-weighted normals; vertices no face uses keep a zero normal (the bake skips them).
  std::vector<glm::dvec3> n(vertices, glm::dvec3(0.0));
  for (std::size_t t = 0; t < out.indices.size(); t += 3) {
    const glm::dvec3 a(out.positions[out.indices[t]]), b(out.positions[out.indices[t + 1]]),
        c(out.positions[out.indices[t + 2]]);
    const glm::dvec3 ng = glm::cross(b - a, c - a);
    for (int k = 0; k < 3; ++k) n[out.indices[t + k]] += ng;
  }
  out.normals.resize(vertices);
  for (std::size_t v = 0; v < vertices; ++v) {
    const double len = glm::length(n[v]);
    out.normals[v] = len > 0 ? glm::vec3(n[v] / len) : glm::vec3(0.0f);
  }
  out.name = "bunny";
  return vertices > 0 && !out.indices.empty();
}

// CPU seconds of the whole process (all TBB workers): a rate per CPU-second stays meaningful when
// the machine is shared and wall time is not.
double processCpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

const MeshObject& bunny() {
  static MeshObject mesh;
  static bool loaded =
      readAsciiPly(std::string(PENUMBRA_DATA_DIR) + "/meshes/bun_zipper.ply", mesh);
  if (!loaded) mesh = MeshObject{};
  return mesh;
}

// The bunny as occluder only (every normal zeroed, so no vertex of it is baked) plus a probe object
// holding every `stride`-th bunny vertex with its normal and no faces: a subsampled bake whose rays
// still see the whole bunny.
std::vector<MeshObject> subsampledScene(std::size_t stride) {
  MeshObject occluder = bunny();
  MeshObject probes;
  probes.name = "probes";
  for (std::size_t v = 0; v < occluder.positions.size(); v += stride) {
    if (occluder.normals[v] == glm::vec3(0.0f)) continue;
    probes.positions.push_back(occluder.positions[v]);
    probes.normals.push_back(occluder.normals[v]);
  }
  std::fill(occluder.normals.begin(), occluder.normals.end(), glm::vec3(0.0f));
  return {occluder, probes};
}

// Enough probes for about 3 M traced rays per case.
std::size_t strideFor(int rays) {
  const double target = 3.0e6;
  const double perVertex = rays / 2.0;
  return std::max<std::size_t>(1, std::size_t(bunny().positions.size() * perVertex / target));
}

void BM_PrtShadowed(benchmark::State& state) {
  if (bunny().positions.empty()) return state.SkipWithError("cannot read bun_zipper.ply");
  PrtSettings s;
  s.order = int(state.range(0));
  s.rays = int(state.range(1));
  s.query = state.range(2) ? RayQuery::kStream : RayQuery::kSingle;
  s.mode = PrtMode::kShadowed;
  const auto scene = subsampledScene(strideFor(s.rays));
  PrtStats stats;
  double rays = 0, secs = 0, cpu = 0;
  for (auto _ : state) {
    const double c0 = processCpuSeconds();
    auto r = bakePrt(scene, s, &stats);
    cpu += processCpuSeconds() - c0;
    if (!r) return state.SkipWithError(r.status().message().c_str());
    rays += double(stats.raysCast);
    secs += stats.secondsVisibility;
  }
  state.counters["Mrays/cpu_s"] = rays / cpu * 1e-6;
  state.counters["probes"] = double(stats.vertices - stats.skippedVertices);
  state.counters["Mrays/s"] = rays / secs * 1e-6;
  state.counters["occluded%"] = 100.0 * double(stats.raysOccluded) / double(stats.raysCast);
  state.SetLabel(s.query == RayQuery::kStream ? "rtcOccluded1M" : "rtcOccluded1");
}

// Raw Embree on the bake's own rays: same origins (offset), same rotated Fibonacci directions, same
// hemisphere culling; only rtcOccluded is timed.
void BM_RawEmbreeOccluded(benchmark::State& state) {
  if (bunny().positions.empty()) return state.SkipWithError("cannot read bun_zipper.ply");
  const int rays = int(state.range(0));
  const bool stream = state.range(1) != 0;
  const auto scene = subsampledScene(strideFor(rays));
  std::vector<WorldMesh> world;
  for (const auto& o : scene) world.push_back(*toWorld(o));
  auto rs = RayScene::build(world);
  if (!rs) return state.SkipWithError(rs.status().message().c_str());
  const auto rtcScene = static_cast<RTCScene>(rs->nativeScene());
  const auto set = sphericalFibonacci(rays);
  const WorldMesh& probes = world[1];
  std::vector<std::vector<RTCRay>> perVertex(probes.positions.size());
  std::size_t total = 0;
  for (std::size_t v = 0; v < probes.positions.size(); ++v) {
    const glm::vec3 n = probes.normals[v];
    const glm::vec3 o = offsetRayOrigin(probes.positions[v], n);
    const glm::dmat3 rot = vertexRotation(1, 1, std::uint32_t(v));
    for (const auto& d0 : set) {
      const glm::vec3 d(glm::normalize(rot * d0));
      if (glm::dot(glm::dvec3(n), glm::dvec3(d)) <= 0) continue;
      RTCRay r{};
      r.org_x = o.x, r.org_y = o.y, r.org_z = o.z, r.tnear = 0;
      r.dir_x = d.x, r.dir_y = d.y, r.dir_z = d.z, r.time = 0;
      r.tfar = std::numeric_limits<float>::infinity(), r.mask = ~0u, r.id = 0, r.flags = 0;
      perVertex[v].push_back(r);
    }
    total += perVertex[v].size();
  }
  auto work = perVertex;
  double cpu = 0;
  for (auto _ : state) {
    state.PauseTiming();
    work = perVertex;  // occlusion overwrites tfar
    state.ResumeTiming();
    const double c0 = processCpuSeconds();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, work.size(), 64),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        RTCIntersectContext ctx;
                        rtcInitIntersectContext(&ctx);
                        for (std::size_t v = r.begin(); v != r.end(); ++v) {
                          auto& batch = work[v];
                          if (stream) {
                            ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
                            rtcOccluded1M(rtcScene, &ctx, batch.data(), unsigned(batch.size()),
                                          sizeof(RTCRay));
                          } else {
                            for (auto& ray : batch) rtcOccluded1(rtcScene, &ctx, &ray);
                          }
                        }
                      });
    cpu += processCpuSeconds() - c0;
  }
  state.counters["Mrays/cpu_s"] = double(total) * double(state.iterations()) / cpu * 1e-6;
  state.counters["Mrays/s"] =
      benchmark::Counter(double(total) * 1e-6, benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(stream ? "rtcOccluded1M" : "rtcOccluded1");
}

void BM_PrtInterreflected(benchmark::State& state) {
  if (bunny().positions.empty()) return state.SkipWithError("cannot read bun_zipper.ply");
  // The whole bunny: bounces gather at hits on it, so every vertex must carry transfer.
  PrtSettings s;
  s.order = int(state.range(0));
  s.rays = int(state.range(1));
  s.mode = PrtMode::kInterreflected;
  s.bounces = 2;
  PrtStats stats;
  double cpu = 0;
  for (auto _ : state) {
    const double c0 = processCpuSeconds();
    auto r = bakePrt({bunny()}, s, &stats);
    cpu += processCpuSeconds() - c0;
    if (!r) return state.SkipWithError(r.status().message().c_str());
  }
  state.counters["bake_cpu_s"] = cpu;
  state.counters["vertices"] = double(stats.vertices - stats.skippedVertices);
  state.counters["visibility_s"] = stats.secondsVisibility;
  state.counters["Mrays/s"] = double(stats.raysCast) / stats.secondsVisibility * 1e-6;
  state.counters["hits/vertex"] = double(stats.hitsStored) / double(stats.vertices);
  for (std::size_t b = 0; b < stats.secondsPerBounce.size(); ++b)
    state.counters["bounce" + std::to_string(b + 1) + "_s"] = stats.secondsPerBounce[b];
}

BENCHMARK(BM_PrtShadowed)
    ->ArgNames({"order", "rays", "stream"})
    ->Args({3, 256, 1})
    ->Args({3, 256, 0})
    ->Args({5, 256, 1})
    ->Args({3, 1024, 1})
    ->Args({3, 1024, 0})
    ->Args({5, 1024, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();
BENCHMARK(BM_RawEmbreeOccluded)
    ->ArgNames({"rays", "stream"})
    ->Args({256, 1})
    ->Args({256, 0})
    ->Args({1024, 1})
    ->Args({1024, 0})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2)
    ->UseRealTime();
BENCHMARK(BM_PrtInterreflected)
    ->ArgNames({"order", "rays"})
    ->Args({3, 64})
    ->Args({3, 256})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
