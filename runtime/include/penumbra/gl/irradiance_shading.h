// Diffuse shading from SH irradiance (Ramamoorthi & Hanrahan 2001) in GLSL 3.30 core:
//   B(n) = (ρ/π) · E(Rᵀn),   E(n) = Σ_lm E_lm Y_lm(n)
// with E_lm the RGB *irradiance* coefficients of core::irradianceFromRadiance (w_l·A_l·L_lm,
// no 1/π folded in; penumbra/core/sh_irradiance.h), Y_lm the basis of penumbra/core/sh.h
// (Condon–Shortley phase, index l(l+1)+m), evaluated by the closed-form polynomials of
// core::shEvaluate's float path. Orders 1..kMaxGlShOrder (order 3 = 9 coefficients is the usual).
//
// Rotation: the environment rotated by R (core::ShRotation(order, R) meaning: a light at d moves
// to R·d) gives E'(n) = E(Rᵀn); the program takes R itself and evaluates at Rᵀn, so uploading
// the unrotated E_lm with R equals uploading ShRotation(order, R).apply(E_lm) with identity.
//
// Output: linear exit radiance B in the RGB of an RGBA32F target (alpha 1), unclamped (ringing
// can make it negative). Needs a current OpenGL 3.3+ core context.
#pragma once

#include <penumbra/core/status.h>
#include <penumbra/gl/mesh_buffers.h>
#include <penumbra/gl/program.h>
#include <penumbra/gl/surface.h>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <vector>

namespace penumbra::gl {

constexpr int kMaxGlShOrder = 5;  // the GLSL closed forms cover bands l <= 4

// kPerVertex: E evaluated in the vertex program, B interpolated across triangles.
// kPerFragment: the world normal interpolated, renormalised and E evaluated per fragment.
enum class ShadingRate { kPerVertex, kPerFragment };

const char* shadingRateName(ShadingRate r);  // "vertex", "fragment"

class IrradianceShading {
 public:
  static core::Expected<IrradianceShading> create(ShadingRate rate);

  // `irradiance`: order² RGB E_lm. Invalid input when order is outside 1..kMaxGlShOrder or the
  // size is not order². `rotation` R must be a rotation (environment rotated by R, see above).
  core::Status setLighting(int order, const std::vector<glm::dvec3>& irradiance,
                           const glm::dmat3& rotation = glm::dmat3(1.0));
  // The surface of the next draws (base-colour texture, alpha; gl/surface.h). Default: none.
  void setSurface(const Surface& surface) { surface_ = surface; }
  // World-to-view and view-to-clip (OpenGL clip conventions, z in [−w, w]).
  void setCamera(const glm::dmat4& view, const glm::dmat4& projection);
  // Draws `mesh` (object space) with world transform `model` and linear albedo ρ into the bound
  // framebuffer in the caller's draw state (draw_state.h: kOpaqueState). Normals use
  // inverse-transpose(model).
  void draw(const MeshBuffers& mesh, const glm::dmat4& model, const glm::vec3& albedo) const;

  ShadingRate rate() const { return rate_; }
  const Program& program() const { return program_; }

 private:
  IrradianceShading(ShadingRate rate, Program program);
  ShadingRate rate_;
  Program program_;
  int locModel_ = -1, locView_ = -1, locProjection_ = -1, locNormalMatrix_ = -1, locAlbedo_ = -1;
  int locOrder_ = -1, locCoeffs_ = -1, locRotation_ = -1;
  detail::SurfaceUniforms surfaceUniforms_;
  Surface surface_;
};

}  // namespace penumbra::gl
