// Projection of an environment map onto real SH (sh.h basis):
//   L_lm = Σ_texels L(texel) · Y_lm(d_texel) · ΔΩ_texel
// with the exact texel solid angles of environment.h, accumulated in double in a fixed order
// (rows are reduced in order, so the result does not depend on the thread count).
//
// Two routines compute the same sum:
//  - projectEnvironment uses the structure of the maps. Equirect maps separate: every row is one
//    circle about +Y, so the basis there is a row factor (the associated Legendre values of the
//    row's elevation, once per row) times cos/sin(mφ) of the column (once per map); a row costs
//    O(W·(2n−1)) multiply-adds instead of O(W·n²), and the row sums are turned into coefficients
//    about +Y and rotated to the sh.h frame once per map. Columns half a turn apart share their
//    cos/sin up to (−1)^m, so rows are folded in half first (three.js mapping, even W). Cube faces
//    share one basis: each face is the +Z face turned by a signed permutation, so the basis of a
//    row of texels is evaluated once in the face's own frame for all six faces, the four texels
//    mirrored across the face's centre lines are folded into four sums (each basis function is
//    even or odd in u and in v), and each face's coefficients are turned into the sh.h frame
//    once. Everything is double; it agrees with the reference to ~1e-13 relative
//    (tests/unit/projection_fast_test.cpp).
//  - projectEnvironmentReference evaluates the double recurrence basis at every texel: plain and
//    slow, the reference the structured path is tested against.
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
// thread; the result is byte-identical for any value (rows are cut into fixed blocks, each summed
// serially, and the block sums are added in row order).
std::vector<glm::dvec3> projectEnvironment(const EnvironmentMap& env, int order,
                                           ShProjectionStats* stats = nullptr, int threads = 0);

// The same sum texel by texel (the basis at each texel's direction, 8-row blocks in order).
std::vector<glm::dvec3> projectEnvironmentReference(const EnvironmentMap& env, int order,
                                                    ShProjectionStats* stats = nullptr,
                                                    int threads = 0);

}  // namespace penumbra::core
