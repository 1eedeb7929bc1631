// `penumbra-bake scene`: bake exactly the effects a scene file declares (docs/SCENE.md) into an
// output directory of packs, per-map SH, a manifest and a report; unchanged units are not re-baked.
// With --shard or --slurm the work is split across processes (scene_distributed.h).
#include "cli_common.h"
#include "depfile.h"
#include "scene_distributed.h"

#include <penumbra/bake/input_file.h>
#include <penumbra/bake/scene_bake.h>
#include <penumbra/bake/scene_file.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <system_error>
#include <vector>

namespace penumbra::cli {
namespace {

struct SceneArgs {
  std::string scene;
  std::string output;
  bool force = false;
  int threads = 0;
  std::string depfile;
  bool quiet = false;
  DistributedArgs distributed;  // --shard, --slurm and its options
};

// What the scene names, before anything is baked: every mesh file (and a .gltf's buffers) and
// every single-file map must be a regular file inside the confinement root (cube-face directories
// and %s patterns are checked face by face by the loader), and the output directory and the
// depfile must be writable and replace no input.
core::Status checkSceneFiles(const SceneArgs& args, const bake::SceneDesc& scene) {
  std::vector<std::string> inputs{args.scene};
  for (const bake::SceneObject& o : scene.objects)
    for (const std::string& f : inputFilesOf(o.mesh)) inputs.push_back(f);
  for (const std::string& f : inputs)
    if (core::Status s = bake::checkInputFile(f); !s) return s;
  for (const bake::SceneEnvironment& e : scene.environments) {
    inputs.push_back(e.path);
    std::error_code ec;
    if (e.path.find("%s") != std::string::npos || std::filesystem::is_directory(e.path, ec))
      continue;
    if (core::Status s = bake::checkInputFile(e.path); !s) return s;
  }
  std::error_code ec;
  if (std::filesystem::exists(args.output, ec) && !std::filesystem::is_directory(args.output, ec))
    return core::Status::io("-o " + args.output + ": exists and is not a directory");
  for (const std::string& in : inputs)
    if (std::filesystem::equivalent(in, args.output, ec))
      return core::Status::usage("-o " + args.output + " names an input (" + in + ")");
  return checkOutputs(inputs, {{"--depfile", args.depfile}});
}

int runScene(const SceneArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  // A FIFO or device as the scene file would block or never end (loadScene opens it as given).
  if (core::Status s = bake::checkInputFile(args.scene); !s) return reportFailure(s);
  core::Expected<bake::SceneDesc> scene = bake::loadScene(args.scene);
  if (!scene) return reportFailure(scene.status());
  if (core::Status s = checkSceneFiles(args, *scene); !s) return reportFailure(s);
  bake::SceneBakeOptions options;
  options.outDir = args.output;
  options.force = args.force;
  options.threads = args.threads;
  options.toolVersion = "penumbra-bake " PENUMBRA_VERSION;
  options.inputFilesOf = [](const std::string& p) { return inputFilesOf(p); };
  if (!args.quiet)
    options.log = [&](const std::string& line) {
      std::fprintf(stderr, "penumbra-bake scene: %6.1f s  %s\n", secondsSince(start), line.c_str());
    };
  if (args.distributed.requested())
    return runDistributed(args.distributed, *scene, options, args.depfile, args.quiet);
  core::Expected<bake::SceneBakeOutcome> out = bake::bakeScene(*scene, options);
  if (!out) return reportFailure(out.status());
  if (!args.depfile.empty())
    if (core::Status s = writeDepfile(args.depfile, out->manifestPath, out->inputs); !s)
      return reportFailure(s);
  // Warnings are said even with --quiet (each also in scene_report.json "warnings").
  if (args.quiet)
    for (const std::string& w : out->warnings)
      std::fprintf(stderr, "penumbra-bake scene: warning: %s\n", w.c_str());
  if (!args.quiet)
    std::fprintf(stderr, "penumbra-bake scene: %zu units baked, %zu up to date, %.1f s -> %s\n",
                 out->unitsBaked, out->unitsUpToDate, secondsSince(start),
                 out->manifestPath.c_str());
  return 0;
}

}  // namespace

Command registerScene(CLI::App& root) {
  auto args = std::make_shared<SceneArgs>();
  CLI::App* app = root.add_subcommand(
      "scene", "Bake exactly what a scene file declares into a directory (docs/SCENE.md)");
  app->add_option("SCENE", args->scene, "scene JSON file")->required();
  app->add_option("-o,--output", args->output, "output directory")->required();
  app->add_flag("--force", args->force, "re-bake every unit even when up to date");
  app->add_option("--threads", args->threads, "worker threads (0: all cores)")
      ->check(CLI::Range(0, 1024));
  CLI::Option* depfile = app->add_option(
      "--depfile", args->depfile,
      "write a Make-style dependency file (target: the manifest) listing every input");
  app->add_flag("--quiet", args->quiet, "no progress lines");
  addDistributedOptions(app, &args->distributed, depfile);
  return {app, [args] { return runScene(*args); }};
}

}  // namespace penumbra::cli
