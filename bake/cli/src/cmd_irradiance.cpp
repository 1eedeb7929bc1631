// `penumbra-bake irradiance`: an environment map's radiance SH and its irradiance SH
// (Ramamoorthi & Hanrahan 2001), windowed against ringing, as one JSON object, with the same
// lighting as Filament, Unity and three.js read it (core/sh_convert.h).
#include "cli_common.h"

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

// Rotation about +Y by `deg` (right-handed): a light at direction d moves to R·d.
nlohmann::json conventionJson(const core::EnvironmentMap& env) {
  nlohmann::json c;
  c["basis"] =
      "real orthonormal spherical harmonics, index l(l+1)+m, Condon-Shortley phase "
      "(Y1,-1 = -sqrt(3/4pi) y, Y1,0 = sqrt(3/4pi) z, Y1,1 = -sqrt(3/4pi) x)";
  c["frame"] = "glTF world: right-handed, +Y up";
  c["radiance_sh"] = "coefficients L_lm of the map's linear radiance";
  c["irradiance_sh"] =
      "E_lm = w_l * A_l * L_lm: E(n) = sum E_lm Y_lm(n) = integral of L(w) max(n.w,0) dw, "
      "no 1/pi; diffuse exit radiance B = albedo/pi * E";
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

// Row-major rows of Q (d_engine = Q·d_penumbra).
nlohmann::json matrixRows(const glm::dmat3& q) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) rows.push_back({q[0][r], q[1][r], q[2][r]});
  return rows;
}

nlohmann::json rgb9(const std::array<glm::dvec3, 9>& v) {
  return rgbArray(std::vector<glm::dvec3>(v.begin(), v.end()));
}

// Every export labelled with its engine's API, quantity and frame (docs/CONVENTIONS.md, "Exports
// to other engines"). `plain`: no window and no rotation, so cmgen's own output is comparable.
nlohmann::json exportsJson(core::MapReading reading, const std::vector<glm::dvec3>& radiance,
                           const std::vector<glm::dvec3>& irradiance, bool unwindowed,
                           double rotateYDeg) {
  const bool readable = reading != core::MapReading::kOther;
  nlohmann::json e;
  e["map_reading"] = core::mapReadingName(reading);
  e["ramamoorthi_hanrahan_radiance_sh"] = {
      {"quantity",
       "radiance L_lm (no pi) in the basis without the Condon-Shortley phase (Ramamoorthi & "
       "Hanrahan 2001, OpenGL Shading Language): odd-m coefficients negated"},
      {"frame", "Penumbra world (glTF: right-handed, +Y up)"},
      {"values", rgbArray(core::toRamamoorthiHanrahan({radiance.begin(), radiance.begin() + 9}))}};

  nlohmann::json f = {
      {"api", "filament::IndirectLight::Builder::irradiance(3, sh)"},
      {"quantity",
       "pre-scaled irradiance f_i = E_i * K_i / pi (basis constants and the Lambertian 1/pi "
       "folded in): Filament's shader sums f_i * poly_i(n), poly = (1, y, z, x, yx, yz, "
       "3z^2-1, zx, x^2-y^2), and multiplies by the albedo"},
      {"frame", readable ? "Filament world (right-handed, +Y up) as cmgen places this map: "
                           "d_filament = placement * d_penumbra"
                         : "Penumbra world (cmgen reads no angular probe): placement identity"},
      {"placement", matrixRows(core::cmgenPlacement(reading))},
      {"values", rgb9(core::toFilamentIrradiance(irradiance, reading))}};
  if (readable && unwindowed && rotateYDeg == 0)
    f["cmgen_equivalent"] =
        std::string("cmgen --sh=3 --sh-shader --sh-window=no --sh-output=sh.txt MAP") +
        (reading == core::MapReading::kCube ? " (the six faces as a horizontal cross)" : "");
  e["filament_irradiance_sh"] = f;

  const core::UnityShConstants u = core::toUnity(irradiance);
  auto v4 = [](const glm::dvec4& v) { return nlohmann::json{v.x, v.y, v.z, v.w}; };
  e["unity"] = {
      {"api", "unity_SHAr, SHAg, SHAb, SHBr, SHBg, SHBb, SHC (ShadeSH9, UnityCG.cginc)"},
      {"quantity", "ShadeSH9(n_unity) = E(n)/pi (irradiance over pi, Unity's SH convention)"},
      {"frame",
       "Unity world (left-handed, +Y up): n_unity = (-x, y, z) of the glTF direction, the x "
       "mirror glTF importers for Unity apply"},
      {"placement", matrixRows(core::unityFromGltf())},
      {"SHAr", v4(u.shAr)},
      {"SHAg", v4(u.shAg)},
      {"SHAb", v4(u.shAb)},
      {"SHBr", v4(u.shBr)},
      {"SHBg", v4(u.shBg)},
      {"SHBb", v4(u.shBb)},
      {"SHC", v4(u.shC)}};

  e["threejs_light_probe"] = {
      {"api",
       "new THREE.LightProbe(new THREE.SphericalHarmonics3().fromArray(values.flat())) (r187)"},
      {"quantity",
       "radiance L_lm (no pi) in three.js's basis (SphericalHarmonics3.getBasisAt: no "
       "Condon-Shortley phase); getIrradianceAt(n) = E(n), no 1/pi"},
      {"frame", readable ? "three.js world (right-handed, +Y up) as three.js places this map "
                           "(equirect: EquirectangularReflectionMapping; cube: a CubeTexture of "
                           "the faces): d_three = placement * d_penumbra"
                         : "Penumbra world (three.js reads no angular probe): placement identity"},
      {"placement", matrixRows(core::threeJsPlacement(reading))},
      {"values", rgb9(core::toThreeJs(radiance, reading))}};
  return e;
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
