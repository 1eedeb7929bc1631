// penumbra-editor's Dear ImGui panels: scene and environment, view, effects, per-object paths,
// lighting previews and performance. Panels whose data source is not in the tree yet say so.
#include "editor_app.h"

#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <vector>

namespace penumbra::editor {
namespace {

void notAvailable(const char* what) { ImGui::TextDisabled("%s: not available yet", what); }

ImTextureID textureId(unsigned id) { return reinterpret_cast<ImTextureID>(std::uintptr_t(id)); }

}  // namespace

void EditorApp::drawUi() {
  refreshPreviews();
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(380, 0), ImGuiCond_FirstUseEver);
  ImGui::Begin("Penumbra editor");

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
    ImGui::TextDisabled("drop a .pnb/mesh or an .exr/.hdr on the window");
    if (scene_) {
      ImGui::Text("%zu objects, %zu triangles, SH order %d, window %s %.3g",
                  scene_->objects().size(), scene_->triangles(), scene_->lightingOrder(),
                  core::shWindowName(scene_->window().shape), scene_->window().width);
    }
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
    ImGui::TextDisabled("drag: orbit, right/shift: pan, wheel: zoom, alt: rotate map");
    ImGui::InputText("png", shotPath_, sizeof shotPath_);
    ImGui::SameLine();
    if (ImGui::Button("Screenshot")) note(screenshot(shotPath_));
  }

  if (ImGui::CollapsingHeader("Effects", ImGuiTreeNodeFlags_DefaultOpen)) {
    const bool pack = scene_ && scene_->isPack();
    ImGui::BeginDisabled(!pack);
    ImGui::Checkbox("shadows (off: unshadowed SH irradiance)", &settings_.effects.shadows);
    ImGui::EndDisabled();
    ImGui::BeginDisabled(true);
    ImGui::Checkbox("interreflection", &settings_.effects.interreflection);
    ImGui::Checkbox("all-frequency (wavelets)", &settings_.effects.allFrequency);
    ImGui::EndDisabled();
    notAvailable("interreflection toggle (a pack holds one transfer)");
    notAvailable("all-frequency (no wavelet transport in packs)");
  }

  if (ImGui::CollapsingHeader("Objects", ImGuiTreeNodeFlags_DefaultOpen) && scene_) {
    float budget = float(scene_->errorBudget());
    if (ImGui::DragFloat("error budget", &budget, 0.0005f, 0.0001f, 1, "%.4f") && budget > 0)
      note(scene_->setErrorBudget(budget));
    ImGui::TextDisabled("error: relative L2 of exit radiance, unshadowed model (PATH_CHOICE.md)");
    const std::vector<ObjectInfo> objects = scene_->objects(settings_, viewHeight());
    if (ImGui::BeginTable("objects", 6, ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg)) {
      ImGui::TableSetupColumn("object");
      ImGui::TableSetupColumn("path");
      ImGui::TableSetupColumn("cost");
      ImGui::TableSetupColumn("error");
      ImGui::TableSetupColumn("chooser");
      ImGui::TableSetupColumn("override");
      ImGui::TableHeadersRow();
      for (std::size_t i = 0; i < objects.size(); ++i) {
        const ObjectInfo& o = objects[i];
        ImGui::PushID(int(i));
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(o.name.c_str());
        ImGui::TableNextColumn();
        if (scene_->isPack()) {
          ImGui::Text("SH %d (baked %d)", o.drawnOrder, o.bakedOrder);
        } else {
          ImGui::Text("SH irr. %d", o.drawnOrder);
        }
        ImGui::TableNextColumn();
        // Multiply-adds per frame per channel of the per-vertex dot product.
        if (o.haveEstimate) {
          ImGui::Text("%.4f ms", o.drawnCostMs);
        } else {
          ImGui::TextDisabled("n/a");
        }
        ImGui::TableNextColumn();
        if (o.haveEstimate) {
          ImGui::Text("%.4f", o.drawnError);
          if (ImGui::IsItemHovered()) {
            ImGui::SetTooltip("chooser: %s %d%s, error %.4f, %.4f ms, %.0f px%s\n%s",
                              runtime::lightingPathName(o.choice.path),
                              o.choice.path == runtime::LightingPath::kSh ? o.choice.shOrder
                                                                          : int(o.choice.terms),
                              o.choice.path == runtime::LightingPath::kSh ? "" : " terms",
                              o.choice.estimatedError, o.choice.estimatedCostMs, o.screenPixels,
                              o.choice.withinBudget ? "" : " (over budget)",
                              o.choice.reason.c_str());
          }
        } else {
          ImGui::TextDisabled("n/a");
        }
        ImGui::TableNextColumn();
        if (o.haveEstimate) {
          ImGui::Text(
              "%s %d", runtime::lightingPathName(o.choice.path),
              o.choice.path == runtime::LightingPath::kSh ? o.choice.shOrder : int(o.choice.terms));
        } else {
          ImGui::TextDisabled("n/a");
        }
        ImGui::TableNextColumn();
        if (scene_->isPack()) {
          std::vector<std::string> names{"auto"};
          for (int n = 1; n <= o.bakedOrder; ++n) names.push_back("sh " + std::to_string(n));
          int current = o.overrideOrder;
          ImGui::SetNextItemWidth(80);
          if (ImGui::BeginCombo("##ovr", names[std::size_t(current)].c_str())) {
            for (int n = 0; n <= o.bakedOrder; ++n) {
              if (ImGui::Selectable(names[std::size_t(n)].c_str(), n == current))
                note(scene_->overrideOrder(o.name, n));
            }
            ImGui::EndCombo();
          }
        }
        ImGui::PopID();
      }
      ImGui::EndTable();
    }
  }

  if (ImGui::CollapsingHeader("Lighting", ImGuiTreeNodeFlags_DefaultOpen)) {
    if (original_.id()) {
      ImGui::TextUnformatted("map (world frame, rotated)");
      ImGui::Image(textureId(original_.id()), ImVec2(192, 96));
      ImGui::Text("SH order %d reconstruction (windowed)", scene_->lightingOrder());
      ImGui::Image(textureId(reconstruction_.id()), ImVec2(192, 96));
    } else {
      ImGui::TextDisabled("no environment map loaded");
    }
  }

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
    notAvailable("accuracy vs time curve (penumbra-bench accuracy CSVs)");
  }
  ImGui::End();
}

}  // namespace penumbra::editor
