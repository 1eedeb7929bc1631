// Sharded scene bakes: the work of one scene bake (scene_bake.h) cut into N shards that separate
// processes — Slurm array tasks, or any other scheduler's (docs/DISTRIBUTED.md) — bake into
// OUT/shards/, and the merge that assembles the packs, the manifests and the report in OUT. A
// merged bake is byte-identical to a one-process bake of the same scene for any N (its packs and
// manifests; scene_report.json too, apart from its timings and output_dir).
//
// Items: the bake's work in a fixed order — every environment ("env.<name>"), then every unit in
// plan order. A unit whose stored rows each depend on one vertex alone (ray-traced shadowed
// transfer without receiver refinement) with more than kShardBlockVertices target vertices is cut
// into blocks "<unit>#<k>" of kShardBlockVertices vertices of its target parts taken in order.
// Block size is fixed, never derived from N, so outputs baked under one N serve any other. Other
// units (refined receivers, interreflection, wavelet heroes) stay whole: their rows are coupled
// (refinement changes the mesh from the transfer, bounces gather every vertex, wavelet
// quantization spans 256-row blocks with one scale per light).
//
// Cost of an item = estimatedRays(): the rays its bake casts, from the plan's settings and vertex
// counts (a traced vertex casts about half its rays: those above its horizon).
// Assignment: whole items longest first, each to the least-loaded shard (ties: lowest index);
// then blocks, in order, fill the shards up to one common level, so a shard gets contiguous runs
// of a unit's blocks. Every process computes the same plan from the same scene and inputs.
//
// OUT/shards/ holds per item its payload (env or unit pack, or a block's rows: float32 little
// endian, order²·3 per vertex) and "<item>.json" (the unit's content hash, the payload's hash,
// what the bake did), the JSON written after the payload. An item is done when its JSON names the
// current content hash and the payload still has its hash, or when OUT already holds the item's
// output up to date (its manifest's content hash). A shard bakes only the items that are not done.
#pragma once

#include <penumbra/bake/scene_bake.h>
#include <penumbra/bake/scene_file.h>
#include <penumbra/bake/scene_plan.h>
#include <penumbra/core/status.h>

#include <cstddef>
#include <string>
#include <vector>

namespace penumbra::bake {

inline constexpr std::size_t kShardBlockVertices = 4096;
// What one environment is counted as: about the rays a core casts in the time the projection of
// a 2k map at order 8 and its radiance cube take (docs/DISTRIBUTED.md).
inline constexpr double kEnvironmentRayCost = 2.0e6;

struct ShardItem {
  enum class Kind { kEnvironment, kUnit, kBlock };
  Kind kind = Kind::kUnit;
  std::string id;     // "env.<name>", "<unit id>" or "<unit id>#<k>"
  std::size_t index;  // kEnvironment: environment index; else plan.units index
  std::size_t block = 0, begin = 0, end = 0;  // kBlock: k and its vertex range
  double cost = 0;                            // estimated rays
  int shard = 0;
};

struct ShardPlan {
  int count = 1;
  std::vector<ShardItem> items;  // the order above
  std::vector<double> load;      // estimated rays per shard
};

// Rays a unit's bake casts, estimated from the plan and the imported vertex counts: traced SH
// V·R/2 per pass (refined receivers: 3 passes over min(max_vertices, 4V) vertices;
// interreflection: one more visibility pass per bounce), wavelet V·6N²·R/2; analytic and mesh-only
// units count their vertices.
double estimatedRays(const PlannedUnit& u, const std::vector<LoadedObject>& loaded);

// Usage error unless 1 <= count <= 100000.
core::Expected<ShardPlan> planShards(const SceneDesc& scene, const ScenePlan& plan,
                                     const std::vector<LoadedObject>& loaded, int count);

// "I/N" with 0 <= I < N (usage error naming the text otherwise).
core::Status parseShardSpec(const std::string& text, int* index, int* count);

struct ShardBakeOutcome {
  std::vector<std::string> baked;    // items this process baked
  std::vector<std::string> already;  // items already done (shard output or OUT up to date)
  double estimatedRays = 0;          // the shard's load
};

// Bakes shard `index` of `count` into options.outDir/shards/ (also writes shards/plan.json: the
// scene file, N and every item's shard). options.force re-bakes done items too.
core::Expected<ShardBakeOutcome> bakeSceneShard(const SceneDesc& scene,
                                                const SceneBakeOptions& options, int index,
                                                int count);

struct ShardState {
  int index = 0;
  std::size_t items = 0;
  std::vector<std::string> missing;  // items not done
  double estimatedRays = 0;
  bool done() const { return missing.empty(); }
};

// Which shards of `count` are done and which items each still lacks (imports and plans the scene
// and hashes its inputs, as a bake does; bakes nothing).
core::Expected<std::vector<ShardState>> sceneShardStates(const SceneDesc& scene,
                                                         const SceneBakeOptions& options,
                                                         int count);

// The scene file and shard count that the last shard recorded in OUT/shards/plan.json.
struct ShardedBake {
  std::string sceneFile;
  int count = 0;
};
core::Expected<ShardedBake> readShardedBake(const std::string& outDir);

// Assembles OUT from OUT/shards/: every environment and unit from its shard output (blocks
// reassembled into the unit's pack) or, when OUT already holds it up to date, kept; then the
// manifests and the report, as bakeScene writes them. Fails before writing anything when an item
// is missing or stale, naming the items and their shards of `count` (0: the count in plan.json).
// Consumed shard outputs are removed afterwards.
core::Expected<SceneBakeOutcome> mergeSceneShards(const SceneDesc& scene,
                                                  const SceneBakeOptions& options, int count = 0);

}  // namespace penumbra::bake
