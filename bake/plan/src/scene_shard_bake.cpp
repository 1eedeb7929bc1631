// One shard of a sharded scene bake (scene_shard.h): the same stage functions as a one-process
// bake (scene_bake_stages.h) on the shard's items, each written into OUT/shards/.
#include "scene_shard_outputs.h"

#include <penumbra/bake/atomic_file.h>
#include <penumbra/bake/content_hash.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace penumbra::bake {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

const char* itemKindName(ShardItem::Kind k) {
  switch (k) {
    case ShardItem::Kind::kEnvironment:
      return "environment";
    case ShardItem::Kind::kUnit:
      return "unit";
    case ShardItem::Kind::kBlock:
      return "block";
  }
  return "?";
}

// shards/plan.json: what `penumbra-bake merge OUT` needs to find the scene, and the assignment for
// people. Every shard writes the same bytes for the same scene and N.
core::Status writePlanJson(const detail::BakeContext& c, const ShardPlan& sp) {
  nlohmann::json items = nlohmann::json::array();
  for (const ShardItem& it : sp.items) {
    nlohmann::json j = {{"id", it.id},
                        {"kind", itemKindName(it.kind)},
                        {"shard", it.shard},
                        {"estimated_rays", it.cost},
                        {"payload", detail::itemPayload(it)}};
    if (it.kind == ShardItem::Kind::kBlock) j["vertices"] = {it.begin, it.end};
    items.push_back(j);
  }
  const nlohmann::json plan = {
      {"format", "penumbra-shard-plan"},
      {"version", 1},
      {"tool", c.options.toolVersion},
      {"scene", std::filesystem::absolute(c.scene.file).lexically_normal().string()},
      {"shards", sp.count},
      {"block_vertices", kShardBlockVertices},
      {"estimated_rays", sp.load},
      {"items", items}};
  return writeFileAtomic(detail::shardDir(c) + "/plan.json", plan.dump(2) + "\n");
}

// Float32 rows as little-endian bytes (the pack stores them so too, docs/PACK_FORMAT.md).
std::string rowBytes(const std::vector<float>& rows) {
  static_assert(sizeof(float) == 4);
  std::string out(rows.size() * 4, '\0');
  for (std::size_t i = 0; i < rows.size(); ++i) {
    std::uint32_t u;
    std::memcpy(&u, &rows[i], 4);
    for (int b = 0; b < 4; ++b) out[4 * i + std::size_t(b)] = char((u >> (8 * b)) & 0xFF);
  }
  return out;
}

core::Status bakeItem(detail::BakeContext* c, const detail::ShardSetup& setup,
                      const ShardItem& item, const detail::ItemKey& key) {
  const std::string payload = detail::shardDir(*c) + "/" + detail::itemPayload(item);
  const auto t0 = Clock::now();
  nlohmann::json extra;
  if (item.kind == ShardItem::Kind::kEnvironment) {
    if (core::Status s = detail::bakeEnvironmentPack(c, c->scene.environments[item.index], payload);
        !s)
      return s;
    extra["seconds"] = since(t0);
  } else {
    const PlannedUnit& u = setup.plan.units[item.index];
    core::Expected<detail::UnitKey> uk = detail::unitKey(c, u);
    if (!uk) return uk.status();
    if (item.kind == ShardItem::Kind::kUnit) {
      detail::UnitRun run;
      if (core::Status s = detail::bakeUnitPack(c, u, *uk, payload, &run); !s) return s;
      run.seconds = since(t0);
      extra["run"] = detail::unitRunJson(run);
    } else {
      std::size_t rays = 0;
      core::Expected<std::vector<float>> rows =
          detail::bakeUnitRows(c, u, item.begin, item.end, &rays);
      if (!rows) return rows.status();
      if (core::Status s = writeFileAtomic(payload, rowBytes(*rows)); !s) return s;
      extra["rays_cast"] = rays;
      extra["vertices"] = {item.begin, item.end};
      extra["seconds"] = since(t0);
    }
  }
  return detail::writeShardOutput(*c, item, key.hash, extra);
}

}  // namespace

core::Expected<ShardBakeOutcome> bakeSceneShard(const SceneDesc& scene,
                                                const SceneBakeOptions& options, int index,
                                                int count) {
  if (index < 0 || index >= count)
    return core::Status::usage("shard " + std::to_string(index) + " of " + std::to_string(count) +
                               ": the index must be in 0.." + std::to_string(count - 1));
  detail::BakeContext c{scene, options, {}, {}, {}, 0, 0};
  std::error_code ec;
  std::filesystem::create_directories(detail::shardDir(c), ec);
  if (!std::filesystem::is_directory(detail::shardDir(c)))
    return core::Status::io(detail::shardDir(c) + ": cannot create the shard directory");
  core::Expected<detail::ShardSetup> setup = detail::setUpShards(&c, count);
  if (!setup) return setup.status();
  if (core::Status s = writePlanJson(c, setup->shards); !s) return s;

  ShardBakeOutcome out;
  out.estimatedRays = setup->shards.load[std::size_t(index)];
  for (const ShardItem& item : setup->shards.items) {
    if (item.shard != index) continue;
    core::Expected<detail::ItemKey> key = detail::itemKey(&c, setup->plan, item);
    if (!key) return key.status();
    if (!options.force && (detail::freshShardOutput(c, item, key->hash) ||
                           detail::doneInOutput(c, setup->plan, item, *key))) {
      out.already.push_back(item.id);
      c.log(item.id + ": done");
      continue;
    }
    if (core::Status s = bakeItem(&c, *setup, item, *key); !s) return s;
    out.baked.push_back(item.id);
    c.log(item.id + ": baked");
  }
  return out;
}

core::Expected<std::vector<ShardState>> sceneShardStates(const SceneDesc& scene,
                                                         const SceneBakeOptions& options,
                                                         int count) {
  detail::BakeContext c{scene, options, {}, {}, {}, 0, 0};
  core::Expected<detail::ShardSetup> setup = detail::setUpShards(&c, count);
  if (!setup) return setup.status();
  return detail::shardStates(&c, *setup);
}

core::Expected<ShardedBake> readShardedBake(const std::string& outDir) {
  const std::string path = (std::filesystem::path(outDir) / "shards" / "plan.json").string();
  std::ifstream in(path, std::ios::binary);
  if (!in)
    return core::Status::io(path + ": cannot be read (no shard of a sharded bake ran in " + outDir +
                            ")");
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (!j.is_object() || j.value("format", "") != "penumbra-shard-plan" || !j.contains("scene") ||
      !j["scene"].is_string() || !j.contains("shards") || !j["shards"].is_number_integer())
    return core::Status::invalid(path + ": not a shard plan written by penumbra-bake");
  ShardedBake b;
  b.sceneFile = j["scene"].get<std::string>();
  b.count = j["shards"].get<int>();
  if (b.count < 1) return core::Status::invalid(path + ": shard count must be >= 1");
  return b;
}

}  // namespace penumbra::bake
