// `penumbra-bake scene --slurm` on a real one-node Slurm cluster: ctest runs this binary inside
// tools/slurm/local_slurm.sh, which starts munged, slurmctld and slurmd on 127.0.0.1 and exports
// SLURM_CONF. A 4-task array gives the bytes of a one-process bake; a task killed mid-bake makes
// the driver fail naming its shard, task and log, and the same command then bakes only that
// shard; --dry-run's script passes `sbatch --test-only` and submits nothing.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_process.h"
#include "shard_scene.h"
#include "test_data.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

namespace penumbra::test {
namespace {

namespace fs = std::filesystem;

void requireCluster() {
  ASSERT_NE(std::getenv("SLURM_CONF"), nullptr)
      << "no Slurm cluster: run through tools/slurm/local_slurm.sh (ctest does)";
}

ProcessResult bake(const std::string& args) {
  return runCommand(shellQuote(PENUMBRA_BAKE) + " " + args);
}

// A program running in the background, its output in files; killed when it goes out of scope.
class Background {
 public:
  Background(const std::string& command, const std::string& errFile) : errFile_(errFile) {
    pid_ = fork();
    if (pid_ == 0) {
      setpgid(0, 0);
      const std::string full = command + " >/dev/null 2>" + shellQuote(errFile) + " </dev/null";
      execl("/bin/sh", "sh", "-c", full.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
  }
  ~Background() {
    if (pid_ > 0) {
      kill(-pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  int wait() {
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  std::string err() const { return readWholeFile(errFile_); }

 private:
  pid_t pid_ = -1;
  std::string errFile_;
};

// The pid and array index of a penumbra-bake process running inside a Slurm task of this
// cluster, or -1.
pid_t findTaskProcess(int* index) {
  const std::string conf = std::string("SLURM_CONF=") + std::getenv("SLURM_CONF");
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    if (readWholeFile(e.path().string() + "/comm") != "penumbra-bake\n") continue;
    const std::string env = readWholeFile(e.path().string() + "/environ");
    if (env.find(conf + '\0') == std::string::npos) continue;
    const std::string key = std::string("SLURM_ARRAY_TASK_ID=");
    const std::size_t at = env.find(key);
    if (at == std::string::npos) continue;
    *index = std::atoi(env.c_str() + at + key.size());
    return pid_t(std::stol(name));
  }
  return -1;
}

TEST(SlurmDriver, FourTaskArrayEqualsTheOneProcessBake) {
  requireCluster();
  PENUMBRA_REQUIRE_DATA(teapot, "meshes/teapot.obj");
  TempDir dir;
  const fs::path scene = writeShardScene(dir.path(), teapot);
  ProcessResult r = bake("scene " + shellQuote(scene.string()) + " -o " +
                         shellQuote(dir.file("one")) + " --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  r = bake("scene " + shellQuote(scene.string()) + " -o " + shellQuote(dir.file("slurm")) +
           " --slurm --shards 4");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("shards 0-3 of 4 (4 tasks)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the default partition has one node, so it needs no shared storage"),
            std::string::npos)
      << r.err;
  expectSameBake(dir.path() / "one", dir.path() / "slurm", "4-task Slurm array");
  for (int t = 0; t < 4; ++t)
    EXPECT_TRUE(
        fs::exists(dir.path() / "slurm/shards/logs" / ("shard-" + std::to_string(t) + ".log")));
  // Unchanged inputs: nothing to submit, the merge finds everything up to date.
  r = bake("scene " + shellQuote(scene.string()) + " -o " + shellQuote(dir.file("slurm")) +
           " --slurm --shards 4");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("every shard is done; nothing to submit"), std::string::npos) << r.err;
}

TEST(SlurmDriver, KilledTaskFailsTheDriverByNameAndTheRerunBakesOnlyThatShard) {
  requireCluster();
  PENUMBRA_REQUIRE_DATA(teapot, "meshes/teapot.obj");
  TempDir dir;
  // A heavier grid (151² vertices, 512 rays: six blocks) so each task traces for a while.
  const fs::path scene = writeShardScene(dir.path(), teapot, 150, 512);
  const std::string command = shellQuote(PENUMBRA_BAKE) + " scene " + shellQuote(scene.string()) +
                              " -o " + shellQuote(dir.file("out")) + " --slurm --shards 4";
  int killed = -1;
  {
    Background driver(command, dir.file("driver1.err"));
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    pid_t victim = -1;
    while (victim < 0 && std::chrono::steady_clock::now() < deadline) {
      victim = findTaskProcess(&killed);
      if (victim < 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ASSERT_GT(victim, 0) << "no task started: " << driver.err();
    ASSERT_EQ(kill(victim, SIGKILL), 0);
    const int rc = driver.wait();
    const std::string err = driver.err();
    EXPECT_EQ(rc, 2) << err;
    const std::string shard = "shard " + std::to_string(killed) + "/4 failed (Slurm task ";
    EXPECT_NE(err.find(shard), std::string::npos) << err;
    EXPECT_NE(err.find("_" + std::to_string(killed) + ", FAILED)"), std::string::npos) << err;
    EXPECT_NE(err.find("log " + dir.file("out") + "/shards/logs/shard-" + std::to_string(killed) +
                       ".log"),
              std::string::npos)
        << err;
    EXPECT_NE(err.find("1 of 4 Slurm tasks failed"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(dir.path() / "out/scene_manifest.json"));
  }
  // The same command: only the killed shard is submitted, then the merge.
  const ProcessResult again = runCommand(command);
  ASSERT_EQ(again.exitCode, 0) << again.err;
  EXPECT_NE(again.err.find("shards " + std::to_string(killed) + " of 4 (1 tasks)"),
            std::string::npos)
      << again.err;
  ProcessResult r = bake("scene " + shellQuote(scene.string()) + " -o " +
                         shellQuote(dir.file("one")) + " --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  expectSameBake(dir.path() / "one", dir.path() / "out", "after the re-run");
}

TEST(SlurmDriver, DryRunScriptPassesSbatchTestOnlyAndSubmitsNothing) {
  requireCluster();
  PENUMBRA_REQUIRE_DATA(teapot, "meshes/teapot.obj");
  TempDir dir;
  const fs::path scene = writeShardScene(dir.path(), teapot);
  const ProcessResult r =
      bake("scene " + shellQuote(scene.string()) + " -o " + shellQuote(dir.file("out")) +
           " --slurm --shards 3 --time 0:10:00 --partition debug --dry-run");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.out.rfind("#!/bin/bash\n", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("#SBATCH --array=0-2\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("#SBATCH --time=0:10:00\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--shard \"${SLURM_ARRAY_TASK_ID}/3\""), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("nothing submitted"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.path() / "out"));
  std::ofstream(dir.file("job.sbatch")) << r.out;
  const ProcessResult test = runCommand("sbatch --test-only " + shellQuote(dir.file("job.sbatch")));
  EXPECT_EQ(test.exitCode, 0) << test.err;
  EXPECT_NE(test.err.find("to start at"), std::string::npos) << test.err;
  const ProcessResult queue = runCommand("squeue -h -o %i");
  EXPECT_EQ(queue.exitCode, 0) << queue.err;
  EXPECT_EQ(queue.out, "") << "a job was submitted";
  // A partition the cluster does not have is refused before anything is written.
  const ProcessResult bad = bake("scene " + shellQuote(scene.string()) + " -o " +
                                 shellQuote(dir.file("out")) + " --slurm --partition nosuch");
  EXPECT_EQ(bad.exitCode, 2) << bad.err;
  EXPECT_NE(bad.err.find("nosuch"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace penumbra::test
