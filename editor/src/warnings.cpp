// Warnings for the artist (warnings.h).
#include "warnings.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace penumbra::editor {
namespace fs = std::filesystem;

std::vector<Warning> bakedSceneWarnings(const std::string& directory) {
  std::vector<Warning> out;
  std::error_code ec;
  const fs::path dir(directory);
  if (fs::is_regular_file(dir / "scene_report.json", ec)) {
    std::ifstream in(dir / "scene_report.json", std::ios::binary);
    const nlohmann::json report = nlohmann::json::parse(in, nullptr, false);
    if (report.is_discarded() || !report.is_object()) {
      out.push_back({"bake", "scene_report.json is not JSON: the bake's warnings are unknown"});
    } else if (report.contains("warnings") && report["warnings"].is_array()) {
      for (const auto& w : report["warnings"])
        if (w.is_string()) out.push_back({"bake", w.get<std::string>()});
    }
  }
  if (fs::is_regular_file(dir / "scene_manifest.json", ec)) {
    std::ifstream in(dir / "scene_manifest.json", std::ios::binary);
    const nlohmann::json manifest = nlohmann::json::parse(in, nullptr, false);
    if (!manifest.is_discarded() && manifest.contains("units") && manifest["units"].is_array()) {
      for (const auto& u : manifest["units"]) {
        if (!u.is_object() || !u.contains("file") || !u["file"].is_string()) continue;
        const fs::path pack = dir / u["file"].get<std::string>();
        const auto packTime = fs::last_write_time(pack, ec);
        if (ec) continue;
        if (!u.contains("inputs") || !u["inputs"].is_array()) continue;
        for (const auto& input : u["inputs"]) {
          if (!input.is_string()) continue;
          const auto t = fs::last_write_time(input.get<std::string>(), ec);
          if (ec) {
            out.push_back({"stale", u["file"].get<std::string>() + ": its input " +
                                        input.get<std::string>() + " is gone"});
          } else if (t > packTime) {
            out.push_back({"stale", u["file"].get<std::string>() + " is older than its input " +
                                        input.get<std::string>() + ": bake the scene again"});
          }
        }
      }
    }
  }
  return out;
}

std::vector<Warning> budgetWarnings(const scene::Scene& scene,
                                    const std::vector<ObjectError>& errors) {
  std::vector<Warning> out;
  const double budget = scene.chooserConfig().errorBudget;
  for (std::size_t i = 0; i < scene.drawableCount(); ++i) {
    const scene::DrawableInfo& d = scene.drawable(i);
    const bool own = i < errors.size() && errors[i].haveEstimate;
    const double e = own ? errors[i].estimate : d.estimatedError;
    if (d.path == scene::DrawnPath::kNone || e <= budget) continue;
    char buf[200];
    std::snprintf(buf, sizeof buf, ": drawn %s misses the error budget (%s %.4f > %.4f)%s",
                  scene::drawnPathName(d.path), own ? errors[i].model : "chooser's model", e,
                  budget,
                  d.decision.withinBudget ? "; the chooser has a path that meets it"
                                          : "; no baked path meets it");
    out.push_back({"budget", d.name + buf});
  }
  return out;
}

std::vector<Warning> mapWarnings(const std::string& path, const bake::EnvLoadStats& stats) {
  std::vector<Warning> out;
  const std::string name = fs::path(path).filename().string();
  if (stats.nonfiniteTexels)
    out.push_back({"map", name + ": " + std::to_string(stats.nonfiniteTexels) + " of " +
                              std::to_string(stats.texels) +
                              " texels are NaN or infinite (set to 0 for the preview)"});
  if (stats.negativeTexels)
    out.push_back({"map", name + ": " + std::to_string(stats.negativeTexels) + " of " +
                              std::to_string(stats.texels) +
                              " texels are negative (clamped to 0)"});
  return out;
}

}  // namespace penumbra::editor
