// The accuracy plot (accuracy_plot.h), drawn with ImGui's draw list.
#include "accuracy_plot.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace penumbra::editor {

namespace {

ImU32 knobColour(std::size_t k) {
  static const ImU32 kColours[] = {IM_COL32(255, 120, 80, 255),  IM_COL32(90, 200, 255, 255),
                                   IM_COL32(140, 230, 120, 255), IM_COL32(240, 210, 80, 255),
                                   IM_COL32(220, 130, 240, 255), IM_COL32(200, 200, 200, 255),
                                   IM_COL32(255, 160, 200, 255), IM_COL32(120, 160, 255, 255),
                                   IM_COL32(180, 140, 90, 255),  IM_COL32(90, 230, 210, 255)};
  return kColours[k % (sizeof kColours / sizeof kColours[0])];
}

bool isHidden(const PlotState& s, const std::string& knob) {
  return std::find(s.hidden.begin(), s.hidden.end(), knob) != s.hidden.end();
}

}  // namespace

void drawAccuracyPlot(const std::vector<AccuracyCurve>& curves, const PlotMarker& marker,
                      PlotState* state) {
  // Picker and legend in one: a checkbox per knob in its colour, wrapped to the panel's width.
  const float avail = ImGui::GetContentRegionAvail().x;
  float x = 0;
  for (std::size_t k = 0; k < curves.size(); ++k) {
    const std::string label = curves[k].knob + " (" + std::to_string(curves[k].points.size()) + ")";
    const float w = ImGui::CalcTextSize(label.c_str()).x + ImGui::GetFrameHeight() + 16;
    if (k > 0 && x + w < avail) {
      ImGui::SameLine();
    } else {
      x = 0;
    }
    x += w;
    bool shown = !isHidden(*state, curves[k].knob);
    ImGui::PushID(int(k));
    ImGui::PushStyleColor(ImGuiCol_Text, knobColour(k));
    if (ImGui::Checkbox(label.c_str(), &shown)) {
      auto& h = state->hidden;
      if (shown)
        h.erase(std::remove(h.begin(), h.end(), curves[k].knob), h.end());
      else
        h.push_back(curves[k].knob);
    }
    ImGui::PopStyleColor();
    ImGui::PopID();
  }

  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const AccuracyCurve& c : curves) {
    if (isHidden(*state, c.knob)) continue;
    for (const AccuracyPoint& p : c.points) {
      if (p.frameMs <= 0 || p.errorVertex <= 0) continue;
      x0 = std::min(x0, std::log10(p.frameMs));
      x1 = std::max(x1, std::log10(p.frameMs));
      y0 = std::min(y0, std::log10(p.errorVertex));
      y1 = std::max(y1, std::log10(p.errorVertex));
    }
  }
  if (x0 > x1) {
    ImGui::TextDisabled("no shown points with frame_ms > 0 and error > 0");
    return;
  }
  // A little air around the data, and at least a decade per axis.
  auto pad = [](double* lo, double* hi) {
    if (*hi - *lo < 1) {
      const double c = 0.5 * (*lo + *hi);
      *lo = c - 0.5;
      *hi = c + 0.5;
    }
    const double m = 0.05 * (*hi - *lo);
    *lo -= m;
    *hi += m;
  };
  pad(&x0, &x1);
  pad(&y0, &y1);

  const float labelW = ImGui::CalcTextSize("1e-10").x + 6, labelH = ImGui::GetTextLineHeight();
  const ImVec2 at = ImGui::GetCursorScreenPos();
  const ImVec2 size(std::max(avail, 200.0f), std::clamp(avail * 0.6f, 160.0f, 320.0f));
  const ImVec2 p0(at.x + labelW, at.y + 4), p1(at.x + size.x - 4, at.y + size.y - labelH - 4);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(p0, p1, IM_COL32(25, 25, 30, 255));
  auto map = [&](double lx, double ly) {
    return ImVec2(float(p0.x + (lx - x0) / (x1 - x0) * (p1.x - p0.x)),
                  float(p1.y - (ly - y0) / (y1 - y0) * (p1.y - p0.y)));
  };
  const ImU32 grid = IM_COL32(70, 70, 80, 255), text = IM_COL32(200, 200, 200, 255);
  for (double t : logTicks(x0, x1)) {
    const float px = map(t, y0).x;
    dl->AddLine(ImVec2(px, p0.y), ImVec2(px, p1.y), grid);
    const std::string s = tickLabel(t);
    dl->AddText(ImVec2(px - ImGui::CalcTextSize(s.c_str()).x / 2, p1.y + 2), text, s.c_str());
  }
  for (double t : logTicks(y0, y1)) {
    const float py = map(x0, t).y;
    dl->AddLine(ImVec2(p0.x, py), ImVec2(p1.x, py), grid);
    const std::string s = tickLabel(t);
    dl->AddText(ImVec2(at.x, py - labelH / 2), text, s.c_str());
  }
  dl->PushClipRect(p0, p1, true);
  for (std::size_t k = 0; k < curves.size(); ++k) {
    if (isHidden(*state, curves[k].knob)) continue;
    std::vector<std::pair<ImVec2, const AccuracyPoint*>> pts;
    for (const AccuracyPoint& p : curves[k].points)
      if (p.frameMs > 0 && p.errorVertex > 0)
        pts.push_back({map(std::log10(p.frameMs), std::log10(p.errorVertex)), &p});
    std::sort(pts.begin(), pts.end(),
              [](const auto& a, const auto& b) { return a.first.x < b.first.x; });
    const ImU32 col = knobColour(k);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      dl->AddCircleFilled(pts[i].first, 2.5f, col);
      if (i) dl->AddLine(pts[i - 1].first, pts[i].first, col);
      if (curves[k].knob == marker.knob && pts[i].second->value == marker.value) {
        dl->AddCircle(pts[i].first, 7.0f, IM_COL32(255, 255, 255, 255), 16, 2.0f);
      }
    }
  }
  dl->PopClipRect();
  ImGui::Dummy(size);
  ImGui::TextDisabled(
      "x: frame time (ms), y: relative L2 vertex error; ring: the object's setting");
}

}  // namespace penumbra::editor
