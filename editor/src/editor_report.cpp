// penumbra-editor's files: the per-object report of script `report` (what the tests read), and
// the lighting setup saved to and loaded from the scene file (lighting_setup.h).
#include "editor_app.h"

#include <penumbra/bake/atomic_file.h>
#include <penumbra/core/rotation.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>

namespace penumbra::editor {

void EditorApp::refreshWarnings() {
  warnings_ = sceneWarnings_;
  if (!scene_) return;
  for (Warning& w : budgetWarnings(scene_->scene(), errors_.errors()))
    warnings_.push_back(std::move(w));
  if (!scene_->environmentPath().empty())
    for (Warning& w : mapWarnings(scene_->environmentPath(), scene_->mapStats()))
      warnings_.push_back(std::move(w));
}

core::Status EditorApp::writeReport(const std::string& path) const {
  using nlohmann::json;
  json objects = json::array();
  if (scene_) {
    const scene::Scene& s = scene_->scene();
    const std::vector<ObjectError>& errors = errors_.errors();
    for (std::size_t i = 0; i < s.drawableCount(); ++i) {
      const scene::DrawableInfo& d = s.drawable(i);
      json o = {{"name", d.name},
                {"path", scene::drawnPathName(d.path)},
                {"sh_order", d.shOrder},
                {"terms", d.terms},
                {"vertices", d.vertices},
                {"chooser_error", d.estimatedError},
                {"cost_model_ms", d.estimatedCostMs}};
      if (i < errors.size()) {
        const ObjectError& e = errors[i];
        if (e.haveEstimate)
          o["estimate"] = {{"model", e.model},
                           {"total", e.estimate},
                           {"truncation", e.truncation},
                           {"tail", e.tail}};
        if (e.haveMeasured)
          o["measured"] = {{"error", e.measured}, {"reference_fraction", e.referenceFraction}};
        if (e.measuredMs >= 0) o["cost_measured_ms"] = e.measuredMs;
      }
      objects.push_back(o);
    }
  }
  json warnings = json::array();
  for (const Warning& w : warnings_) warnings.push_back({{"kind", w.kind}, {"text", w.text}});
  const ReferenceSnapshot& r = errors_.reference();
  const Region v = viewRegion();
  json report = {{"objects", objects},
                 {"warnings", warnings},
                 {"reference",
                  {{"on", errors_.referenceOn()},
                   {"cube", r.cubeSize},
                   {"texels_done", r.texelsDone},
                   {"texel_count", r.texelCount},
                   {"rays", r.rays},
                   {"seconds", r.seconds}}},
                 {"layout",
                  {{"window", {windowW_, windowH_}},
                   {"panel_width", panelWidth()},
                   {"view_region", {v.x, v.y, v.width, v.height}},
                   {"view_size", {viewWidth(), viewHeight()}}}},
                 {"view_mode", viewModeName(viewMode_)},
                 {"environment", scene_ ? scene_->scene().currentEnvironment() : ""},
                 {"rotation_y_deg", settings_.rotateYDeg},
                 {"exposure_ev", settings_.tone.exposureEv}};
  return bake::writeFileAtomic(path, report.dump(2) + "\n");
}

core::Status EditorApp::saveLighting(const std::string& sceneFile) {
  if (!scene_) return core::Status::usage("save-lighting: open a scene first");
  LightingSetup s;
  if (!scene_->environmentPath().empty()) {
    // Relative to the scene file when it lies below the scene file's directory.
    const std::filesystem::path base = std::filesystem::absolute(sceneFile).parent_path();
    const std::filesystem::path map = std::filesystem::absolute(scene_->environmentPath());
    const std::filesystem::path rel = map.lexically_relative(base);
    s.map = !rel.empty() && *rel.begin() != ".." ? rel.string() : map.string();
  } else {
    s.environment = scene_->scene().currentEnvironment();
  }
  s.rotationYDeg = settings_.rotateYDeg;
  s.exposureEv = settings_.tone.exposureEv;
  s.tone = settings_.tone.curve == gl::ToneCurve::kAces       ? "aces"
           : settings_.tone.curve == gl::ToneCurve::kReinhard ? "reinhard"
                                                              : "clamp";
  for (const ObjectInfo& o : scene_->objects())
    if (o.overrideText != "default") s.overrides.emplace_back(o.name, o.overrideText);
  if (core::Status st = writeLightingSetup(sceneFile, s); !st) return st;
  setSceneFile(sceneFile);
  return core::Status::ok();
}

core::Status EditorApp::loadLighting(const std::string& sceneFile, bool missingIsError) {
  if (!scene_) return core::Status::usage("load-lighting: open a scene first");
  auto setup = readLightingSetup(sceneFile);
  if (!setup) return setup.status();
  if (!*setup) {
    setSceneFile(sceneFile);
    return missingIsError ? core::Status::invalid(sceneFile + ": has no \"lighting\" to load")
                          : core::Status::ok();
  }
  const LightingSetup& s = **setup;
  if (!s.map.empty()) {
    const std::filesystem::path p(s.map);
    const std::string map =
        p.is_absolute() ? s.map : (std::filesystem::path(sceneFile).parent_path() / p).string();
    if (core::Status st = openEnvironment(map); !st) return st;
  } else if (!s.environment.empty()) {
    if (core::Status st = scene_->setBakedEnvironment(s.environment); !st)
      return core::Status(st.errorClass(), sceneFile + ": /lighting/environment: " + st.message());
    previewDirty_ = true;
  }
  settings_.rotateYDeg = s.rotationYDeg;
  settings_.tone.exposureEv = s.exposureEv;
  settings_.tone.curve = s.tone == "aces"       ? gl::ToneCurve::kAces
                         : s.tone == "reinhard" ? gl::ToneCurve::kReinhard
                                                : gl::ToneCurve::kClamp;
  if (core::Status st = scene_->setPolicy("baked"); !st) return st;
  for (const auto& [name, text] : s.overrides)
    if (core::Status st = scene_->applyOverride(name, text); !st)
      return core::Status(st.errorClass(),
                          sceneFile + ": /lighting/overrides/" + name + ": " + st.message());
  setSceneFile(sceneFile);
  return core::Status::ok();
}

}  // namespace penumbra::editor
