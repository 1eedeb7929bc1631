// Scene bake, stage 4: the manifests and the report (scene_bake_stages.h). scene_manifest.pnb is
// what the runtime reads (pack format 1.2 scene chunks, no JSON in a game); scene_manifest.json
// says the same for people and keeps the content hashes the next incremental bake compares.
#include "scene_bake_stages.h"

#include <penumbra/bake/atomic_file.h>
#include <penumbra/bake/pack_writer.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

namespace penumbra::bake::detail {
namespace {

SceneUnitKind unitKindOf(const std::string& kind) {
  if (kind == "environment") return SceneUnitKind::kEnvironment;
  if (kind == "shadowed") return SceneUnitKind::kShadowed;
  if (kind == "interreflected") return SceneUnitKind::kInterreflected;
  if (kind == "wavelet") return SceneUnitKind::kWavelet;
  return SceneUnitKind::kMesh;
}

}  // namespace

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

core::Expected<std::uint32_t> packHeaderCrc(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char b[64] = {};
  if (!in.read(reinterpret_cast<char*>(b), sizeof b))
    return core::Status::io(path + ": cannot read its pack header");
  return std::uint32_t(b[60]) | std::uint32_t(b[61]) << 8 | std::uint32_t(b[62]) << 16 |
         std::uint32_t(b[63]) << 24;
}

core::Status writeManifests(const BakeContext& c, const ScenePlan& plan,
                            const std::vector<UnitRecord>& units,
                            const std::map<std::size_t, json>& computed,
                            const std::map<std::size_t, json>& skipped, const json& reportIn) {
  const SceneDesc& scene = c.scene;
  PackSceneDesc bin;
  bin.name = scene.name;
  bin.seed = scene.seed;
  json manifestUnits = json::array(), manifestEnvs = json::array();
  std::map<std::string, std::uint32_t> unitIndex;
  for (const UnitRecord& u : units) {
    unitIndex[u.id] = std::uint32_t(bin.units.size());
    bin.units.push_back({u.id, unitKindOf(u.kind), u.file, u.headerCrc});
    json j = {{"id", u.id},
              {"kind", u.kind},
              {"file", u.file},
              {"hash", u.hash},
              {"output_hash", u.outputHash},
              {"header_crc", u.headerCrc},
              {"inputs", u.inputs}};
    if (!u.settings.is_null()) {
      j["settings"] = u.settings;
      j["targets"] = u.targets;
      j["ray_scene"] = u.raySceneNames;
      j["instances"] = u.instances;
    }
    manifestUnits.push_back(j);
  }
  for (const SceneEnvironment& e : scene.environments) {
    const std::string source = std::filesystem::path(e.path).filename().string();
    bin.environments.push_back({e.name, source, unitIndex.at("env." + e.name)});
    manifestEnvs.push_back(
        {{"name", e.name}, {"source", source}, {"file", "env." + e.name + ".pnb"}});
  }

  json manifestObjects = json::array(), reportObjects = json::array();
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    const ObjectPlan& p = plan.objects[i];
    const std::size_t owner = p.instanceOf == PlannedUnit::kNone ? i : p.instanceOf;
    PackSceneObject bo;
    bo.name = o.name;
    bo.hero = o.hero;
    bo.bakedFromWorld = p.bakedFromWorld;
    json unitsOf = json::object();
    for (const PlannedUnit& u : plan.units) {
      if (std::find(u.targets.begin(), u.targets.end(), owner) == u.targets.end()) continue;
      unitsOf[unitKindName(u.kind)] = u.id;
      const std::uint32_t k = unitIndex.at(u.id);
      if (u.kind == UnitKind::kWavelet)
        bo.waveletUnit = k;
      else if (u.kind == UnitKind::kMesh)
        bo.meshUnit = k;
      else
        bo.shUnit = k;
    }
    json parts = json::array();
    std::size_t vertices = 0, triangles = 0;
    for (std::size_t k = 0; k < c.loaded[i].parts.size(); ++k) {
      const MeshObject& m = c.loaded[i].parts[k];
      const MeshObject& baked = c.loaded[owner].parts[k];
      parts.push_back({{"name", m.name},
                       {"pack_object", baked.name},
                       {"world_from_object", matrixJson(m.worldFromObject)}});
      bo.parts.push_back({m.name, baked.name, m.worldFromObject});
      vertices += m.vertexCount();
      triangles += m.triangleCount();
    }
    json mo = {{"name", o.name},
               {"hero", o.hero},
               {"units", unitsOf},
               {"parts", parts},
               {"baked_from_world", matrix3Json(p.bakedFromWorld)}};
    if (p.instanceOf != PlannedUnit::kNone) {
      mo["instance_of"] = scene.objects[owner].name;
      bo.instanceOf = scene.objects[owner].name;
    }
    manifestObjects.push_back(mo);
    bin.objects.push_back(std::move(bo));

    json sk = skipped.at(i);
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
                             {"parts", c.loaded[i].parts.size()},
                             {"vertices", vertices},
                             {"triangles", triangles},
                             {"convex", p.convex},
                             {"convex_reason", p.convexReason},
                             {"isolated", p.isolated},
                             {"isolated_reason", p.isolationReason},
                             {"computed", computed.at(i)},
                             {"skipped", sk}});
  }

  json report = reportIn;
  report["objects"] = reportObjects;
  const json manifest = {{"format", "penumbra-scene-manifest"},
                         {"version", 2},
                         {"tool", c.options.toolVersion},
                         {"scene", scene.name},
                         {"seed", scene.seed},
                         {"binary", "scene_manifest.pnb"},
                         {"environments", manifestEnvs},
                         {"objects", manifestObjects},
                         {"units", manifestUnits}};
  PackBuilder pack;
  if (core::Status s = pack.setScene(std::move(bin)); !s) return s;
  if (core::Status s = pack.setMetadataJson(
          json({{"tool", c.options.toolVersion}, {"kind", "scene manifest"}}).dump());
      !s)
    return s;
  if (core::Status s = writeFileAtomic(c.path("scene_report.json"), report.dump(2) + "\n"); !s)
    return s;
  // The binary manifest last but one and the JSON last: the JSON's hashes say what is up to date.
  if (core::Status s = pack.write(c.path("scene_manifest.pnb")); !s) return s;
  return writeFileAtomic(c.path("scene_manifest.json"), manifest.dump(2) + "\n");
}

}  // namespace penumbra::bake::detail
