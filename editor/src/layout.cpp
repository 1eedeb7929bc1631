// The editor window's split (layout.h).
#include "layout.h"

#include <algorithm>

namespace penumbra::editor {

int clampPanelWidth(int requested, int windowWidth) {
  const int most = std::max(windowWidth - kMinViewWidth, 0);
  return std::clamp(requested, std::min(kMinPanelWidth, most), std::max(most, 0));
}

Region panelRegion(int windowWidth, int windowHeight, int panelWidth) {
  return {0, 0, clampPanelWidth(panelWidth, windowWidth), std::max(windowHeight, 1)};
}

Region viewRegion(int windowWidth, int windowHeight, int panelWidth) {
  const int p = clampPanelWidth(panelWidth, windowWidth);
  return {p, 0, std::max(windowWidth - p, 1), std::max(windowHeight, 1)};
}

}  // namespace penumbra::editor
