// `penumbra-bake inverse-lighting`: the distant lighting that explains a linear photo of a known
// model seen by a known camera (Marschner & Greenberg, "Inverse Lighting for Photography", 1997),
// in SH or a fixed cube Haar basis, by regularised least squares (bake/inverse), written as the
// irradiance command's SH JSON, an EXR environment map and a JSON report.
#include "cli_common.h"
#include "depfile.h"
#include "sh_exports_json.h"

#include <penumbra/bake/env_loader.h>
#include <penumbra/bake/exr_writer.h>
#include <penumbra/bake/inverse_lighting.h>
#include <penumbra/bake/lighting_basis.h>
#include <penumbra/bake/photo_input.h>
#include <penumbra/bake/photo_operator.h>
#include <penumbra/core/environment_lighting.h>
#include <penumbra/core/sh.h>
#include <penumbra/core/sh_irradiance.h>
#include <penumbra/core/sh_projection.h>

#include <chrono>
#include <cmath>
#include <memory>

namespace penumbra::cli {
namespace {

struct InverseArgs {
  std::string mesh, photo, mask, camera = "auto";
  int width = 0, height = 0;
  double fov = 40;
  std::string basis = "sh";
  int order = 3, cube = 16, shOrder = 3;
  std::size_t terms = 96;
  std::string transfer = "shadowed";
  int bounces = 1, rays = 256, raysPerTexel = 1;
  std::uint64_t seed = 1;
  std::vector<double> albedo;
  std::string regularization = "gcv";
  double lambda = 0;
  bool nonNegative = false;
  int erode = 1;
  double addNoise = 0, keepFraction = 1;
  std::uint64_t noiseSeed = 1;
  std::string truth;
  std::string output, map, residual, fit, report;
  int mapWidth = 256;
  int threads = 0;
  bool timing = false, quiet = false;
};

nlohmann::json rgbJson(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

double relativeError(const std::vector<glm::dvec3>& x, const std::vector<glm::dvec3>& ref,
                     std::size_t begin = 0, std::size_t end = ~std::size_t(0)) {
  double e = 0, r = 0;
  for (std::size_t i = begin; i < std::min(end, x.size()); ++i) {
    const glm::dvec3 d = x[i] - ref[i];
    e += glm::dot(d, d);
    r += glm::dot(ref[i], ref[i]);
  }
  return r > 0 ? std::sqrt(e / r) : std::sqrt(e);
}

nlohmann::json channelJson(const bake::RegularizedSolution& s, double rms, double photoRms) {
  nlohmann::json j = {{"lambda", s.lambda},
                      {"gcv", s.gcv},
                      {"effective_parameters", s.effectiveParameters},
                      {"residual_norm", s.residualNorm},
                      {"residual_rms", rms},
                      {"relative_residual", photoRms > 0 ? rms / photoRms : 0.0},
                      {"smoothness_norm", s.smoothnessNorm},
                      {"noise_sigma_estimate", s.noiseSigma},
                      {"rank", s.rank},
                      {"condition_number_regularized", s.conditionRegularized}};
  // 0 from the solver means A is rank-deficient: JSON has no infinity.
  j["condition_number"] = s.conditionNumber > 0 ? nlohmann::json(s.conditionNumber) : nullptr;
  if (s.constrained)
    j["non_negativity"] = {{"projected", s.constraintsActive},
                           {"active_constraints", s.activeConstraints},
                           {"min_radiance_before", s.minConstraintBefore},
                           {"min_radiance_after", s.minConstraintAfter},
                           {"nnls_iterations", s.nnlsIterations}};
  return j;
}

// Usage checks that need no file.
core::Status checkArgs(const InverseArgs& a) {
  if (a.basis != "sh" && a.basis != "haar")
    return core::Status::usage("--basis '" + a.basis + "' is not sh or haar");
  if (a.regularization == "fixed" && !(a.lambda >= 0))
    return core::Status::usage("--regularization fixed needs --lambda >= 0");
  if (a.regularization != "fixed" && a.lambda != 0)
    return core::Status::usage("--lambda applies to --regularization fixed only");
  if (!(a.addNoise >= 0 && a.addNoise <= 1))
    return core::Status::usage("--add-noise must lie in [0, 1] (a fraction of the mean pixel)");
  if (!(a.keepFraction > 0 && a.keepFraction <= 1))
    return core::Status::usage("--keep-fraction must lie in (0, 1]");
  if (a.output.empty() && a.map.empty() && a.report.empty() && a.residual.empty() && a.fit.empty())
    return core::Status::usage(
        "nothing to write: give -o SH.json, --map MAP.exr, --report, --residual or --fit");
  if (!std::isfinite(a.fov)) return core::Status::usage("--fov must be finite");
  return core::Status::ok();
}

int runInverse(const InverseArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  if (core::Status s = checkArgs(a); !s) return reportFailure(s);
  std::vector<std::string> inputs = inputFilesOf(a.mesh);
  for (const std::string* p : {&a.photo, &a.mask, &a.truth})
    if (!p->empty()) inputs.push_back(*p);
  if (core::Status s = checkOutputs(inputs, {{"-o", a.output},
                                             {"--map", a.map},
                                             {"--residual", a.residual},
                                             {"--fit", a.fit},
                                             {"--report", a.report}});
      !s)
    return reportFailure(s);
  bake::PrtMode mode;
  if (!bake::parsePrtMode(a.transfer, &mode))
    return reportFailure(core::Status::usage("unknown --transfer '" + a.transfer + "'"));
  bake::RegularizationRule rule;
  if (!bake::parseRegularizationRule(a.regularization, &rule))
    return reportFailure(core::Status::usage("--regularization '" + a.regularization +
                                             "' is not gcv, lcurve or fixed"));
  core::Expected<bake::LightingBasis> basis = a.basis == "sh"
                                                  ? bake::LightingBasis::sh(a.order)
                                                  : bake::LightingBasis::haar(a.cube, a.terms);
  if (!basis) return reportFailure(basis.status());

  std::string photoFormat;
  core::Expected<core::ImageRgb> photo = bake::loadPhoto(a.photo, &photoFormat);
  if (!photo) return reportFailure(photo.status());
  if ((a.width > 0 && a.width != photo->width) || (a.height > 0 && a.height != photo->height))
    return reportFailure(core::Status::invalid(
        a.photo + " is " + std::to_string(photo->width) + "x" + std::to_string(photo->height) +
        " but the camera's image is " + std::to_string(a.width > 0 ? a.width : photo->width) + "x" +
        std::to_string(a.height > 0 ? a.height : photo->height) + " (--width/--height)"));
  std::vector<std::uint8_t> mask;
  if (!a.mask.empty()) {
    auto m = bake::loadMask(a.mask, photo->width, photo->height);
    if (!m) return reportFailure(m.status());
    mask = std::move(*m);
  }

  core::Expected<bake::ImportedScene> scene = importForBake(a.mesh, 0, a.albedo);
  if (!scene) return reportFailure(scene.status());
  const scene::Bounds bounds = bake::worldBoundsOf(scene->objects);
  scene::Camera camera;
  if (a.camera == "auto") {
    camera = scene::autoCamera(bounds, double(photo->width) / double(photo->height), a.fov);
  } else {
    auto c = scene::parseCamera(a.camera, bounds);
    if (!c) return reportFailure(core::Status::usage(c.status().message()));
    camera = *c;
  }

  bake::PhotoOperatorSettings ps;
  ps.mode = mode;
  ps.bounces = a.bounces;
  ps.rays = a.rays;
  ps.raysPerTexel = a.raysPerTexel;
  ps.seed = a.seed;
  ps.erode = a.erode;
  ps.keepFraction = a.keepFraction;
  ps.threads = a.threads;
  if (!a.quiet) std::fprintf(stderr, "penumbra-bake inverse-lighting: baking the transfer...\n");
  core::Expected<bake::PhotoOperator> op = bake::buildPhotoOperator(
      scene->objects, camera, photo->width, photo->height, mask, *basis, ps);
  if (!op) return reportFailure(op.status());
  if (a.addNoise > 0) bake::addRelativeNoise(*op, a.addNoise, a.noiseSeed, &*photo);

  bake::InverseLightingOptions io;
  io.rule = rule;
  io.lambda = a.lambda;
  io.nonNegative = a.nonNegative;
  core::Expected<bake::InverseLightingResult> result =
      bake::solveInverseLighting(*op, *photo, *basis, io);
  if (!result) return reportFailure(result.status());
  const std::vector<glm::dvec3>& x = result->coefficients;

  // SH of the recovered lighting: the coefficients themselves, or the Haar cube projected.
  std::vector<glm::dvec3> radiance;
  int shOrder = a.order;
  if (basis->kind() == bake::LightingBasis::Kind::kSh) {
    radiance = x;
  } else {
    shOrder = a.shOrder;
    radiance = core::projectEnvironment(basis->toCube(x, a.cube), shOrder, nullptr, a.threads);
  }
  const std::vector<double> unit(std::size_t(shOrder), 1.0);
  const std::vector<glm::dvec3> irradiance = core::irradianceFromRadiance(shOrder, radiance, unit);

  nlohmann::json truth;
  if (!a.truth.empty()) {
    bake::EnvLoadOptions eo;
    eo.clampNegative = true;  // as penumbra-render reads maps
    auto env = bake::loadEnvironment(a.truth, eo);
    if (!env) return reportFailure(env.status());
    core::EnvironmentLightingSettings ls;
    ls.order = core::kMaxShOrder;
    ls.window = core::ShWindow::kNone;
    ls.cubeFaceSize = core::defaultCubeFaceSize(basis->faceSize());
    ls.threads = a.threads;
    auto lighting = core::computeEnvironmentLighting(*env, ls);
    if (!lighting) return reportFailure(lighting.status());
    const std::vector<glm::dvec3> ref = basis->coefficientsOf(*lighting);
    truth["map"] = a.truth;
    truth["relative_error"] = relativeError(x, ref);
    truth["coefficients"] = rgbArray(ref);
    if (basis->kind() == bake::LightingBasis::Kind::kSh) {
      nlohmann::json bands = nlohmann::json::array();
      for (int l = 0; l < a.order; ++l)
        bands.push_back(relativeError(x, ref, std::size_t(l * l), std::size_t((l + 1) * (l + 1))));
      truth["relative_error_per_band"] = bands;
    }
  }

  if (!a.output.empty()) {
    nlohmann::json doc;
    doc["convention"] = shConventionJson();
    doc["convention"]["radiance_sh"] =
        "coefficients L_lm of the distant radiance recovered from the photo";
    doc["convention"]["docs"] = "docs/INVERSE_LIGHTING.md, docs/CONVENTIONS.md";
    doc["source"] = {{"photo", sourceJson(a.photo)}, {"mesh", sourceJson(a.mesh)}};
    doc["basis"] = basis->describe();
    doc["order"] = shOrder;
    doc["coefficients"] = core::shCount(shOrder);
    doc["radiance_sh"] = rgbArray(radiance);
    doc["irradiance_sh"] = rgbArray(irradiance);
    doc["window"] = {{"mode", "none"}, {"factors", unit}};
    if (basis->kind() == bake::LightingBasis::Kind::kSh)
      doc["radiance_sh_stddev"] = rgbArray(result->stddev);
    else
      doc["haar"] = {{"cube", a.cube},
                     {"terms", basis->haarTerms()},
                     {"coefficients", rgbArray(x)},
                     {"stddev", rgbArray(result->stddev)},
                     {"quantity",
                      "orthonormal Haar coefficients of raw cube texel radiance "
                      "(core/wavelet_cube.h index face*N^2 + k)"}};
    if (shOrder >= 3)
      doc["exports"] = exportsJson(core::MapReading::kOther, radiance, irradiance, true, 0,
                                   "lighting recovered in world directions, not read from a map");
    if (core::Status s = writeJson(doc, a.output); !s) return reportFailure(s);
  }
  if (!a.map.empty())
    if (core::Status s = bake::writeExrRgb(a.map, basis->toEquirect(x, a.mapWidth)); !s)
      return reportFailure(s);
  if (!a.residual.empty())
    if (core::Status s = bake::writeExrRgb(a.residual, bake::residualImage(*op, *photo, x)); !s)
      return reportFailure(s);
  if (!a.fit.empty())
    if (core::Status s = bake::writeExrRgb(a.fit, op->render(x, glm::vec3(0.0f))); !s)
      return reportFailure(s);

  if (!a.report.empty()) {
    const bake::PhotoPixelCounts& n = op->counts();
    nlohmann::json channels = nlohmann::json::array();
    for (int c = 0; c < 3; ++c)
      channels.push_back(channelJson(result->channels[std::size_t(c)], result->residualRms[c],
                                     result->photoRms[c]));
    nlohmann::json report = {
        {"photo",
         {{"file", a.photo},
          {"format", photoFormat},
          {"width", photo->width},
          {"height", photo->height}}},
        {"mesh", a.mesh},
        {"camera",
         {{"eye", rgbJson(camera.eye)},
          {"target", rgbJson(camera.target)},
          {"up", rgbJson(camera.up)},
          {"fov_y_deg", camera.fovYDeg},
          {"pixel_rays", "Embree, one ray through each pixel centre"}}},
        {"pixels",
         {{"total", n.pixels},
          {"on_model", n.hit},
          {"blended_skipped", n.blended},
          {"silhouette_eroded", n.eroded},
          {"masked_out", n.masked},
          {"coverage_dropped", n.uncovered},
          {"used", n.used},
          {"vertices_interpolated", n.verticesUsed}}},
        {"basis", basis->describe()},
        {"unknowns_per_channel", basis->count()},
        {"transfer",
         basis->kind() == bake::LightingBasis::Kind::kSh
             ? nlohmann::json{{"kind", "sh prt"},
                              {"mode", a.transfer},
                              {"rays", a.rays},
                              {"bounces", mode == bake::PrtMode::kInterreflected ? a.bounces : 0},
                              {"seed", a.seed}}
             : nlohmann::json{{"kind", "wavelet rows, float"},
                              {"rays_per_texel", a.raysPerTexel},
                              {"seed", a.seed}}},
        {"regularization",
         {{"rule", a.regularization},
          {"smoothness", basis->kind() == bake::LightingBasis::Kind::kSh
                             ? "sum l(l+1) L_lm^2 (integral of |grad L|^2 over the sphere)"
                             : "sum over neighbouring cube texels of (L_a - L_b)^2"},
          {"non_negative", a.nonNegative}}},
        {"channels", channels},
        {"coefficients", rgbArray(x)},
        {"stddev", rgbArray(result->stddev)},
        {"noise_added", a.addNoise},
        {"keep_fraction", a.keepFraction}};
    if (a.addNoise > 0) report["noise_seed"] = a.noiseSeed;
    if (!truth.is_null()) report["truth"] = truth;
    if (a.timing) report["seconds"] = secondsSince(start);
    if (core::Status s = writeJson(report, a.report); !s) return reportFailure(s);
  }
  warnDroppedFaces(*scene);
  return 0;
}

}  // namespace

Command registerInverseLighting(CLI::App& root) {
  auto a = std::make_shared<InverseArgs>();
  CLI::App* app = root.add_subcommand(
      "inverse-lighting",
      "Recover the distant lighting of a linear photo of a known model (docs/INVERSE_LIGHTING.md)");
  app->add_option("MESH", a->mesh,
                  "the model: glTF/GLB (Draco too, node hierarchy), PLY, OBJ, OFF "
                  "or STL")
      ->required();
  app->add_option("--photo", a->photo, "linear HDR photo (EXR or Radiance .hdr)")->required();
  app->add_option("--mask", a->mask,
                  "pixels to use: PNG (channel >= 128) or HDR (> 0.5), the photo's size");
  app->add_option("--camera", a->camera,
                  "auto, or \"eye=x,y,z;target=x,y,z;fov=deg[;up=x,y,z]\" (penumbra-render's)")
      ->capture_default_str();
  app->add_option("--fov", a->fov, "vertical field of view of the auto camera, degrees")
      ->check(CLI::Range(1.0, 170.0))
      ->capture_default_str();
  app->add_option("--width", a->width, "the camera's image width (must equal the photo's)")
      ->check(CLI::Range(1, 65536));
  app->add_option("--height", a->height, "the camera's image height (must equal the photo's)")
      ->check(CLI::Range(1, 65536));
  app->add_option("--basis", a->basis, "sh or haar")->capture_default_str();
  app->add_option("--order", a->order, "sh: SH bands, 2..8")
      ->check(CLI::Range(2, 8))
      ->capture_default_str();
  app->add_option("--cube", a->cube, "haar: cube face size N, a power of two in 8..64")
      ->capture_default_str();
  app->add_option("--terms", a->terms, "haar: fixed number of coarse-to-fine terms")
      ->capture_default_str();
  app->add_option("--sh-order", a->shOrder, "haar: order of the SH JSON projected from the cube")
      ->check(CLI::Range(1, 8))
      ->capture_default_str();
  app->add_option("--transfer", a->transfer, "sh: unshadowed|shadowed|interreflected")
      ->capture_default_str();
  app->add_option("--bounces", a->bounces, "interreflected bounces")
      ->check(CLI::Range(0, 64))
      ->capture_default_str();
  app->add_option("--rays", a->rays, "sh: directions per vertex (as penumbra-bake prt)")
      ->check(CLI::Range(1, 1 << 20))
      ->capture_default_str();
  app->add_option("--rays-per-texel", a->raysPerTexel, "haar: rays per cube texel")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app->add_option("--seed", a->seed, "seed of the transfer bakes")->capture_default_str();
  app->add_option("--albedo", a->albedo, "override every object's albedo: R,G,B in [0, 1]")
      ->delimiter(',');
  app->add_option("--regularization", a->regularization, "gcv|lcurve|fixed")->capture_default_str();
  app->add_option("--lambda", a->lambda, "fixed: the smoothness weight lambda");
  app->add_flag("--non-negative", a->nonNegative,
                "constrain the recovered radiance to be >= 0 (NNLS on the least-distance dual)");
  app->add_option("--erode", a->erode, "drop pixels within N of a silhouette")
      ->check(CLI::Range(0, 64))
      ->capture_default_str();
  app->add_option("--add-noise", a->addNoise,
                  "validation: add Gaussian noise of this fraction of the mean pixel");
  app->add_option("--noise-seed", a->noiseSeed, "validation: seed of --add-noise");
  app->add_option("--keep-fraction", a->keepFraction,
                  "validation: use only this leftmost fraction of the model's pixels");
  app->add_option("--truth", a->truth,
                  "validation: the map the photo was lit with; the report gives the error");
  app->add_option("-o,--output", a->output,
                  "SH JSON (the irradiance command's format; '-': stdout)");
  app->add_option("--map", a->map, "the recovered lighting as an equirect EXR (three.js mapping)");
  app->add_option("--map-width", a->mapWidth, "--map width (height = width/2)")
      ->check(CLI::Range(2, 8192))
      ->capture_default_str();
  app->add_option("--residual", a->residual, "photo - fit on the used pixels, EXR");
  app->add_option("--fit", a->fit, "the model rendered under the recovered lighting, EXR");
  app->add_option("--report", a->report, "JSON report ('-': stdout)");
  app->add_option("--threads", a->threads, "worker threads (0: all cores)")
      ->check(CLI::Range(0, 1024));
  app->add_flag("--timing", a->timing, "add \"seconds\" to the report");
  app->add_flag("--quiet", a->quiet, "no progress line");
  return {app, [a] { return runInverse(*a); }};
}

}  // namespace penumbra::cli
