// The shard plan of a scene bake (bake/plan scene_shard.h): fixed vertex blocks whatever N is,
// every item in exactly one shard, whole items within Graham's 4/3 − 1/(3N) bound of the optimum
// found by brute force, blocks filling the shards to a common level in contiguous runs, the ray
// estimates by hand, and the I/N parser.
#include <penumbra/bake/scene_shard.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <random>

namespace penumbra::bake {
namespace {

// One object per unit, each of `vertices` vertices.
struct Synthetic {
  Synthetic() { plan.units.reserve(64); }  // add() hands out references into it
  SceneDesc scene;
  ScenePlan plan;
  std::vector<LoadedObject> loaded;

  PlannedUnit& add(const std::string& name, UnitKind kind, std::size_t vertices) {
    SceneObject o;
    o.name = name;
    scene.objects.push_back(o);
    LoadedObject l;
    MeshObject m;
    m.name = name;
    m.positions.resize(vertices);
    l.parts.push_back(m);
    loaded.push_back(l);
    PlannedUnit u;
    u.id = name + "." + unitKindName(kind);
    u.kind = kind;
    u.targets = {scene.objects.size() - 1};
    u.scene = u.targets;
    plan.units.push_back(u);
    return plan.units.back();
  }
  // Traced shadowed transfer without refinement: the kind that splits into vertex blocks.
  PlannedUnit& addSplit(const std::string& name, std::size_t vertices, int rays) {
    PlannedUnit& u = add(name, UnitKind::kShadowed, vertices);
    u.order = 3;
    u.rays = rays;
    u.refine.enabled = false;
    return u;
  }
};

TEST(ShardPlan, RayEstimatesByHand) {
  Synthetic s;
  PlannedUnit& sh = s.addSplit("a", 1000, 256);
  EXPECT_DOUBLE_EQ(estimatedRays(sh, s.loaded), 1000 * 128.0);
  PlannedUnit& ir = s.add("b", UnitKind::kInterreflected, 1000);
  ir.rays = 64;
  ir.maxBounces = 3;
  ir.refine.enabled = false;
  EXPECT_DOUBLE_EQ(estimatedRays(ir, s.loaded), 1000 * 32.0 * 4);
  ir.refine.enabled = true;
  ir.refine.maxVertices = 2500;  // min(2500, 4·1000) vertices, 3 refinement passes + 3 bounces
  EXPECT_DOUBLE_EQ(estimatedRays(ir, s.loaded), 2500 * 32.0 * 6);
  PlannedUnit& w = s.add("c", UnitKind::kWavelet, 100);
  w.wavelet.cube = 8;
  w.wavelet.raysPerTexel = 4;
  EXPECT_DOUBLE_EQ(estimatedRays(w, s.loaded), 100 * 6.0 * 64 * 0.5 * 4);
  PlannedUnit& an = s.add("d", UnitKind::kShadowed, 50);
  an.analytic = true;
  an.rays = 256;
  EXPECT_DOUBLE_EQ(estimatedRays(an, s.loaded), 50.0);
}

TEST(ShardPlan, BlocksAreFixedAndEveryItemIsInOneShard) {
  Synthetic s;
  s.scene.environments.push_back({});
  s.scene.environments.back().name = "sky";
  s.addSplit("big", 10000, 64);
  s.add("small", UnitKind::kMesh, 10);
  PlannedUnit& refined = s.add("floor", UnitKind::kShadowed, 20000);
  refined.rays = 64;
  refined.refine.enabled = true;  // refined receivers stay whole
  for (int n : {1, 2, 3, 7, 64}) {
    auto p = planShards(s.scene, s.plan, s.loaded, n);
    ASSERT_TRUE(p) << p.status().message();
    std::vector<std::string> ids;
    for (const ShardItem& it : p->items) {
      ids.push_back(it.id);
      EXPECT_GE(it.shard, 0);
      EXPECT_LT(it.shard, n);
    }
    EXPECT_EQ(ids, (std::vector<std::string>{"env.sky", "big.shadowed#0", "big.shadowed#1",
                                             "big.shadowed#2", "small.mesh", "floor.shadowed"}))
        << "N = " << n;
    EXPECT_EQ(p->items[1].begin, 0u);
    EXPECT_EQ(p->items[1].end, kShardBlockVertices);
    EXPECT_EQ(p->items[3].begin, 2 * kShardBlockVertices);
    EXPECT_EQ(p->items[3].end, 10000u);
    double sum = 0, loads = 0;
    for (const ShardItem& it : p->items) sum += it.cost;
    for (double l : p->load) loads += l;
    EXPECT_NEAR(loads, sum, 1e-9 * sum);
  }
  EXPECT_FALSE(planShards(s.scene, s.plan, s.loaded, 0));
}

// The least makespan over every assignment of `costs` to n shards.
double bruteForceMakespan(const std::vector<double>& costs, int n) {
  std::vector<double> load(std::size_t(n), 0.0);
  double best = 1e300;
  std::function<void(std::size_t)> go = [&](std::size_t i) {
    if (i == costs.size()) {
      best = std::min(best, *std::max_element(load.begin(), load.end()));
      return;
    }
    for (int s = 0; s < n; ++s) {
      load[std::size_t(s)] += costs[i];
      if (load[std::size_t(s)] < best) go(i + 1);
      load[std::size_t(s)] -= costs[i];
    }
  };
  go(0);
  return best;
}

TEST(ShardPlan, WholeItemsWithinGrahamsBoundOfTheOptimum) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> vertices(1, 5000), count(3, 9);
  double worst = 0;
  for (int trial = 0; trial < 60; ++trial) {
    for (int n : {2, 3}) {
      Synthetic s;
      std::vector<double> costs;
      const int items = count(rng);
      for (int i = 0; i < items; ++i) {
        const std::size_t v = std::size_t(vertices(rng));
        s.add("o" + std::to_string(i), UnitKind::kMesh, v);  // cost = vertices
        costs.push_back(double(v));
      }
      auto p = planShards(s.scene, s.plan, s.loaded, n);
      ASSERT_TRUE(p);
      const double lpt = *std::max_element(p->load.begin(), p->load.end());
      const double opt = bruteForceMakespan(costs, n);
      const double bound = 4.0 / 3.0 - 1.0 / (3.0 * n);
      EXPECT_LE(lpt, bound * opt * (1 + 1e-12)) << "trial " << trial << ", N = " << n;
      worst = std::max(worst, lpt / opt);
    }
  }
  EXPECT_GE(worst, 1.0);
}

TEST(ShardPlan, BlocksFillTheShardsToOneLevelInContiguousRuns) {
  Synthetic s;
  s.add("a", UnitKind::kMesh, 300000);  // a large whole item: one shard is loaded already
  s.addSplit("hero", 40 * kShardBlockVertices, 16);  // 40 blocks of 4096 · 8 rays
  const double block = double(kShardBlockVertices) * 8;
  for (int n : {2, 3, 5}) {
    auto p = planShards(s.scene, s.plan, s.loaded, n);
    ASSERT_TRUE(p);
    // The blocks' total (40 · block) and the whole item (300,000) over n shards: every shard ends
    // within one block of the common level (the whole item's shard may stay above it).
    const double total = 300000 + 40 * block;
    const double level = std::max(total / n, 300000.0 > total / n ? (total - 300000) / (n - 1) : 0);
    for (int k = 0; k < n; ++k) {
      if (p->load[std::size_t(k)] == 300000) continue;  // the whole item's shard, no blocks
      EXPECT_NEAR(p->load[std::size_t(k)], level, block) << "N = " << n << ", shard " << k;
    }
    // Each shard's blocks are one contiguous run.
    std::vector<int> runs(static_cast<std::size_t>(n), 0);
    int previous = -1;
    for (const ShardItem& it : p->items) {
      if (it.kind != ShardItem::Kind::kBlock) continue;
      if (it.shard != previous) ++runs[std::size_t(it.shard)];
      previous = it.shard;
    }
    for (int k = 0; k < n; ++k) EXPECT_LE(runs[std::size_t(k)], 1) << "N = " << n;
  }
}

TEST(ShardPlan, ParsesShardSpecs) {
  int i = -1, n = -1;
  ASSERT_TRUE(parseShardSpec("0/1", &i, &n));
  EXPECT_EQ(i, 0);
  EXPECT_EQ(n, 1);
  ASSERT_TRUE(parseShardSpec("6/7", &i, &n));
  EXPECT_EQ(i, 6);
  EXPECT_EQ(n, 7);
  for (const char* bad : {"", "1", "/", "1/", "/2", "2/2", "-1/2", "1/-2", "a/2", "1/2/3", " 1/2",
                          "1/200000", "1.0/2"}) {
    const core::Status st = parseShardSpec(bad, &i, &n);
    EXPECT_FALSE(st) << bad;
    if (!st) {
      EXPECT_NE(st.message().find("I/N"), std::string::npos) << st.message();
    }
  }
}

}  // namespace
}  // namespace penumbra::bake
