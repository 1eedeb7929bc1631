// penumbra-benchmark-glossy: the per-frame CPU cost of glossy PRT's transferred radiance on the
// Utah teapot and the Stanford bunny (runtime/glossy_transfer.h; docs/GLOSSY.md has the measured
// table), clustered PCA (Sloan, Hall, Hart & Snyder 2003: the lighting projected onto each
// cluster's K·(N+1) basis matrices once, then N multiply-adds of n² RGB per vertex) against the
// whole per-vertex matrix-vector product (Sloan, Kautz & Snyder 2002 §6: n⁴ multiply-adds per
// channel and vertex), orders 3..6, in vertices per second. Both produce the same thing,
// t_v = M_v·L for every vertex; the lobe convolution and the evaluation at the reflected view
// direction that follow are the same n² work for both and are left out.
//
// Data: teapot.obj (and the Stanford bunny, bun_zipper.ply) imported and prepared as a bake would,
// shadowed matrices (256 rays, mono), the lighting pedestrian_overpass_1k.hdr projected to SH in
// the bake frame. For every (K, N) the table printed at the end gives the compression ratio against
// the whole float32 matrices and two errors computed here from the stored basis and int16 weights
// (not the compressor's own figure): ‖M − M̂‖_F/‖M‖_F over the object, and ‖t − t̂‖/‖t‖ of the
// transferred radiance under that lighting. One thread, as the runtime functions are; the table's
// times are medians of every timed frame's thread CPU time (Google Benchmark's own columns are
// printed too).
#include <penumbra/bake/cpca.h>
#include <penumbra/bake/env_loader.h>
#include <penumbra/bake/glossy_bake.h>
#include <penumbra/bake/import.h>
#include <penumbra/bake/pack_glossy.h>
#include <penumbra/core/sh_projection.h>
#include <penumbra/runtime/glossy_transfer.h>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <map>
#include <memory>
#include <tuple>
#include <vector>

namespace {

using namespace penumbra;

constexpr int kRays = 256;

struct Compressed {
  bake::PackGlossy pack;
  runtime::GlossyTransferView view;
  double matrixError = 0, radianceError = 0, seconds = 0;
};

struct OrderData {
  int order = 0;
  std::uint32_t vertices = 0;
  std::size_t dimension = 0;
  bake::GlossyResult bake;
  bake::PackGlossy whole;
  runtime::GlossyTransferView view;
  std::vector<glm::vec3> lighting;  // n² RGB, bake frame
  std::vector<glm::vec3> exact;     // vertices × n²: M_v·L in double, the error reference
  double bakeSeconds = 0;
  std::map<std::pair<int, int>, std::unique_ptr<Compressed>> cpca;
};

// Mesh 0: the teapot (3,241 vertices once welded); 1: the Stanford bunny (34,834), for Sloan
// 2003's vertex counts (tens of thousands per object).
const char* const kMeshes[] = {"teapot.obj", "bun_zipper.ply"};

const bake::MeshObject& mesh(int which) {
  static std::map<int, bake::MeshObject> meshes;
  auto it = meshes.find(which);
  if (it != meshes.end()) return it->second;
  auto s = bake::importScene(std::string(PENUMBRA_DATA_DIR) + "/meshes/" + kMeshes[which], {});
  if (!s || s->objects.empty()) {
    std::fprintf(stderr, "%s: %s\n", kMeshes[which],
                 s ? "no objects" : s.status().message().c_str());
    std::exit(1);
  }
  return meshes[which] = std::move(s->objects[0]);
}

const core::EnvironmentMap& environment() {
  static const core::EnvironmentMap env = [] {
    auto e = bake::loadEnvironment(
        std::string(PENUMBRA_DATA_DIR) + "/envmaps/pedestrian_overpass_1k.hdr", {});
    if (!e) {
      std::fprintf(stderr, "pedestrian_overpass_1k.hdr: %s\n", e.status().message().c_str());
      std::exit(1);
    }
    return std::move(*e);
  }();
  return env;
}

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// This thread's CPU time in ms: frames are timed by it, not by the wall clock, because the
// machine these numbers come from is shared (a preempted frame would count the other process).
double threadMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

std::map<std::pair<int, int>, std::unique_ptr<OrderData>> gOrders;  // (mesh, order)

OrderData& orderData(int which, int order) {
  std::unique_ptr<OrderData>& slot = gOrders[{which, order}];
  if (slot) return *slot;
  slot = std::make_unique<OrderData>();
  OrderData& d = *slot;
  d.order = order;
  const auto t0 = std::chrono::steady_clock::now();
  bake::GlossySettings s;
  s.order = order;
  s.mode = bake::PrtMode::kShadowed;
  s.rays = kRays;
  auto r = bake::bakeGlossy({mesh(which)}, s);
  if (!r) {
    std::fprintf(stderr, "bakeGlossy: %s\n", r.status().message().c_str());
    std::exit(1);
  }
  d.bakeSeconds = seconds(t0);
  d.bake = std::move(*r);
  d.vertices = std::uint32_t(mesh(which).vertexCount());
  d.dimension = std::size_t(order) * order * order * order * std::size_t(d.bake.channels);
  runtime::GlossyMaterial m;  // the material does not enter t_v
  d.whole = bake::packGlossyMatrices(d.bake, 0, m);
  d.view = bake::viewOf(d.whole, d.vertices);
  for (const glm::dvec3& c : core::projectEnvironment(environment(), order))
    d.lighting.push_back(glm::vec3(c));
  const std::size_t n2 = std::size_t(order) * order;
  d.exact.resize(std::size_t(d.vertices) * n2);
  for (std::uint32_t v = 0; v < d.vertices; ++v)
    for (std::size_t i = 0; i < n2; ++i) {
      glm::dvec3 t(0.0);
      for (std::size_t j = 0; j < n2; ++j)
        for (int c = 0; c < 3; ++c)
          t[c] +=
              double(
                  d.whole.matrices[std::size_t(v) * d.dimension + (i * n2 + j) * d.bake.channels +
                                   (d.bake.channels == 3 ? c : 0)]) *
              double(d.lighting[j][c]);
      d.exact[std::size_t(v) * n2 + i] = glm::vec3(t);
    }
  std::printf("%s, order %d: %u vertices, %d channel(s), %.1f MB of matrices, baked in %.1f s\n",
              kMeshes[which], order, d.vertices, d.bake.channels,
              d.vertices * double(d.dimension) * 4 / 1e6, d.bakeSeconds);
  return d;
}

Compressed& compressed(int which, int order, int clusters, int vectors) {
  OrderData& d = orderData(which, order);
  std::unique_ptr<Compressed>& slot = d.cpca[{clusters, vectors}];
  if (slot) return *slot;
  slot = std::make_unique<Compressed>();
  Compressed& c = *slot;
  const auto t0 = std::chrono::steady_clock::now();
  bake::CpcaSettings cs;
  cs.clusters = clusters;
  cs.vectors = vectors;
  cs.weights = bake::CpcaWeights::kInt16;
  auto r = bake::compressCpca(d.whole.matrices.data(), d.vertices, d.dimension, cs);
  if (!r) {
    std::fprintf(stderr, "compressCpca: %s\n", r.status().message().c_str());
    std::exit(1);
  }
  c.seconds = seconds(t0);
  c.pack = bake::packGlossyCpca(d.bake, std::move(*r), runtime::GlossyMaterial{});
  c.view = bake::viewOf(c.pack, d.vertices);
  // Errors from the stored arrays as a reader sees them (basis rows, dequantised int16 weights).
  const runtime::GlossyTransferView& g = c.view;
  const std::size_t n2 = g.coefficients(), rows = g.vectors + 1;
  double num = 0, den = 0, tnum = 0, tden = 0;
  std::vector<double> mhat(d.dimension);
  for (std::uint32_t v = 0; v < d.vertices; ++v) {
    const float* b = g.basis + std::size_t(g.clusterOf[v]) * rows * d.dimension;
    for (std::size_t e = 0; e < d.dimension; ++e) mhat[e] = b[e];
    for (std::uint32_t k = 0; k < g.vectors; ++k) {
      const double w = g.weight(v, k);
      const float* bk = b + (k + 1) * d.dimension;
      for (std::size_t e = 0; e < d.dimension; ++e) mhat[e] += w * bk[e];
    }
    const float* m = d.whole.matrices.data() + std::size_t(v) * d.dimension;
    for (std::size_t e = 0; e < d.dimension; ++e) {
      num += (mhat[e] - m[e]) * (mhat[e] - m[e]);
      den += double(m[e]) * m[e];
    }
    const int ch = d.bake.channels;
    for (std::size_t i = 0; i < n2; ++i) {
      glm::dvec3 t(0.0);
      for (std::size_t j = 0; j < n2; ++j)
        for (int cc = 0; cc < 3; ++cc)
          t[cc] += mhat[(i * n2 + j) * ch + (ch == 3 ? cc : 0)] * double(d.lighting[j][cc]);
      const glm::dvec3 ref(d.exact[std::size_t(v) * n2 + i]);
      for (int cc = 0; cc < 3; ++cc) {
        tnum += (t[cc] - ref[cc]) * (t[cc] - ref[cc]);
        tden += ref[cc] * ref[cc];
      }
    }
  }
  c.matrixError = den > 0 ? std::sqrt(num / den) : 0;
  c.radianceError = tden > 0 ? std::sqrt(tnum / tden) : 0;
  return c;
}

double medianOf(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t k = v.size();
  return k == 0 ? 0.0 : k % 2 ? v[k / 2] : 0.5 * (v[k / 2 - 1] + v[k / 2]);
}

// Per (mesh, order, K, N) every timed frame in ms (K = 0: the whole matrices; −K: the projection
// alone), over all repetitions.
std::map<std::tuple<int, int, int, int>, std::vector<double>> gFrames;

void BM_WholeMatrices(benchmark::State& state) {
  const int which = int(state.range(0)), order = int(state.range(1));
  OrderData& d = orderData(which, order);
  const std::size_t n2 = d.view.coefficients();
  std::vector<glm::vec3> out(std::size_t(d.vertices) * n2);
  std::vector<double>& frames = gFrames[{which, order, 0, 0}];
  for (auto _ : state) {
    const double t0 = threadMs();
    for (std::uint32_t v = 0; v < d.vertices; ++v)
      runtime::glossyTransferredRadiance(d.view, v, d.lighting.data(), nullptr,
                                         out.data() + std::size_t(v) * n2);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
    frames.push_back(threadMs() - t0);
  }
  state.SetItemsProcessed(std::int64_t(state.iterations()) * d.vertices);
  state.counters["MB"] = d.view.storedBytes() / 1e6;
}

void BM_Cpca(benchmark::State& state) {
  const int which = int(state.range(0)), order = int(state.range(1)),
            clusters = int(state.range(2)), vectors = int(state.range(3));
  OrderData& d = orderData(which, order);
  Compressed& c = compressed(which, order, clusters, vectors);
  const std::size_t n2 = c.view.coefficients();
  std::vector<glm::vec3> projected(std::size_t(c.view.clusters) * (c.view.vectors + 1) * n2);
  std::vector<glm::vec3> out(std::size_t(d.vertices) * n2);
  std::vector<double>& frames = gFrames[{which, order, clusters, vectors}];
  for (auto _ : state) {
    const double t0 = threadMs();
    runtime::projectGlossyLighting(c.view, d.lighting.data(), projected.data());
    for (std::uint32_t v = 0; v < d.vertices; ++v)
      runtime::glossyTransferredRadiance(c.view, v, nullptr, projected.data(),
                                         out.data() + std::size_t(v) * n2);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
    frames.push_back(threadMs() - t0);
  }
  state.SetItemsProcessed(std::int64_t(state.iterations()) * d.vertices);
  state.counters["ratio"] = double(d.view.storedBytes()) / double(c.view.storedBytes());
  state.counters["matrix_err"] = c.matrixError;
  state.counters["radiance_err"] = c.radianceError;
}

// The projection alone (what a GPU would do on the CPU each frame before the vertex program).
void BM_CpcaProjection(benchmark::State& state) {
  const int which = int(state.range(0)), order = int(state.range(1)),
            clusters = int(state.range(2)), vectors = int(state.range(3));
  Compressed& c = compressed(which, order, clusters, vectors);
  OrderData& d = orderData(which, order);
  std::vector<glm::vec3> projected(std::size_t(c.view.clusters) * (c.view.vectors + 1) *
                                   c.view.coefficients());
  std::vector<double>& frames = gFrames[{which, order, -clusters, vectors}];
  for (auto _ : state) {
    const double t0 = threadMs();
    runtime::projectGlossyLighting(c.view, d.lighting.data(), projected.data());
    benchmark::DoNotOptimize(projected.data());
    benchmark::ClobberMemory();
    frames.push_back(threadMs() - t0);
  }
}

// (K, N): the teapot gets the whole grid; the bunny, ten times the vertices, the settings that
// hold up at its size.
const std::vector<std::pair<int, int>> kTeapotKn = {{16, 4}, {16, 8},  {64, 4},
                                                    {64, 8}, {64, 16}, {256, 8}};
const std::vector<std::pair<int, int>> kBunnyKn = {{64, 8}, {256, 8}, {256, 16}};

void registerAll() {
  for (int which : {0, 1})
    for (int order = 3; order <= 6; ++order) {
      benchmark::RegisterBenchmark("BM_WholeMatrices", BM_WholeMatrices)
          ->Args({which, order})
          ->Unit(benchmark::kMillisecond);
      for (const auto& [k, n] : which == 0 ? kTeapotKn : kBunnyKn) {
        benchmark::RegisterBenchmark("BM_Cpca", BM_Cpca)
            ->Args({which, order, k, n})
            ->Unit(benchmark::kMillisecond);
        benchmark::RegisterBenchmark("BM_CpcaProjection", BM_CpcaProjection)
            ->Args({which, order, k, n})
            ->Unit(benchmark::kMillisecond);
      }
    }
}

}  // namespace

int main(int argc, char** argv) {
  registerAll();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  // Medians of all timed frames of this run; x whole = the whole-matrix frame over this one.
  std::printf(
      "\n| mesh | order | vertices | K | N | stored MB | ratio | matrix error | radiance error | "
      "projection ms | frame ms | Hz | Mvertices/s | x whole | CPCA s |\n"
      "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const auto& [key, d] : gOrders) {
    const auto [which, order] = key;
    const auto whole = gFrames.find({which, order, 0, 0});
    const double wholeMs = whole == gFrames.end() ? 0.0 : medianOf(whole->second);
    if (wholeMs > 0)
      std::printf(
          "| %s | %d | %u | whole | – | %.2f | 1 | 0 | 0 | – | %.3f | %.0f | %.2f | 1 | – |\n",
          kMeshes[which], order, d->vertices, d->view.storedBytes() / 1e6, wholeMs, 1e3 / wholeMs,
          d->vertices / wholeMs / 1e3);
    for (const auto& [kn, c] : d->cpca) {
      const auto f = gFrames.find({which, order, kn.first, kn.second});
      const auto p = gFrames.find({which, order, -kn.first, kn.second});
      const double ms = f == gFrames.end() ? 0.0 : medianOf(f->second);
      const double pms = p == gFrames.end() ? 0.0 : medianOf(p->second);
      std::printf(
          "| %s | %d | %u | %d | %d | %.2f | %.1f | %.4f | %.4f | %.3f | %.3f | %.0f | %.2f | %.2f "
          "| "
          "%.1f |\n",
          kMeshes[which], order, d->vertices, kn.first, kn.second, c->view.storedBytes() / 1e6,
          double(d->view.storedBytes()) / double(c->view.storedBytes()), c->matrixError,
          c->radianceError, pms, ms, ms > 0 ? 1e3 / ms : 0.0, ms > 0 ? d->vertices / ms / 1e3 : 0.0,
          ms > 0 && wholeMs > 0 ? wholeMs / ms : 0.0, c->seconds);
    }
  }
  benchmark::Shutdown();
  return 0;
}
