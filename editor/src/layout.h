// The editor window's split: a column of panels on the left (it scrolls; its right edge drags its
// width) and the 3D view in the rest of the window. The view is its own region, so the camera
// frames the scene where it is seen and no panel covers it. Pure arithmetic, tested on its own.
#pragma once

namespace penumbra::editor {

inline constexpr int kDefaultPanelWidth = 430;
inline constexpr int kMinPanelWidth = 280;
inline constexpr int kMinViewWidth = 160;

// A rectangle of the window's framebuffer in pixels, origin at the top-left (ImGui's).
struct Region {
  int x = 0, y = 0, width = 0, height = 0;
};

// The panel width kept for a window `windowWidth` wide: within kMinPanelWidth and what leaves
// kMinViewWidth for the view (the view wins on windows too narrow for both).
int clampPanelWidth(int requested, int windowWidth);

// The panel column and the 3D view of a windowWidth × windowHeight framebuffer.
Region panelRegion(int windowWidth, int windowHeight, int panelWidth);
Region viewRegion(int windowWidth, int windowHeight, int panelWidth);

}  // namespace penumbra::editor
