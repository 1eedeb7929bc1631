// The sbatch script of a sharded scene bake: one Slurm array task per shard, each running
// `penumbra-bake scene SCENE -o OUT --shard ${SLURM_ARRAY_TASK_ID}/N` (docs/DISTRIBUTED.md).
#pragma once

#include <penumbra/core/status.h>

#include <string>
#include <vector>

namespace penumbra::cli {

struct SlurmJobSpec {
  std::string jobName;  // --job-name
  std::string tool;     // absolute path of penumbra-bake, as every node must find it
  std::string scene;    // absolute
  std::string outDir;   // absolute, on storage the nodes share
  int shards = 1;
  std::vector<int> tasks;  // the shard indices to run (ascending)
  std::string partition;   // empty: the cluster's default
  std::string timeLimit;   // empty: the partition's default
  int cpusPerTask = 1;     // --cpus-per-task, and each task's --threads
  bool force = false;
  std::string token;  // the task fails unless OUT/shards/submit-<token> is visible on its node
};

// Slurm's array syntax for ascending indices: "0-3", "1,4-6".
std::string arraySpec(const std::vector<int>& tasks);

// Log of shard `index`: OUT/shards/logs/shard-<index>.log (the script's --output pattern).
std::string shardLogPath(const std::string& outDir, int index);

// The script. Usage error when a path or option holds characters an #SBATCH line cannot carry
// (white space, quotes, backslashes, '$', '%'), or the time limit is not one of Slurm's formats.
core::Expected<std::string> sbatchScript(const SlurmJobSpec& spec);

}  // namespace penumbra::cli
