// The environment map drawn behind a scene: each pixel shows the radiance L(Rᵀd) along its world
// view ray d (R the environment's rotation, as in irradiance_shading.h), bilinearly filtered, in
// the map's own mapping (penumbra/core/environment.h: three.js or OpenEXR lat-long equirect, or an
// OpenGL-order cube, uploaded unmirrored). Linear radiance into the bound RGBA32F target.
// Needs a current OpenGL 3.3+ core context.
#pragma once

#include <penumbra/core/environment.h>
#include <penumbra/core/status.h>
#include <penumbra/gl/program.h>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

namespace penumbra::gl {

class EnvironmentBackground {
 public:
  // Uploads the map as RGB32F; invalid input for an empty map or one larger than the driver's
  // texture limit.
  static core::Expected<EnvironmentBackground> create(const core::EnvironmentMap& env);

  EnvironmentBackground(EnvironmentBackground&& other) noexcept;
  EnvironmentBackground& operator=(EnvironmentBackground&& other) noexcept;
  EnvironmentBackground(const EnvironmentBackground&) = delete;
  EnvironmentBackground& operator=(const EnvironmentBackground&) = delete;
  ~EnvironmentBackground();

  // Full-screen pass: draw it first, then the scene, with depth test and writes off
  // (draw_state.h kBackgroundState, the caller's).
  // Only the rotation part of `view` is used. `scale` multiplies the radiance.
  void draw(const glm::dmat4& view, const glm::dmat4& projection,
            const glm::dmat3& rotation = glm::dmat3(1.0), float scale = 1.0f) const;

 private:
  explicit EnvironmentBackground(Program program);
  void release();
  Program program_;
  unsigned texture_ = 0;
  unsigned vao_ = 0;
  int mapping_ = 0;  // uMapping in environment_background.frag
  int width_ = 0, height_ = 0;
};

}  // namespace penumbra::gl
