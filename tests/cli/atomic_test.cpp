// A bake killed with SIGKILL at a random moment (seeded delays spread over the whole run: import,
// bake, write, fsync, rename) must leave the previous output byte-identical, or — when it got to
// finish — the complete new output; never a prefix, and never a temporary file beside it.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "run_process.h"
#include "test_data.h"

namespace {

using namespace penumbra::test;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Runs penumbra-bake with `args`; kills it with SIGKILL after `killAfter` seconds (< 0: never).
// Returns true when the process had exited on its own (status 0) before the kill.
bool runBake(const std::vector<std::string>& args, double killAfter, double* seconds = nullptr) {
  const auto t0 = Clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(PENUMBRA_BAKE));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    freopen("/dev/null", "w", stderr);
    freopen("/dev/null", "w", stdout);
    execv(PENUMBRA_BAKE, argv.data());
    _exit(127);
  }
  int status = 0;
  bool reaped = false;
  if (killAfter < 0) {
    reaped = waitpid(pid, &status, 0) == pid;
  } else {
    const auto deadline = t0 + std::chrono::duration<double>(killAfter);
    while (!reaped && Clock::now() < deadline) {
      reaped = waitpid(pid, &status, WNOHANG) == pid;
      if (!reaped) std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    if (!reaped) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
    }
  }
  const bool finished = reaped && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (seconds) *seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return finished;
}

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

// `make(out, variant)` gives the arguments of a bake writing `out`; variants 0 and 1 produce
// different bytes. Trials kill variant-1 bakes over a variant-0 output. Outputs are compared
// byte for byte, except JSON "seconds" lines.
// Drops the pretty-printed "seconds" line of penumbra-bake's JSON (timing is not content).
std::string withoutTimings(const std::string& text) {
  std::string out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) eol = text.size() - 1;
    const std::string line = text.substr(pos, eol + 1 - pos);
    if (line.find("\"seconds\":") == std::string::npos) out += line;
    pos = eol + 1;
  }
  return out;
}

void killTrials(const std::string& what,
                const std::function<std::vector<std::string>(const std::string&, int)>& make,
                int trials, std::uint32_t seed) {
  TempDir work, refs;
  const std::string out = work.file("out.bin");
  const std::string ref1 = refs.file("ref1.bin");
  double full = 0;
  ASSERT_TRUE(runBake(make(out, 0), -1)) << what << ": baseline bake failed";
  ASSERT_TRUE(runBake(make(ref1, 1), -1, &full)) << what << ": reference bake failed";
  const std::string before = withoutTimings(readWholeFile(out));
  const std::string after = withoutTimings(readWholeFile(ref1));
  ASSERT_FALSE(before.empty());
  ASSERT_NE(before, after) << what << ": the two variants must differ for the test to bite";
  std::mt19937 rng(seed);
  // Delays cover most of the run (the run time varies with load, so some trials finish).
  std::uniform_real_distribution<double> delay(0.0, 0.9 * full);
  int killed = 0, finished = 0;
  for (int t = 0; t < trials; ++t) {
    const double d = delay(rng);
    const bool done = runBake(make(out, 1), d);
    const std::string now = withoutTimings(readWholeFile(out));
    if (done) {
      ++finished;
      EXPECT_EQ(now, after) << what << " trial " << t << ": finished but not the full new output";
      // Restore the old output for the next trial (through the same atomic path).
      ASSERT_TRUE(runBake(make(out, 0), -1));
    } else {
      ++killed;
      EXPECT_TRUE(now == before || now == after)
          << what << " trial " << t << " killed at " << d << " s: output is neither the old "
          << "nor the new file (" << now.size() << " bytes; old " << before.size() << ", new "
          << after.size() << ")";
    }
    EXPECT_EQ(entries(work.path()), std::vector<std::string>{"out.bin"})
        << what << " trial " << t << " killed at " << d << " s left files behind";
    // Clean up for the next trial so one leftover is not reported again.
    for (const auto& e : entries(work.path()))
      if (e != "out.bin") fs::remove(work.path() / e);
  }
  std::printf("%s: full run %.2f s, %d trials killed, %d finished\n", what.c_str(), full, killed,
              finished);
  EXPECT_GE(killed, 2) << "delays too long: (almost) no trial was killed";
}

// Kills the bake the moment anything but out.bin appears in its directory (polled continuously):
// with a named temporary written in place (the old recipe) this catches every run mid-write and
// left ".out.bin.tmp.<pid>.0" behind 5 times out of 5; with an unnamed O_TMPFILE temporary the
// name exists only between link and rename, so nothing may remain whatever the poll sees.
TEST(AtomicOutput, KilledTheMomentATemporaryAppears) {
  PENUMBRA_REQUIRE_DATA(mesh, "meshes/bun_zipper.ply");
  TempDir work, refs;
  const std::string out = work.file("out.bin");
  auto args = [&](const std::string& o, const char* order) {
    return std::vector<std::string>{"prt",     mesh, "--mode", "unshadowed", "--order", order,
                                    "--quiet", "-o", o};
  };
  ASSERT_TRUE(runBake(args(out, "7"), -1));
  ASSERT_TRUE(runBake(args(refs.file("new"), "8"), -1));
  const std::string before = readWholeFile(out), after = readWholeFile(refs.file("new"));
  int seen = 0;
  for (int trial = 0; trial < 3; ++trial) {
    const pid_t pid = fork();
    if (pid == 0) {
      std::vector<std::string> a = args(out, "8");
      std::vector<char*> argv{const_cast<char*>(PENUMBRA_BAKE)};
      for (auto& x : a) argv.push_back(x.data());
      argv.push_back(nullptr);
      execv(PENUMBRA_BAKE, argv.data());
      _exit(127);
    }
    int status = 0;
    for (;;) {
      if (waitpid(pid, &status, WNOHANG) == pid) break;
      if (entries(work.path()).size() > 1) {
        ++seen;
        kill(pid, SIGKILL);
        waitpid(pid, &status, 0);
        break;
      }
    }
    const std::string now = readWholeFile(out);
    EXPECT_TRUE(now == before || now == after)
        << "trial " << trial << ": " << now.size() << " bytes";
    EXPECT_EQ(entries(work.path()), std::vector<std::string>{"out.bin"}) << "trial " << trial;
    for (const auto& e : entries(work.path()))
      if (e != "out.bin") fs::remove(work.path() / e);
    if (now == after) {  // back to the old output
      ASSERT_TRUE(runBake(args(out, "7"), -1));
    }
  }
  std::printf("temporary seen (and the bake killed) in %d of 3 trials\n", seen);
}

TEST(AtomicOutput, PrtPackKilledDuringTheShadowedBake) {
  PENUMBRA_REQUIRE_DATA(mesh, "meshes/teapot.obj");
  killTrials(
      "teapot shadowed",
      [&](const std::string& out, int v) {
        return std::vector<std::string>{"prt",     mesh,  "--mode", "shadowed",
                                        "--rays",  "512", "--seed", v ? "2" : "1",
                                        "--quiet", "-o",  out};
      },
      6, 12345);
}

TEST(AtomicOutput, PrtPackKilledDuringALargeWrite) {
  // Unshadowed order 8 on the bunny: analytic transfer, a 9 MB pack, so import, writing and
  // fsync take most of the run and kills land inside the write.
  PENUMBRA_REQUIRE_DATA(mesh, "meshes/bun_zipper.ply");
  killTrials(
      "bunny unshadowed order 8",
      [&](const std::string& out, int v) {
        return std::vector<std::string>{"prt",         mesh,      "--mode", "unshadowed", "--order",
                                        v ? "8" : "7", "--quiet", "-o",     out};
      },
      8, 777);
}

TEST(AtomicOutput, IrradianceJsonKilledAnywhere) {
  PENUMBRA_REQUIRE_DATA(map, "envmaps/pedestrian_overpass_1k.hdr");
  killTrials(
      "irradiance json",
      [&](const std::string& out, int v) {
        // --order differs, so the documents differ in more than their timing.
        return std::vector<std::string>{"irradiance", map, "--order", v ? "12" : "3", "-o", out};
      },
      6, 99);
}

}  // namespace
