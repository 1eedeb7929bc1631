// `penumbra-bake wavelet`: all-frequency wavelet transport (Ng, Ramamoorthi & Hanrahan 2003) of the
// hero objects of a mesh file (or of the pixels of a fixed view), written as a .pnb 1.1 pack; with
// --glossy, their triple product visibility and BRDF tables instead (Ng, Ramamoorthi & Hanrahan
// 2004), a 1.6 pack.
#include "cli_common.h"
#include "depfile.h"

#include <penumbra/bake/import.h>
#include <penumbra/bake/pack_writer.h>
#include <penumbra/bake/triple_material.h>
#include <penumbra/bake/wavelet_bake.h>
#include <penumbra/core/brdf_table.h>
#include <penumbra/core/wavelet_cube.h>

#include <cstdio>
#include <memory>

namespace penumbra::cli {
namespace {

struct WaveletArgs {
  std::string mesh;
  int cube = 0;
  int bits = 8;
  bool dither = false;
  int raysPerTexel = 1;
  std::string view;
  std::vector<std::string> objects;
  std::vector<double> albedo;
  std::size_t subdivideTo = 0;
  int threads = 0;
  std::uint64_t seed = 1;
  float kd = 0.8f, ks = 0.2f, exponent = 32.0f;
  // --glossy: the triple product instead of the diffuse transport.
  std::string glossy;
  int glossyNormals = 8, glossyViews = 4;
  std::size_t brdfTerms = 128, visibilityTerms = 0;
  float roughness = 0.5f, specular = 0.2f;
  std::string output;
  std::string report;
  bool quiet = false;
};

nlohmann::json transportJson(const std::string& name, const core::WaveletTransport& t,
                             std::size_t skipped) {
  const std::size_t lights = t.lights();
  const double dense = double(t.rows) * double(lights);
  return {{"name", name},
          {"rows", t.rows},
          {"lights", lights},
          {"non_zeros", t.nonZeros()},
          {"runs", t.runs()},
          {"sparsity", dense > 0 ? 1.0 - double(t.nonZeros()) / dense : 0.0},
          {"density", t.density()},
          {"matrix_bytes", t.matrixBytes()},
          {"bytes_per_row", t.rows ? double(t.matrixBytes()) / t.rows : 0.0},
          {"dense_float_bytes", dense * 4},
          {"skipped_rows", skipped}};
}

core::Expected<core::BrdfModel> glossyModel(const std::string& name) {
  if (name == "lambert") return core::BrdfModel::kLambert;
  if (name == "blinn-phong") return core::BrdfModel::kBlinnPhong;
  if (name == "ggx") return core::BrdfModel::kGgx;
  return core::Status::usage("--glossy '" + name + "' is not lambert, blinn-phong or ggx");
}

nlohmann::json rowsJson(const core::HaarRows& r) {
  return {{"rows", r.rows},
          {"non_zeros", r.nonZeros()},
          {"density", r.density()},
          {"bytes", r.bytes()},
          {"bytes_per_row", r.rows ? double(r.bytes()) / r.rows : 0.0}};
}

// The heroes' triple product visibility, and per distinct material its BRDF tables (a material
// is shared by every hero with the same lobes).
core::Status bakeGlossy(const WaveletArgs& args, bake::WaveletBakeSettings settings,
                        const bake::ImportedScene& scene, bake::WaveletBakeStats& stats,
                        const bake::WaveletProgress& progress, bake::PackBuilder& pack,
                        nlohmann::json& objects, nlohmann::json& glossyJson,
                        nlohmann::json& glossySeconds) {
  core::Expected<core::BrdfModel> model = glossyModel(args.glossy);
  if (!model) return model.status();
  settings.maxTermsPerRow = args.visibilityTerms;
  core::BrdfTableLayout layout;
  layout.faceSize = args.cube;
  layout.normalFaceSize = args.glossyNormals;
  layout.viewFaceSize = args.glossyViews;
  if (core::Status s = core::validateBrdfTableLayout(layout); !s) return s;
  const auto t0 = std::chrono::steady_clock::now();
  core::Expected<std::vector<bake::TripleVisibility>> vis =
      bake::bakeTripleVisibility(scene.objects, settings, &stats, progress);
  if (!vis) return vis.status();
  const double visibilitySeconds = secondsSince(t0);
  bake::TripleMaterialSettings ms;
  ms.model = *model;
  ms.roughness = args.roughness;
  ms.exponent = args.exponent;
  ms.specular = args.specular;
  core::HaarRowsOptions to;
  to.quantize = args.bits != 0;
  to.quantization.bits = args.bits == 0 ? 8 : args.bits;
  to.maxTerms = args.brdfTerms;
  std::vector<std::pair<std::vector<core::BrdfLobe>, std::shared_ptr<bake::PackTripleMaterial>>>
      materials;
  const auto same = [](const std::vector<core::BrdfLobe>& a, const std::vector<core::BrdfLobe>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (a[i].model != b[i].model || a[i].exponent != b[i].exponent ||
          a[i].roughness != b[i].roughness || a[i].f0 != b[i].f0 || a[i].tint != b[i].tint)
        return false;
    return true;
  };
  const auto t1 = std::chrono::steady_clock::now();
  std::size_t tableBytes = 0, tableNonZeros = 0, tableEntries = 0;
  for (bake::TripleVisibility& v : *vis) {
    const bake::MeshObject& m = scene.objects[v.objectIndex];
    const std::vector<core::BrdfLobe> lobes = bake::tripleLobesFor(m, ms);
    std::shared_ptr<bake::PackTripleMaterial> material;
    for (auto& [l, mat] : materials)
      if (same(l, lobes)) material = mat;
    if (!material) {
      material = std::make_shared<bake::PackTripleMaterial>();
      material->layout = layout;
      for (const core::BrdfLobe& lobe : lobes) {
        core::Expected<core::BrdfTable> t = core::buildBrdfTable(lobe, layout, to);
        if (!t) return core::Status::invalid("object '" + m.name + "': " + t.status().message());
        tableBytes += t->rows.bytes();
        tableNonZeros += t->rows.nonZeros();
        tableEntries += t->rows.rows;
        material->lobes.push_back(std::move(*t));
      }
      materials.emplace_back(lobes, material);
    }
    nlohmann::json lobesJson = nlohmann::json::array();
    for (const core::BrdfLobe& l : lobes)
      lobesJson.push_back(
          {{"model", core::brdfModelName(l.model)},
           {"tint", {l.tint.x, l.tint.y, l.tint.z}},
           {"roughness", l.model == core::BrdfModel::kGgx ? l.roughness : 0.0f},
           {"f0", l.model == core::BrdfModel::kGgx ? l.f0 : 0.0f},
           {"exponent", l.model == core::BrdfModel::kBlinnPhong ? l.exponent : 0.0f}});
    objects.push_back({{"name", v.name},
                       {"vertices", m.vertexCount()},
                       {"triangles", m.triangleCount()},
                       {"visibility", rowsJson(v.visibility)},
                       {"skipped_rows", v.skippedRows.size()},
                       {"lobes", lobesJson}});
    bake::PackObject o = bake::packObjectOf(m);
    o.triple = bake::PackTriple{std::move(v.visibility), material};
    if (core::Status s = pack.addObject(std::move(o)); !s) return s;
  }
  glossyJson = {{"model", args.glossy},
                {"normal_face_size", args.glossyNormals},
                {"view_face_size", args.glossyViews},
                {"brdf_terms", args.brdfTerms},
                {"visibility_terms", args.visibilityTerms},
                {"materials", materials.size()},
                {"table_entries", tableEntries},
                {"table_non_zeros", tableNonZeros},
                {"table_bytes", tableBytes}};
  // Timings go to the report only: the pack's bytes must not depend on the run.
  glossySeconds = {{"glossy_visibility", visibilitySeconds}, {"glossy_tables", secondsSince(t1)}};
  return core::Status::ok();
}

int runWavelet(const WaveletArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  // Before the bake: an output that replaces an input, clashes with another or cannot be written.
  if (core::Status s =
          checkOutputs(inputFilesOf(args.mesh), {{"-o", args.output}, {"--report", args.report}});
      !s)
    return reportFailure(s);
  if (args.cube < bake::kWaveletMinCube || args.cube > bake::kWaveletMaxCube ||
      (args.cube & (args.cube - 1)) != 0)
    return reportFailure(core::Status::usage("--cube " + std::to_string(args.cube) +
                                             " must be a power of two in 8..64"));
  if (args.bits != 0 && (args.bits < 6 || args.bits > 8))
    return reportFailure(core::Status::usage("--bits " + std::to_string(args.bits) +
                                             " must be 6, 7 or 8 (0: float values)"));
  bake::WaveletBakeSettings settings;
  settings.cubeSize = args.cube;
  settings.bits = args.bits;
  settings.dither = args.dither;
  settings.raysPerTexel = args.raysPerTexel;
  settings.seed = args.seed;
  settings.threads = args.threads;
  settings.heroObjects = args.objects;

  bake::WaveletCamera camera;
  const bool image = !args.view.empty();
  if (image) {
    core::Expected<bake::WaveletCamera> c = bake::parseWaveletCamera(args.view);
    if (!c) return reportFailure(c.status());
    camera = *c;
    if (!args.objects.empty())
      return reportFailure(
          core::Status::usage("--object and --view cannot be combined: a view "
                              "shades every visible surface"));
    if (!args.glossy.empty())
      return reportFailure(core::Status::usage(
          "--glossy and --view cannot be combined: the triple product relights vertices"));
  }

  core::Expected<bake::ImportedScene> scene =
      importForBake(args.mesh, args.subdivideTo, args.albedo);
  if (!scene) return reportFailure(scene.status());
  const double importSeconds = secondsSince(start);

  ProgressLine progressLine("penumbra-bake wavelet", args.quiet);
  auto progress = [&](const char* phase, double fraction) { progressLine.update(phase, fraction); };

  bake::WaveletBakeStats stats;
  bake::PackBuilder pack;
  nlohmann::json objects = nlohmann::json::array();
  nlohmann::json glossyJson, glossySeconds;
  if (image) {
    bake::WaveletMaterial material;
    material.kd = args.kd;
    material.ks = args.ks;
    material.exponent = args.exponent;
    core::Expected<bake::WaveletObjectTransport> r =
        bake::bakeWaveletImage(scene->objects, camera, material, settings, &stats, progress);
    if (!r) return reportFailure(r.status());
    objects.push_back(transportJson(r->name, r->transport, r->skippedRows.size()));
    bake::PackObject o;
    o.name = r->name;
    o.albedo = glm::vec3(1.0f);
    o.albedoInTransfer = false;
    o.hasWavelet = true;
    o.wavelet = std::move(r->transport);
    o.waveletRows = bake::WaveletRows::kPixels;
    o.imageWidth = std::uint32_t(camera.width);
    o.imageHeight = std::uint32_t(camera.height);
    o.waveletDithered = args.dither && args.bits != 0;
    if (core::Status s = pack.addObject(std::move(o)); !s) return reportFailure(s);
  } else if (!args.glossy.empty()) {
    if (core::Status s = bakeGlossy(args, settings, *scene, stats, progress, pack, objects,
                                    glossyJson, glossySeconds);
        !s)
      return reportFailure(s);
  } else {
    core::Expected<std::vector<bake::WaveletObjectTransport>> r =
        bake::bakeWaveletTransport(scene->objects, settings, &stats, progress);
    if (!r) return reportFailure(r.status());
    for (bake::WaveletObjectTransport& t : *r) {
      const bake::MeshObject& m = scene->objects[t.objectIndex];
      objects.push_back(transportJson(t.name, t.transport, t.skippedRows.size()));
      objects.back()["vertices"] = m.vertexCount();
      objects.back()["triangles"] = m.triangleCount();
      objects.back()["albedo"] = {m.albedo.x, m.albedo.y, m.albedo.z};
      bake::PackObject o = bake::packObjectOf(m);
      o.albedoInTransfer = false;  // mono transport (ρ = 1) × the row albedo
      o.hasWavelet = true;
      o.wavelet = std::move(t.transport);
      o.waveletDithered = args.dither && args.bits != 0;
      if (core::Status s = pack.addObject(std::move(o)); !s) return reportFailure(s);
    }
  }

  nlohmann::json settingsJson = {{"cube", args.cube},
                                 {"lights", core::cubeWaveletCount(args.cube)},
                                 {"bits", args.bits},
                                 {"values", args.bits == 0 ? "float32" : "int8"},
                                 {"dithered", args.dither && args.bits != 0},
                                 {"rays_per_texel", args.raysPerTexel},
                                 {"seed", args.seed},
                                 {"rows", image ? "pixels" : "vertices"},
                                 {"hero_objects", args.objects},
                                 {"subdivide_to", args.subdivideTo}};
  if (!glossyJson.is_null()) settingsJson["glossy"] = glossyJson;
  if (image) {
    settingsJson["view"] = camera.text;
    settingsJson["material"] = {{"kd", args.kd},
                                {"ks", args.ks},
                                {"exponent", args.exponent},
                                {"brdf", "kd/pi + ks (e+8)/(8 pi) max(n.h,0)^e"}};
  }
  nlohmann::json meta = {
      {"tool", "penumbra-bake " PENUMBRA_VERSION},
      {"kind", image                 ? "wavelet-image"
               : args.glossy.empty() ? "wavelet-prt"
                                     : "triple-product"},
      {"source", sourceJson(args.mesh)},
      {"settings", settingsJson},
      {"convention",
       {{"basis", "orthonormal non-standard Haar per cube face (core/haar2d.h), j = face*N^2+k"},
        {"frame",
         "world directions, glTF frame (right-handed, +Y up); cube faces of "
         "core/environment.h"},
        {"quantity",
         image ? "T = V f_BlinnPhong max(n.w,0) dOmega; B = sum_j Ltilde_j Ttilde_j"
         : args.glossy.empty()
             ? "T = V max(n.w,0) dOmega/pi (rho = 1); B_c = rho_c sum_j Ltilde_j "
               "Ttilde_j, Ltilde = Haar of raw texel radiance"
             : "V = unoccluded fraction per texel; rho~ = f_r max(n.w,0) dOmega per (normal, "
               "view) slot; B_c = sum_lobes tint_c sum_ijk C_ijk Ltilde_i,c Vtilde_j rho~_k"}}},
      {"objects", objects}};
  if (core::Status s = pack.setMetadataJson(meta.dump()); !s) return reportFailure(s);
  if (core::Status s = writePack(pack, args.output); !s) return reportFailure(s);

  if (!args.report.empty()) {
    const double rows = double(stats.rows);
    nlohmann::json report = {
        {"output", args.output},
        {"source", args.mesh},
        {"settings", settingsJson},
        {"objects", objects},
        {"rows", stats.rows},
        {"skipped_rows", stats.skippedRows},
        {"non_zeros", stats.nonZeros},
        {"matrix_bytes", stats.matrixBytes},
        {"rays_cast", stats.raysCast},
        {"rays_occluded", stats.raysOccluded},
        {"texels_traced", stats.texelsTraced},
        {"dropped_faces", scene->droppedFaces},
        {"texels_below_horizon", stats.texelsSkipped},
        {"faces_below_horizon", stats.facesSkipped},
        {"rays_per_second",
         stats.secondsTrace > 0 ? double(stats.raysCast) / stats.secondsTrace : 0},
        {"bake_seconds_per_row",
         rows > 0 ? (stats.secondsTrace + stats.secondsCompress) / rows : 0},
        {"seconds",
         {{"import", importSeconds},
          {"setup", stats.secondsSetup},
          {"trace", stats.secondsTrace},
          {"compress", stats.secondsCompress},
          {"total", secondsSince(start)}}}};
    for (auto it = glossySeconds.begin(); glossySeconds.is_object() && it != glossySeconds.end();
         ++it)
      report["seconds"][it.key()] = *it;
    if (core::Status s = writeJson(report, args.report); !s) return reportFailure(s);
  }
  warnDroppedFaces(*scene);
  return 0;
}

}  // namespace

Command registerWavelet(CLI::App& root) {
  auto args = std::make_shared<WaveletArgs>();
  CLI::App* app = root.add_subcommand(
      "wavelet", "Bake all-frequency Haar wavelet transport (Ng 2003) into a .pnb pack");
  app->add_option("MESH", args->mesh, "glTF/GLB (Draco too), PLY, OBJ, OFF or STL")->required();
  app->add_option("--cube", args->cube, "cube face size N, a power of two in 8..64")->required();
  app->add_option("--bits", args->bits, "quantization bits 6, 7 or 8; 0 stores float values")
      ->capture_default_str();
  app->add_flag("--dither", args->dither, "dithered quantization (default: round to nearest)");
  app->add_option("--rays-per-texel", args->raysPerTexel, "jittered rays per cube texel")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app->add_option("--view", args->view,
                  "image relighting: \"eye=x,y,z;target=x,y,z;fov=deg;size=WxH\" (rows = pixels)");
  app->add_option("--object", args->objects, "hero object (repeatable; default: all objects)");
  app->add_option("--albedo", args->albedo, "override every object's albedo: R,G,B in [0, 1]")
      ->delimiter(',');
  app->add_option("--kd", args->kd, "--view: Blinn-Phong diffuse reflectance")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app->add_option("--ks", args->ks, "--view: Blinn-Phong specular reflectance")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app->add_option("--exponent", args->exponent,
                  "--view, --glossy blinn-phong: Blinn-Phong exponent")
      ->check(CLI::Range(0.0, 1.0e4))
      ->capture_default_str();
  app->add_option("--glossy", args->glossy,
                  "bake the triple product (Ng 2004) instead: visibility and BRDF tables of a "
                  "Lambert lobe plus lambert, blinn-phong or ggx (roughness from the glTF)")
      ->check(CLI::IsMember({"lambert", "blinn-phong", "ggx"}));
  app->add_option("--glossy-normals", args->glossyNormals,
                  "--glossy: BRDF table normals on a 6xMxM cube")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app->add_option("--glossy-views", args->glossyViews,
                  "--glossy: BRDF table view directions on a 6xMxM cube")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app->add_option("--brdf-terms", args->brdfTerms,
                  "--glossy: Haar terms kept per BRDF table entry (0: all)")
      ->capture_default_str();
  app->add_option("--visibility-terms", args->visibilityTerms,
                  "--glossy: Haar terms kept per vertex visibility (0: all)")
      ->capture_default_str();
  app->add_option("--roughness", args->roughness,
                  "--glossy ggx: roughness where the file gives none")
      ->check(CLI::Range(double(core::kGgxMinRoughness), 1.0))
      ->capture_default_str();
  app->add_option("--specular", args->specular, "--glossy blinn-phong: specular reflectance")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app->add_option("--subdivide-to", args->subdivideTo,
                  "subdivide each object until it has at least V vertices");
  app->add_option("--threads", args->threads, "worker threads (0: all cores)")
      ->check(CLI::Range(0, 1024));
  app->add_option("--seed", args->seed, "seed of the texel jitter")->capture_default_str();
  app->add_option("-o,--output", args->output, "the .pnb pack to write ('-': stdout)")->required();
  app->add_option("--report", args->report, "write a JSON report here ('-': stdout)");
  app->add_flag("--quiet", args->quiet, "no progress line");
  return {app, [args] { return runWavelet(*args); }};
}

}  // namespace penumbra::cli
