// The merge of a sharded scene bake (scene_shard.h): the one-process executor (runSceneBake) with
// the shards' outputs as the source of every environment and unit, so the manifests and the
// report come from the same code as a one-process bake's.
#include "scene_shard_outputs.h"

#include <penumbra/bake/atomic_file.h>

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

namespace penumbra::bake {
namespace {

namespace fs = std::filesystem;

// Puts `from` at `to` atomically: a hard link renamed over the target (no copy: the shard's
// payload is already on this file system and fsync'ed), or a copy where links are refused.
core::Status placeFile(const std::string& from, const std::string& to) {
  const fs::path target(to);
  const fs::path tmp = target.parent_path() /
                       ("." + target.filename().string() + ".merge." + std::to_string(getpid()));
  std::error_code ec;
  fs::remove(tmp, ec);
  fs::create_hard_link(from, tmp, ec);
  if (!ec) {
    fs::rename(tmp, target, ec);
    if (!ec) return core::Status::ok();
    fs::remove(tmp, ec);
  }
  std::ifstream in(from, std::ios::binary);
  if (!in) return core::Status::io(from + ": cannot be read");
  return writeFileAtomic(to, [&](AtomicFileSink& sink) -> core::Status {
    std::vector<char> buf(std::size_t(1) << 20);
    while (in) {
      in.read(buf.data(), std::streamsize(buf.size()));
      if (in.gcount() > 0)
        if (core::Status s = sink.write(buf.data(), std::size_t(in.gcount())); !s) return s;
    }
    if (in.bad()) return core::Status::io(from + ": read failed");
    return core::Status::ok();
  });
}

core::Expected<std::vector<float>> readRows(const std::string& path, std::size_t floats) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes(floats * 4, '\0');
  if (!in || !in.read(bytes.data(), std::streamsize(bytes.size())) || in.peek() != EOF)
    return core::Status::io(path + ": expected " + std::to_string(floats * 4) + " bytes of rows");
  std::vector<float> rows(floats);
  for (std::size_t i = 0; i < floats; ++i) {
    std::uint32_t u = 0;
    for (int b = 0; b < 4; ++b)
      u |= std::uint32_t(std::uint8_t(bytes[4 * i + std::size_t(b)])) << (8 * b);
    std::memcpy(&rows[i], &u, 4);
  }
  return rows;
}

class ShardSource : public detail::OutputSource {
 public:
  explicit ShardSource(int count) : count_(count) {}

  core::Status prepare(detail::BakeContext* c, const ScenePlan& plan) override {
    core::Expected<ShardPlan> sp = planShards(c->scene, plan, c->loaded, count_);
    if (!sp) return sp.status();
    setup_.plan = plan;
    setup_.shards = std::move(*sp);
    core::Expected<std::vector<ShardState>> states = detail::shardStates(c, setup_);
    if (!states) return states.status();
    std::string missing, rerun;
    std::size_t n = 0;
    for (const ShardState& s : *states) {
      if (s.done()) continue;
      rerun += (rerun.empty() ? "" : ", ") + std::to_string(s.index);
      for (const std::string& id : s.missing) {
        if (++n <= 8)
          missing += (missing.empty() ? "" : ", ") + id + " (shard " + std::to_string(s.index) +
                     "/" + std::to_string(count_) + ")";
      }
    }
    if (n > 8) missing += ", and " + std::to_string(n - 8) + " more";
    if (n > 0)
      return core::Status::invalid(detail::shardDir(*c) + ": " + std::to_string(n) +
                                   " shard outputs missing or stale: " + missing +
                                   "; bake shards " + rerun + " of " + std::to_string(count_) +
                                   " again (--shard I/" + std::to_string(count_) + ")");
    for (const ShardItem& it : setup_.shards.items) {
      if (it.kind == ShardItem::Kind::kEnvironment)
        envItems_[it.index] = &it;
      else
        unitItems_[it.index].push_back(&it);
    }
    return core::Status::ok();
  }

  core::Status environment(detail::BakeContext* c, const SceneEnvironment& env,
                           const detail::UnitRecord& r, std::string* status,
                           double* seconds) override {
    std::size_t e = 0;
    while (e < c->scene.environments.size() && c->scene.environments[e].name != env.name) ++e;
    const ShardItem& item = *envItems_.at(e);
    *seconds = 0;
    if (std::optional<nlohmann::json> j = detail::freshShardOutput(*c, item, r.hash)) {
      if (core::Status s = take(*c, item, c->path(r.file)); !s) return s;
      *status = "baked";
      *seconds = j->value("seconds", 0.0);
      return core::Status::ok();
    }
    if (!c->upToDate(r.id, r.hash, r.file))
      return core::Status::internal(r.id + ": neither a shard output nor up to date");
    *status = "up to date";
    return core::Status::ok();
  }

  core::Status unit(detail::BakeContext* c, const PlannedUnit& u, const detail::UnitKey& key,
                    detail::UnitRun* run) override {
    std::size_t k = 0;
    while (k < setup_.plan.units.size() && setup_.plan.units[k].id != u.id) ++k;
    const std::vector<const ShardItem*>& items = unitItems_.at(k);
    const std::string file = u.id + ".pnb";
    if (items.size() == 1 && items[0]->kind == ShardItem::Kind::kUnit) {
      if (std::optional<nlohmann::json> j = detail::freshShardOutput(*c, *items[0], key.hash)) {
        if (core::Status s = take(*c, *items[0], c->path(file)); !s) return s;
        *run = detail::unitRunFromJson(j->value("run", nlohmann::json::object()));
        run->status = "baked";
        return core::Status::ok();
      }
    } else {
      std::vector<nlohmann::json> blocks;
      for (const ShardItem* it : items) {
        core::Expected<detail::ItemKey> ik = detail::itemKey(c, setup_.plan, *it);
        if (!ik) return ik.status();
        std::optional<nlohmann::json> j = detail::freshShardOutput(*c, *it, ik->hash);
        if (!j) break;
        blocks.push_back(std::move(*j));
      }
      if (blocks.size() == items.size()) {
        const std::size_t row = detail::unitRowFloats(u);
        std::vector<float> rows;
        rows.reserve(detail::unitTargetVertices(*c, u) * row);
        for (std::size_t b = 0; b < items.size(); ++b) {
          core::Expected<std::vector<float>> part =
              readRows(detail::shardDir(*c) + "/" + detail::itemPayload(*items[b]),
                       (items[b]->end - items[b]->begin) * row);
          if (!part) return part.status();
          rows.insert(rows.end(), part->begin(), part->end());
          run->raysCast += blocks[b].value("rays_cast", std::size_t(0));
          run->seconds += blocks[b].value("seconds", 0.0);
        }
        if (core::Status s =
                detail::writeUnitPackFromRows(c, u, key, std::move(rows), c->path(file));
            !s)
          return s;
        for (const ShardItem* it : items) consumed_.push_back(it);
        run->status = "baked";
        return core::Status::ok();
      }
    }
    if (!c->upToDate(u.id, key.hash, file))
      return core::Status::internal(u.id + ": neither shard outputs nor up to date");
    run->status = "up to date";
    return core::Status::ok();
  }

  // Removes the shard outputs the merge used (payload and JSON), once the manifests are written.
  void removeConsumed(const detail::BakeContext& c) const {
    for (const ShardItem* it : consumed_) {
      std::error_code ec;
      fs::remove(fs::path(detail::shardDir(c)) / detail::itemPayload(*it), ec);
      fs::remove(fs::path(detail::shardDir(c)) / (detail::itemStem(*it) + ".json"), ec);
    }
  }

 private:
  core::Status take(const detail::BakeContext& c, const ShardItem& item, const std::string& to) {
    consumed_.push_back(&item);
    return placeFile(detail::shardDir(c) + "/" + detail::itemPayload(item), to);
  }

  int count_;
  detail::ShardSetup setup_;
  std::map<std::size_t, const ShardItem*> envItems_;
  std::map<std::size_t, std::vector<const ShardItem*>> unitItems_;
  std::vector<const ShardItem*> consumed_;
};

}  // namespace

core::Expected<SceneBakeOutcome> mergeSceneShards(const SceneDesc& scene,
                                                  const SceneBakeOptions& options, int count) {
  if (count <= 0) {
    core::Expected<ShardedBake> b = readShardedBake(options.outDir);
    if (!b) return b.status();
    count = b->count;
  }
  SceneBakeOptions merged = options;
  merged.force = false;  // the shards decided what to bake; OUT's manifest says what is up to date
  ShardSource source(count);
  core::Expected<SceneBakeOutcome> out = detail::runSceneBake(scene, merged, source);
  if (!out) return out;
  detail::BakeContext c{scene, merged, {}, {}, {}, 0, 0};
  source.removeConsumed(c);
  return out;
}

}  // namespace penumbra::bake
