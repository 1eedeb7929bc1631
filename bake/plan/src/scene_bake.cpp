// Scene bake executor (scene_bake.h): import, plan, then the environments and every unit that is
// not up to date, then the manifests and the report — one stage per file (scene_bake_stages.h).
// The same executor merges a sharded bake, with the shards as the source of each output.
#include <penumbra/bake/scene_bake.h>

#include "scene_bake_stages.h"

#include <penumbra/bake/content_hash.h>
#include <penumbra/core/environment_lighting.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>

namespace penumbra::bake {
namespace detail {

void BakeContext::log(const std::string& line) const {
  if (options.log) options.log(line);
}

std::string BakeContext::path(const std::string& file) const {
  return (std::filesystem::path(options.outDir) / file).string();
}

core::Expected<std::uint64_t> BakeContext::hashOf(const std::string& p) {
  const auto it = fileHash.find(p);
  if (it != fileHash.end()) return it->second;
  core::Expected<std::uint64_t> h = hashFile(p);
  if (!h) return h.status();
  fileHash[p] = *h;
  return *h;
}

bool BakeContext::upToDate(const std::string& id, const std::string& hash,
                           const std::string& file) const {
  const auto it = previous.find(id);
  if (it == previous.end() || it->second.first != hash) return false;
  core::Expected<std::uint64_t> h = hashFile(path(file));
  return h && hashHex(*h) == it->second.second;
}

// The previous manifest's unit hashes (none with --force, or when it is missing or unreadable).
void readPrevious(BakeContext* c) {
  if (c->options.force) return;
  std::ifstream in(c->path("scene_manifest.json"), std::ios::binary);
  if (!in) return;
  const nlohmann::json old = nlohmann::json::parse(in, nullptr, false);
  if (!old.is_object() || !old.contains("units") || !old["units"].is_array()) return;
  for (const nlohmann::json& u : old["units"])
    if (u.is_object() && u.value("id", "") != "" && u.contains("hash") &&
        u.contains("output_hash") && u["hash"].is_string() && u["output_hash"].is_string())
      c->previous[u["id"].get<std::string>()] = {u["hash"], u["output_hash"]};
}

void setLightingSettings(BakeContext* c, const ScenePlan& plan) {
  int shOrder = 3, maxCube = 0;
  for (const PlannedUnit& u : plan.units) {
    shOrder = std::max(shOrder, u.order);
    if (u.kind == UnitKind::kWavelet) maxCube = std::max(maxCube, u.wavelet.cube);
  }
  c->lightingOrder = shOrder;
  c->lightingCube = core::defaultCubeFaceSize(maxCube);
}

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// A one-process bake: what is not up to date is baked in place.
class BakingSource : public OutputSource {
 public:
  core::Status environment(BakeContext* c, const SceneEnvironment& env, const UnitRecord& r,
                           std::string* status, double* seconds) override {
    const auto t0 = Clock::now();
    *status = "up to date";
    if (!c->upToDate(r.id, r.hash, r.file)) {
      if (core::Status s = bakeEnvironmentPack(c, env, c->path(r.file)); !s) return s;
      *status = "baked";
    }
    *seconds = since(t0);
    return core::Status::ok();
  }
  core::Status unit(BakeContext* c, const PlannedUnit& u, const UnitKey& key,
                    UnitRun* run) override {
    const auto t0 = Clock::now();
    if (c->upToDate(u.id, key.hash, u.id + ".pnb")) {
      run->status = "up to date";
    } else if (core::Status s = bakeUnitPack(c, u, key, c->path(u.id + ".pnb"), run); !s) {
      return s;
    }
    run->seconds = since(t0);
    return core::Status::ok();
  }
};

}  // namespace

core::Expected<SceneBakeOutcome> runSceneBake(const SceneDesc& scene,
                                              const SceneBakeOptions& options,
                                              OutputSource& source) {
  const auto start = Clock::now();
  std::error_code ec;
  std::filesystem::create_directories(options.outDir, ec);
  if (!std::filesystem::is_directory(options.outDir))
    return core::Status::io(options.outDir + ": cannot create the output directory");
  BakeContext c{scene, options, {}, {}, {}, 0, 0};

  const auto importStart = Clock::now();
  if (core::Status s = importObjects(&c); !s) return s;
  const double importSeconds = since(importStart);
  const auto planStart = Clock::now();
  const ScenePlan plan = planScene(scene, c.loaded);
  const double planSeconds = since(planStart);
  readPrevious(&c);
  setLightingSettings(&c, plan);
  if (core::Status s = source.prepare(&c, plan); !s) return s;

  nlohmann::json report = {{"scene", scene.file},
                           {"output_dir", options.outDir},
                           {"warnings", nlohmann::json::array()},
                           {"environments", nlohmann::json::array()},
                           {"units", nlohmann::json::array()}};
  std::vector<UnitRecord> units;
  for (const SceneEnvironment& env : scene.environments) {
    core::Expected<UnitRecord> r = environmentRecord(&c, env);
    if (!r) return r.status();
    std::string status;
    double seconds = 0;
    if (core::Status s = source.environment(&c, env, *r, &status, &seconds); !s) return s;
    ++(status == "baked" ? c.baked : c.fresh);
    core::Expected<std::uint64_t> oh = hashFile(c.path(r->file));
    if (!oh) return oh.status();
    r->outputHash = hashHex(*oh);
    core::Expected<std::uint32_t> crc = packHeaderCrc(c.path(r->file));
    if (!crc) return crc.status();
    r->headerCrc = *crc;
    units.push_back(*r);
    report["environments"].push_back(
        {{"name", env.name}, {"status", status}, {"seconds", seconds}});
    c.log(r->id + ": " + status);
  }

  std::map<std::size_t, nlohmann::json> computed, skipped;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    computed[i] = nlohmann::json::array();
    skipped[i] = nlohmann::json::array();
  }
  for (const PlannedUnit& u : plan.units) {
    core::Expected<UnitKey> key = unitKey(&c, u);
    if (!key) return key.status();
    UnitRun run;
    if (core::Status s = source.unit(&c, u, *key, &run); !s) return s;
    ++(run.status == "baked" ? c.baked : c.fresh);
    UnitRecord r;
    if (core::Status s = recordUnit(&c, u, *key, run, &r, &report, &computed, &skipped); !s)
      return s;
    units.push_back(std::move(r));
  }

  report["units_baked"] = c.baked;
  report["units_up_to_date"] = c.fresh;
  report["seconds"] = {{"import", importSeconds}, {"plan", planSeconds}, {"total", since(start)}};
  if (core::Status s = writeManifests(c, plan, units, computed, skipped, report); !s) return s;

  SceneBakeOutcome out;
  out.manifestPath = c.path("scene_manifest.json");
  out.reportPath = c.path("scene_report.json");
  out.unitsBaked = c.baked;
  out.unitsUpToDate = c.fresh;
  for (const nlohmann::json& w : report["warnings"]) out.warnings.push_back(w.get<std::string>());
  std::set<std::string> inputs = {scene.file};
  for (const LoadedObject& l : c.loaded) inputs.insert(l.inputFiles.begin(), l.inputFiles.end());
  for (const SceneEnvironment& e : scene.environments) inputs.insert(e.path);
  out.inputs.assign(inputs.begin(), inputs.end());
  return out;
}

}  // namespace detail

core::Expected<SceneBakeOutcome> bakeScene(const SceneDesc& scene,
                                           const SceneBakeOptions& options) {
  detail::BakingSource source;
  return detail::runSceneBake(scene, options, source);
}

}  // namespace penumbra::bake
