// Reading and writing the scene file's "lighting" object (lighting_setup.h).
#include "lighting_setup.h"

#include <penumbra/bake/atomic_file.h>
#include <penumbra/bake/input_file.h>

#include <nlohmann/json.hpp>

#include <cmath>

namespace penumbra::editor {
namespace {

using Json = nlohmann::ordered_json;
constexpr std::uint64_t kMaxSceneFileBytes = 64ull << 20;

core::Expected<Json> readScene(const std::string& path) {
  std::string text;
  if (core::Status st = bake::readInputFile(path, &text, kMaxSceneFileBytes); !st) return st;
  Json j = Json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object())
    return core::Status::invalid(path + ": not a JSON object (a penumbra-bake scene file)");
  return j;
}

core::Status bad(const std::string& path, const std::string& key, const std::string& what) {
  return core::Status::invalid(path + ": /lighting" + key + ": " + what);
}

}  // namespace

core::Expected<std::optional<LightingSetup>> readLightingSetup(const std::string& path) {
  auto scene = readScene(path);
  if (!scene) return scene.status();
  if (!scene->contains("lighting")) return std::optional<LightingSetup>();
  const Json& l = (*scene)["lighting"];
  if (!l.is_object()) return bad(path, "", "must be an object");
  LightingSetup s;
  for (const auto& [key, value] : l.items()) {
    if (key == "environment" || key == "map" || key == "tone") {
      if (!value.is_string() || value.get<std::string>().empty())
        return bad(path, "/" + key, "must be a non-empty string");
      (key == "environment" ? s.environment
       : key == "map"       ? s.map
                            : s.tone) = value.get<std::string>();
    } else if (key == "rotation_y_deg" || key == "exposure_ev") {
      if (!value.is_number() || !std::isfinite(value.get<double>()))
        return bad(path, "/" + key, "must be a finite number");
      (key == "rotation_y_deg" ? s.rotationYDeg : s.exposureEv) = value.get<double>();
    } else if (key == "overrides") {
      if (!value.is_object()) return bad(path, "/overrides", "must be an object");
      for (const auto& [name, o] : value.items()) {
        if (!o.is_string()) return bad(path, "/overrides/" + name, "must be a string");
        s.overrides.emplace_back(name, o.get<std::string>());
      }
    } else {
      return bad(path, "/" + key, "unknown key");
    }
  }
  if (!s.environment.empty() && !s.map.empty())
    return bad(path, "", "give \"environment\" or \"map\", not both");
  if (s.tone != "aces" && s.tone != "reinhard" && s.tone != "clamp")
    return bad(path, "/tone", "must be aces, reinhard or clamp");
  return std::optional<LightingSetup>(std::move(s));
}

core::Status writeLightingSetup(const std::string& path, const LightingSetup& s) {
  auto scene = readScene(path);
  if (!scene) return scene.status();
  Json l = Json::object();
  if (!s.environment.empty()) l["environment"] = s.environment;
  if (!s.map.empty()) l["map"] = s.map;
  l["rotation_y_deg"] = s.rotationYDeg;
  l["exposure_ev"] = s.exposureEv;
  l["tone"] = s.tone;
  Json o = Json::object();
  for (const auto& [name, text] : s.overrides) o[name] = text;
  if (!o.empty()) l["overrides"] = o;
  (*scene)["lighting"] = l;
  return bake::writeFileAtomic(path, scene->dump(2) + "\n");
}

}  // namespace penumbra::editor
