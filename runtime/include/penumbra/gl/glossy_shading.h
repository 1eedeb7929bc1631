// Glossy PRT drawn in GLSL 3.30 core (Sloan, Kautz & Snyder 2002 §6; CPCA reconstruction in the
// vertex program: Sloan, Hall, Hart & Snyder 2003): glossy_transfer.vert forms per vertex
//   B = diffuse + specular ⊙ Σ_i λ_{l(i)} t_i Y_i(R),   R = bakeFromWorld · reflect(−v, n),
// t the transferred radiance of glossy_mesh_buffers.h (streamed per frame, or reconstructed from
// the vertex's cluster weights), λ the material's zonal lobe (core/sh_lobe.h), v the unit vector
// to the eye, n the world normal; `diffuse` is prt_transfer.glsl's Σ L_i T_i when a diffuse SH
// transfer (PrtMeshBuffers) is given to draw(), else 0. The CPU reference is
// runtime::glossyExitRadiance; tests/gl/glossy_shading_test.cpp compares them on llvmpipe.
//
// Output: linear exit radiance in the RGB of an RGBA32F target (alpha 1), unclamped, times the
// surface's base colour (surface.h). Needs a current OpenGL 3.3+ core context; not thread-safe.
#pragma once

#include <penumbra/core/status.h>
#include <penumbra/gl/glossy_mesh_buffers.h>
#include <penumbra/gl/program.h>
#include <penumbra/gl/prt_lighting_block.h>
#include <penumbra/gl/prt_mesh_buffers.h>
#include <penumbra/gl/surface.h>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <vector>

namespace penumbra::gl {

class GlossyShading {
 public:
  static core::Expected<GlossyShading> create();
  GlossyShading(GlossyShading&& other) noexcept;
  GlossyShading& operator=(GlossyShading&& other) noexcept;
  GlossyShading(const GlossyShading&) = delete;
  GlossyShading& operator=(const GlossyShading&) = delete;
  ~GlossyShading();

  // World-to-view, view-to-clip and the eye's world position.
  void setCamera(const glm::dmat4& view, const glm::dmat4& projection, const glm::dvec3& eye);
  // The diffuse term's lighting: n² RGB radiance SH in the bake frame (PrtShading::setLighting's
  // rules); only read when draw() is given a diffuse transfer.
  core::Status setLighting(const std::vector<glm::vec3>& radiance);
  // λ_0 … λ_{n−1} (at most 8, finite) and the specular RGB scale.
  core::Status setMaterial(const std::vector<double>& lobe, const glm::vec3& specular);
  void setSurface(const Surface& surface) { surface_ = surface; }
  // Draws `mesh` with world transform `model`; bakeFromWorld rotates world directions into the
  // bake frame (identity for objects that have not moved since their bake). `diffuse` may be null.
  void draw(const GlossyMeshBuffers& mesh, const glm::dmat4& model, const glm::dmat3& bakeFromWorld,
            const PrtMeshBuffers* diffuse);
  // Each vertex as a 1-pixel point (for tests): the vertex program's output reaches a pixel as is.
  void drawPoints(const GlossyMeshBuffers& mesh, const glm::dmat4& model,
                  const glm::dmat3& bakeFromWorld, const PrtMeshBuffers* diffuse);

 private:
  explicit GlossyShading(Program program);
  void prepare(const GlossyMeshBuffers& mesh, const glm::dmat4& model,
               const glm::dmat3& bakeFromWorld, const PrtMeshBuffers* diffuse);
  void release();
  void take(GlossyShading& other);  // everything but the program
  Program program_;
  int locModel_ = -1, locView_ = -1, locProjection_ = -1, locNormal_ = -1, locBake_ = -1,
      locEye_ = -1, locOrder_ = -1, locMode_ = -1, locVectors_ = -1, locLobe_ = -1,
      locSpecular_ = -1, locDiffuse_ = -1;
  detail::SurfaceUniforms surfaceUniforms_;
  Surface surface_;
  unsigned block_ = 0;
  PrtLightingBlock lighting_;
  float lobe_[8] = {};
  glm::vec3 specular_{1.0f};
};

}  // namespace penumbra::gl
