// penumbra-benchmark-triple: the glossy triple product (Ng, Ramamoorthi & Hanrahan 2004) per frame
// against lighting terms, cube size and vertex count, in vertices per second next to the paper's
// published rate (300,000 vertices at 3–5 s per frame, 2004).
//
// Data: synthetic visibility of a sphere of vertices (normal = position, so normals and view
// directions vary as on a mesh): 1 above the vertex's horizon and 0 below, with 0–4 random texel
// rectangles blocked, Haar per face and 8-bit per (vertex, face); a material of a Lambert lobe and
// a GGX lobe (roughness 0.3) tabulated over 6×8² normals and 6×2² views, 128 terms per entry,
// 8-bit; lighting pedestrian_overpass_1k.hdr resampled to the cube, area-weighted term selection.
// The eye is 3 radii from the centre.
#include <penumbra/core/brdf_table.h>
#include <penumbra/core/environment.h>
#include <penumbra/core/haar_rows.h>
#include <penumbra/core/wavelet_cube.h>
#include <penumbra/runtime/triple_relight.h>
#ifdef PENUMBRA_HAVE_ENV
#include <penumbra/bake/env_loader.h>
#endif

#include <benchmark/benchmark.h>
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

namespace {

using namespace penumbra;

constexpr std::size_t kPoolRows = 4096;  // distinct visibility rows; vertex v uses row v·P/V

core::EnvironmentMap lightingCube(int n) {
#ifdef PENUMBRA_HAVE_ENV
  auto eq = bake::loadEnvironment(
      std::string(PENUMBRA_DATA_DIR) + "/envmaps/pedestrian_overpass_1k.hdr", {});
  if (eq) return core::equirectToCube(*eq, n, 2);
  std::fprintf(stderr, "pedestrian_overpass_1k.hdr not loaded (%s); using a synthetic sky\n",
               eq.status().message().c_str());
#endif
  core::EnvironmentMap m;
  m.kind = core::EnvironmentMap::Kind::kCube;
  for (int f = 0; f < 6; ++f) {
    m.faces[f] = core::ImageRgb(n, n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) m.faces[f].set(i, j, glm::vec3(f == 2 ? 1.5f : 0.5f));
  }
  m.faces[2].set(n / 3, n / 4, glm::vec3(60000.0f));
  return m;
}

glm::vec3 spiralNormal(std::size_t u) {
  const double z = 1.0 - 2.0 * (double(u) + 0.5) / double(kPoolRows);
  const double phi = 2.0 * M_PI * double(u) * 45.0 / double(kPoolRows);
  const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
  return glm::vec3(float(s * std::cos(phi)), float(z), float(s * std::sin(phi)));
}

std::vector<float> visibilityRow(int n, std::size_t u) {
  const std::size_t face = std::size_t(n) * n;
  std::vector<float> t(6 * face, 0.0f);
  const glm::vec3 nrm = spiralNormal(u);
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        if (glm::dot(glm::vec3(core::cubeTexelDirection(core::CubeFace(f), n, i, j)), nrm) > 0.0f)
          t[f * face + std::size_t(j) * n + i] = 1.0f;
  std::mt19937 rng(std::uint32_t(u) * 2654435761u + std::uint32_t(n));
  std::uniform_int_distribution<int> pick(0, n - 1), pf(0, 5), count(0, 4);
  for (int o = count(rng); o > 0; --o) {
    const int f = pf(rng), i0 = pick(rng), j0 = pick(rng);
    const int i1 = std::min(n, i0 + 1 + pick(rng) / 2), j1 = std::min(n, j0 + 1 + pick(rng) / 2);
    for (int j = j0; j < j1; ++j)
      for (int i = i0; i < i1; ++i) t[f * face + std::size_t(j) * n + i] = 0.0f;
  }
  return t;
}

struct Fixture {
  int n = 0;
  std::uint32_t vertices = 0;
  core::HaarRows visibility;
  std::vector<core::BrdfTable> tables;
  std::vector<glm::vec3> positions, normals;
  std::unique_ptr<runtime::TripleRelighter> relighter;
  double tableSeconds = 0, visibilitySeconds = 0;

  Fixture(int faceSize, std::uint32_t count) : n(faceSize), vertices(count) {
    auto t0 = std::chrono::steady_clock::now();
    core::BrdfTableLayout layout;
    layout.faceSize = n;
    layout.normalFaceSize = 8;
    layout.viewFaceSize = 2;
    core::BrdfLobe lambert;
    lambert.tint = glm::vec3(0.5f, 0.35f, 0.25f);
    core::BrdfLobe ggx;
    ggx.model = core::BrdfModel::kGgx;
    ggx.roughness = 0.3f;
    ggx.f0 = 0.04f;
    core::HaarRowsOptions to;
    to.maxTerms = 128;
    for (const core::BrdfLobe& l : {lambert, ggx})
      tables.push_back(std::move(*core::buildBrdfTable(l, layout, to)));
    tableSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    t0 = std::chrono::steady_clock::now();
    // Pool rows in parallel (Haar in double), then one builder in vertex order.
    std::vector<std::vector<float>> pool(kPoolRows);
    const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
    std::vector<std::thread> workers;
    for (unsigned t = 0; t < threads; ++t)
      workers.emplace_back([&, t] {
        for (std::size_t u = t; u < kPoolRows; u += threads) {
          std::vector<float> row = visibilityRow(n, u);
          std::vector<double> d(row.begin(), row.end());
          core::cubeHaarForward(d.data(), n);
          for (std::size_t j = 0; j < d.size(); ++j) row[j] = float(d[j]);
          pool[u] = std::move(row);
        }
      });
    for (auto& w : workers) w.join();
    core::HaarRowsOptions vo;  // 8 bits per (vertex, face)
    core::HaarRowsBuilder b(n, vo);
    for (std::uint32_t v = 0; v < vertices; ++v) {
      const std::size_t u = std::size_t(v) * kPoolRows / vertices;
      b.addHaarRow(pool[u].data());
      const glm::vec3 nrm = spiralNormal(u);
      normals.push_back(nrm);
      positions.push_back(nrm);
    }
    visibility = std::move(*b.build());
    visibilitySeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    relighter = std::make_unique<runtime::TripleRelighter>(
        core::viewOf(visibility), runtime::tripleMaterialOf(tables), positions, normals);
    relighter->setLighting(lightingCube(n));
    std::size_t tableNnz = 0, tableBytes = 0;
    for (const core::BrdfTable& t : tables) {
      tableNnz += t.rows.nonZeros();
      tableBytes += t.rows.bytes();
    }
    std::printf(
        "6x%dx%d, %u vertices: visibility %.1f non-zeros per vertex (%.2f%%), %.1f MB; BRDF "
        "tables %u entries, %.1f non-zeros per entry, %.1f MB, built in %.1f s; %d threads\n",
        n, n, vertices, double(visibility.nonZeros()) / vertices, 100.0 * visibility.density(),
        visibility.bytes() / 1e6, tables[1].rows.rows + tables[0].rows.rows,
        double(tableNnz) / (tables[1].rows.rows + tables[0].rows.rows), tableBytes / 1e6,
        tableSeconds, relighter->threads());
  }
};

std::unique_ptr<Fixture> gFixture;
Fixture& fixture(int n, std::uint32_t vertices) {
  if (!gFixture || gFixture->n != n || gFixture->vertices != vertices) {
    gFixture.reset();
    gFixture = std::make_unique<Fixture>(n, vertices);
  }
  return *gFixture;
}

double medianOf(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t k = v.size();
  return k == 0 ? 0.0 : k % 2 ? v[k / 2] : 0.5 * (v[k / 2 - 1] + v[k / 2]);
}

struct Row {
  double ms = 0, selectMs = 0, oneThreadMs = 0, entries = 0, closure = 0, visNnz = 0;
};
std::map<std::tuple<int, int, int>, Row> gTable;

void BM_Triple(benchmark::State& state) {
  const int n = int(state.range(0));
  const std::size_t terms = std::size_t(state.range(1));
  const auto vertices = std::uint32_t(state.range(2));
  const bool one = state.range(3) == 1;
  Fixture& f = fixture(n, vertices);
  std::unique_ptr<runtime::TripleRelighter> single;
  runtime::TripleRelighter* r = f.relighter.get();
  if (one) {
    single = std::make_unique<runtime::TripleRelighter>(core::viewOf(f.visibility),
                                                        runtime::tripleMaterialOf(f.tables),
                                                        f.positions, f.normals, nullptr, 1);
    single->setLightingWavelets(f.relighter->lightingWavelets());
    r = single.get();
  }
  std::vector<float> out(std::size_t(vertices) * 3);
  runtime::TripleRelightOptions o;
  o.terms = terms;
  runtime::TripleFrameStats s;
  std::vector<double> ms, sel;
  int frame = 0;
  for (auto _ : state) {
    // The camera orbits, so the view slots (and the entries used) change every frame.
    const float a = 0.05f * float(frame++);
    s = r->relight(o, glm::vec3(3.0f * std::sin(a), 0.8f, 3.0f * std::cos(a)), out.data());
    ms.push_back(s.milliseconds);
    sel.push_back(s.selectMilliseconds);
    benchmark::DoNotOptimize(out.data());
  }
  Row& row = gTable[{n, int(terms), int(vertices)}];
  if (one) {
    row.oneThreadMs = medianOf(ms);
  } else {
    row.ms = medianOf(ms);
    row.selectMs = medianOf(sel);
    row.entries = double(s.entries);
    row.closure = double(s.closure);
    row.visNnz = double(s.visibilityNonZeros) / vertices;
  }
  state.counters["Mvertices/s"] = vertices / (medianOf(ms) * 1e3);
  state.counters["entries"] = double(s.entries);
  state.counters["Hz"] = 1e3 / medianOf(ms);
}

}  // namespace

BENCHMARK(BM_Triple)
    ->ArgsProduct({{32}, {100, 200}, {30000, 150000}, {0, 1}})
    ->ArgsProduct({{64}, {100, 200}, {30000, 75000}, {0, 1}})
    ->Iterations(12)
    ->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  // The paper: 300,000 vertices at 3–5 s per frame (2004) = 60,000–100,000 vertices per second.
  std::printf(
      "\n| cube | K | vertices | entries | closure | vis nnz/vertex | ms (2 threads) | Hz | "
      "Mvertices/s | 1 thread ms | x paper (100k/s) |\n|---|---:|---:|---:|---:|---:|---:|---:|"
      "---:|---:|---:|\n");
  for (const auto& [key, r] : gTable) {
    const auto [n, k, v] = key;
    const double rate = v / (r.ms * 1e-3);
    std::printf("| 6x%dx%d | %d | %d | %.0f | %.0f | %.0f | %.2f | %.1f | %.2f | %.2f | %.0f |\n",
                n, n, k, v, r.entries, r.closure, r.visNnz, r.ms, 1e3 / r.ms, rate / 1e6,
                r.oneThreadMs, rate / 1e5);
  }
  benchmark::Shutdown();
  return 0;
}
