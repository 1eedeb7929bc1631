// penumbra-benchmark-lighting-update: the per-frame lighting update of a game whose sky changes
// every frame, through the scene layer's public API: a 6×64² cube captured by the game →
// Scene::setEnvironmentCube (SH at the scene's order, 3 bands here) → Scene::update (the Haar
// transform, the spectrum the chooser reads, area-weighted selection of 200 terms for a 6×64²
// hero). The hero has 64 vertices, so its sparse product (penumbra-benchmark-wavelet) is a few
// microseconds of the figure. One thread. A headless EGL context (llvmpipe here) is needed only
// because a Scene owns GL buffers; nothing timed draws. After the runs a summary prints the
// median of every case's iterations.
#include <penumbra/bake/env_loader.h>
#include <penumbra/bake/pack_writer.h>
#include <penumbra/core/environment_lighting.h>
#include <penumbra/core/haar2d.h>
#include <penumbra/core/job_system.h>
#include <penumbra/core/rotation.h>
#include <penumbra/core/wavelet_cube.h>
#include <penumbra/core/wavelet_sparse.h>
#include <penumbra/gl_headless/headless_context.h>
#include <penumbra/runtime/baked_scene.h>
#include <penumbra/runtime/lighting_spectrum.h>
#include <penumbra/runtime/pack.h>
#include <penumbra/scene/scene.h>

#include <benchmark/benchmark.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace {

using namespace penumbra;

constexpr int kFace = 64;
constexpr int kFrames = 16;  // distinct captured cubes, cycled so no frame repeats the last

std::map<std::string, std::vector<double>> gTimes;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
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

// The "captured" skies: a real map as a 6×64² cube, turned about +Y by a different angle each
// frame (time of day) and scaled, as a game's probe capture would change.
const std::vector<core::EnvironmentMap>& frames() {
  static const std::vector<core::EnvironmentMap> cubes = [] {
    std::vector<core::EnvironmentMap> out;
    auto eq = bake::loadEnvironment(
        std::string(PENUMBRA_DATA_DIR) + "/envmaps/pedestrian_overpass_1k.hdr", {});
    if (!eq) {
      std::fprintf(stderr, "cannot load the map: %s\n", eq.status().message().c_str());
      std::exit(2);
    }
    const core::EnvironmentMap base = core::equirectToCube(*eq, 2 * kFace, 2);
    for (int f = 0; f < kFrames; ++f) {
      core::EnvironmentMap c = core::lightingCube(base, kFace, core::rotationAboutY(7.0 * f));
      for (core::ImageRgb& face : c.faces)
        for (float& v : face.rgb) v *= 1.0f + 0.01f * f;
      out.push_back(std::move(c));
    }
    return out;
  }();
  return cubes;
}

// A 64-vertex hero (an 8×8 grid, normals spread over the upper hemisphere) with unshadowed 6×64²
// wavelet transport, through the pack writer and reader as a game's bake would give it.
std::vector<char> heroPack() {
  bake::PackObject o;
  o.name = "hero";
  constexpr int kSide = 8;
  for (int j = 0; j < kSide; ++j)
    for (int i = 0; i < kSide; ++i) {
      o.positions.emplace_back(float(i), 0.0f, float(j));
      const glm::vec3 n(0.3f * (i - 3.5f) / 3.5f, 1.0f, 0.3f * (j - 3.5f) / 3.5f);
      o.normals.push_back(glm::normalize(n));
    }
  for (int j = 0; j + 1 < kSide; ++j)
    for (int i = 0; i + 1 < kSide; ++i) {
      const std::uint32_t a = std::uint32_t(j * kSide + i), b = a + 1, c = a + kSide, d = c + 1;
      o.indices.insert(o.indices.end(), {a, c, b, b, c, d});
    }
  const std::size_t lights = core::cubeWaveletCount(kFace);
  core::WaveletTransportBuilder builder(kFace, core::WaveletBuildOptions{});
  std::vector<float> row(lights);
  for (const glm::vec3& n : o.normals) {
    for (int f = 0; f < 6; ++f)
      for (int y = 0; y < kFace; ++y)
        for (int x = 0; x < kFace; ++x) {
          const glm::dvec3 d = core::cubeTexelDirection(core::CubeFace(f), kFace, x, y);
          row[std::size_t(f) * kFace * kFace + std::size_t(y) * kFace + x] =
              float(std::max(0.0, glm::dot(glm::dvec3(n), d)) *
                    core::cubeTexelSolidAngle(kFace, x, y) / 3.14159265358979);
        }
    builder.addTexelRow(row.data());
  }
  auto t = builder.build();
  if (!t) std::exit(2);
  o.hasWavelet = true;
  o.wavelet = std::move(*t);
  bake::PackBuilder pack;
  if (!pack.addObject(std::move(o))) std::exit(2);
  auto bytes = pack.serialize();
  if (!bytes) std::exit(2);
  return std::vector<char>(bytes->begin(), bytes->end());
}

struct World {
  std::optional<gl::HeadlessContext> context;
  std::unique_ptr<scene::Scene> scene;
  std::string error;
};

World& world() {
  static World w = [] {
    World out;
    auto ctx = gl::HeadlessContext::create();
    if (!ctx) {
      out.error = ctx.status().message();
      return out;
    }
    out.context.emplace(std::move(*ctx));
    frames();  // loaded before any timing
    std::printf("GL: %s (only buffers are made; nothing timed draws)\n",
                out.context->describe().c_str());
    const std::vector<char> bytes = heroPack();
    auto file = runtime::PackFile::fromMemory(bytes.data(), bytes.size(), "hero.pnb");
    if (!file) {
      out.error = file.status().message();
      return out;
    }
    auto baked = runtime::BakedScene::fromPack(std::move(*file));
    if (!baked) {
      out.error = baked.status().message();
      return out;
    }
    scene::SceneOptions so;
    so.jobs = &core::serialJobSystem();
    auto s = scene::Scene::create(std::move(*baked), so);
    if (!s) {
      out.error = s.status().message();
      return out;
    }
    out.scene = std::move(*s);
    scene::PathOverride wavelet;
    wavelet.mode = scene::PathOverride::Mode::kWavelet;
    wavelet.terms = 200;
    if (!out.scene->setPathOverride(0, wavelet)) out.error = "hero has no wavelet path";
    return out;
  }();
  return w;
}

// The frame a game runs when its sky changed: setEnvironmentCube + update (no draw).
void BM_SceneLightingUpdate(benchmark::State& state) {
  World& w = world();
  if (!w.scene) {
    state.SkipWithError(("no scene: " + w.error).c_str());
    return;
  }
  int frame = 0;
  timed(state, "scene: setEnvironmentCube + update", [&] {
    const core::EnvironmentMap& cube = frames()[std::size_t(frame++ % kFrames)];
    core::Status st = w.scene->setEnvironmentCube(cube);
    if (st) st = w.scene->update();
    if (!st) state.SkipWithError(st.message().c_str());
  });
  const scene::DrawableInfo& info = w.scene->drawable(0);
  state.counters["terms"] = double(info.terms);
  state.counters["select_ms"] = info.relight.selectMilliseconds;
  state.counters["product_ms"] = info.relight.productMilliseconds;
}

// Its parts, for the table: the one map → lighting routine at the scene's settings, and the
// spectrum the chooser and the relighter read.
void BM_ComputeEnvironmentLighting(benchmark::State& state) {
  World& w = world();
  core::EnvironmentLightingSettings s;
  s.order = w.scene ? w.scene->lightingOrder() : 3;
  s.cubeFaceSize = kFace;
  s.threads = 1;
  s.radianceOrder = s.order;
  int frame = 0;
  timed(state, "computeEnvironmentLighting (3 bands, per frame)", [&] {
    auto l = core::computeEnvironmentLighting(frames()[std::size_t(frame++ % kFrames)], s);
    benchmark::DoNotOptimize(l);
  });
}

void BM_LightingSpectrum(benchmark::State& state) {
  core::EnvironmentLightingSettings s;
  s.order = 3;
  s.cubeFaceSize = kFace;
  s.threads = 1;
  s.radianceOrder = s.order;
  std::vector<core::EnvironmentLighting> lit;
  for (const core::EnvironmentMap& c : frames())
    lit.push_back(*core::computeEnvironmentLighting(c, s));
  runtime::LightingSpectrumOptions o;
  o.waveletFaceSize = kFace;
  o.threads = 1;
  int frame = 0;
  timed(state, "LightingSpectrum::compute (Haar, priorities, residual curve)", [&] {
    auto sp =
        runtime::LightingSpectrum::compute(lit[std::size_t(frame++ % kFrames)], glm::dmat3(1.0), o);
    benchmark::DoNotOptimize(sp);
  });
}

void printSummary() {
  std::printf("\nSame-run summary, 6x%dx%d cube, one thread (median of every iteration):\n", kFace,
              kFace);
  for (const auto& [name, times] : gTimes)
    std::printf("  %-64s %8.3f ms (%zu iterations)\n", name.c_str(), 1e3 * median(times),
                times.size());
}

}  // namespace

BENCHMARK(BM_SceneLightingUpdate)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ComputeEnvironmentLighting)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LightingSpectrum)->Unit(benchmark::kMillisecond)->UseRealTime();

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  printSummary();
  benchmark::Shutdown();
  return 0;
}
