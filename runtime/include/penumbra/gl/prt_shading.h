// SH precomputed radiance transfer drawn in GLSL 3.30 core (Sloan, Kautz & Snyder 2002): the
// vertex program forms
//   B_c = outputScale_c · Σ_{i < order²} L_{i,c} T_{i,c}     (mono transfer: T_{i,c} = T_i)
// per vertex from the object's transfer texture (prt_mesh_buffers.h) and up to 64 RGB radiance
// coefficients L_i in the uniform block of prt_transfer.glsl (gl::PrtLightingBlock, one buffer
// updated per draw), and the colour is interpolated to the fragment stage. Engines that want PRT in
// their own materials include prt_transfer.glsl instead of using this class.
//
// L_i are *radiance* SH (runtime/lighting.h basis and units) in the object's bake frame: pass
// runtime::Lighting::inObjectFrame(worldFromBake, order, &L) each frame (worldFromBake identity
// for an object that has not moved since its bake). Coefficients past the uploaded count are
// zero, so lighting of a lower order than the object's truncates the sum.
//
// Sums are in float on the GPU; against runtime::PrtScene::relight (double) the difference stays
// within ~1e-5 of Σ_i |L_i T_i| (tests/gl/prt_shading_test.cpp measures it).
//
// Output: linear exit radiance in the RGB of an RGBA32F target (alpha 1), unclamped.
// Needs a current OpenGL 3.3+ core context. Not thread-safe (GL state).
#pragma once

#include <penumbra/core/sh.h>
#include <penumbra/core/status.h>
#include <penumbra/gl/program.h>
#include <penumbra/gl/prt_lighting_block.h>
#include <penumbra/gl/prt_mesh_buffers.h>
#include <penumbra/gl/surface.h>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <vector>

namespace penumbra::gl {

class PrtShading {
 public:
  // Internal error (with the driver's log) when the program does not build.
  static core::Expected<PrtShading> create();
  PrtShading(PrtShading&& other) noexcept;
  PrtShading& operator=(PrtShading&& other) noexcept;
  PrtShading(const PrtShading&) = delete;
  PrtShading& operator=(const PrtShading&) = delete;
  ~PrtShading();

  // `radiance`: n² RGB coefficients, n in 1..core::kMaxShOrder, all finite; anything else is
  // invalid input and leaves the previous lighting in place. Cheap: kept on the CPU until the next
  // draw.
  core::Status setLighting(const std::vector<glm::vec3>& radiance);
  // The surface of the next draws (base-colour texture, alpha; gl/surface.h). Default: none.
  void setSurface(const Surface& surface) { surface_ = surface; }
  // World-to-view and view-to-clip (OpenGL clip conventions).
  void setCamera(const glm::dmat4& view, const glm::dmat4& projection);
  // Draws the triangles of `mesh` with world transform `model` into the bound framebuffer in the
  // caller's draw state (draw_state.h: kOpaqueState); binds the program, VAO and texture unit 0.
  void draw(const PrtMeshBuffers& mesh, const glm::dmat4& model);
  // Each vertex as one 1-pixel point (no index buffer): the vertex program's output lands in a
  // pixel unchanged by interpolation. For tests and debugging views.
  void drawPoints(const PrtMeshBuffers& mesh, const glm::dmat4& model);

  const Program& program() const { return program_; }

 private:
  explicit PrtShading(Program program);
  void prepare(const PrtMeshBuffers& mesh, const glm::dmat4& model);
  void release();
  Program program_;
  int locModel_ = -1, locView_ = -1, locProjection_ = -1;
  detail::SurfaceUniforms surfaceUniforms_;
  Surface surface_;
  unsigned block_ = 0;  // uniform buffer of PrtLightingBlock
  PrtLightingBlock lighting_;
};

}  // namespace penumbra::gl
