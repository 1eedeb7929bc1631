// penumbra-editor's panel column (Dear ImGui): scene and environment, view, effects, reference,
// warnings, the per-object table, lighting previews and performance. The column sits at the
// window's left edge (layout.h), scrolls, and its right edge drags its width; the 3D view is the
// rest of the window.
#include "editor_app.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace penumbra::editor {
namespace {

ImTextureID textureId(unsigned id) { return reinterpret_cast<ImTextureID>(std::uintptr_t(id)); }

}  // namespace

PlotMarker EditorApp::markerFor(const std::string& object) const {
  if (!scene_) return {};
  const auto i = scene_->scene().findDrawable(object);
  if (!i) return {};
  const scene::DrawableInfo& d = scene_->scene().drawable(*i);
  if (d.path == scene::DrawnPath::kWavelet) return {"wavelet_terms", std::to_string(d.terms)};
  if (d.path == scene::DrawnPath::kSh || d.path == scene::DrawnPath::kIrradiance)
    return {"sh_order", std::to_string(d.shOrder)};
  return {};
}

void EditorApp::drawUi() {
  refreshPreviews();
  refreshWarnings();
  const Region panel = panelRegion(windowW_, windowH_, panelWidth_);
  ImGui::SetNextWindowPos(ImVec2(0, 0), ImGuiCond_Always);
  // A width set by a script or a window resize is applied; one dragged by the user is kept.
  if (panel.width != uiPanelWidth_)
    ImGui::SetNextWindowSize(ImVec2(float(panel.width), float(panel.height)), ImGuiCond_Always);
  ImGui::SetNextWindowSizeConstraints(
      ImVec2(float(std::min(kMinPanelWidth, panel.width)), float(panel.height)),
      ImVec2(float(std::max(windowW_ - kMinViewWidth, 1)), float(panel.height)));
  ImGui::Begin("Penumbra editor", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse |
                   ImGuiWindowFlags_NoBringToFrontOnFocus);
  // The right edge's drag resizes the column (Always above re-applies the kept width).
  panelWidth_ = clampPanelWidth(int(ImGui::GetWindowWidth()), windowW_);
  uiPanelWidth_ = panelWidth_;

  if (ImGui::CollapsingHeader("Scene", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::InputText("scene", scenePath_, sizeof scenePath_);
    ImGui::SameLine();
    if (ImGui::Button("Open")) note(openScene(scenePath_));
    ImGui::InputText("map", envPath_, sizeof envPath_);
    ImGui::SameLine();
    if (ImGui::Button("Load")) note(openEnvironment(envPath_));
    if (!envChoices_.empty() && ImGui::BeginCombo("maps here", envPath_)) {
      for (const std::string& e : envChoices_) {
        if (ImGui::Selectable(e.c_str(), e == envPath_)) note(openEnvironment(e));
      }
      ImGui::EndCombo();
    }
    if (scene_ && scene_->isBakedScene() &&
        ImGui::BeginCombo("environment", scene_->scene().currentEnvironment().c_str())) {
      for (const std::string& e : scene_->bakedEnvironments()) {
        if (ImGui::Selectable(e.c_str(), e == scene_->scene().currentEnvironment())) {
          note(scene_->setBakedEnvironment(e));
          previewDirty_ = true;
        }
      }
      ImGui::EndCombo();
    }
    ImGui::TextDisabled("drop a .pnb/mesh or an .exr/.hdr on the window");
    if (scene_) {
      ImGui::TextWrapped("%zu objects, %zu triangles, SH order %d, window %s %.3g",
                         scene_->objects().size(), scene_->triangles(), scene_->lightingOrder(),
                         core::shWindowName(scene_->window().shape), scene_->window().width);
    }
    ImGui::InputText("scene file", sceneFile_, sizeof sceneFile_);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("the scene JSON the bake read: its \"lighting\" holds the setup below");
    if (ImGui::Button("Save lighting")) note(saveLighting(sceneFile_));
    ImGui::SameLine();
    if (ImGui::Button("Load lighting")) note(loadLighting(sceneFile_));
    if (!status_.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "%s", status_.c_str());
  }

  if (ImGui::CollapsingHeader("View", ImGuiTreeNodeFlags_DefaultOpen)) {
    float rot = float(settings_.rotateYDeg);
    if (ImGui::SliderFloat("env rotation", &rot, -180, 180, "%.1f deg")) settings_.rotateYDeg = rot;
    if (ImGui::InputFloat("rotation (deg)", &rot, 1, 15, "%.3f")) settings_.rotateYDeg = rot;
    float ev = float(settings_.tone.exposureEv);
    if (ImGui::DragFloat("exposure (EV)", &ev, 0.05f, -10, 10, "%.2f"))
      settings_.tone.exposureEv = ev;
    int curve = settings_.tone.curve == gl::ToneCurve::kAces       ? 0
                : settings_.tone.curve == gl::ToneCurve::kReinhard ? 1
                                                                   : 2;
    if (ImGui::Combo("tone", &curve, "aces\0reinhard\0clamp\0")) {
      settings_.tone.curve = curve == 0   ? gl::ToneCurve::kAces
                             : curve == 1 ? gl::ToneCurve::kReinhard
                                          : gl::ToneCurve::kClamp;
    }
    ImGui::Checkbox("environment background", &settings_.envBackground);
    if (ImGui::Button("Reset camera")) {
      settings_.autoCamera = true;
      reframe();
    }
    ImGui::SameLine();
    ImGui::TextDisabled("(?)");
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip(
          "on the view: drag orbits, right or shift drag pans, wheel zooms, alt drag "
          "rotates the map");
    ImGui::InputText("png", shotPath_, sizeof shotPath_);
    ImGui::SameLine();
    if (ImGui::Button("Screenshot")) note(screenshot(shotPath_));
  }

  if (ImGui::CollapsingHeader("Effects", ImGuiTreeNodeFlags_DefaultOpen)) {
    const bool pack = scene_ && scene_->isPack();
    ImGui::BeginDisabled(!pack);
    ImGui::Checkbox("shadows (off: unshadowed SH irradiance)", &settings_.effects.shadows);
    ImGui::EndDisabled();
    ImGui::BeginDisabled(!(scene_ && scene_->hasWaveletObjects()));
    ImGui::Checkbox("all-frequency (wavelets; off: SH fallback)", &settings_.effects.allFrequency);
    ImGui::EndDisabled();
    ImGui::TextDisabled("interreflection: as baked (a pack holds one transfer)");
  }

  drawReferencePanel();
  drawMaterialPanel();
  drawWarnings();

  if (ImGui::CollapsingHeader("Objects", ImGuiTreeNodeFlags_DefaultOpen) && scene_) {
    drawObjectTable();
  }

  if (ImGui::CollapsingHeader("Lighting", ImGuiTreeNodeFlags_DefaultOpen)) {
    if (original_.id()) {
      const float w = std::min(ImGui::GetContentRegionAvail().x, 384.0f);
      ImGui::TextUnformatted("map (world frame, rotated)");
      ImGui::Image(textureId(original_.id()), ImVec2(w, w / 2));
      ImGui::Text("SH order %d reconstruction (windowed)", scene_->lightingOrder());
      ImGui::Image(textureId(reconstruction_.id()), ImVec2(w, w / 2));
    } else {
      ImGui::TextDisabled("no environment map loaded");
    }
  }

  if (ImGui::CollapsingHeader("Match photo")) matchPhoto_.draw(scene_.get(), settings_.camera);

  if (ImGui::CollapsingHeader("Performance", ImGuiTreeNodeFlags_DefaultOpen)) {
    std::vector<float> ms(frameMs_.begin(), frameMs_.end());
    const float last = ms.empty() ? 0.0f : ms.back();
    const float top = ms.empty() ? 1.0f : *std::max_element(ms.begin(), ms.end());
    char label[64];
    std::snprintf(label, sizeof label, "%.2f ms", double(last));
    ImGui::PlotLines("frame time", ms.data(), int(ms.size()), 0, label, 0.0f, top * 1.2f,
                     ImVec2(0, 60));
    ImGui::Text("view %dx%d, mean %.2f ms over %zu frames", viewWidth(), viewHeight(),
                meanFrameMs(), frameCount_);
    if (accuracy_.empty()) {
      ImGui::TextWrapped(
          "accuracy vs time: --accuracy DIR or script 'accuracy DIR' "
          "(penumbra-bench accuracy --out DIR)");
    } else {
      const std::vector<ObjectInfo> objects =
          scene_ ? scene_->objects() : std::vector<ObjectInfo>();
      const std::string name = selected_ >= 0 && std::size_t(selected_) < objects.size()
                                   ? objects[std::size_t(selected_)].name
                                   : "";
      bool matched = false;
      const std::vector<AccuracyCurve> curves = curvesForObject(accuracy_, name, &matched);
      ImGui::TextWrapped("accuracy vs time, %s: %s", accuracyDir_.c_str(),
                         matched ? ("object '" + name + "'").c_str()
                                 : "no rows name the selected object; all rows");
      drawAccuracyPlot(curves, markerFor(name), &plot_);
    }
  }
  ImGui::End();
}

void EditorApp::drawReferencePanel() {
  if (!ImGui::CollapsingHeader("Reference", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ImGui::TextWrapped(
      "Ray-traced ground truth: direct shadowed diffuse light, one ray per cube texel per vertex "
      "(Embree, in the background).");
  bool on = errors_.referenceOn();
  ImGui::BeginDisabled(!(scene_ && scene_->hasEnvironment()));
  if (ImGui::Checkbox("reference", &on) && scene_) {
    errors_.setReference(on, scene_->scene());
    if (!on) viewMode_ = ViewMode::kDrawn;
  }
  ImGui::EndDisabled();
  if (!errors_.referenceOn()) return;
  const ReferenceSnapshot& r = errors_.reference();
  ImGui::ProgressBar(float(r.fraction()), ImVec2(-1, 0));
  ImGui::Text("cube 6x%d^2, %zu of %zu texels, %.3g Mrays in %.1f s", r.cubeSize, r.texelsDone,
              r.texelCount, double(r.rays) * 1e-6, r.seconds);
  int mode = int(viewMode_);
  ImGui::RadioButton("drawn", &mode, int(ViewMode::kDrawn));
  ImGui::SameLine();
  ImGui::RadioButton("reference", &mode, int(ViewMode::kReference));
  ImGui::SameLine();
  ImGui::RadioButton("difference", &mode, int(ViewMode::kDifference));
  ImGui::SameLine();
  ImGui::RadioButton("split", &mode, int(ViewMode::kSplit));
  viewMode_ = ViewMode(mode);
  if (viewMode_ == ViewMode::kDifference) {
    ImGui::SliderFloat("heat scale", &heatScale_, 0.01f, 1.0f, "%.2f",
                       ImGuiSliderFlags_Logarithmic);
    ImGui::TextDisabled("|drawn - reference| / mean reference: black 0, red >= scale");
  }
  if (viewMode_ == ViewMode::kSplit) ImGui::TextDisabled("left: drawn, right: reference");
}

void EditorApp::drawWarnings() {
  if (warnings_.empty()) return;
  char header[64];
  std::snprintf(header, sizeof header, "Warnings (%zu)###warnings", warnings_.size());
  if (!ImGui::CollapsingHeader(header, ImGuiTreeNodeFlags_DefaultOpen)) return;
  for (const Warning& w : warnings_) {
    ImGui::TextColored(ImVec4(1, 0.75f, 0.3f, 1), "%s:", w.kind.c_str());
    ImGui::SameLine();
    ImGui::TextWrapped("%s", w.text.c_str());
  }
}

}  // namespace penumbra::editor
