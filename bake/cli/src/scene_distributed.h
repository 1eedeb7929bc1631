// `penumbra-bake scene` across processes and machines (docs/DISTRIBUTED.md): `--shard I/N` bakes
// one shard into OUT/shards/ (bake/plan scene_shard.h), `--slurm` submits every shard as a Slurm
// job array, follows it and merges.
#pragma once

#include <penumbra/bake/scene_bake.h>
#include <penumbra/bake/scene_file.h>

#include <CLI/CLI.hpp>

#include <string>

namespace penumbra::cli {

struct DistributedArgs {
  std::string shard;  // "I/N"
  bool slurm = false;
  int shards = 8;  // --slurm: N (shards without work are not submitted)
  std::string partition, timeLimit;
  int cpusPerTask = 1;
  bool dryRun = false;
  bool requested() const { return !shard.empty() || slurm; }
};

// Registers --shard, --slurm, --shards, --partition, --time, --cpus-per-task and --dry-run on the
// scene subcommand (the Slurm options need --slurm; --shard excludes --slurm and --depfile).
void addDistributedOptions(CLI::App* scene, DistributedArgs* args, CLI::Option* depfile);

// Runs the shard or the Slurm driver instead of a one-process bake; returns the exit code.
int runDistributed(const DistributedArgs& args, const bake::SceneDesc& scene,
                   const bake::SceneBakeOptions& options, const std::string& depfile, bool quiet);

// The Slurm driver (slurm_driver.cpp).
int runSlurm(const DistributedArgs& args, const bake::SceneDesc& scene,
             bake::SceneBakeOptions options, const std::string& depfile, bool quiet);

}  // namespace penumbra::cli
