// penumbra-editor's state and behaviour, independent of the window system: the open scene, the
// view settings, the offscreen 3D view, script commands, camera gestures and the ImGui panels.
#pragma once

#include "accuracy_curve.h"
#include "accuracy_plot.h"
#include "editor_scene.h"
#include "layout.h"
#include "lighting_setup.h"
#include "match_photo_panel.h"
#include "object_errors.h"
#include "reference_view.h"
#include "script.h"
#include "view_display.h"
#include "warnings.h"

#include <penumbra/core/status.h>
#include <penumbra/gl/framebuffer.h>

#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace penumbra::editor {

class EditorApp {
 public:
  // Needs a current GL 3.3 core context (and an ImGui context for drawUi()).
  static core::Expected<std::unique_ptr<EditorApp>> create();

  core::Status openScene(const std::string& path);
  core::Status openEnvironment(const std::string& path);
  // penumbra-bench accuracy --out DIR: its curves plotted for the selected object.
  core::Status openAccuracy(const std::string& dir);
  // A dropped file: an EXR/HDR map becomes the environment, anything else opens as a scene.
  core::Status openDropped(const std::string& path);

  // Runs one script command. `waitFrames` gets how many frames to draw before the next one.
  // `quit` is set by "quit". Errors name the script line.
  core::Status execute(const ScriptCommand& command, int* waitFrames, bool* quit);

  // The window's framebuffer size: the panel column takes the left (layout.h), the 3D view the
  // rest (a fixed `size` W H is the view's, and the window follows: fixedSize()).
  void setWindowSize(int fbW, int fbH);
  int viewWidth() const;
  int viewHeight() const;
  int panelWidth() const { return clampPanelWidth(panelWidth_, windowW_); }
  // Where the 3D view is drawn in the window (top-left origin).
  Region viewRegion() const { return editor::viewRegion(windowW_, windowH_, panelWidth_); }
  // True when a script fixed the view size: *w, *h get the window size that gives it.
  bool fixedSize(int* w, int* h) const;

  // Renders the 3D view into the offscreen target, then shows it in the view region.
  core::Status renderView();
  void presentView(int fbW, int fbH);
  // A whole-window screenshot (UI included) asked for by a script: true once, at the end of the
  // frame it is due, with the path to write the window's pixels to.
  bool windowScreenshotDue(std::string* path);
  // Per-object numbers, warnings and layout as JSON (script `report`; docs/EDITOR.md).
  core::Status writeReport(const std::string& path) const;
  core::Status saveLighting(const std::string& sceneFile);
  // `missingIsError` false: a scene file without "lighting" loads nothing and is fine.
  core::Status loadLighting(const std::string& sceneFile, bool missingIsError = true);
  void setSceneFile(const std::string& path);
  // Writes the last rendered view: .exr linear, anything else an 8-bit sRGB PNG (tone mapped
  // with the view's exposure and curve, as penumbra-render -o).
  core::Status screenshot(const std::string& path);

  // Mouse gestures on the view, in window pixels (ignored when the UI has the mouse).
  void orbit(double dxPixels, double dyPixels);
  void pan(double dxPixels, double dyPixels);
  void zoom(double factor);  // distance to the target × factor
  void rotateEnvironmentBy(double deg);

  void drawUi();
  // Whether the mouse at window pixel (x, y) is over the 3D view (gestures apply there only).
  bool overView(double x, double y) const;
  void recordFrameTime(double ms);
  double meanFrameMs() const;
  std::size_t framesRecorded() const { return frameCount_; }

  const std::string& statusLine() const { return status_; }

 private:
  EditorApp(ViewDisplay display) : display_(std::move(display)) {}
  void reframe();
  void refreshPreviews();
  void note(const core::Status& s);
  void afterFrame();
  void refreshWarnings();
  void drawObjectTable();
  void drawReferencePanel();
  // material_panel.cpp: albedo pickers (parameterized re-shading) and the `albedo` command.
  void drawMaterialPanel();
  core::Status setAlbedo(const std::string& name, const glm::vec3& rho);
  struct AlbedoEdit {
    std::size_t rows = 0, terms = 0;
    double ms = -1;
  } lastAlbedoEdit_;
  void drawWarnings();
  PlotMarker markerFor(const std::string& object) const;
  gl::ToneMapSettings displayTone() const;

  ViewDisplay display_;
  std::unique_ptr<EditorScene> scene_;
  ViewSettings settings_;
  MatchPhotoPanel matchPhoto_;
  std::optional<gl::Framebuffer> view_;
  int windowW_ = 1280, windowH_ = 720;  // the window's framebuffer
  int panelWidth_ = kDefaultPanelWidth;
  int uiPanelWidth_ = -1;        // the width ImGui's window had last frame
  int fixedW_ = 0, fixedH_ = 0;  // a script's view size
  // UI state.
  char scenePath_[1024] = {}, envPath_[1024] = {}, shotPath_[1024] = "penumbra-editor.png";
  std::vector<std::string> envChoices_;
  std::string status_;
  std::vector<AccuracyCurve> accuracy_;
  std::string accuracyDir_;
  int selected_ = 0;  // selected object row
  // Lat-long previews of the map and of its windowed SH reconstruction (rotated as lit).
  PreviewTexture original_, reconstruction_;
  double previewRotation_ = 1e300, previewExposure_ = 1e300;
  bool previewDirty_ = true;
  // Honest numbers and the reference (object_errors.h, reference_view.h).
  ObjectErrors errors_;
  std::unique_ptr<ReferenceView> referenceView_;
  ViewMode viewMode_ = ViewMode::kDrawn;
  float heatScale_ = 0.25f;
  std::vector<Warning> sceneWarnings_, warnings_;
  PlotState plot_;
  char sceneFile_[1024] = {};
  char filter_[128] = {};
  int sortColumn_ = -1;
  bool sortAscending_ = true;
  std::string windowShot_;
  int windowShotFrames_ = 0;
  // Frame times, newest last.
  std::deque<float> frameMs_;
  double frameSum_ = 0;
  std::size_t frameCount_ = 0;
};

}  // namespace penumbra::editor
