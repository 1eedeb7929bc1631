// `penumbra-bake merge OUT`: assembles a sharded scene bake (`penumbra-bake scene --shard I/N`)
// into the packs, manifests and report a one-process bake writes (bake/plan scene_shard.h).
#include "cli_common.h"
#include "depfile.h"

#include <penumbra/bake/input_file.h>
#include <penumbra/bake/scene_file.h>
#include <penumbra/bake/scene_shard.h>

#include <chrono>
#include <cstdio>
#include <memory>

namespace penumbra::cli {
namespace {

struct MergeArgs {
  std::string output;
  int threads = 0;
  std::string depfile;
  bool quiet = false;
};

int runMerge(const MergeArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  core::Expected<bake::ShardedBake> sharded = bake::readShardedBake(args.output);
  if (!sharded) return reportFailure(sharded.status());
  if (core::Status s = bake::checkInputFile(sharded->sceneFile); !s) return reportFailure(s);
  core::Expected<bake::SceneDesc> scene = bake::loadScene(sharded->sceneFile);
  if (!scene) return reportFailure(scene.status());
  if (core::Status s = checkOutputs({sharded->sceneFile}, {{"--depfile", args.depfile}}); !s)
    return reportFailure(s);
  bake::SceneBakeOptions options;
  options.outDir = args.output;
  options.threads = args.threads;
  options.toolVersion = "penumbra-bake " PENUMBRA_VERSION;
  options.inputFilesOf = [](const std::string& p) { return inputFilesOf(p); };
  if (!args.quiet)
    options.log = [&](const std::string& line) {
      std::fprintf(stderr, "penumbra-bake merge: %6.1f s  %s\n", secondsSince(start), line.c_str());
    };
  core::Expected<bake::SceneBakeOutcome> out =
      bake::mergeSceneShards(*scene, options, sharded->count);
  if (!out) return reportFailure(out.status());
  if (!args.depfile.empty())
    if (core::Status s = writeDepfile(args.depfile, out->manifestPath, out->inputs); !s)
      return reportFailure(s);
  if (args.quiet)
    for (const std::string& w : out->warnings)
      std::fprintf(stderr, "penumbra-bake merge: warning: %s\n", w.c_str());
  if (!args.quiet)
    std::fprintf(stderr,
                 "penumbra-bake merge: %d shards: %zu units baked, %zu up to date, %.1f s -> %s\n",
                 sharded->count, out->unitsBaked, out->unitsUpToDate, secondsSince(start),
                 out->manifestPath.c_str());
  return 0;
}

}  // namespace

Command registerMerge(CLI::App& root) {
  auto args = std::make_shared<MergeArgs>();
  CLI::App* app = root.add_subcommand(
      "merge", "Assemble a sharded scene bake (scene --shard I/N) in OUT (docs/DISTRIBUTED.md)");
  app->add_option("OUT", args->output, "the output directory the shards baked into")->required();
  app->add_option("--threads", args->threads, "worker threads (0: all cores)")
      ->check(CLI::Range(0, 1024));
  app->add_option("--depfile", args->depfile,
                  "write a Make-style dependency file (target: the manifest) listing every input");
  app->add_flag("--quiet", args->quiet, "no progress lines");
  return {app, [args] { return runMerge(*args); }};
}

}  // namespace penumbra::cli
