// Sharded scene bakes (bake/plan scene_shard.h) end to end: `penumbra-bake scene --shard I/N` for
// every I, then `penumbra-bake merge`, gives the bytes of a one-process bake for N = 1, 2, 4 and 7
// (every pack, both manifests; the report apart from its timings); a missing shard makes the
// merge fail naming it, and a shard whose outputs are done bakes nothing again.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_process.h"
#include "shard_scene.h"
#include "test_data.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <set>

namespace penumbra::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const char* kCube = "/usr/share/assimp/models/OFF/Cube.off";
const char* kStudio = "/usr/share/blender/datafiles/studiolights/world/studio.exr";

ProcessResult bake(const std::string& args) {
  return runCommand(shellQuote(PENUMBRA_BAKE) + " " + args);
}

TEST(ShardedSceneBake, MergedBakeIsByteIdenticalToOneProcessForAnyShardCount) {
  PENUMBRA_REQUIRE_DATA(teapot, "meshes/teapot.obj");
  TempDir dir;
  const fs::path scene = writeShardScene(dir.path(), teapot);
  const fs::path one = dir.path() / "one";
  ProcessResult r =
      bake("scene " + shellQuote(scene.string()) + " -o " + shellQuote(one.string()) + " --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  // The scene holds every kind of unit the plan can make.
  const json report = json::parse(readWholeFile((one / "scene_report.json").string()));
  std::set<std::string> kinds;
  bool refined = false, analytic = false, instance = false;
  for (const json& u : report["units"]) {
    kinds.insert(u["kind"].get<std::string>());
    refined = refined || u.contains("refinement");
  }
  for (const json& o : report["objects"])
    for (const json& c : o["computed"]) {
      analytic = analytic || c.value("reason", "") == "convex and isolated";
      instance = instance || c.contains("instance_of");
    }
  EXPECT_EQ(kinds, (std::set<std::string>{"mesh", "shadowed", "interreflected", "wavelet"}));
  EXPECT_TRUE(refined && analytic && instance);

  for (int n : {1, 2, 4, 7}) {
    const fs::path out = dir.path() / ("n" + std::to_string(n));
    for (int i = 0; i < n; ++i) {
      r = bake("scene " + shellQuote(scene.string()) + " -o " + shellQuote(out.string()) +
               " --quiet --shard " + std::to_string(i) + "/" + std::to_string(n));
      ASSERT_EQ(r.exitCode, 0) << "shard " << i << "/" << n << ": " << r.err;
    }
    // The grid's unit was baked in vertex blocks, spread over the shards.
    const json plan = json::parse(readWholeFile((out / "shards/plan.json").string()));
    std::set<int> gridShards;
    std::size_t blocks = 0;
    for (const json& it : plan["items"])
      if (it["kind"] == "block") {
        ++blocks;
        gridShards.insert(it["shard"].get<int>());
      }
    EXPECT_EQ(blocks, 3u);  // 101² = 10,201 vertices in blocks of 4,096
    if (n >= 4) {
      EXPECT_GE(gridShards.size(), 2u) << "N = " << n;
    }
    r = bake("merge " + shellQuote(out.string()) + " --quiet");
    ASSERT_EQ(r.exitCode, 0) << "merge N = " << n << ": " << r.err;
    expectSameBake(one, out, "N = " + std::to_string(n));
    // The merge consumed the shard outputs; only the plan stays.
    std::size_t left = 0;
    for (const auto& e : fs::directory_iterator(out / "shards"))
      left += e.path().filename() != "plan.json";
    EXPECT_EQ(left, 0u) << "N = " << n;
  }
}

TEST(ShardedSceneBake, MissingShardFailsTheMergeNamingItAndDoneShardsAreNotRebaked) {
  PENUMBRA_REQUIRE_DATA(teapot, "meshes/teapot.obj");
  TempDir dir;
  const fs::path scene = writeShardScene(dir.path(), teapot);
  const fs::path out = dir.path() / "out";
  const std::string base =
      "scene " + shellQuote(scene.string()) + " -o " + shellQuote(out.string());
  for (int i : {0, 2})
    ASSERT_EQ(bake(base + " --quiet --shard " + std::to_string(i) + "/3").exitCode, 0);
  ProcessResult r = bake("merge " + shellQuote(out.string()));
  EXPECT_EQ(r.exitCode, 3) << r.err;
  EXPECT_NE(r.err.find("(shard 1/3)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bake shards 1 of 3 again"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "scene_manifest.json"));  // nothing written before the check

  // Shard 0 again: every item is done, nothing is baked; then shard 1 and the merge succeed.
  r = bake(base + " --shard 0/3");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find(": 0 items baked"), std::string::npos) << r.err;
  ASSERT_EQ(bake(base + " --quiet --shard 1/3").exitCode, 0);
  r = bake("merge " + shellQuote(out.string()) + " --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  // A second sharded bake of the unchanged scene finds everything up to date in OUT.
  r = bake(base + " --shard 1/3");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find(": 0 items baked"), std::string::npos) << r.err;
}

TEST(ShardedSceneBake, ShardSpecAndOptionsAreChecked) {
  TempDir dir;
  const std::string scene = dir.file("scene.json");
  std::ofstream(scene) << json({{"version", 1},
                                {"environments", {{{"name", "studio"}, {"map", kStudio}}}},
                                {"objects", {{{"name", "a"}, {"mesh", kCube}}}}})
                              .dump();
  const std::string base = "scene " + shellQuote(scene) + " -o " + shellQuote(dir.file("o"));
  for (const char* bad : {"3/3", "-1/2", "1", "1/0", "a/b", "1/2x"}) {
    const ProcessResult r = bake(base + " --shard " + bad);
    EXPECT_EQ(r.exitCode, 1) << bad;
    EXPECT_NE(r.err.find("--shard"), std::string::npos) << bad << ": " << r.err;
  }
  EXPECT_EQ(bake(base + " --shard 0/2 --slurm").exitCode, 1);
  EXPECT_EQ(bake(base + " --dry-run").exitCode, 1);  // needs --slurm
  EXPECT_EQ(bake(base + " --shards 4").exitCode, 1);
  const ProcessResult m = bake("merge " + shellQuote(dir.file("nothing")));
  EXPECT_EQ(m.exitCode, 2);
  EXPECT_NE(m.err.find("no shard of a sharded bake ran"), std::string::npos) << m.err;
}

TEST(ShardedSceneBake, SlurmDryRunPrintsTheArrayScriptAndRefusesWhatSbatchCannotCarry) {
  // --dry-run needs no cluster (without one, the node count is said to be unknown).
  PENUMBRA_REQUIRE_DATA(teapot, "meshes/teapot.obj");
  TempDir dir;
  const fs::path scene = writeShardScene(dir.path(), teapot);
  const std::string base = "scene " + shellQuote(scene.string()) + " -o ";
  ProcessResult r = bake(base + shellQuote(dir.file("out")) +
                         " --slurm --shards 5 --time 1-12:00 --cpus-per-task 2 --dry-run");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  for (const char* line :
       {"#SBATCH --array=0-4\n", "#SBATCH --cpus-per-task=2\n", "#SBATCH --time=1-12:00\n",
        "--shard \"${SLURM_ARRAY_TASK_ID}/5\" --threads \"${SLURM_CPUS_PER_TASK:-2}\""})
    EXPECT_NE(r.out.find(line), std::string::npos) << line << " not in\n" << r.out;
  EXPECT_NE(r.out.find("#SBATCH --output=" + dir.file("out") + "/shards/logs/shard-%a.log"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find(" scene '" + scene.string() + "' -o \"$out\""), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir.path() / "out"));
  for (const char* bad : {"1:xx", "-5", "1::2", "2-", "1:2:3:4"}) {
    r = bake(base + shellQuote(dir.file("out")) + " --slurm --dry-run --time=" + bad);
    EXPECT_EQ(r.exitCode, 1) << bad;
    EXPECT_NE(r.err.find("--time"), std::string::npos) << bad << ": " << r.err;
  }
  r = bake(base + shellQuote(dir.file("with space")) + " --slurm --dry-run");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("an #SBATCH line cannot carry white space"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace penumbra::test
