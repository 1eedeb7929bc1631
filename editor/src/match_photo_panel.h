// penumbra-editor's "Match photo" panel: inverse lighting (Marschner & Greenberg 1997;
// bake/inverse) from a linear photo of the open model, seen by a camera in penumbra-render's syntax
// (or the editor's own view), solved in SH; it shows the recovered map and the residual image and
// applies the recovered lighting to the scene (as environment "matched", lit through
// core::environmentLightingFromSh, as penumbra-render --ratio-lighting lights it).
#pragma once

#include "editor_scene.h"

#include <penumbra/bake/inverse_lighting.h>
#include <penumbra/core/status.h>
#include <penumbra/scene/camera.h>

#include <optional>
#include <string>
#include <vector>

namespace penumbra::editor {

class MatchPhotoPanel {
 public:
  MatchPhotoPanel() = default;
  MatchPhotoPanel(const MatchPhotoPanel&) = delete;
  MatchPhotoPanel& operator=(const MatchPhotoPanel&) = delete;
  ~MatchPhotoPanel();

  // The panel's widgets, inside the editor's column (needs an ImGui frame and the GL context).
  // `scene` may be null; `view` is the editor's current camera ("view" in the camera field).
  void draw(EditorScene* scene, const scene::Camera& view);

  // What the widgets run. `model`: a mesh file (empty: the open scene's file); `camera`: "view"
  // for `view`, else penumbra-render's camera syntax.
  core::Status solve(const std::string& model, const std::string& photo, const std::string& mask,
                     const std::string& camera, int order, bool shadowed, const scene::Camera& view,
                     const std::string& scenePath);
  // Lights the scene with the last recovered lighting.
  core::Status apply(EditorScene& scene) const;
  const std::optional<bake::InverseLightingResult>& result() const { return result_; }

 private:
  void upload(const core::ImageRgb& image, unsigned* texture, double scale);

  char model_[1024] = "";
  char photo_[1024] = "";
  char mask_[1024] = "";
  char camera_[512] = "view";
  int order_ = 3;
  bool shadowed_ = true;
  std::string status_;
  std::optional<bake::InverseLightingResult> result_;
  int resultOrder_ = 0;
  unsigned mapTexture_ = 0, residualTexture_ = 0;
  int mapW_ = 0, mapH_ = 0, residualW_ = 0, residualH_ = 0;
};

}  // namespace penumbra::editor
