// penumbra-scene-paths: for each environment of a baked scene (penumbra-bake scene), which lighting
// path PathChooser (docs/PATH_CHOICE.md) gives each object once its hysteresis has settled, with
// the estimated error and cost, and what the bake skipped (scene_report.json).
//   penumbra-scene-paths OUT_DIR [--budget B] [--pixels P] [--frames F]
#include <penumbra/runtime/baked_scene.h>
#include <penumbra/runtime/path_choice.h>
#include <penumbra/runtime/wavelet_relight.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <new>
#include <string>

namespace {
using namespace penumbra;

int fail(const core::Status& s) {
  std::fprintf(stderr, "penumbra-scene-paths: %s\n", s.message().c_str());
  return s.exitCode() == 0 ? 4 : s.exitCode();
}

// The bake report's "skipped" entries, printed as they are; a missing report is only noted.
void printSkipped(const std::string& dir) {
  const std::string path = (std::filesystem::path(dir) / "scene_report.json").string();
  try {
    std::ifstream in(path);
    if (!in) return void(std::printf("skipped at bake: (no %s)\n", path.c_str()));
    const nlohmann::json report = nlohmann::json::parse(in);
    std::printf("skipped at bake:\n");
    for (const auto& o : report.at("objects"))
      for (const auto& s : o.at("skipped"))
        std::printf("  %-10s %s: %s\n", o.at("name").get<std::string>().c_str(),
                    s.at("what").get<std::string>().c_str(),
                    s.at("why").get<std::string>().c_str());
  } catch (const std::exception& e) {
    std::printf("skipped at bake: (%s unreadable: %s)\n", path.c_str(), e.what());
  }
}
}  // namespace

static int run(int argc, char** argv) {
  using namespace penumbra::runtime;
  PathChooserConfig config;
  config.errorBudget = 0.05;  // as samples/game_loop
  double pixels = 400;
  long frames = 30;
  bool ok = argc >= 2 && argc % 2 == 0;
  for (int i = 2; ok && i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    char* end = nullptr;
    const double v = std::strtod(argv[i + 1], &end);
    ok = *end == '\0' && v > 0;
    if (flag == "--budget")
      config.errorBudget = v;
    else if (flag == "--pixels")
      pixels = v;
    else if (flag == "--frames")
      frames = long(v);
    else
      ok = false;
  }
  if (!ok || frames < 1) {
    std::fprintf(stderr, "usage: %s OUT_DIR [--budget B>0] [--pixels P>0] [--frames F>=1]\n",
                 argv[0]);
    return 1;
  }
  auto scene = BakedScene::open(argv[1]);
  if (!scene) return fail(scene.status());
  auto chooser = PathChooser::Builder().config(config).build();
  if (!chooser) return fail(chooser.status());

  // Per object: its capabilities (parts summed; wavelet data of its first part).
  struct Entry {
    const BakedObject* object;
    core::WaveletTransportView transport;
    WaveletObjectInfo info;
    ObjectCapabilities caps;
  };
  std::vector<std::unique_ptr<Entry>> entries;
  LightingSpectrumOptions options;
  for (const BakedObject& o : scene->objects()) {
    auto& e = entries.emplace_back(new Entry{&o, {}, {}, {}});
    for (const BakedPart& p : o.parts) {
      const PackView& v = (o.sh ? o.sh : o.wavelet ? o.wavelet : o.mesh).pack->view();
      const std::size_t k = o.sh ? p.sh : o.wavelet ? p.wavelet : p.mesh;
      e->caps.vertices += v.object(k).vertexCount;
      if (o.sh) e->caps.maxShOrder = std::max<int>(e->caps.maxShOrder, v.object(k).order);
    }
    if (!o.wavelet) continue;
    e->transport = waveletTransportView(o.wavelet.pack->view(), o.parts[0].wavelet);
    e->info = describeWaveletTransport(e->transport);
    e->caps.wavelet = &e->info;
    options.waveletFaceSize = e->info.faceSize;
  }

  std::printf("scene %s (%s): %zu objects, %zu environments; budget %g%%, %g px, %ld frames\n",
              scene->name().c_str(), scene->directory().c_str(), scene->objectCount(),
              scene->environmentCount(), 100 * config.errorBudget, pixels, frames);
  printSkipped(scene->directory());
  for (std::size_t m = 0; m < scene->environmentCount(); ++m) {
    const BakedEnvironment& env = scene->environment(m);
    // The lighting the bake stored: the same spectrum a game's scene layer computes.
    auto spectrum = LightingSpectrum::compute(env.lighting, glm::dmat3(1.0), options);
    if (!spectrum) return fail(spectrum.status());
    std::printf("\nenvironment %s (%s)\n", env.name.c_str(), env.source.c_str());
    std::printf("  %-10s %-16s %10s %12s  %s\n", "object", "path", "est. error", "est. cost ms",
                "reason");
    for (auto& e : entries) {
      const char* name = e->object->name.c_str();
      if (e->object->meshOnly()) {
        std::printf("  %-10s %-16s %10s %12s  %s\n", name, "irradiance", "-", "-",
                    "mesh only: lit by the environment's SH irradiance (no transfer baked)");
        continue;
      }
      PathState state;
      Decision d;
      for (long f = 0; f < frames; ++f) d = chooser->choose(e->caps, pixels, *spectrum, &state);
      const std::string path = d.path == LightingPath::kWavelet
                                   ? "wavelet k=" + std::to_string(d.terms)
                                   : "sh order " + std::to_string(d.shOrder);
      std::printf("  %-10s %-16s %9.3f%% %12.5f  %s\n", name, path.c_str(), 100 * d.estimatedError,
                  d.estimatedCostMs, d.reason.c_str());
    }
  }
  return 0;
}

#ifndef PENUMBRA_REVISION
#define PENUMBRA_REVISION "unknown"
#endif

int main(int argc, char** argv) {
  // One line and exit class 4 for an exception escaping a worker thread or a noexcept frame.
  std::set_terminate([] {
    std::fprintf(stderr, "penumbra-scene-paths: internal error: uncaught exception\n");
    std::_Exit(4);
  });
  if (argc == 2 && std::string(argv[1]) == "--version") {
    std::printf("penumbra-scene-paths " PENUMBRA_VERSION " (" PENUMBRA_REVISION ")\n");
    return 0;
  }
  try {
    return run(argc, argv);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "penumbra-scene-paths: out of memory\n");
    return 4;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "penumbra-scene-paths: internal error: %s\n", e.what());
    return 4;
  }
}
