// `penumbra-bake prt`: per-vertex SH precomputed radiance transfer (Sloan, Kautz & Snyder 2002)
// of every object of a mesh file, written as a .pnb pack, with a report of what was done and
// what was skipped.
#include "cli_common.h"
#include "depfile.h"

#include <penumbra/bake/import.h>
#include <penumbra/bake/pack_writer.h>
#include <penumbra/bake/prt_bake.h>
#include <penumbra/core/sh.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <sstream>

namespace penumbra::cli {
namespace {

struct PrtArgs {
  std::string mesh;
  int order = 3;
  std::string mode = "shadowed";
  int bounces = 1;
  int rays = 256;
  std::vector<double> albedo;
  std::size_t subdivideTo = 0;
  int threads = 0;
  std::uint64_t seed = 1;
  bool rgb = false;
  bool half = false;
  std::string output;
  std::string report;
  std::string depfile;
  bool quiet = false;
};

nlohmann::json prepJson(const bake::MeshPrepStats& s) {
  return {{"input_vertices", s.inputVertices},
          {"input_triangles", s.inputTriangles},
          {"welded_vertices", s.weldedVertices},
          {"unreferenced_vertices_dropped", s.unreferencedVertices},
          {"degenerate_triangles_dropped", s.degenerateTriangles},
          {"generated_normals", s.generatedNormals},
          {"subdivision_steps", s.subdivisionSteps}};
}

int runPrt(const PrtArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  bake::PrtSettings settings;
  if (!bake::parsePrtMode(args.mode, &settings.mode))
    return reportFailure(core::Status::usage("unknown --mode '" + args.mode + "'"));
  // Before the bake: an output that replaces an input, clashes with another or cannot be written.
  if (core::Status s = checkOutputs(
          inputFilesOf(args.mesh),
          {{"-o", args.output}, {"--report", args.report}, {"--depfile", args.depfile}});
      !s)
    return reportFailure(s);
  settings.order = args.order;
  settings.bounces = args.bounces;
  settings.rays = args.rays;
  settings.seed = args.seed;
  settings.threads = args.threads;
  settings.rgb = args.rgb;

  core::Expected<bake::ImportedScene> scene =
      importForBake(args.mesh, args.subdivideTo, args.albedo);
  if (!scene) return reportFailure(scene.status());
  const double importSeconds = secondsSince(start);

  ProgressLine progressLine("penumbra-bake prt", args.quiet);
  auto progress = [&](const char* phase, double fraction) { progressLine.update(phase, fraction); };
  bake::PrtStats stats;
  core::Expected<bake::PrtResult> result =
      bake::bakePrt(scene->objects, settings, &stats, progress);
  if (!result) return reportFailure(result.status());

  bake::PackBuilder pack;
  nlohmann::json objects = nlohmann::json::array();
  for (std::size_t i = 0; i < scene->objects.size(); ++i) {
    const bake::MeshObject& m = scene->objects[i];
    bake::PackObject o = bake::packObjectOf(m);
    o.transferOrder = std::uint32_t(result->order);
    o.transferChannels = std::uint32_t(result->channels);
    o.transferStorage =
        args.half ? bake::TransferStorage::kFloat16 : bake::TransferStorage::kFloat32;
    o.albedoInTransfer = result->objects[i].albedoInTransfer;
    o.transfer = std::move(result->objects[i].transfer);
    objects.push_back({{"name", m.name},
                       {"vertices", m.vertexCount()},
                       {"triangles", m.triangleCount()},
                       {"albedo", {m.albedo.x, m.albedo.y, m.albedo.z}},
                       {"skipped_vertices", result->objects[i].skippedVertices.size()},
                       {"preparation", prepJson(scene->prep[i])}});
    if (core::Status s = pack.addObject(std::move(o)); !s) return reportFailure(s);
  }

  nlohmann::json skipped = nlohmann::json::array();
  if (settings.mode == bake::PrtMode::kUnshadowed)
    skipped.push_back("visibility rays: unshadowed transfer is analytic (A_l Y_lm(n) rho/pi)");
  if (settings.mode != bake::PrtMode::kInterreflected)
    skipped.push_back("interreflection: mode " + args.mode + " gathers no bounces");
  if (stats.skippedVertices)
    skipped.push_back(std::to_string(stats.skippedVertices) +
                      " vertices with a zero or non-finite normal (transfer left zero)");
  if (scene->skippedPrimitives)
    skipped.push_back(std::to_string(scene->skippedPrimitives) +
                      " point/line primitives (not triangles)");
  if (scene->droppedFaces)
    skipped.push_back(std::to_string(scene->droppedFaces) +
                      " faces dropped by the reader (a vertex index out of range, or fewer than 3 "
                      "vertices)");

  nlohmann::json settingsJson = {
      {"order", settings.order},
      {"coefficients", core::shCount(settings.order)},
      {"mode", bake::prtModeName(settings.mode)},
      {"bounces", settings.mode == bake::PrtMode::kInterreflected ? settings.bounces : 0},
      {"rays_per_vertex", settings.rays},
      {"seed", settings.seed},
      {"channels", result->channels},
      {"storage", args.half ? "float16" : "float32"},
      {"subdivide_to", args.subdivideTo}};
  nlohmann::json meta = {
      {"tool", "penumbra-bake " PENUMBRA_VERSION},
      {"kind", "sh-prt"},
      {"source", sourceJson(args.mesh)},
      {"settings", settingsJson},
      {"convention",
       {{"basis", "real orthonormal SH, index l(l+1)+m, Condon-Shortley phase"},
        {"frame", "world directions, glTF frame (right-handed, +Y up)"},
        {"quantity",
         "transfer T: exit radiance B = sum_i L_i T_i, L_i radiance SH; T includes "
         "albedo/pi, the clamped cosine and visibility (textured objects, albedo_in_transfer "
         "false: baked for albedo 1, the runtime multiplies albedo x texture per fragment)"}}},
      {"objects", objects}};
  // Timings live in the report, not the pack, so identical inputs give identical packs.
  if (core::Status s = pack.setMetadataJson(meta.dump()); !s) return reportFailure(s);
  if (core::Status s = writePack(pack, args.output); !s) return reportFailure(s);

  if (!args.report.empty()) {
    const double total = secondsSince(start);
    nlohmann::json report = {
        {"output", args.output},
        {"source", args.mesh},
        {"settings", settingsJson},
        {"objects", objects},
        {"vertices", stats.vertices},
        {"rays_cast", stats.raysCast},
        {"rays_occluded", stats.raysOccluded},
        {"dropped_faces", scene->droppedFaces},
        {"rays_per_second",
         stats.secondsVisibility > 0 ? stats.raysCast / stats.secondsVisibility : 0},
        {"seconds",
         {{"import", importSeconds},
          {"setup", stats.secondsSetup},
          {"visibility", stats.secondsVisibility},
          {"bounces", stats.secondsPerBounce},
          {"total", total}}},
        {"skipped", skipped}};
    if (core::Status s = writeJson(report, args.report); !s) return reportFailure(s);
  }
  if (!args.depfile.empty())
    if (core::Status s = writeDepfile(args.depfile, args.output, args.mesh); !s)
      return reportFailure(s);
  warnDroppedFaces(*scene);
  return 0;
}

}  // namespace

Command registerPrt(CLI::App& root) {
  auto args = std::make_shared<PrtArgs>();
  CLI::App* app = root.add_subcommand("prt", "Bake per-vertex SH PRT transfer into a .pnb pack");
  app->add_option("MESH", args->mesh, "glTF/GLB (Draco too), PLY, OBJ, OFF or STL")->required();
  app->add_option("--order", args->order, "SH bands, 2..8 (order² coefficients)")
      ->check(CLI::Range(2, 8))
      ->capture_default_str();
  app->add_option("--mode", args->mode, "unshadowed|shadowed|interreflected")
      ->capture_default_str();
  app->add_option("--bounces", args->bounces, "interreflection bounces K")
      ->check(CLI::Range(0, 64))
      ->capture_default_str();
  app->add_option("--rays", args->rays, "directions per vertex over the sphere")
      ->check(CLI::Range(1, 1 << 20))
      ->capture_default_str();
  app->add_option("--albedo", args->albedo, "override every object's albedo: R,G,B in [0, 1]")
      ->delimiter(',');
  app->add_option("--subdivide-to", args->subdivideTo,
                  "subdivide each object until it has at least V vertices");
  app->add_option("--threads", args->threads, "worker threads (0: all cores)")
      ->check(CLI::Range(0, 1024));
  app->add_option("--seed", args->seed, "seed of the direction sets")->capture_default_str();
  app->add_flag("--rgb", args->rgb, "three transfer channels even for grey albedos");
  app->add_flag("--half", args->half, "store the transfer as float16");
  app->add_option("-o,--output", args->output, "the .pnb pack to write ('-': stdout)")->required();
  app->add_option("--report", args->report, "write a JSON report here ('-': stdout)");
  app->add_option("--depfile", args->depfile,
                  "write a Make-style dependency file here ('-': stdout)");
  app->add_flag("--quiet", args->quiet, "no progress line");
  return {app, [args] { return runPrt(*args); }};
}

}  // namespace penumbra::cli
