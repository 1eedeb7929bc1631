// The per-object table: every drawable with its drawn path, its own estimated error, the error
// measured against the reference, its measured cost and the chooser's view; a filter box,
// sortable and resizable columns, full names in tooltips, rows clipped to what is visible so
// scenes of hundreds of objects stay cheap to show.
#include "editor_app.h"

#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <numeric>

namespace penumbra::editor {
namespace {

enum Column { kName, kPath, kVertices, kCost, kEstimate, kMeasured, kChooser, kOverride, kCount };

std::string chooserText(const runtime::Decision& c) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s %d%s", runtime::lightingPathName(c.path),
                c.path == runtime::LightingPath::kSh ? c.shOrder : int(c.terms),
                c.withinBudget ? "" : " (over)");
  return buf;
}

}  // namespace

void EditorApp::drawObjectTable() {
  float budget = float(scene_->errorBudget());
  if (ImGui::DragFloat("error budget", &budget, 0.0005f, 0.0001f, 1, "%.4f") && budget > 0)
    note(scene_->setErrorBudget(budget));
  ImGui::SetNextItemWidth(-1);
  ImGui::InputTextWithHint("##filter", "filter objects by name", filter_, sizeof filter_);
  const std::vector<ObjectInfo> objects = scene_->objects(settings_, viewHeight());
  const std::vector<ObjectError>& errors = errors_.errors();
  auto err = [&](std::size_t i) -> const ObjectError* {
    return i < errors.size() ? &errors[i] : nullptr;
  };

  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < objects.size(); ++i)
    if (!filter_[0] || objects[i].name.find(filter_) != std::string::npos) rows.push_back(i);

  const ImGuiTableFlags flags = ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg |
                                ImGuiTableFlags_Resizable | ImGuiTableFlags_Sortable |
                                ImGuiTableFlags_ScrollX | ImGuiTableFlags_ScrollY |
                                ImGuiTableFlags_SizingFixedFit;
  const float rowH = ImGui::GetTextLineHeightWithSpacing() + 4;
  const float height = rowH * float(std::min<std::size_t>(rows.size(), 14) + 1) + 8;
  if (!ImGui::BeginTable("objects", kCount, flags, ImVec2(0, height))) return;
  ImGui::TableSetupScrollFreeze(1, 1);
  ImGui::TableSetupColumn("object", ImGuiTableColumnFlags_DefaultSort, 0, kName);
  ImGui::TableSetupColumn("path", 0, 0, kPath);
  ImGui::TableSetupColumn("vertices", 0, 0, kVertices);
  ImGui::TableSetupColumn("cost ms", 0, 0, kCost);
  ImGui::TableSetupColumn("est. error", 0, 0, kEstimate);
  ImGui::TableSetupColumn("measured", 0, 0, kMeasured);
  ImGui::TableSetupColumn("chooser", ImGuiTableColumnFlags_NoSort, 0, kChooser);
  ImGui::TableSetupColumn("override", ImGuiTableColumnFlags_NoSort, 0, kOverride);
  ImGui::TableHeadersRow();

  if (ImGuiTableSortSpecs* specs = ImGui::TableGetSortSpecs(); specs && specs->SpecsCount > 0) {
    sortColumn_ = int(specs->Specs[0].ColumnUserID);
    sortAscending_ = specs->Specs[0].SortDirection == ImGuiSortDirection_Ascending;
  }
  auto key = [&](std::size_t i) -> double {
    const ObjectError* e = err(i);
    switch (sortColumn_) {
      case kVertices:
        return double(objects[i].vertices);
      case kCost:
        return e && e->measuredMs >= 0 ? e->measuredMs : objects[i].drawnCostMs;
      case kEstimate:
        return e && e->haveEstimate ? e->estimate : -1;
      case kMeasured:
        return e && e->haveMeasured ? e->measured : -1;
      default:
        return 0;
    }
  };
  std::stable_sort(rows.begin(), rows.end(), [&](std::size_t a, std::size_t b) {
    const bool less = sortColumn_ == kName || sortColumn_ == kPath
                          ? (sortColumn_ == kName ? objects[a].name < objects[b].name
                                                  : objects[a].drawnPath < objects[b].drawnPath)
                          : key(a) < key(b);
    const bool greater = sortColumn_ == kName || sortColumn_ == kPath
                             ? (sortColumn_ == kName ? objects[b].name < objects[a].name
                                                     : objects[b].drawnPath < objects[a].drawnPath)
                             : key(b) < key(a);
    return sortAscending_ ? less : greater;
  });

  ImGuiListClipper clipper;
  clipper.Begin(int(rows.size()));
  while (clipper.Step()) {
    for (int r = clipper.DisplayStart; r < clipper.DisplayEnd; ++r) {
      const std::size_t i = rows[std::size_t(r)];
      const ObjectInfo& o = objects[i];
      const ObjectError* e = err(i);
      ImGui::PushID(int(i));
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      if (ImGui::Selectable(
              o.name.c_str(), selected_ == int(i),
              ImGuiSelectableFlags_SpanAllColumns | ImGuiSelectableFlags_AllowItemOverlap))
        selected_ = int(i);
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", o.name.c_str());
      ImGui::TableNextColumn();
      if (o.hasSh)
        ImGui::Text("%s (baked %d)", o.drawnPath.c_str(), o.bakedOrder);
      else
        ImGui::TextUnformatted(o.drawnPath.c_str());
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", o.drawnPath.c_str());
      ImGui::TableNextColumn();
      ImGui::Text("%zu", o.vertices);
      ImGui::TableNextColumn();
      if (e && e->measuredMs >= 0) {
        ImGui::Text("%.3f", e->measuredMs);
      } else {
        ImGui::TextDisabled("~%.3f", o.drawnCostMs);
      }
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip(
            "measured: GPU time of its draw%s (timer queries, a few frames late)\n"
            "model: %.4f ms (PATH_CHOICE.md)",
            o.drawnTerms ? " + CPU relighting" : "", o.drawnCostMs);
      ImGui::TableNextColumn();
      if (e && e->haveEstimate) {
        ImGui::Text("%.4f", e->estimate);
        if (ImGui::IsItemHovered()) {
          if (std::strcmp(e->model, "transfer") == 0)
            ImGui::SetTooltip(
                "from its own transfer: truncation %.4f (exact, drawn vs all baked "
                "terms), tail %.4f (model beyond the baked order)",
                e->truncation, e->tail);
          else
            ImGui::SetTooltip("%s", std::strcmp(e->model, "all terms") == 0
                                        ? "drawn terms against all terms of its own transport "
                                          "(exact)"
                                        : "no transfer: the lighting's unshadowed model");
        }
      } else {
        ImGui::TextDisabled("n/a");
      }
      ImGui::TableNextColumn();
      if (e && e->haveMeasured) {
        if (e->referenceFraction < 1)
          ImGui::Text("%.4f (%.0f%%)", e->measured, 100 * e->referenceFraction);
        else
          ImGui::Text("%.4f", e->measured);
        if (ImGui::IsItemHovered())
          ImGui::SetTooltip(
              "drawn per-vertex exit radiance vs the ray-traced reference "
              "(relative L2; %.0f%% of texels summed)",
              100 * e->referenceFraction);
      } else {
        ImGui::TextDisabled(errors_.referenceOn() ? "..." : "-");
      }
      ImGui::TableNextColumn();
      if (o.haveEstimate) {
        ImGui::TextUnformatted(chooserText(o.choice).c_str());
        if (ImGui::IsItemHovered())
          ImGui::SetTooltip("error %.4f (its model), %.4f ms, %.0f px\n%s", o.choice.estimatedError,
                            o.choice.estimatedCostMs, o.screenPixels, o.choice.reason.c_str());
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
  }
  ImGui::EndTable();
  ImGui::TextDisabled("%zu of %zu objects shown", rows.size(), objects.size());
}

}  // namespace penumbra::editor
