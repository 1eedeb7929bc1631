// `penumbra-bake scene SCENE -o OUT --slurm`: checks that OUT can be shared, finds the shards that
// are missing or stale (bake/plan scene_shard.h), writes and submits the sbatch job array
// (slurm_script.h), follows its tasks with squeue, names each failed task and its log, and merges
// locally once every shard is done.
#include "cli_common.h"
#include "depfile.h"
#include "scene_distributed.h"
#include "slurm_process.h"
#include "slurm_script.h"
#include "slurm_shared_fs.h"

#include <penumbra/bake/atomic_file.h>
#include <penumbra/bake/scene_shard.h>

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <thread>

namespace penumbra::cli {
namespace {

namespace fs = std::filesystem;

volatile std::sig_atomic_t gStop = 0;
void onStop(int) { gStop = 1; }

// Array task states after which a task runs no more (squeue's %T).
bool finalState(const std::string& s) {
  return s == "COMPLETED" || s == "FAILED" || s == "CANCELLED" || s == "TIMEOUT" ||
         s == "NODE_FAIL" || s == "OUT_OF_MEMORY" || s == "PREEMPTED" || s == "BOOT_FAIL" ||
         s == "DEADLINE" || s == "SPECIAL_EXIT" || s == "REVOKED";
}

// Nodes of the partition (the default one when empty), from sinfo; -1 with `why` when sinfo fails.
int partitionNodes(const std::string& partition, std::string* why) {
  std::vector<std::string> argv = {"sinfo", "-h", "-o", "%P %D"};
  if (!partition.empty()) argv.insert(argv.end(), {"-p", partition});
  const ProgramResult r = runProgram(argv);
  if (r.exitCode != 0) {
    *why = "sinfo: " + (r.err.empty() ? "exit " + std::to_string(r.exitCode) : firstLine(r.err));
    return -1;
  }
  int nodes = 0;
  bool any = false;
  std::istringstream in(r.out);
  std::string name;
  int n = 0;
  while (in >> name >> n) {
    // Without -p, sinfo lists every partition; the default one is marked with '*'.
    if (partition.empty() && name.back() != '*') continue;
    nodes += n;
    any = true;
  }
  if (!any) {
    *why = partition.empty() ? "sinfo shows no default partition"
                             : "sinfo shows no partition named " + partition;
    return -1;
  }
  return nodes;
}

std::string lastLogLine(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "(no log: the task did not start)";
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  if (last.size() > 240) last = last.substr(0, 240) + "...";
  return last.empty() ? "(empty log)" : last;
}

std::string randomToken() {
  std::random_device rd;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%08x%08x", rd(), rd());
  return buf;
}

// One squeue poll: array index → state for every task of `job` still known to the controller.
// `gone` when squeue no longer knows the job (purged after it ended).
std::map<int, std::string> pollJob(const std::string& job, bool* gone, std::string* error) {
  std::map<int, std::string> states;
  const ProgramResult r = runProgram({"squeue", "-h", "-r", "-t", "all", "-j", job, "-o", "%K %T"});
  *gone = false;
  if (r.exitCode != 0) {
    if (r.err.find("Invalid job id") != std::string::npos)
      *gone = true;
    else
      *error = "squeue: " + firstLine(r.err.empty() ? r.out : r.err);
    return states;
  }
  std::istringstream in(r.out);
  std::string index, state;
  while (in >> index >> state) {
    try {
      states[std::stoi(index)] = state;
    } catch (const std::exception&) {
      // a job that is no array (N/A) cannot be ours; ignore the line
    }
  }
  if (states.empty()) *gone = true;
  return states;
}

}  // namespace

int runSlurm(const DistributedArgs& args, const bake::SceneDesc& scene,
             bake::SceneBakeOptions options, const std::string& depfile, bool quiet) {
  const auto start = std::chrono::steady_clock::now();
  auto say = [&](const std::string& line) {
    if (!quiet) std::fprintf(stderr, "penumbra-bake scene: %s\n", line.c_str());
  };
  std::error_code ec;
  options.outDir = fs::absolute(options.outDir).lexically_normal().string();
  while (options.outDir.size() > 1 && options.outDir.back() == '/') options.outDir.pop_back();
  const std::string sceneFile = fs::absolute(scene.file).lexically_normal().string();
  const std::string tool = fs::read_symlink("/proc/self/exe", ec).string();
  if (ec || tool.empty())
    return reportFailure(core::Status::io("cannot find penumbra-bake's path"));
  const int count = args.shards;

  // The shards that still have work: the plan, OUT's manifest and the shard outputs say which.
  core::Expected<std::vector<bake::ShardState>> states =
      bake::sceneShardStates(scene, options, count);
  if (!states) return reportFailure(states.status());
  std::vector<int> tasks;
  for (const bake::ShardState& s : *states)
    if (s.items > 0 && (options.force || !s.done())) tasks.push_back(s.index);

  // OUT must be visible to every node that runs a task: its file system (or, before the first
  // run, that of the directory it will be made in) against the partition's node count.
  fs::path existing = options.outDir;
  while (!fs::exists(existing, ec) && existing.has_parent_path() &&
         existing != existing.parent_path())
    existing = existing.parent_path();
  const FsKind fsKind = fileSystemOf(existing.string());
  std::string why;
  const int nodes = partitionNodes(args.partition, &why);
  if (nodes < 0 && !args.dryRun) return reportFailure(core::Status::io(why));
  const std::string where =
      args.partition.empty() ? "the default partition" : "partition " + args.partition;
  if (nodes > 1 && fsKind.reach == FsReach::kLocal)
    return reportFailure(core::Status::usage(
        "-o " + options.outDir + " is on a local file system (" + fsKind.name + ") but " + where +
        " has " + std::to_string(nodes) +
        " nodes: the tasks would not see it; put OUT on storage every node shares (NFS, Lustre, "
        "GPFS, CephFS, BeeGFS)"));
  if (nodes < 0)
    say(options.outDir + " is on " + fsKind.name + " (" + why + ": node count unknown)");
  else if (fsKind.reach == FsReach::kShared)
    say(options.outDir + " is on " + fsKind.name + ", shared by the nodes of " + where);
  else if (nodes <= 1)
    say(options.outDir + " is on " + fsKind.name + "; " + where +
        " has one node, so it needs no shared storage");
  else
    say("warning: " + options.outDir + " is on " + fsKind.name +
        ", which may not be shared by the " + std::to_string(nodes) + " nodes of " + where +
        "; each task checks that it sees OUT");

  SlurmJobSpec spec;
  spec.jobName = "penumbra-" + scene.name;
  for (char& ch : spec.jobName)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-' && ch != '_' && ch != '.')
      ch = '_';
  spec.tool = tool;
  spec.scene = sceneFile;
  spec.outDir = options.outDir;
  spec.shards = count;
  spec.tasks = tasks.empty() ? std::vector<int>{0} : tasks;
  spec.partition = args.partition;
  spec.timeLimit = args.timeLimit;
  spec.cpusPerTask = args.cpusPerTask;
  spec.force = options.force;
  spec.token = randomToken();
  core::Expected<std::string> script = sbatchScript(spec);
  if (!script) return reportFailure(script.status());
  if (args.dryRun) {
    std::fwrite(script->data(), 1, script->size(), stdout);
    std::fflush(stdout);
    say(tasks.empty() ? std::string("dry run: every shard is done; nothing to submit")
                      : "dry run: would submit shards " + arraySpec(tasks) + " of " +
                            std::to_string(count) + "; nothing submitted");
    return 0;
  }

  const fs::path shardDir = fs::path(options.outDir) / "shards";
  if (!tasks.empty()) {
    fs::create_directories(shardDir / "logs", ec);
    if (!fs::is_directory(options.outDir))
      return reportFailure(
          core::Status::io(options.outDir + ": cannot create the output directory"));
    if (!fs::is_directory(shardDir / "logs"))
      return reportFailure(core::Status::io((shardDir / "logs").string() + ": cannot be created"));
    const std::string tokenFile = (shardDir / ("submit-" + spec.token)).string();
    const std::string scriptFile = (shardDir / (spec.jobName + ".sbatch")).string();
    if (core::Status s = bake::writeFileAtomic(tokenFile, "penumbra-bake --slurm\n"); !s)
      return reportFailure(s);
    if (core::Status s = bake::writeFileAtomic(scriptFile, *script); !s) return reportFailure(s);
    const ProgramResult sub = runProgram({"sbatch", "--parsable", scriptFile});
    if (sub.exitCode != 0) {
      fs::remove(tokenFile, ec);
      return reportFailure(core::Status::io(
          "sbatch " + scriptFile + ": " +
          (sub.err.empty() ? "exit " + std::to_string(sub.exitCode) : firstLine(sub.err))));
    }
    const std::string job = firstLine(sub.out).substr(0, firstLine(sub.out).find(';'));
    say("submitted Slurm job " + job + ": shards " + arraySpec(tasks) + " of " +
        std::to_string(count) + " (" + std::to_string(tasks.size()) + " tasks), logs in " +
        (shardDir / "logs").string());

    // Follow the tasks until each has ended (or the controller forgot the job).
    std::signal(SIGINT, onStop);
    std::signal(SIGTERM, onStop);
    std::map<int, std::string> last;
    std::string lastLine;
    for (;;) {
      bool gone = false;
      std::string error;
      std::map<int, std::string> now = pollJob(job, &gone, &error);
      if (!error.empty()) say("warning: " + error);
      for (const auto& [k, v] : now) last[k] = v;
      bool running = !gone && error.empty();
      if (running) {
        std::map<std::string, int> byState;
        bool allFinal = true;
        for (int t : tasks) {
          const auto it = last.find(t);
          const std::string st = it == last.end() ? "PENDING" : it->second;
          ++byState[st];
          allFinal = allFinal && finalState(st);
        }
        std::string line = "job " + job + ":";
        for (const auto& [st, n] : byState) line += " " + std::to_string(n) + " " + st;
        if (line != lastLine) say(line);
        lastLine = line;
        running = !allFinal;
      }
      if (!running && error.empty()) break;
      for (int i = 0; i < 10 && !gStop; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (gStop) {
        runProgram({"scancel", job});
        fs::remove(tokenFile, ec);
        std::fprintf(stderr, "penumbra-bake: interrupted; cancelled Slurm job %s\n", job.c_str());
        return 130;
      }
    }
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    fs::remove(tokenFile, ec);

    // Which shards did their work: the outputs decide, whatever the scheduler said.
    core::Expected<std::vector<bake::ShardState>> after =
        bake::sceneShardStates(scene, options, count);
    if (!after) return reportFailure(after.status());
    std::size_t failed = 0;
    for (int t : tasks) {
      const bake::ShardState& s = (*after)[std::size_t(t)];
      if (s.done()) continue;
      ++failed;
      const auto it = last.find(t);
      const std::string log = shardLogPath(options.outDir, t);
      std::fprintf(stderr,
                   "penumbra-bake: shard %d/%d failed (Slurm task %s_%d, %s): %zu of %zu items "
                   "not baked; log %s: %s\n",
                   t, count, job.c_str(), t,
                   it == last.end() ? "state unknown" : it->second.c_str(), s.missing.size(),
                   s.items, log.c_str(), lastLogLine(log).c_str());
    }
    if (failed > 0) {
      std::fprintf(stderr,
                   "penumbra-bake: %zu of %zu Slurm tasks failed; the same command again bakes "
                   "only the shards that are missing or stale\n",
                   failed, tasks.size());
      return 2;
    }
  } else {
    say("every shard is done; nothing to submit");
  }

  // Merge here: the driver is the one process that saw every task end.
  core::Expected<bake::SceneBakeOutcome> out = bake::mergeSceneShards(scene, options, count);
  if (!out) return reportFailure(out.status());
  if (!depfile.empty())
    if (core::Status s = writeDepfile(depfile, out->manifestPath, out->inputs); !s)
      return reportFailure(s);
  if (quiet)  // without --quiet the merge's progress lines said them
    for (const std::string& w : out->warnings)
      std::fprintf(stderr, "penumbra-bake scene: warning: %s\n", w.c_str());
  char summary[160];
  std::snprintf(summary, sizeof summary,
                "%zu Slurm tasks merged: %zu units baked, %zu up to date, %.1f s", tasks.size(),
                out->unitsBaked, out->unitsUpToDate, secondsSince(start));
  say(std::string(summary) + " -> " + out->manifestPath);
  return 0;
}

}  // namespace penumbra::cli
