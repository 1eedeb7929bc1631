// The stages of a scene bake (scene_bake.h), one file each: import the objects, bake each
// environment, bake each unit, write the manifests and the report. runSceneBake() runs them in
// order for bakeScene() and for the merge of a sharded bake (scene_shard.h); a shard runs the
// same stage functions on its part of the work.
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
  int lightingOrder = 3, lightingCube = 64;  // setLightingSettings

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

// What a unit's bake did, as the report and the per-object entries say it. A shard stores it
// beside its output (unitRunJson) and the merge reads it back, so the merged report says what a
// one-process bake says.
struct UnitRun {
  json refinement = json();  // receiver refinement per target part (null: not run)
  std::vector<std::string> warnings;
  std::string status;  // "baked", "up to date"
  double seconds = 0;
  std::size_t raysCast = 0;
  int bouncesGathered = 0;
  std::vector<double> bounceFractions;  // energy added by bounce b / energy before it
  std::string bounceStop;               // why bouncing stopped
  json extra = json::object();
  std::string note;
};
json unitRunJson(const UnitRun& run);
UnitRun unitRunFromJson(const json& j);  // missing members take their defaults

// An environment's record (id, kind, file, content hash, inputs; no output hash yet).
core::Expected<UnitRecord> environmentRecord(BakeContext* c, const SceneEnvironment& env);
// env.<name>.pnb at `packPath`: core::computeEnvironmentLighting at the context's lighting order
// with its radiance cube (or cmgen's SH through core::environmentLightingFromSh).
core::Status bakeEnvironmentPack(BakeContext* c, const SceneEnvironment& env,
                                 const std::string& packPath);

// A unit's identity: its canonical settings, its content hash and the input files it reads.
struct UnitKey {
  json settings;
  std::string hash;
  std::vector<std::string> inputs;
};
core::Expected<UnitKey> unitKey(BakeContext* c, const PlannedUnit& u);

// Bakes the whole unit into its pack at `packPath`; fills run (status "baked", rays, bounces…).
core::Status bakeUnitPack(BakeContext* c, const PlannedUnit& u, const UnitKey& key,
                          const std::string& packPath, UnitRun* run);

// Units whose stored rows depend each on its own vertex alone, so fixed vertex blocks can be baked
// apart: ray-traced shadowed transfer without receiver refinement (refinement changes the mesh
// from the transfer; bounces and wavelet quantization couple rows).
bool unitSplitsByVertex(const PlannedUnit& u);
// Vertices of the unit's target parts, concatenated in target order: the index space of blocks.
std::size_t unitTargetVertices(const BakeContext& c, const PlannedUnit& u);
// Floats per stored row of a split unit: order² coefficients × 3 channels (scene bakes are RGB).
std::size_t unitRowFloats(const PlannedUnit& u);
// Rows [begin, end) of that index space, as the pack stores them (ρ applied, float32).
core::Expected<std::vector<float>> bakeUnitRows(BakeContext* c, const PlannedUnit& u,
                                                std::size_t begin, std::size_t end,
                                                std::size_t* raysCast);
// The pack of a split unit from all its rows: the bytes bakeUnitPack writes.
core::Status writeUnitPackFromRows(BakeContext* c, const PlannedUnit& u, const UnitKey& key,
                                   std::vector<float> rows, const std::string& packPath);

// How the executor obtains each output in the directory: a one-process bake bakes what is not up
// to date (scene_bake.cpp); a merge takes it from the shards (scene_shard_merge.cpp). Each call
// leaves the output at c->path(file) and says "baked" or "up to date" in `status` / run->status.
class OutputSource {
 public:
  virtual ~OutputSource() = default;
  // Called once the plan, the previous manifest and the lighting settings are known, before any
  // output is written: a merge checks here that every shard output is present.
  virtual core::Status prepare(BakeContext* /*c*/, const ScenePlan& /*plan*/) {
    return core::Status::ok();
  }
  virtual core::Status environment(BakeContext* c, const SceneEnvironment& env,
                                   const UnitRecord& record, std::string* status,
                                   double* seconds) = 0;
  virtual core::Status unit(BakeContext* c, const PlannedUnit& u, const UnitKey& key,
                            UnitRun* run) = 0;
};

// The executor every whole-directory bake runs: import, plan, the environments, every unit, the
// manifests and the report.
core::Expected<SceneBakeOutcome> runSceneBake(const SceneDesc& scene,
                                              const SceneBakeOptions& options,
                                              OutputSource& source);

// Stage 1: import every object (one import per distinct mesh, albedo and subdivision).
core::Status importObjects(BakeContext* c);

// The lighting every environment is baked with: the scene's highest SH order (at least 3) and the
// radiance cube serving every hero's wavelet face size (core::defaultCubeFaceSize).
void setLightingSettings(BakeContext* c, const ScenePlan& plan);

// The previous manifest's unit hashes (none with --force, or when it is missing or unreadable).
void readPrevious(BakeContext* c);

// Stage 3's bookkeeping once a unit's pack is in the directory: its record, its report entry and
// the per-object computed/skipped entries.
core::Status recordUnit(BakeContext* c, const PlannedUnit& u, const UnitKey& key,
                        const UnitRun& run, UnitRecord* record, json* report,
                        std::map<std::size_t, json>* computed,
                        std::map<std::size_t, json>* skipped);

// Stage 4: scene_manifest.pnb (what the runtime reads), scene_manifest.json (the same for people
// and for the next incremental bake) and scene_report.json.
core::Status writeManifests(const BakeContext& c, const ScenePlan& plan,
                            const std::vector<UnitRecord>& units,
                            const std::map<std::size_t, json>& computed,
                            const std::map<std::size_t, json>& skipped, const json& report);

// The u32 at offset 60 of a written pack: its header CRC (docs/PACK_FORMAT.md).
core::Expected<std::uint32_t> packHeaderCrc(const std::string& path);

}  // namespace penumbra::bake::detail
