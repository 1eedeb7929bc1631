// Shard outputs in OUT/shards/ (scene_shard_outputs.h): file names, content keys, the done test.
#include "scene_shard_outputs.h"

#include <penumbra/bake/atomic_file.h>
#include <penumbra/bake/content_hash.h>

#include <filesystem>
#include <fstream>

namespace penumbra::bake::detail {

std::string shardDir(const BakeContext& c) { return c.path("shards"); }

std::string itemStem(const ShardItem& item) {
  if (item.kind != ShardItem::Kind::kBlock) return item.id;
  const std::string unit = item.id.substr(0, item.id.rfind('#'));
  return unit + ".b" + std::to_string(item.block);
}

std::string itemPayload(const ShardItem& item) {
  return itemStem(item) + (item.kind == ShardItem::Kind::kBlock ? ".rows" : ".pnb");
}

core::Expected<ItemKey> itemKey(BakeContext* c, const ScenePlan& plan, const ShardItem& item) {
  ItemKey k;
  if (item.kind == ShardItem::Kind::kEnvironment) {
    core::Expected<UnitRecord> r = environmentRecord(c, c->scene.environments[item.index]);
    if (!r) return r.status();
    k.outputHash = k.hash = r->hash;
    return k;
  }
  core::Expected<UnitKey> u = unitKey(c, plan.units[item.index]);
  if (!u) return u.status();
  k.outputHash = k.hash = u->hash;
  if (item.kind == ShardItem::Kind::kBlock)
    k.hash += ":" + std::to_string(item.begin) + "-" + std::to_string(item.end);
  return k;
}

std::optional<json> freshShardOutput(const BakeContext& c, const ShardItem& item,
                                     const std::string& hash) {
  const std::filesystem::path dir(shardDir(c));
  std::ifstream in(dir / (itemStem(item) + ".json"), std::ios::binary);
  if (!in) return std::nullopt;
  json j = json::parse(in, nullptr, false);
  if (!j.is_object() || j.value("item", "") != item.id || j.value("hash", "") != hash)
    return std::nullopt;
  core::Expected<std::uint64_t> h = hashFile((dir / itemPayload(item)).string());
  if (!h || hashHex(*h) != j.value("payload_hash", "")) return std::nullopt;
  return j;
}

bool doneInOutput(const BakeContext& c, const ScenePlan& plan, const ShardItem& item,
                  const ItemKey& key) {
  if (item.kind == ShardItem::Kind::kEnvironment) {
    const std::string id = "env." + c.scene.environments[item.index].name;
    return c.upToDate(id, key.outputHash, id + ".pnb");
  }
  const PlannedUnit& u = plan.units[item.index];
  return c.upToDate(u.id, key.outputHash, u.id + ".pnb");
}

core::Status writeShardOutput(const BakeContext& c, const ShardItem& item, const std::string& hash,
                              json extra) {
  const std::filesystem::path dir(shardDir(c));
  core::Expected<std::uint64_t> h = hashFile((dir / itemPayload(item)).string());
  if (!h) return h.status();
  json j = {{"item", item.id},
            {"hash", hash},
            {"payload", itemPayload(item)},
            {"payload_hash", hashHex(*h)}};
  for (auto& [k, v] : extra.items()) j[k] = v;
  return writeFileAtomic((dir / (itemStem(item) + ".json")).string(), j.dump(2) + "\n");
}

core::Expected<ShardSetup> setUpShards(BakeContext* c, int count) {
  if (core::Status s = importObjects(c); !s) return s;
  ShardSetup setup;
  setup.plan = planScene(c->scene, c->loaded);
  readPrevious(c);
  setLightingSettings(c, setup.plan);
  core::Expected<ShardPlan> sp = planShards(c->scene, setup.plan, c->loaded, count);
  if (!sp) return sp.status();
  setup.shards = std::move(*sp);
  return setup;
}

core::Expected<std::vector<ShardState>> shardStates(BakeContext* c, const ShardSetup& setup) {
  std::vector<ShardState> states(std::size_t(setup.shards.count));
  for (int s = 0; s < setup.shards.count; ++s) {
    states[std::size_t(s)].index = s;
    states[std::size_t(s)].estimatedRays = setup.shards.load[std::size_t(s)];
  }
  for (const ShardItem& item : setup.shards.items) {
    ShardState& st = states[std::size_t(item.shard)];
    ++st.items;
    core::Expected<ItemKey> key = itemKey(c, setup.plan, item);
    if (!key) return key.status();
    if (!freshShardOutput(*c, item, key->hash) && !doneInOutput(*c, setup.plan, item, *key))
      st.missing.push_back(item.id);
  }
  return states;
}

}  // namespace penumbra::bake::detail
