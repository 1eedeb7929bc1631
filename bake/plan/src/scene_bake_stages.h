// The stages of a scene bake (scene_bake.h), one file each: import the objects, bake each
// environment, bake each unit, write the manifests and the report. bakeScene() runs them in order.
#pragma once

#include <penumbra/bake/scene_bake.h>
#include <penumbra/bake/scene_plan.h>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace penumbra::bake::detail {

using nlohmann::json;

json matrixJson(const glm::dmat4& m);
json matrix3Json(const glm::dmat3& m);

// What every stage shares: options, the loaded objects, file hashes, the previous manifest.
struct BakeContext {
  const SceneDesc& scene;
  const SceneBakeOptions& options;
  std::vector<LoadedObject> loaded;
  std::map<std::string, std::uint64_t> fileHash;  // each input file hashed once
  // Previous manifest: unit id → (content hash, output file hash).
  std::map<std::string, std::pair<std::string, std::string>> previous;
  std::size_t baked = 0, fresh = 0;

  void log(const std::string& line) const;
  std::string path(const std::string& file) const;  // inside the output directory
  core::Expected<std::uint64_t> hashOf(const std::string& path);
  // Up to date: the previous manifest has `hash` for `id` and `file` still has its output hash.
  bool upToDate(const std::string& id, const std::string& hash, const std::string& file) const;
};

// A unit as the manifests record it.
struct UnitRecord {
  std::string id, kind, file, hash, outputHash;
  std::uint32_t headerCrc = 0;  // of the unit's pack (binary manifest)
  json settings;                // null for environments
  std::vector<std::string> targets, raySceneNames, instances, inputs;
};

// Stage 1: import every object (one import per distinct mesh, albedo and subdivision).
core::Status importObjects(BakeContext* c);

// Stage 2: env.<name>.pnb per environment: core::computeEnvironmentLighting at `order` with a
// radiance cube of `cubeFaceSize` (the lighting the runtime draws with).
core::Status bakeEnvironments(BakeContext* c, int order, int cubeFaceSize,
                              std::vector<UnitRecord>* units, json* report);

// Stage 3: one unit's pack, unless up to date; fills its record, its report entry and the
// per-object computed/skipped entries.
core::Status bakeUnit(BakeContext* c, const PlannedUnit& u, UnitRecord* record, json* report,
                      std::map<std::size_t, json>* computed, std::map<std::size_t, json>* skipped);

// Stage 4: scene_manifest.pnb (what the runtime reads), scene_manifest.json (the same for people
// and for the next incremental bake) and scene_report.json.
core::Status writeManifests(const BakeContext& c, const ScenePlan& plan,
                            const std::vector<UnitRecord>& units,
                            const std::map<std::size_t, json>& computed,
                            const std::map<std::size_t, json>& skipped, const json& report);

// The u32 at offset 60 of a written pack: its header CRC (docs/PACK_FORMAT.md).
core::Expected<std::uint32_t> packHeaderCrc(const std::string& path);

}  // namespace penumbra::bake::detail
