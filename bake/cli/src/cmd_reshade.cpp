// `penumbra-bake reshade`: interreflected SH PRT with the named objects' albedos kept editable
// (parameterized re-shading, Séquin & Smyrl 1989; bake/reshade_bake.h). The pack holds the RGB
// transfer at the file's albedos (drawn as any PRT pack) and the expression (format 1.4) that
// scene::Scene::setEditableAlbedo and the editor re-evaluate; --set evaluates edits into the
// stored transfer instead, and the report gives the expression's storage.
#include "cli_common.h"
#include "depfile.h"

#include <penumbra/bake/import.h>
#include <penumbra/bake/pack_writer.h>
#include <penumbra/bake/reshade_bake.h>
#include <penumbra/core/sh.h>

#include <chrono>
#include <memory>
#include <sstream>

namespace penumbra::cli {
namespace {

struct ReshadeArgs {
  std::string mesh;
  std::vector<std::string> editable;
  std::vector<std::string> set;  // NAME=R,G,B
  int maxEditable = 16;
  int order = 3;
  int bounces = 2;
  int rays = 256;
  std::uint64_t seed = 1;
  int threads = 0;
  std::size_t subdivideTo = 0;
  std::size_t maxCoefficients = std::size_t{1} << 28;
  std::string output;
  std::string report;
  bool quiet = false;
};

// "NAME=R,G,B" → (NAME, ρ); usage error otherwise.
core::Status parseSet(const std::string& s, std::string* name, glm::vec3* rho) {
  const std::size_t eq = s.rfind('=');
  if (eq == std::string::npos || eq == 0)
    return core::Status::usage("--set '" + s + "' is not NAME=R,G,B");
  *name = s.substr(0, eq);
  std::istringstream in(s.substr(eq + 1));
  char c1 = 0, c2 = 0;
  if (!(in >> rho->r >> c1 >> rho->g >> c2 >> rho->b) || c1 != ',' || c2 != ',' ||
      !(in >> std::ws).eof())
    return core::Status::usage("--set '" + s + "' is not NAME=R,G,B");
  return core::Status::ok();
}

int runReshade(const ReshadeArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  if (core::Status s =
          checkOutputs(inputFilesOf(args.mesh), {{"-o", args.output}, {"--report", args.report}});
      !s)
    return reportFailure(s);
  auto scene = importForBake(args.mesh, args.subdivideTo, {});
  if (!scene) return reportFailure(scene.status());
  const std::vector<bake::MeshObject>& objects = scene->objects;
  const auto indexOf = [&](const std::string& name) -> long {
    for (std::size_t o = 0; o < objects.size(); ++o)
      if (objects[o].name == name) return long(o);
    return -1;
  };
  bake::ReshadeSettings rs;
  rs.prt.order = args.order;
  rs.prt.bounces = args.bounces;
  rs.prt.rays = args.rays;
  rs.prt.seed = args.seed;
  rs.prt.threads = args.threads;
  rs.maxEditable = args.maxEditable;
  rs.maxCoefficients = args.maxCoefficients;
  for (const std::string& name : args.editable) {
    const long o = indexOf(name);
    if (o < 0)
      return reportFailure(core::Status::usage("--editable '" + name + "': no object of " +
                                               args.mesh + " has that name"));
    rs.editable.push_back(std::uint32_t(o));
  }
  ProgressLine progressLine("penumbra-bake reshade", args.quiet);
  auto result = bake::bakeReshade(
      objects, rs, [&](const char* phase, double f) { progressLine.update(phase, f); });
  if (!result) return reportFailure(result.status());

  runtime::ReshadeEvaluator eval(runtime::viewOf(result->data));
  nlohmann::json edits = nlohmann::json::array();
  for (const std::string& s : args.set) {
    std::string name;
    glm::vec3 rho;
    if (core::Status st = parseSet(s, &name, &rho); !st) return reportFailure(st);
    const long o = indexOf(name);
    const int var = o < 0 ? -1 : eval.variableOf(std::uint32_t(o));
    if (var < 0)
      return reportFailure(core::Status::usage("--set '" + s + "': '" + name +
                                               "' is not one of the --editable objects"));
    if (core::Status st = eval.setAlbedo(std::size_t(var), rho); !st)
      return reportFailure(core::Status::usage("--set '" + s + "': " + st.message()));
    edits.push_back({{"object", name}, {"albedo", {rho.r, rho.g, rho.b}}});
  }
  eval.update();

  bake::PackBuilder pack;
  const std::size_t row = std::size_t(args.order) * std::size_t(args.order) * 3;
  for (std::size_t o = 0; o < objects.size(); ++o) {
    bake::PackObject p = bake::packObjectOf(objects[o]);
    const int var = eval.variableOf(std::uint32_t(o));
    if (var >= 0) p.albedo = eval.albedo(std::size_t(var));
    p.transferOrder = std::uint32_t(args.order);
    p.transferChannels = 3;
    p.albedoInTransfer = !objects[o].albedoPerFragment();
    const auto first =
        eval.transfer().begin() + std::ptrdiff_t(std::size_t(result->data.objectRowBegin[o]) * row);
    p.transfer.assign(first, first + std::ptrdiff_t(objects[o].positions.size() * row));
    if (core::Status s = pack.addObject(std::move(p)); !s) return reportFailure(s);
  }
  // The expression keeps the bake's albedos: an edit is relative to what the rays were traced
  // with only through the polynomial, so the stored transfer may show edits (--set) while the
  // expression still starts from the file's albedos.
  if (core::Status s = pack.setReshade(result->data); !s) return reportFailure(s);
  const bake::ReshadeStorage& st = result->storage;
  nlohmann::json storage = {{"rows", st.rows},
                            {"editable_objects", st.variables},
                            {"monomials", st.monomials},
                            {"signatures", st.signatures},
                            {"terms", st.terms},
                            {"max_terms_per_row", st.maxTermsPerRow},
                            {"terms_per_degree", st.termsPerDegree},
                            {"coefficient_bytes", st.coefficientBytes},
                            {"index_bytes", st.indexBytes},
                            {"unshared_index_bytes", st.unsharedIndexBytes},
                            {"plain_rgb_transfer_bytes", st.plainTransferBytes},
                            {"coefficient_channels", result->channels}};
  nlohmann::json settings = {{"order", args.order},          {"bounces", args.bounces},
                             {"rays_per_vertex", args.rays}, {"seed", args.seed},
                             {"editable", args.editable},    {"max_editable", args.maxEditable}};
  nlohmann::json meta = {{"tool", "penumbra-bake " PENUMBRA_VERSION},
                         {"kind", "sh-prt-reshade"},
                         {"source", sourceJson(args.mesh)},
                         {"settings", settings},
                         {"edits", edits},
                         {"storage", storage}};
  if (core::Status s = pack.setMetadataJson(meta.dump()); !s) return reportFailure(s);
  if (core::Status s = writePack(pack, args.output); !s) return reportFailure(s);
  if (!args.report.empty()) {
    nlohmann::json report = {{"output", args.output},
                             {"source", args.mesh},
                             {"settings", settings},
                             {"edits", edits},
                             {"storage", storage},
                             {"rays_cast", result->prtStats.raysCast},
                             {"seconds",
                              {{"visibility", result->prtStats.secondsVisibility},
                               {"gather", result->secondsGather},
                               {"total", secondsSince(start)}}}};
    if (core::Status s = writeJson(report, args.report); !s) return reportFailure(s);
  }
  warnDroppedFaces(*scene);
  return 0;
}

}  // namespace

Command registerReshade(CLI::App& root) {
  auto args = std::make_shared<ReshadeArgs>();
  CLI::App* app = root.add_subcommand(
      "reshade", "Bake interreflected SH PRT with editable albedos (parameterized re-shading)");
  app->add_option("MESH", args->mesh, "glTF/GLB (Draco too), PLY, OBJ, OFF or STL")->required();
  app->add_option("--editable", args->editable,
                  "objects whose uniform albedo stays editable (names, comma-separated)")
      ->delimiter(',')
      ->required();
  app->add_option("--max-editable", args->maxEditable, "bound on the editable objects, 0..255")
      ->check(CLI::Range(0, 255))
      ->capture_default_str();
  app->add_option("--set", args->set, "evaluate an edit into the stored transfer: NAME=R,G,B");
  app->add_option("--order", args->order, "SH bands, 2..8")
      ->check(CLI::Range(2, 8))
      ->capture_default_str();
  app->add_option("--bounces", args->bounces, "interreflection bounces, 1..7")
      ->check(CLI::Range(1, 7))
      ->capture_default_str();
  app->add_option("--rays", args->rays, "directions per vertex over the sphere")
      ->check(CLI::Range(1, 1 << 20))
      ->capture_default_str();
  app->add_option("--seed", args->seed, "seed of the direction sets")->capture_default_str();
  app->add_option("--threads", args->threads, "worker threads (0: all cores)")
      ->check(CLI::Range(0, 1024));
  app->add_option("--subdivide-to", args->subdivideTo,
                  "subdivide each object until it has at least V vertices");
  app->add_option("--max-coefficients", args->maxCoefficients,
                  "bound on the expression's coefficient floats")
      ->capture_default_str();
  app->add_option("-o,--output", args->output, "the .pnb pack to write ('-': stdout)")->required();
  app->add_option("--report", args->report, "write a JSON report here ('-': stdout)");
  app->add_flag("--quiet", args->quiet, "no progress line");
  return {app, [args] { return runReshade(*args); }};
}

}  // namespace penumbra::cli
