// Haar wavelets on a cube map: six faces in OpenGL order (environment.h), each its own 2D Haar
// tree (haar2d.h); no basis function crosses a face edge.
//
// Global index: j = face·N² + k with k = y·N + x the in-face coefficient (haar2d.h layout); a
// texel-domain cube uses the same index for texel (i, j) of a face: face·N² + j·N + i.
// Lighting: the transform of RAW texel radiance (no solid angle). Transport: the transform of
// T(texel) = V·max(n·ω, 0)·(ρ/π)·ΔΩ(texel), so B = Σ_j L̃_j·T̃_j with ΔΩ applied exactly once.
#pragma once

#include <penumbra/core/environment.h>
#include <penumbra/core/status.h>

#include <cstdint>
#include <vector>

namespace penumbra::core {

inline std::size_t cubeWaveletCount(int n) { return 6 * std::size_t(n) * std::size_t(n); }

// In-place transforms of a whole cube (6·N² values, face-major).
void cubeHaarForward(float* cube, int n);
void cubeHaarForward(double* cube, int n);
void cubeHaarInverse(float* cube, int n);
void cubeHaarInverse(double* cube, int n);

// RGB wavelet coefficients of a lighting cube, channel-planar: r[j], g[j], b[j].
struct CubeWaveletsRgb {
  int n = 0;
  std::vector<float> r, g, b;
  std::size_t count() const { return r.size(); }
};

// Haar transform of a kCube environment map's raw texel radiance. Fails (invalid input) when the
// map is not a cube or its face size is not a power of two in 1..1024. Accumulates in double.
Expected<CubeWaveletsRgb> cubeHaarForwardRgb(const EnvironmentMap& cube);

// Support of every cube coefficient (index j): in texels (size², same on every face) and as an
// exact solid angle (sum of cubeTexelSolidAngle over the support, steradians; the six faces'
// scaling functions sum to 4π).
std::vector<float> cubeSupportTexels(int n);
std::vector<double> cubeSupportSolidAngles(int n);

}  // namespace penumbra::core
