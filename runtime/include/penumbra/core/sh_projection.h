// Projection of an environment map onto real SH (sh.h basis):
//   L_lm = Σ_texels L(texel) · Y_lm(d_texel) · ΔΩ_texel
// with the exact texel solid angles of environment.h, accumulated in double in a fixed order
// (rows are reduced in order, so the result does not depend on the thread count).
#pragma once

#include <penumbra/core/environment.h>

#include <glm/vec3.hpp>

#include <vector>

namespace penumbra::core {

struct ShProjectionStats {
  double solidAngle = 0;  // Σ ΔΩ over the texels: 4π up to rounding for a complete map
  std::size_t texels = 0;
};

// order² RGB radiance coefficients of `env`; order >= 1. `threads` = 0 uses every hardware
// thread; the result is byte-identical for any value (rows are cut into fixed 8-row blocks, each
// summed serially, and the block sums are added in row order).
std::vector<glm::dvec3> projectEnvironment(const EnvironmentMap& env, int order,
                                           ShProjectionStats* stats = nullptr, int threads = 0);

}  // namespace penumbra::core
