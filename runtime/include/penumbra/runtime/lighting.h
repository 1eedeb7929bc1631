// Distant lighting as the runtime holds it: RGB radiance SH (core/sh.h basis: real, orthonormal,
// index l(l+1)+m, Condon–Shortley phase) of order 1..8, plus the environment's rotation.
//
// Units: the coefficients L_i are of *radiance* (what core::projectEnvironment returns), not of
// irradiance and without any 1/π: a PRT vertex's exit radiance is B = Σ_i L_i T_i, and the
// irradiance at normal n is Σ A_l L_lm Y_lm(n) (core/sh_irradiance.h).
//
// Rotation: R carries the environment along — a light at direction d in the map is lit from
// R·d in the world (core/sh_rotation.h's meaning).
//
// Built once through Builder (validated in build()), then immutable: the frame loop reads it from
// any thread without locks.
#pragma once

#include <penumbra/core/sh.h>
#include <penumbra/core/status.h>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include <vector>

namespace penumbra::runtime {

class Lighting {
 public:
  class Builder {
   public:
    // order² RGB radiance coefficients in the map's own frame.
    Builder& radiance(int order, std::vector<glm::dvec3> coefficients);
    Builder& rotation(const glm::dmat3& worldFromMap);
    // Fails (Status::invalid) on an order outside 1..core::kMaxShOrder, a coefficient count other than order²,
    // non-finite values or a matrix that is not a proper rotation.
    core::Expected<Lighting> build() const;

   private:
    int order_ = 0;
    std::vector<glm::dvec3> coefficients_;
    glm::dmat3 rotation_{1.0};
  };

  int order() const { return order_; }
  // Radiance coefficients in the world frame (the rotation applied).
  const std::vector<glm::dvec3>& worldRadiance() const { return world_; }

  // Coefficients of this lighting as seen from an object whose current orientation is
  // `worldFromBake` relative to the pose it was baked in (identity for static objects): the
  // world lighting rotated by worldFromBakeᵀ, truncated or zero-padded to `order`. `out` gets
  // order² RGB triples as floats (what the GL programs take).
  void inObjectFrame(const glm::dmat3& worldFromBake, int order, std::vector<glm::vec3>* out) const;

 private:
  int order_ = 0;
  std::vector<glm::dvec3> world_;
};

}  // namespace penumbra::runtime
