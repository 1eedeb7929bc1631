// `penumbra-bake relight`: per-vertex exit radiance of a baked pack under an environment map,
// evaluated on the CPU (B = Σ L_i T_i, Sloan, Kautz & Snyder 2002) — the reference the GL path is
// tested against, and a tool for pipelines. CSV rows: object,index,x,y,z,r,g,b (linear radiance;
// x, y, z the stored object-space position). Wavelet packs (Ng, Ramamoorthi & Hanrahan 2003): the
// map through core::computeEnvironmentLighting and core::lightingCube (the lighting every program
// relights with), Haar-transformed, top-K terms, sparse product; pixel rows give x, y the pixel
// and z 0, or an EXR image with -o *.exr.
#include "cli_common.h"

#include <penumbra/bake/atomic_file.h>
#include <penumbra/bake/env_loader.h>
#include <penumbra/bake/exr_writer.h>
#include <penumbra/bake/input_file.h>
#include <penumbra/core/environment_lighting.h>
#include <penumbra/core/job_system.h>
#include <penumbra/core/rotation.h>
#include <penumbra/core/wavelet_cube.h>
#include <penumbra/runtime/lighting.h>
#include <penumbra/runtime/pack.h>
#include <penumbra/runtime/prt_scene.h>
#include <penumbra/runtime/wavelet_relight.h>

#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

namespace penumbra::cli {
namespace {

struct RelightArgs {
  std::string pack;
  std::string env;
  std::string layout = "auto";
  std::string window = "none";
  double rotateYDeg = 0;
  std::string output;
  std::size_t terms = 0;
  std::string select = "area";
  CLI::Option* termsOption = nullptr;
  CLI::Option* selectOption = nullptr;
  int threads = 0;
};

bool endsWith(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  for (std::size_t i = 0; i < suffix.size(); ++i) {
    const char c = s[s.size() - suffix.size() + i];
    if (std::tolower(static_cast<unsigned char>(c)) != suffix[i]) return false;
  }
  return true;
}

void appendNumber(std::string* out, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  *out += buf;
}

// Relit radiance past FLT_MAX (a finite map near FLT_MAX, RGBE 255,255,255,255) would print "inf"
// on every row with exit 0: an overflow is invalid input.
core::Status checkFinite(const std::string& env, const float* rgb, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(rgb[i]))
      return core::Status::invalid(env +
                                   ": relit radiance overflows float (the map's radiance is " +
                                   "too large to relight)");
  return core::Status::ok();
}

int runWaveletRelight(const RelightArgs& args, const runtime::PackView& view,
                      const core::EnvironmentMap& env) {
  core::WaveletPriority priority = core::WaveletPriority::kArea;
  if (args.select == "unweighted")
    priority = core::WaveletPriority::kUnweighted;
  else if (args.select == "transport")
    priority = core::WaveletPriority::kTransport;
  else if (args.select != "area")
    return reportFailure(core::Status::usage("--select '" + args.select +
                                             "': expected unweighted, transport or area"));
  if (args.termsOption->count() && args.terms == 0)
    return reportFailure(core::Status::usage("--terms must be at least 1"));
  // The lighting every program relights with: core::computeEnvironmentLighting's radiance cube
  // (of the size penumbra-render and the scene bake use), then core::lightingCube per face size.
  int maxFace = 0;
  for (std::size_t i = 0; i < view.objectCount(); ++i)
    if (const runtime::PackWaveletInfo* w = view.wavelet(i))
      maxFace = std::max(maxFace, int(w->faceSize));
  core::EnvironmentLightingSettings ls;
  ls.cubeFaceSize = core::defaultCubeFaceSize(maxFace);
  core::Expected<core::EnvironmentLighting> lighting = core::computeEnvironmentLighting(env, ls);
  if (!lighting) return reportFailure(lighting.status());
  const glm::dmat3 rotation = core::rotationAboutY(args.rotateYDeg);
  const bool exr = endsWith(args.output, ".exr");
  std::string csv = "object,index,x,y,z,r,g,b\n";
  bool wroteImage = false;
  for (std::size_t i = 0; i < view.objectCount(); ++i) {
    const runtime::PackWaveletInfo* w = view.wavelet(i);
    if (!w) continue;
    const runtime::PackObjectInfo& info = view.object(i);
    core::JobSystem* jobs = args.threads == 1 ? &core::serialJobSystem() : nullptr;
    runtime::WaveletRelighter relighter(runtime::waveletTransportView(view, i), jobs, args.threads);
    if (core::Status s =
            relighter.setLighting(core::lightingCube(lighting->cube, int(w->faceSize), rotation));
        !s)
      return reportFailure(s);
    runtime::WaveletRelightOptions options;
    options.priority = priority;
    options.terms = args.termsOption->count() ? args.terms : std::size_t(w->lights);
    std::vector<float> rgb(std::size_t(w->rows) * 3);
    relighter.relight(options, rgb.data());
    if (core::Status s = checkFinite(args.env, rgb.data(), rgb.size()); !s) return reportFailure(s);
    const bool pixels = w->rowKind == runtime::WaveletRows::kPixels;
    if (exr) {
      if (!pixels)
        return reportFailure(core::Status::usage(
            "-o " + args.output + ": an EXR image needs a per-pixel (--view) pack; object '" +
            std::string(info.name) + "' has vertex rows (write CSV instead)"));
      if (wroteImage)
        return reportFailure(core::Status::usage("the pack holds several views; write CSV"));
      core::ImageRgb image(int(w->width), int(w->height));
      std::copy(rgb.begin(), rgb.end(), image.rgb.begin());
      if (core::Status s = bake::writeExrRgb(args.output, image); !s) return reportFailure(s);
      wroteImage = true;
      continue;
    }
    const runtime::Span<float> pos = view.positions(i);
    for (std::size_t r = 0; r < w->rows; ++r) {
      csv += info.name;
      csv += ',';
      csv += std::to_string(r);
      float xyz[3] = {0, 0, 0};
      if (pixels) {
        xyz[0] = float(r % w->width);
        xyz[1] = float(r / w->width);
      } else {
        for (int c = 0; c < 3; ++c) xyz[c] = pos[3 * r + c];
      }
      for (float x : {xyz[0], xyz[1], xyz[2], rgb[3 * r], rgb[3 * r + 1], rgb[3 * r + 2]}) {
        csv += ',';
        appendNumber(&csv, x);
      }
      csv += '\n';
    }
  }
  if (exr) return 0;
  if (core::Status s = writeText(args.output, csv); !s) return reportFailure(s);
  return 0;
}

int runRelight(const RelightArgs& args) {
  bake::EnvLoadOptions envOptions;
  if (!bake::parseEnvLayout(args.layout, &envOptions.layout))
    return reportFailure(core::Status::usage("unknown --layout '" + args.layout + "'"));
  if (core::Status s = checkOutputs({args.pack, args.env}, {{"-o", args.output}}); !s)
    return reportFailure(s);
  if (core::Status s = bake::checkInputFile(args.pack); !s) return reportFailure(s);
  core::Expected<runtime::PackFile> file = runtime::PackFile::open(args.pack);
  if (!file) return reportFailure(file.status());
  bool wavelet = false;
  for (std::size_t i = 0; i < file->view().objectCount(); ++i)
    wavelet = wavelet || file->view().object(i).hasWavelet;
  if (wavelet) {
    core::Expected<core::EnvironmentMap> env = bake::loadEnvironment(args.env, envOptions, nullptr);
    if (!env) return reportFailure(env.status());
    return runWaveletRelight(args, file->view(), *env);
  }
  if (args.termsOption->count() || args.selectOption->count())
    return reportFailure(core::Status::usage(
        args.pack + " is an SH PRT pack: --terms and --select apply to wavelet packs only"));
  if (endsWith(args.output, ".exr"))
    return reportFailure(core::Status::usage(
        "-o " + args.output + ": EXR output needs a per-pixel wavelet pack; write CSV"));
  core::Expected<runtime::PrtScene> scene = runtime::PrtScene::fromPack(file->view());
  if (!scene)
    return reportFailure(core::Status::invalid(args.pack + ": " + scene.status().message()));
  core::Expected<core::EnvironmentMap> env = bake::loadEnvironment(args.env, envOptions, nullptr);
  if (!env) return reportFailure(env.status());

  // The one routine's SH (window as asked: none by default, the unwindowed reference).
  core::ShWindow window = core::ShWindow::kNone;
  if (!core::parseShWindow(args.window, &window))
    return reportFailure(core::Status::usage("--window '" + args.window +
                                             "' is not one of none, hann, lanczos, auto"));
  core::EnvironmentLightingSettings ls;
  ls.order = scene->maxOrder();
  ls.window = window;
  ls.cubeFaceSize = 8;  // SH only: the cube is not used
  core::Expected<core::EnvironmentLighting> env8 = core::computeEnvironmentLighting(*env, ls);
  if (!env8) return reportFailure(env8.status());
  core::Expected<runtime::Lighting> lighting = runtime::Lighting::Builder()
                                                   .radiance(ls.order, env8->windowed)
                                                   .rotation(core::rotationAboutY(args.rotateYDeg))
                                                   .build();
  if (!lighting) return reportFailure(lighting.status());

  std::string csv = "object,index,x,y,z,r,g,b\n";
  std::vector<glm::vec3> coeffs, colors;
  for (std::size_t i = 0; i < scene->objectCount(); ++i) {
    const runtime::PrtObject& o = scene->object(i);
    // Transfer was baked in world space at the pack's pose: no per-object rotation.
    lighting->inObjectFrame(glm::dmat3(1.0), o.order, &coeffs);
    scene->relight(i, coeffs, &colors);
    if (core::Status s =
            checkFinite(args.env, reinterpret_cast<const float*>(colors.data()), colors.size() * 3);
        !s)
      return reportFailure(s);
    for (std::size_t v = 0; v < o.vertexCount(); ++v) {
      csv += o.name;
      csv += ',';
      csv += std::to_string(v);
      for (float x : {o.positions[v].x, o.positions[v].y, o.positions[v].z, colors[v].x,
                      colors[v].y, colors[v].z}) {
        csv += ',';
        appendNumber(&csv, x);
      }
      csv += '\n';
    }
  }
  if (core::Status s = writeText(args.output, csv); !s) return reportFailure(s);
  return 0;
}

}  // namespace

Command registerRelight(CLI::App& root) {
  auto args = std::make_shared<RelightArgs>();
  CLI::App* app = root.add_subcommand(
      "relight", "Per-vertex exit radiance of a pack under an environment map, as CSV");
  app->add_option("PACK", args->pack, "a .pnb pack")->required();
  app->add_option("--env", args->env, "environment map (EXR, .hdr, faces)")->required();
  app->add_option("--layout", args->layout, "auto|equirect|hcross|vcross|probe|faces")
      ->capture_default_str();
  app->add_option("--rotate-y", args->rotateYDeg, "rotate the map about +Y by DEG degrees");
  app->add_option("--window", args->window,
                  "SH packs: window against ringing, none (the unwindowed reference), hann, "
                  "lanczos or auto (what the runtime draws)")
      ->capture_default_str();
  app->add_option(
      "-o,--output", args->output,
      "write the CSV here instead of stdout ('-': stdout; *.exr: image of a per-pixel wavelet "
      "pack)");
  args->termsOption =
      app->add_option("--terms", args->terms, "wavelet packs: lighting terms K (default: all)");
  args->selectOption = app->add_option("--select", args->select,
                                       "wavelet packs: unweighted|transport|area (default area)");
  app->add_option("--threads", args->threads, "wavelet packs: product threads (0: all cores)")
      ->check(CLI::Range(0, 1024));
  return {app, [args] { return runRelight(*args); }};
}

}  // namespace penumbra::cli
