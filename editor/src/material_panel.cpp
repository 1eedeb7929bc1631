// The editor's "Materials" panel: an albedo picker per object whose albedo the pack's
// parameterized re-shading expression keeps editable (Séquin & Smyrl 1989; runtime/reshade.h).
// An edit goes through scene::Scene::setEditableAlbedo — the rows that depend on it re-evaluated
// and re-uploaded, interreflections included, no re-bake — and the panel says what it cost.
// Script: `albedo NAME R G B` does the same (docs/EDITOR.md).
#include <imgui.h>

#include <chrono>
#include <cstdio>
#include <string>

#include "editor_app.h"

namespace penumbra::editor {

core::Status EditorApp::setAlbedo(const std::string& name, const glm::vec3& rho) {
  if (!scene_) return core::Status::usage("albedo: no scene is open");
  scene::Scene& s = scene_->scene();
  for (const scene::EditableAlbedo& e : s.editableAlbedos()) {
    if (e.name != name) continue;
    const auto t0 = std::chrono::steady_clock::now();
    runtime::ReshadeUpdateStats st;
    if (core::Status r = s.setEditableAlbedo(e.drawable, rho, &st); !r) return r;
    lastAlbedoEdit_.rows = st.rowsEvaluated;
    lastAlbedoEdit_.terms = st.termsEvaluated;
    lastAlbedoEdit_.ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return core::Status::ok();
  }
  return core::Status::usage("albedo: '" + name +
                             "' has no editable albedo (bake it with penumbra-bake reshade "
                             "--editable)");
}

void EditorApp::drawMaterialPanel() {
  if (!scene_) return;
  const std::vector<scene::EditableAlbedo> editable = scene_->scene().editableAlbedos();
  if (editable.empty()) return;
  if (!ImGui::CollapsingHeader("Materials (re-shading)", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ImGui::TextDisabled("albedos kept editable by the bake; interreflections follow");
  for (const scene::EditableAlbedo& e : editable) {
    float rgb[3] = {e.albedo.r, e.albedo.g, e.albedo.b};
    // Linear reflectance, as the bake and the pack store it (no sRGB curve on the numbers).
    if (ImGui::ColorEdit3(e.name.c_str(), rgb, ImGuiColorEditFlags_Float)) {
      note(setAlbedo(e.name, glm::vec3(rgb[0], rgb[1], rgb[2])));
    }
  }
  if (lastAlbedoEdit_.ms >= 0)
    ImGui::Text("last edit: %zu rows, %zu terms re-evaluated in %.3f ms", lastAlbedoEdit_.rows,
                lastAlbedoEdit_.terms, lastAlbedoEdit_.ms);
}

}  // namespace penumbra::editor
