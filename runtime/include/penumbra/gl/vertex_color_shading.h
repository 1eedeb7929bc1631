// Draws per-vertex linear colours computed on the CPU (StreamedColorMesh; e.g. the all-frequency
// wavelet path of Ng, Ramamoorthi & Hanrahan 2003, whose relighter outputs RGB exit radiance per
// vertex) in GLSL 3.30 core, interpolated across triangles, into the RGB of an RGBA32F target
// (alpha 1), unclamped. Needs a current OpenGL 3.3+ core context.
#pragma once

#include <penumbra/core/status.h>
#include <penumbra/gl/program.h>
#include <penumbra/gl/streamed_color_mesh.h>
#include <penumbra/gl/surface.h>

#include <glm/vec3.hpp>

#include <glm/mat4x4.hpp>

namespace penumbra::gl {

class VertexColorShading {
 public:
  static core::Expected<VertexColorShading> create();

  void setCamera(const glm::dmat4& view, const glm::dmat4& projection);
  // The surface of the next draws (gl/surface.h), and a factor on the streamed colours (a
  // textured hero's baseColorFactor: its rows are baked for ρ = 1). Defaults: none, 1.
  void setSurface(const Surface& surface, const glm::vec3& colorScale = glm::vec3(1.0f)) {
    surface_ = surface;
    colorScale_ = colorScale;
  }
  // In the caller's draw state (draw_state.h: kOpaqueState).
  void draw(StreamedColorMesh& mesh, const glm::dmat4& model) const;

  const Program& program() const { return program_; }

 private:
  explicit VertexColorShading(Program program);
  Program program_;
  int locModel_ = -1, locView_ = -1, locProjection_ = -1, locColorScale_ = -1;
  detail::SurfaceUniforms surfaceUniforms_;
  Surface surface_;
  glm::vec3 colorScale_{1.0f};
};

}  // namespace penumbra::gl
