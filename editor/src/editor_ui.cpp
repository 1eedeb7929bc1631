// penumbra-editor's Dear ImGui panels: scene and environment, view, effects, per-object paths,
// lighting previews and performance. Panels whose data source is not in the tree yet say so.
#include "editor_app.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace penumbra::editor {
namespace {

void notAvailable(const char* what) { ImGui::TextDisabled("%s: not available yet", what); }

ImTextureID textureId(unsigned id) { return reinterpret_cast<ImTextureID>(std::uintptr_t(id)); }

// Log-log plot of relative error against frame time, one colour per knob.
void accuracyPlot(const std::vector<AccuracyCurve>& curves) {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const AccuracyCurve& c : curves) {
    for (const AccuracyPoint& p : c.points) {
      if (p.frameMs <= 0 || p.errorVertex <= 0) continue;
      x0 = std::min(x0, std::log10(p.frameMs));
      x1 = std::max(x1, std::log10(p.frameMs));
      y0 = std::min(y0, std::log10(p.errorVertex));
      y1 = std::max(y1, std::log10(p.errorVertex));
    }
  }
  if (x0 > x1) {
    ImGui::TextDisabled("no points with frame_ms > 0 and error > 0");
    return;
  }
  if (x1 - x0 < 1e-6) x1 = x0 + 1, x0 -= 1;
  if (y1 - y0 < 1e-6) y1 = y0 + 1, y0 -= 1;
  const ImVec2 size(360, 200), at = ImGui::GetCursorScreenPos();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(at, ImVec2(at.x + size.x, at.y + size.y), IM_COL32(25, 25, 30, 255));
  auto map = [&](double lx, double ly) {
    return ImVec2(float(at.x + 8 + (lx - x0) / (x1 - x0) * (size.x - 16)),
                  float(at.y + size.y - 8 - (ly - y0) / (y1 - y0) * (size.y - 16)));
  };
  const ImU32 colours[] = {IM_COL32(255, 120, 80, 255),  IM_COL32(90, 200, 255, 255),
                           IM_COL32(140, 230, 120, 255), IM_COL32(240, 210, 80, 255),
                           IM_COL32(220, 130, 240, 255), IM_COL32(200, 200, 200, 255)};
  for (std::size_t k = 0; k < curves.size(); ++k) {
    std::vector<ImVec2> pts;
    for (const AccuracyPoint& p : curves[k].points)
      if (p.frameMs > 0 && p.errorVertex > 0)
        pts.push_back(map(std::log10(p.frameMs), std::log10(p.errorVertex)));
    std::sort(pts.begin(), pts.end(), [](const ImVec2& a, const ImVec2& b) { return a.x < b.x; });
    const ImU32 col = colours[k % 6];
    for (std::size_t i = 0; i < pts.size(); ++i) {
      dl->AddCircleFilled(pts[i], 2.5f, col);
      if (i) dl->AddLine(pts[i - 1], pts[i], col);
    }
  }
  ImGui::Dummy(size);
  ImGui::TextDisabled("x: frame ms 10^%.1f..10^%.1f, y: vertex rel. L2 10^%.1f..10^%.1f", x0, x1,
                      y0, y1);
  for (std::size_t k = 0; k < curves.size(); ++k) {
    const ImU32 c = colours[k % 6];
    ImGui::TextColored(ImColor(c).Value, "%s (%zu)", curves[k].knob.c_str(),
                       curves[k].points.size());
    if (k % 3 != 2 && k + 1 < curves.size()) ImGui::SameLine();
  }
}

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
    ImGui::BeginDisabled(!(scene_ && scene_->hasWaveletObjects()));
    ImGui::Checkbox("all-frequency (wavelets; off: SH fallback)", &settings_.effects.allFrequency);
    ImGui::EndDisabled();
    ImGui::BeginDisabled(true);
    ImGui::Checkbox("interreflection", &settings_.effects.interreflection);
    ImGui::EndDisabled();
    notAvailable("interreflection toggle (a pack holds one transfer)");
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
        if (ImGui::Selectable(o.name.c_str(), selected_ == int(i))) selected_ = int(i);
        ImGui::TableNextColumn();
        if (o.hasSh) {
          ImGui::Text("%s (baked SH %d)", o.drawnPath.c_str(), o.bakedOrder);
        } else {
          ImGui::TextUnformatted(o.drawnPath.c_str());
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
          ImGui::SetNextItemWidth(110);
          if (ImGui::BeginCombo("##ovr", o.overrideText.c_str())) {
            if (ImGui::Selectable("default", o.overrideText == "default"))
              note(scene_->overrideOrder(o.name, 0));
            if (ImGui::Selectable("auto (chooser)", o.overrideText == "auto"))
              note(scene_->overrideAuto(o.name));
            for (int n = 1; n <= o.bakedOrder; ++n) {
              const std::string label = "sh " + std::to_string(n);
              if (ImGui::Selectable(label.c_str(), o.overrideText == label))
                note(scene_->overrideOrder(o.name, n));
            }
            if (o.hasWavelet) {
              for (std::size_t k : {10, 30, 100, 200, 500, 1000}) {
                if (k > o.waveletLights) break;
                const std::string label = "wavelet " + std::to_string(k);
                if (ImGui::Selectable(label.c_str(), o.overrideText == label))
                  note(scene_->overrideWavelet(o.name, int(k)));
              }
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
    if (accuracy_.empty()) {
      ImGui::TextDisabled(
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
      ImGui::Text("accuracy vs time, %s: %s", accuracyDir_.c_str(),
                  matched ? ("object '" + name + "'").c_str()
                          : "no rows name the selected object; all rows");
      accuracyPlot(curves);
    }
  }
  ImGui::End();
}

}  // namespace penumbra::editor
