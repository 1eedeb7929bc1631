// What a shard leaves in OUT/shards/ per item (scene_shard.h): the payload and "<item>.json", and
// the test of whether an item is done. Shared by the shard bake, the state query and the merge.
#pragma once

#include "scene_bake_stages.h"

#include <penumbra/bake/scene_shard.h>

#include <optional>
#include <string>

namespace penumbra::bake::detail {

// OUT/shards
std::string shardDir(const BakeContext& c);

// File names inside shards/: "<item>.json" and the payload ("env.x.pnb", "<unit>.pnb",
// "<unit>.b<k>.rows"). Block ids "<unit>#<k>" become "<unit>.b<k>" (no '#' in file names).
std::string itemStem(const ShardItem& item);
std::string itemPayload(const ShardItem& item);

// The item's identity: the content hash of its environment or unit (what OUT's manifest records)
// and the item's own (for a block, the unit's with the vertex range).
struct ItemKey {
  std::string outputHash, hash;
};
core::Expected<ItemKey> itemKey(BakeContext* c, const ScenePlan& plan, const ShardItem& item);

// The item's JSON when the item is done in shards/ (same hash, payload unchanged); nullopt if not.
std::optional<json> freshShardOutput(const BakeContext& c, const ShardItem& item,
                                     const std::string& hash);

// Whether OUT already holds the item's environment or unit up to date (the previous manifest).
bool doneInOutput(const BakeContext& c, const ScenePlan& plan, const ShardItem& item,
                  const ItemKey& key);

// Writes the item's JSON after its payload: hash, payload and its hash, plus `extra` members.
core::Status writeShardOutput(const BakeContext& c, const ShardItem& item, const std::string& hash,
                              json extra);

// The shared front of every sharded step: import, plan, the previous manifest, the lighting
// settings and the shard plan.
struct ShardSetup {
  ScenePlan plan;
  ShardPlan shards;
};
core::Expected<ShardSetup> setUpShards(BakeContext* c, int count);

// Per shard, the items not done (the first `count` shards of `setup`).
core::Expected<std::vector<ShardState>> shardStates(BakeContext* c, const ShardSetup& setup);

}  // namespace penumbra::bake::detail
