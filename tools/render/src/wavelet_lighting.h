// The lighting of a wavelet pack: an environment map resampled to the pack's cube (face size N),
// as `penumbra-bake relight` does (bake/cli/src/cmd_relight.cpp), optionally rotated about +Y.
#pragma once

#include <penumbra/core/environment.h>

#include <glm/mat3x3.hpp>

namespace penumbra::render {

// Raw texel radiance of the cube of face size n that lights the scene when the map is rotated by
// `rotation` (a light at direction d moves to R·d): texel t gets the mean of L(Rᵀ·ω) over a
// supersampled grid of directions ω in t. With R = identity this is exactly cmd_relight.cpp's
// cube (a cube of size n as is; an equirect through core::equirectToCube with the same
// supersampling; another cube through an equirect of 4N×2N first), so images match its CSV.
core::EnvironmentMap waveletLightingCube(const core::EnvironmentMap& env, int n,
                                         const glm::dmat3& rotation);

}  // namespace penumbra::render
