// Parameterized re-shading (bake/reshade_bake.h, runtime/reshade.h): the time to show one edited
// albedo in a 100-object room (a floor, a wall and 98 boxes; 16 editable objects), re-evaluated
// from the baked polynomial with selective update, against what the edit costs without it — a full
// interreflected bakePrt of the room with the same rays and bounces. Also the bake of the
// expression itself, and a full evaluation (every row) for scale.
#include <penumbra/bake/prt_bake.h>
#include <penumbra/bake/reshade_bake.h>
#include <penumbra/runtime/reshade.h>

#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <memory>

#include "quad_scenes.h"

namespace {

using namespace penumbra;

std::vector<bake::MeshObject> room() { return test::boxRoom(98, 16, false); }

bake::ReshadeSettings reshadeSettings(int bounces) {
  bake::ReshadeSettings rs;
  rs.prt.order = 3;
  rs.prt.bounces = bounces;
  rs.prt.rays = 128;
  for (std::uint32_t o = 2; o < 18; ++o) rs.editable.push_back(o);  // 16 boxes
  return rs;
}

struct Baked {
  bake::ReshadeResult result;
  std::unique_ptr<runtime::ReshadeEvaluator> eval;
};

Baked& baked(int bounces) {
  static std::map<int, Baked> cache;
  Baked& b = cache[bounces];
  if (!b.eval) {
    auto r = bake::bakeReshade(room(), reshadeSettings(bounces));
    if (!r) {
      std::fprintf(stderr, "%s\n", r.status().message().c_str());
      std::abort();
    }
    b.result = std::move(*r);
    b.eval = std::make_unique<runtime::ReshadeEvaluator>(runtime::viewOf(b.result.data));
    const bake::ReshadeStorage& s = b.result.storage;
    std::fprintf(stderr,
                 "bounces %d: %zu rows, %zu monomials, %zu signatures, %zu terms, coefficients "
                 "%.1f MB, index %.2f MB (unshared %.2f MB), plain RGB transfer %.2f MB\n",
                 bounces, s.rows, s.monomials, s.signatures, s.terms, s.coefficientBytes / 1e6,
                 s.indexBytes / 1e6, s.unsharedIndexBytes / 1e6, s.plainTransferBytes / 1e6);
  }
  return b;
}

// One box's albedo edited per iteration (alternating between two values), update() re-evaluates.
void BM_EditOneObject(benchmark::State& state) {
  Baked& b = baked(int(state.range(0)));
  std::size_t k = 0;
  runtime::ReshadeUpdateStats st;
  for (auto _ : state) {
    b.eval->setAlbedo(0, (k++ & 1) ? glm::vec3(0.9f, 0.3f, 0.2f) : glm::vec3(0.2f, 0.4f, 0.8f));
    st = b.eval->update();
    benchmark::DoNotOptimize(b.eval->transfer().data());
  }
  state.counters["rows"] = double(st.rowsEvaluated);
  state.counters["of_rows"] = double(b.result.storage.rows);
  state.counters["terms"] = double(st.termsEvaluated);
}
BENCHMARK(BM_EditOneObject)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

void BM_EvaluateAll(benchmark::State& state) {
  Baked& b = baked(int(state.range(0)));
  for (auto _ : state) {
    b.eval->evaluateAll();
    benchmark::DoNotOptimize(b.eval->transfer().data());
  }
}
BENCHMARK(BM_EvaluateAll)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

// The same edit without the expression: the whole room re-baked (same rays, bounces).
void BM_Rebake(benchmark::State& state) {
  std::vector<bake::MeshObject> objects = room();
  bake::PrtSettings s = reshadeSettings(int(state.range(0))).prt;
  s.mode = bake::PrtMode::kInterreflected;
  std::size_t k = 0;
  for (auto _ : state) {
    objects[2].albedo = (k++ & 1) ? glm::vec3(0.9f, 0.3f, 0.2f) : glm::vec3(0.2f, 0.4f, 0.8f);
    auto r = bake::bakePrt(objects, s);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_Rebake)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_BakeExpression(benchmark::State& state) {
  const std::vector<bake::MeshObject> objects = room();
  const bake::ReshadeSettings rs = reshadeSettings(int(state.range(0)));
  for (auto _ : state) {
    auto r = bake::bakeReshade(objects, rs);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_BakeExpression)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
