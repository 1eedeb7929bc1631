// `penumbra-bake irradiance`: an environment map's radiance SH and its irradiance SH
// (Ramamoorthi & Hanrahan 2001), windowed against ringing, as one JSON object, with the same
// lighting as Filament, Unity and three.js read it (core/sh_convert.h).
#include "cli_common.h"
#include "sh_exports_json.h"

#include <penumbra/bake/env_loader.h>
#include <penumbra/core/rotation.h>
#include <penumbra/core/sh.h>
#include <penumbra/core/sh_convert.h>
#include <penumbra/core/sh_irradiance.h>
#include <penumbra/core/sh_projection.h>
#include <penumbra/core/sh_rotation.h>

#include <glm/gtc/constants.hpp>

#include <array>
#include <chrono>
#include <cmath>
#include <memory>

namespace penumbra::cli {
namespace {

struct IrradianceArgs {
  std::string map;
  std::string layout = "auto";
  int order = 3;
  std::string window = "none";
  double rotateYDeg = 0;
  std::string output;
  bool replaceNonFinite = false;
  bool clampNegative = false;
  bool timing = false;
};

nlohmann::json conventionJson(const core::EnvironmentMap& env) {
  nlohmann::json c = shConventionJson();
  c["radiance_sh"] = "coefficients L_lm of the map's linear radiance";
  if (env.kind == core::EnvironmentMap::Kind::kCube)
    c["map_mapping"] = "cube, OpenGL face order +X,-X,+Y,-Y,+Z,-Z, row 0 at t = 0";
  else if (env.mapping == core::EquirectMapping::kOpenExrLatLong)
    c["map_mapping"] = "equirect, OpenEXR envmap=latlong (Imf::LatLongMap): centre column along +Z";
  else
    c["map_mapping"] = "equirect, three.js: centre column along +X, top row +Y";
  c["docs"] = "docs/CONVENTIONS.md";
  c["exports"] = "docs/CONVENTIONS.md, Exports to other engines";
  return c;
}

// Which of sh_convert.h's readings Penumbra applied to this map (the engines' placements depend on
// it).
core::MapReading readingOf(const core::EnvironmentMap& env, const bake::EnvLoadStats& stats) {
  if (env.kind == core::EnvironmentMap::Kind::kCube)
    return stats.layout == bake::EnvLayout::kProbe ? core::MapReading::kOther
                                                   : core::MapReading::kCube;
  return env.mapping == core::EquirectMapping::kOpenExrLatLong
             ? core::MapReading::kEquirectOpenExrLatLong
             : core::MapReading::kEquirectThreeJs;
}

int runIrradiance(const IrradianceArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  if (core::Status s = checkOutputs({args.map}, {{"-o", args.output}}); !s) return reportFailure(s);
  bake::EnvLoadOptions options;
  if (!bake::parseEnvLayout(args.layout, &options.layout))
    return reportFailure(core::Status::usage("unknown --layout '" + args.layout + "'"));
  core::ShWindow window;
  if (!core::parseShWindow(args.window, &window))
    return reportFailure(core::Status::usage("unknown --window '" + args.window + "'"));
  options.replaceNonFinite = args.replaceNonFinite;
  options.clampNegative = args.clampNegative;

  bake::EnvLoadStats loadStats;
  core::Expected<core::EnvironmentMap> env = bake::loadEnvironment(args.map, options, &loadStats);
  if (!env) return reportFailure(env.status());

  core::ShProjectionStats projStats;
  std::vector<glm::dvec3> radiance = core::projectEnvironment(*env, args.order, &projStats);
  if (args.rotateYDeg != 0) {
    const core::ShRotation rot(args.order, core::rotationAboutY(args.rotateYDeg));
    std::vector<double> channel(radiance.size());
    for (int c = 0; c < 3; ++c) {
      for (std::size_t i = 0; i < radiance.size(); ++i) channel[i] = radiance[i][c];
      rot.apply(channel.data(), channel.data());
      for (std::size_t i = 0; i < radiance.size(); ++i) radiance[i][c] = channel[i];
    }
  }
  for (const glm::dvec3& v : radiance)
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
      return reportFailure(
          core::Status::invalid(args.map + ": projection overflowed (radiance too large)"));

  const core::WindowChoice choice = core::chooseShWindow(window, args.order, radiance);
  const std::vector<glm::dvec3> irradiance =
      core::irradianceFromRadiance(args.order, radiance, choice.factors);

  nlohmann::json doc;
  doc["convention"] = conventionJson(*env);
  doc["map"] = args.map;
  doc["layout"] = bake::envLayoutName(loadStats.layout);
  doc["format"] = loadStats.format;
  doc["order"] = args.order;
  doc["coefficients"] = core::shCount(args.order);
  doc["rotate_y_deg"] = args.rotateYDeg;
  doc["radiance_sh"] = rgbArray(radiance);
  doc["irradiance_sh"] = rgbArray(irradiance);
  nlohmann::json w;
  w["mode"] = core::shWindowName(choice.mode);
  w["shape"] = core::shWindowName(choice.shape);
  w["width"] = choice.width;
  w["factors"] = choice.factors;
  w["min_irradiance"] = choice.minIrradiance;
  doc["window"] = w;
  if (args.order >= 3) {
    bool unwindowed = true;
    for (double w : choice.factors) unwindowed = unwindowed && w == 1.0;
    doc["exports"] =
        exportsJson(readingOf(*env, loadStats), radiance, irradiance, unwindowed, args.rotateYDeg);
  }
  doc["texels"] = loadStats.texels;
  doc["solid_angle"] = projStats.solidAngle;
  doc["nonfinite_texels"] = loadStats.nonfiniteTexels;
  doc["negative_texels"] = loadStats.negativeTexels;
  // Only on request: without it the JSON is the same bytes on every run (build pipelines diff it).
  if (args.timing) doc["seconds"] = secondsSince(start);

  const core::Status written = writeJson(doc, args.output);
  if (!written) return reportFailure(written);
  return 0;
}

}  // namespace

Command registerIrradiance(CLI::App& root) {
  auto args = std::make_shared<IrradianceArgs>();
  CLI::App* app = root.add_subcommand(
      "irradiance", "Project an HDR environment map onto SH and convolve it to irradiance");
  app->add_option("MAP", args->map, "EXR or Radiance .hdr map, a face directory or a %s pattern")
      ->required();
  app->add_option("--layout", args->layout, "auto|equirect|hcross|vcross|probe|faces")
      ->capture_default_str();
  app->add_option("--order", args->order, "number of SH bands (order 3 = 9 coefficients)")
      ->check(CLI::Range(1, 30))
      ->capture_default_str();
  app->add_option("--window", args->window, "none|hann|lanczos|auto")->capture_default_str();
  app->add_option("--rotate-y", args->rotateYDeg, "rotate the map about +Y by DEG degrees");
  app->add_option("-o,--output", args->output,
                  "write the JSON here instead of stdout ('-': stdout)");
  app->add_flag("--timing", args->timing, "add \"seconds\" (the run's wall time) to the JSON");
  app->add_flag("--replace-nonfinite", args->replaceNonFinite,
                "replace NaN/Inf texels by 0 instead of failing");
  app->add_flag("--clamp-negative", args->clampNegative, "clamp negative texels to 0");
  return {app, [args] { return runIrradiance(*args); }};
}

}  // namespace penumbra::cli
