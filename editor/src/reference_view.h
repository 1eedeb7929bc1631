// Draws the ray-traced reference where the artist works: each drawable with per-vertex colours —
// the reference exit radiance itself, or a heat map of |drawn − reference| — over, or beside
// (a split at the middle of the view), the drawn paths.
#pragma once

#include "object_errors.h"

#include <penumbra/core/status.h>
#include <penumbra/gl/framebuffer.h>
#include <penumbra/gl/streamed_color_mesh.h>
#include <penumbra/gl/vertex_color_shading.h>
#include <penumbra/scene/scene.h>

#include <memory>
#include <optional>
#include <vector>

namespace penumbra::editor {

enum class ViewMode {
  kDrawn,       // the scene's paths only
  kReference,   // the reference instead
  kDifference,  // heat map of the relative difference (black 0, blue, green, yellow, red ≥ scale)
  kSplit,       // drawn on the left half, the reference on the right
};
const char* viewModeName(ViewMode m);  // "drawn", "reference", "difference", "split"

// The heat-map colour of a relative difference e ≥ 0 at full scale `scale` (linear RGB in [0, 1]).
glm::vec3 heatColour(double e, double scale);

class ReferenceView {
 public:
  static core::Expected<std::unique_ptr<ReferenceView>> create(const scene::Scene& scene);

  // Draws `mode` (not kDrawn) into `target`, which holds the drawn frame already (kSplit keeps
  // its left half). Invalid input when the reference has no data yet.
  core::Status draw(ViewMode mode, const ObjectErrors& errors, const scene::Camera& camera,
                    const gl::Framebuffer& target, double heatScale);

 private:
  ReferenceView(gl::VertexColorShading shading) : shading_(std::move(shading)) {}
  gl::VertexColorShading shading_;
  std::vector<std::optional<gl::StreamedColorMesh>> meshes_;  // per drawable
  std::vector<glm::dmat4> world_;
  std::vector<float> rgb_;
};

}  // namespace penumbra::editor
