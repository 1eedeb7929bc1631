// `penumbra-bake scene --shard I/N` and the options of the Slurm driver (scene_distributed.h).
#include "scene_distributed.h"

#include "cli_common.h"

#include <penumbra/bake/scene_shard.h>

#include <cstdio>

namespace penumbra::cli {
namespace {

int runShard(const DistributedArgs& args, const bake::SceneDesc& scene,
             const bake::SceneBakeOptions& options, bool quiet) {
  const auto start = std::chrono::steady_clock::now();
  int index = 0, count = 0;
  if (core::Status s = bake::parseShardSpec(args.shard, &index, &count); !s)
    return reportFailure(s);
  core::Expected<bake::ShardBakeOutcome> out = bake::bakeSceneShard(scene, options, index, count);
  if (!out) return reportFailure(out.status());
  if (!quiet)
    std::fprintf(stderr,
                 "penumbra-bake scene: shard %d/%d: %zu items baked, %zu already done "
                 "(%.3g rays estimated), %.1f s -> %s/shards\n",
                 index, count, out->baked.size(), out->already.size(), out->estimatedRays,
                 secondsSince(start), options.outDir.c_str());
  return 0;
}

}  // namespace

void addDistributedOptions(CLI::App* app, DistributedArgs* args, CLI::Option* depfile) {
  CLI::Option* shard =
      app->add_option("--shard", args->shard,
                      "bake only shard I of N (0 <= I < N) into OUT/shards/; `penumbra-bake merge "
                      "OUT` assembles the shards (docs/DISTRIBUTED.md)")
          ->type_name("I/N");
  CLI::Option* slurm = app->add_flag(
      "--slurm", args->slurm,
      "bake as a Slurm job array: write the sbatch script into OUT/shards/, submit it, follow the "
      "tasks and merge; a re-run bakes only the shards that are missing or stale");
  shard->excludes(slurm);
  if (depfile) shard->excludes(depfile);
  app->add_option("--shards", args->shards, "--slurm: number of shards N (default 8)")
      ->check(CLI::Range(1, 100000))
      ->needs(slurm);
  app->add_option("--partition", args->partition, "--slurm: the Slurm partition")->needs(slurm);
  app->add_option("--time", args->timeLimit,
                  "--slurm: each task's time limit (Slurm's formats: MINUTES, HH:MM:SS, D-HH:MM)")
      ->type_name("LIMIT")
      ->needs(slurm);
  app->add_option("--cpus-per-task", args->cpusPerTask,
                  "--slurm: CPUs (and bake threads) per task (default 1)")
      ->check(CLI::Range(1, 1024))
      ->needs(slurm);
  app->add_flag("--dry-run", args->dryRun, "--slurm: print the sbatch script, submit nothing")
      ->needs(slurm);
}

int runDistributed(const DistributedArgs& args, const bake::SceneDesc& scene,
                   const bake::SceneBakeOptions& options, const std::string& depfile, bool quiet) {
  if (!args.shard.empty()) return runShard(args, scene, options, quiet);
  return runSlurm(args, scene, options, depfile, quiet);
}

}  // namespace penumbra::cli
