// Scene bake executor: import, plan, hash, bake the units that are not up to date, write packs,
// per-map SH, manifest and report (scene_bake.h). Incremental interreflection: bakePrt has no
// early stop, so bounces are added one bake at a time (K = 0, 1, 2, ...) until a bounce adds less
// than the stop fraction of the energy so far.
#include <penumbra/bake/scene_bake.h>

#include "wavelet_step.h"

#include <penumbra/bake/atomic_file.h>
#include <penumbra/bake/content_hash.h>
#include <penumbra/bake/env_loader.h>
#include <penumbra/bake/import.h>
#include <penumbra/bake/pack_writer.h>
#include <penumbra/bake/prt_bake.h>
#include <penumbra/bake/scene_plan.h>
#include <penumbra/core/sh.h>
#include <penumbra/core/sh_projection.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace penumbra::bake {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

json matrixJson(const glm::dmat4& m) {
  json a = json::array();
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) a.push_back(m[c][r]);
  return a;
}
json matrix3Json(const glm::dmat3& m) {
  json a = json::array();
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) a.push_back(m[c][r]);
  return a;
}

std::string partName(const SceneObject& o, const MeshObject& part, std::size_t parts) {
  return parts == 1 ? o.name : o.name + "/" + part.name;
}

// The object as it enters a hash: everything that changes what a bake sees.
json objectCanonical(const SceneObject& o) {
  json j = {{"name", o.name},
            {"mesh", o.mesh},
            {"transform", matrixJson(o.transform)},
            {"subdivide_to", o.subdivideTo}};
  j["node"] = o.node ? json(*o.node) : json(nullptr);
  j["albedo"] = o.albedo ? json{o.albedo->x, o.albedo->y, o.albedo->z} : json(nullptr);
  return j;
}

json unitSettings(const PlannedUnit& u, std::uint64_t seed) {
  json s = {{"kind", unitKindName(u.kind)}, {"seed", seed}};
  if (u.kind == UnitKind::kShadowed || u.kind == UnitKind::kInterreflected) {
    s["order"] = u.order;
    s["rays_per_vertex"] = u.analytic ? 0 : u.rays;
    s["analytic"] = u.analytic;
  }
  if (u.kind == UnitKind::kInterreflected) {
    s["max_bounces"] = u.maxBounces;
    s["stop_fraction"] = u.stopFraction;
  }
  if (u.kind == UnitKind::kWavelet) {
    s["cube"] = u.wavelet.cube;
    s["bits"] = u.wavelet.bits;
    s["rays_per_texel"] = u.wavelet.raysPerTexel;
  }
  return s;
}

// Σ_v Σ_c T[v, 0, c] over the given objects: proportional to the exit radiance the transfer gives
// under a uniform white environment (L_0 = 1, all other L_i = 0).
double dcEnergy(const PrtResult& r, const std::vector<std::size_t>& which) {
  const std::size_t stride = std::size_t(r.order * r.order * r.channels);
  double e = 0;
  for (std::size_t i : which) {
    const std::vector<float>& t = r.objects[i].transfer;
    for (std::size_t v = 0; v + stride <= t.size(); v += stride)
      for (int c = 0; c < r.channels; ++c) e += double(t[v + std::size_t(c)]);
  }
  return e;
}

struct UnitRun {
  std::string status;  // "baked", "up to date"
  double seconds = 0;
  std::size_t raysCast = 0;
  int bouncesGathered = 0;
  std::vector<double> bounceFractions;  // energy added by bounce b / energy before it
  std::string bounceStop;               // why bouncing stopped
  json extra = json::object();
  std::string note;
};

}  // namespace

core::Expected<SceneBakeOutcome> bakeScene(const SceneDesc& scene,
                                           const SceneBakeOptions& options) {
  const auto start = Clock::now();
  auto log = [&](const std::string& s) {
    if (options.log) options.log(s);
  };
  const std::string label = scene.file;
  auto inputsOf = [&](const std::string& p) {
    return options.inputFilesOf ? options.inputFilesOf(p) : std::vector<std::string>{p};
  };
  std::error_code ec;
  fs::create_directories(options.outDir, ec);
  if (!fs::is_directory(options.outDir))
    return core::Status::io(options.outDir + ": cannot create the output directory");

  // Import: one import per distinct (mesh, albedo, subdivision); instances reuse it.
  const auto importStart = Clock::now();
  std::vector<LoadedObject> loaded(scene.objects.size());
  std::map<std::string, ImportedScene> imports;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    const std::string ptr = "/objects/" + std::to_string(i);
    std::ostringstream key;
    key << o.mesh << '|' << o.subdivideTo << '|';
    if (o.albedo) key << o.albedo->x << ',' << o.albedo->y << ',' << o.albedo->z;
    auto it = imports.find(key.str());
    if (it == imports.end()) {
      ImportOptions io;
      io.prep.subdivideToVertices = o.subdivideTo;
      io.albedoOverride = o.albedo;
      core::Expected<ImportedScene> imp = importScene(o.mesh, io);
      if (!imp)
        return core::Status(imp.status().errorClass(),
                            label + ": " + ptr + "/mesh: " + imp.status().message());
      it = imports.emplace(key.str(), std::move(*imp)).first;
    }
    const ImportedScene& imp = it->second;
    LoadedObject& l = loaded[i];
    std::string available;
    for (std::size_t p = 0; p < imp.objects.size(); ++p) {
      const MeshObject& m = imp.objects[p];
      available += (available.empty() ? "" : ", ") + m.name;
      if (o.node && !(m.name == *o.node || m.name.rfind(*o.node + "#", 0) == 0)) continue;
      l.parts.push_back(m);
      l.prep.push_back(imp.prep[p]);
    }
    if (l.parts.empty())
      return core::Status::invalid(label + ": " + ptr + "/node: no object named '" +
                                   o.node.value_or("") + "' in " + o.mesh +
                                   " (it has: " + available.substr(0, 400) + ")");
    for (MeshObject& m : l.parts) {
      m.worldFromObject = o.transform * m.worldFromObject;
      m.name = partName(o, m, l.parts.size());
    }
    l.world = worldGeometryOf(l.parts);
    l.inputFiles = inputsOf(o.mesh);
  }
  const double importSeconds = since(importStart);

  const auto planStart = Clock::now();
  const ScenePlan plan = planScene(scene, loaded);
  const double planSeconds = since(planStart);

  // File hashes (each file once).
  std::map<std::string, std::uint64_t> fileHash;
  auto hashOf = [&](const std::string& path) -> core::Expected<std::uint64_t> {
    auto it = fileHash.find(path);
    if (it != fileHash.end()) return it->second;
    core::Expected<std::uint64_t> h = hashFile(path);
    if (!h) return h.status();
    fileHash[path] = *h;
    return *h;
  };

  // Previous manifest: unit id → (hash, output file hash).
  std::map<std::string, std::pair<std::string, std::string>> previous;
  const std::string manifestPath = (fs::path(options.outDir) / "scene_manifest.json").string();
  const std::string reportPath = (fs::path(options.outDir) / "scene_report.json").string();
  if (!options.force) {
    std::ifstream in(manifestPath, std::ios::binary);
    if (in) {
      json old = json::parse(in, nullptr, false);
      if (old.is_object() && old.contains("units") && old["units"].is_array())
        for (const json& u : old["units"])
          if (u.is_object() && u.value("id", "") != "" && u.contains("hash") &&
              u.contains("output_hash") && u["hash"].is_string() && u["output_hash"].is_string())
            previous[u["id"].get<std::string>()] = {u["hash"], u["output_hash"]};
    }
  }
  auto upToDate = [&](const std::string& id, const std::string& hash, const std::string& file) {
    auto it = previous.find(id);
    if (it == previous.end() || it->second.first != hash) return false;
    core::Expected<std::uint64_t> h = hashFile((fs::path(options.outDir) / file).string());
    return h && hashHex(*h) == it->second.second;
  };

  int shOrder = 3;
  for (const PlannedUnit& u : plan.units) shOrder = std::max(shOrder, u.order);

  json manifestEnvs = json::array(), reportEnvs = json::array();
  json manifestUnits = json::array(), reportUnits = json::array();
  std::size_t baked = 0, fresh = 0;

  // Environment maps: radiance SH for the runtime's lighting.
  for (const SceneEnvironment& env : scene.environments) {
    const auto t0 = Clock::now();
    core::Expected<std::uint64_t> fh = hashOf(env.path);
    if (!fh)
      return core::Status::io(label + ": environment '" + env.name + "': " + fh.status().message());
    ContentHash h;
    h.field(options.toolVersion).field("environment").u64(*fh).field(env.layout);
    h.u64(env.clampNegative ? 1 : 0).u64(std::uint64_t(shOrder));
    const std::string id = "env." + env.name;
    const std::string file = id + ".json";
    const std::string hash = hashHex(h.value());
    std::string status = "up to date";
    if (!upToDate(id, hash, file)) {
      EnvLoadOptions lo;
      if (!parseEnvLayout(env.layout, &lo.layout)) lo.layout = EnvLayout::kAuto;
      lo.clampNegative = env.clampNegative;
      EnvLoadStats ls;
      core::Expected<core::EnvironmentMap> map = loadEnvironment(env.path, lo, &ls);
      if (!map)
        return core::Status(map.status().errorClass(),
                            label + ": environment '" + env.name + "': " + map.status().message());
      const std::vector<glm::dvec3> sh =
          core::projectEnvironment(*map, shOrder, nullptr, options.threads);
      json coeffs = json::array();
      for (const glm::dvec3& c : sh) coeffs.push_back({c.x, c.y, c.z});
      const json doc = {{"tool", options.toolVersion},
                        {"source", env.path},
                        {"format", ls.format},
                        {"order", shOrder},
                        {"quantity",
                         "radiance SH coefficients L_i (real orthonormal basis, index l(l+1)+m, "
                         "Condon-Shortley phase; world directions, glTF frame), RGB"},
                        {"radiance_sh", coeffs}};
      if (core::Status s =
              writeFileAtomic((fs::path(options.outDir) / file).string(), doc.dump(2) + "\n");
          !s)
        return s;
      status = "baked";
      ++baked;
    } else {
      ++fresh;
    }
    core::Expected<std::uint64_t> oh = hashFile((fs::path(options.outDir) / file).string());
    if (!oh) return oh.status();
    manifestEnvs.push_back({{"name", env.name}, {"source", env.path}, {"file", file}});
    manifestUnits.push_back({{"id", id},
                             {"kind", "environment"},
                             {"file", file},
                             {"hash", hash},
                             {"output_hash", hashHex(*oh)},
                             {"inputs", json::array({env.path})}});
    reportEnvs.push_back({{"name", env.name}, {"status", status}, {"seconds", since(t0)}});
    log(id + ": " + status);
  }

  std::map<std::size_t, json> computed, skipped;  // per object
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    computed[i] = json::array();
    skipped[i] = json::array();
  }

  for (const PlannedUnit& u : plan.units) {
    const auto t0 = Clock::now();
    const json settings = unitSettings(u, scene.seed);
    // Hash: tool, settings, every object of the ray scene and their files.
    ContentHash h;
    h.field(options.toolVersion).field(settings.dump());
    std::set<std::string> unitInputs;
    for (std::size_t i : u.scene) {
      h.field(objectCanonical(scene.objects[i]).dump());
      h.u64(std::find(u.targets.begin(), u.targets.end(), i) != u.targets.end() ? 1 : 0);
      for (const std::string& f : loaded[i].inputFiles) {
        core::Expected<std::uint64_t> fh = hashOf(f);
        if (!fh)
          return core::Status::io(label + ": object '" + scene.objects[i].name +
                                  "': " + fh.status().message());
        h.field(f).u64(*fh);
        unitInputs.insert(f);
      }
    }
    const std::string hash = hashHex(h.value());
    const std::string file = u.id + ".pnb";
    UnitRun run;

    if (upToDate(u.id, hash, file)) {
      run.status = "up to date";
      ++fresh;
    } else {
      // The ray scene in component order; targets' parts get stored.
      std::vector<MeshObject> sceneParts;
      std::vector<std::size_t> targetPartIdx;
      std::vector<std::string> targetPartNames;
      for (std::size_t i : u.scene) {
        const bool target = std::find(u.targets.begin(), u.targets.end(), i) != u.targets.end();
        for (const MeshObject& m : loaded[i].parts) {
          if (target) {
            targetPartIdx.push_back(sceneParts.size());
            targetPartNames.push_back(m.name);
          }
          sceneParts.push_back(m);
        }
      }
      PrtResult prt;
      const bool sh = u.kind == UnitKind::kShadowed || u.kind == UnitKind::kInterreflected;
      if (sh) {
        PrtSettings ps;
        ps.order = u.order;
        ps.rays = u.rays;
        ps.seed = scene.seed;
        ps.threads = options.threads;
        ps.rgb = true;
        std::vector<MeshObject> traced;
        if (u.analytic) {
          // Convex and isolated: only the object itself, and no rays.
          ps.mode = PrtMode::kUnshadowed;
          PrtStats st;
          auto r = bakePrt(sceneParts, ps, &st);
          if (!r) return r.status();
          prt = std::move(*r);
        } else {
          ps.mode = PrtMode::kShadowed;
          PrtStats st;
          auto r = bakePrt(sceneParts, ps, &st);
          if (!r) return r.status();
          prt = std::move(*r);
          run.raysCast += st.raysCast;
          if (u.kind == UnitKind::kInterreflected) {
            double energy = dcEnergy(prt, targetPartIdx);
            run.bounceStop = "reached the maximum of " + std::to_string(u.maxBounces) + " bounces";
            for (int k = 1; k <= u.maxBounces; ++k) {
              ps.mode = PrtMode::kInterreflected;
              ps.bounces = k;
              PrtStats sk;
              auto rk = bakePrt(sceneParts, ps, &sk);
              if (!rk) return rk.status();
              run.raysCast += sk.raysCast;
              const double ek = dcEnergy(*rk, targetPartIdx);
              const double fraction = energy > 0 ? (ek - energy) / energy : 0.0;
              prt = std::move(*rk);
              run.bouncesGathered = k;
              run.bounceFractions.push_back(fraction);
              energy = ek;
              if (fraction < u.stopFraction) {
                std::ostringstream s;
                s << "bounce " << k << " added " << fraction << " of the energy so far, below "
                  << u.stopFraction;
                run.bounceStop = s.str();
                break;
              }
            }
          }
        }
      }
      std::vector<PackObject> packObjects;
      for (std::size_t t = 0; t < targetPartIdx.size(); ++t) {
        const MeshObject& m = sceneParts[targetPartIdx[t]];
        PackObject o = packObjectOf(m);
        if (sh) {
          o.transferOrder = std::uint32_t(prt.order);
          o.transferChannels = std::uint32_t(prt.channels);
          o.albedoInTransfer = true;
          o.transfer = std::move(prt.objects[targetPartIdx[t]].transfer);
        }
        packObjects.push_back(std::move(o));
      }
      if (u.kind == UnitKind::kWavelet) {
        auto w = runWaveletStep(sceneParts, targetPartNames, u.wavelet, scene.seed, options.threads,
                                &packObjects);
        if (!w) return w.status();
        run.raysCast = w->raysCast;
        run.extra = {{"rows", w->rows},
                     {"non_zeros", w->nonZeros},
                     {"matrix_bytes", w->matrixBytes},
                     {"stored", w->stored}};
        run.note = w->note;
      }
      PackBuilder pack;
      json objs = json::array();
      for (PackObject& o : packObjects) {
        objs.push_back(o.name);
        if (core::Status s = pack.addObject(std::move(o)); !s) return s;
      }
      json meta = {{"tool", options.toolVersion},
                   {"kind", u.kind == UnitKind::kMesh ? "mesh" : (sh ? "sh-prt" : "wavelet")},
                   {"unit", u.id},
                   {"settings", settings},
                   {"objects", objs}};
      if (sh)
        meta["convention"] = {
            {"basis", "real orthonormal SH, index l(l+1)+m, Condon-Shortley phase"},
            {"frame", "world directions of the unit's prototype, glTF frame"},
            {"quantity",
             "transfer T: exit radiance B = sum_i L_i T_i; T includes albedo/pi, the "
             "clamped cosine and visibility"}};
      if (core::Status s = pack.setMetadataJson(meta.dump()); !s) return s;
      if (core::Status s = pack.write((fs::path(options.outDir) / file).string()); !s) return s;
      run.status = "baked";
      ++baked;
    }
    run.seconds = since(t0);
    core::Expected<std::uint64_t> oh = hashFile((fs::path(options.outDir) / file).string());
    if (!oh) return oh.status();

    json targets = json::array(), sceneNames = json::array(), instances = json::array();
    for (std::size_t i : u.targets) targets.push_back(scene.objects[i].name);
    for (std::size_t i : u.scene) sceneNames.push_back(scene.objects[i].name);
    for (std::size_t i : u.instances) instances.push_back(scene.objects[i].name);
    manifestUnits.push_back(
        {{"id", u.id},
         {"kind", unitKindName(u.kind)},
         {"file", file},
         {"hash", hash},
         {"output_hash", hashHex(*oh)},
         {"settings", settings},
         {"targets", targets},
         {"ray_scene", sceneNames},
         {"instances", instances},
         {"inputs", json(std::vector<std::string>(unitInputs.begin(), unitInputs.end()))}});
    json ru = {{"id", u.id},
               {"kind", unitKindName(u.kind)},
               {"status", run.status},
               {"seconds", run.seconds},
               {"rays_cast", run.raysCast},
               {"targets", targets},
               {"ray_scene", sceneNames}};
    if (!run.note.empty()) ru["note"] = run.note;
    if (!run.extra.empty()) ru["wavelet"] = run.extra;
    if (u.kind == UnitKind::kInterreflected && !u.analytic && run.status == "baked") {
      ru["bounces_gathered"] = run.bouncesGathered;
      ru["bounce_energy_fractions"] = run.bounceFractions;
      ru["residual"] = run.bounceFractions.empty() ? 0.0 : run.bounceFractions.back();
      ru["bounce_stop"] = run.bounceStop;
    }
    reportUnits.push_back(ru);
    log(u.id + ": " + run.status + (run.note.empty() ? "" : " (" + run.note + ")"));

    // Per-object entries.
    const bool sharedScene = u.scene.size() > 1;
    auto entryFor = [&](std::size_t i, bool instance) {
      json e = {{"effect", unitKindName(u.kind)}, {"unit", u.id}, {"status", run.status}};
      if (u.kind == UnitKind::kShadowed || u.kind == UnitKind::kInterreflected) {
        e["order"] = u.order;
        e["mode"] = u.analytic ? "unshadowed (analytic)" : "ray traced";
        e["rays_cast"] = (instance || u.analytic) ? 0 : run.raysCast;
        if (!instance && !u.analytic && sharedScene) e["rays_cast_scope"] = "unit";
        if (u.analytic) e["reason"] = "convex and isolated";
      }
      if (u.kind == UnitKind::kWavelet) {
        e["cube"] = u.wavelet.cube;
        e["bits"] = u.wavelet.bits;
        e["rays_per_texel"] = u.wavelet.raysPerTexel;
        e["rays_cast"] = run.raysCast;
        if (!run.note.empty()) e["note"] = run.note;
      }
      if (u.kind == UnitKind::kInterreflected && ru.contains("residual")) {
        e["bounces_gathered"] = ru["bounces_gathered"];
        e["residual"] = ru["residual"];
      }
      if (instance) e["instance_of"] = scene.objects[u.targets[0]].name;
      return e;
    };
    for (std::size_t i : u.targets) computed[i].push_back(entryFor(i, false));
    for (std::size_t i : u.instances) computed[i].push_back(entryFor(i, true));
    if (u.analytic) {
      for (std::size_t i : u.targets) {
        skipped[i].push_back({{"what", std::string(unitKindName(u.kind)) + ": shadow rays"},
                              {"why", "convex and isolated"}});
        if (u.kind == UnitKind::kInterreflected)
          skipped[i].push_back({{"what", "interreflection bounces"},
                                {"why", "convex and isolated: no ray can hit any surface"}});
      }
    } else if (u.kind == UnitKind::kInterreflected && run.status == "baked" &&
               run.bouncesGathered < u.maxBounces) {
      for (std::size_t i : u.targets)
        skipped[i].push_back({{"what", "bounces " + std::to_string(run.bouncesGathered + 1) + ".." +
                                           std::to_string(u.maxBounces)},
                              {"why", run.bounceStop}});
    }
  }

  // Objects: manifest and report entries.
  json manifestObjects = json::array(), reportObjects = json::array();
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    const ObjectPlan& p = plan.objects[i];
    const std::size_t owner = p.instanceOf == PlannedUnit::kNone ? i : p.instanceOf;
    json units = json::object();
    for (const PlannedUnit& u : plan.units)
      if (std::find(u.targets.begin(), u.targets.end(), owner) != u.targets.end())
        units[unitKindName(u.kind)] = u.id;
    json parts = json::array();
    std::size_t vertices = 0, triangles = 0;
    for (std::size_t k = 0; k < loaded[i].parts.size(); ++k) {
      const MeshObject& m = loaded[i].parts[k];
      const MeshObject& baked = loaded[owner].parts[k];
      parts.push_back({{"name", m.name},
                       {"pack_object", baked.name},
                       {"world_from_object", matrixJson(m.worldFromObject)}});
      vertices += m.vertexCount();
      triangles += m.triangleCount();
    }
    json mo = {{"name", o.name},
               {"hero", o.hero},
               {"units", units},
               {"parts", parts},
               {"baked_from_world", matrix3Json(p.bakedFromWorld)}};
    if (p.instanceOf != PlannedUnit::kNone) mo["instance_of"] = scene.objects[owner].name;
    manifestObjects.push_back(mo);

    json sk = skipped[i];
    if (!o.effects.allFrequency)
      sk.push_back({{"what", "wavelet transport"},
                    {"why", o.hero ? "not declared" : "not declared (not a hero)"}});
    if (o.effects.irradianceOnly())
      sk.push_back({{"what", "PRT transfer"}, {"why", "irradiance only: lit by the maps' SH"}});
    if (p.instanceOf != PlannedUnit::kNone)
      sk.push_back({{"what", "own bake"},
                    {"why", "instance of " + scene.objects[owner].name +
                                ": same mesh, differs by a rotation and uniform scale; its "
                                "lighting is rotated by baked_from_world at run time"}});
    reportObjects.push_back({{"name", o.name},
                             {"hero", o.hero},
                             {"mesh", o.mesh},
                             {"parts", loaded[i].parts.size()},
                             {"vertices", vertices},
                             {"triangles", triangles},
                             {"convex", p.convex},
                             {"convex_reason", p.convexReason},
                             {"isolated", p.isolated},
                             {"isolated_reason", p.isolationReason},
                             {"computed", computed[i]},
                             {"skipped", sk}});
  }

  SceneBakeOutcome out;
  out.manifestPath = manifestPath;
  out.reportPath = reportPath;
  out.unitsBaked = baked;
  out.unitsUpToDate = fresh;
  std::set<std::string> inputs = {scene.file};
  for (const LoadedObject& l : loaded) inputs.insert(l.inputFiles.begin(), l.inputFiles.end());
  for (const SceneEnvironment& e : scene.environments) inputs.insert(e.path);
  out.inputs.assign(inputs.begin(), inputs.end());

  const json manifest = {{"format", "penumbra-scene-manifest"},
                         {"version", 1},
                         {"tool", options.toolVersion},
                         {"scene", scene.name},
                         {"seed", scene.seed},
                         {"environments", manifestEnvs},
                         {"objects", manifestObjects},
                         {"units", manifestUnits}};
  const json report = {
      {"scene", scene.file},
      {"output_dir", options.outDir},
      {"units_baked", baked},
      {"units_up_to_date", fresh},
      {"environments", reportEnvs},
      {"units", reportUnits},
      {"objects", reportObjects},
      {"seconds", {{"import", importSeconds}, {"plan", planSeconds}, {"total", since(start)}}}};
  if (core::Status s = writeFileAtomic(reportPath, report.dump(2) + "\n"); !s) return s;
  if (core::Status s = writeFileAtomic(manifestPath, manifest.dump(2) + "\n"); !s) return s;
  return out;
}

}  // namespace penumbra::bake
