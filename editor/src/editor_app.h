// penumbra-editor's state and behaviour, independent of the window system: the open scene, the
// view settings, the offscreen 3D view, script commands, camera gestures and the ImGui panels.
#pragma once

#include "accuracy_curve.h"
#include "editor_scene.h"
#include "script.h"
#include "view_display.h"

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

  // The view's pixel size for a window framebuffer of fbW×fbH (a fixed `size` wins).
  void setWindowSize(int fbW, int fbH);
  int viewWidth() const;
  int viewHeight() const;
  // True when a script or the UI fixed the view size, so the window should follow it.
  bool fixedSize(int* w, int* h) const;

  // Renders the 3D view into the offscreen target, then shows it over the whole window.
  core::Status renderView();
  void presentView(int fbW, int fbH);
  // Writes the last rendered view: .exr linear, anything else an 8-bit sRGB PNG (tone mapped
  // with the view's exposure and curve, as penumbra-render -o).
  core::Status screenshot(const std::string& path);

  // Mouse gestures on the view, in window pixels (ignored when the UI has the mouse).
  void orbit(double dxPixels, double dyPixels);
  void pan(double dxPixels, double dyPixels);
  void zoom(double factor);  // distance to the target × factor
  void rotateEnvironmentBy(double deg);

  void drawUi();
  void recordFrameTime(double ms);
  double meanFrameMs() const;
  std::size_t framesRecorded() const { return frameCount_; }

  const std::string& statusLine() const { return status_; }

 private:
  EditorApp(ViewDisplay display) : display_(std::move(display)) {}
  void reframe();
  void refreshPreviews();
  void note(const core::Status& s);

  ViewDisplay display_;
  std::unique_ptr<EditorScene> scene_;
  ViewSettings settings_;
  std::optional<gl::Framebuffer> view_;
  int windowW_ = 1280, windowH_ = 720;
  int fixedW_ = 0, fixedH_ = 0;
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
  // Frame times, newest last.
  std::deque<float> frameMs_;
  double frameSum_ = 0;
  std::size_t frameCount_ = 0;
};

}  // namespace penumbra::editor
