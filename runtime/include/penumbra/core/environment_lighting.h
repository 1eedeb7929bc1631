// One distant environment as every Penumbra program lights with it. computeEnvironmentLighting() is
// the only routine that turns a map into lighting: the bake stores its result in environment packs
// (docs/PACK_FORMAT.md, `ENVH`), and penumbra-render, penumbra-editor and `penumbra-bake relight`
// call it on a map given on their command line. SH objects, wavelet heroes and the path chooser's
// spectrum (runtime/lighting_spectrum.h) are all derived from one EnvironmentLighting, so the
// error a chooser estimates describes the lighting that is drawn.
//
// What it holds (all in the map's own frame; world directions, glTF frame, core/environment.h):
//  - radiance: RGB radiance SH of order kMaxShOrder (64 coefficients, core/sh.h basis: real,
//    orthonormal, index l(l+1)+m, Condon–Shortley phase), unwindowed: *radiance*, no 1/π, no
//    cosine. Band energies (Parseval) and lower orders come from it. Bands from radianceOrder
//    on are zero (not projected: a per-frame capture), never missing energy of the map.
//  - windowed: the first order² of `radiance` times the window factors w_l chosen for `order`
//    (core/sh_irradiance.h chooseShWindow): what SH PRT objects and SH irradiance are lit with.
//  - totalEnergy: ∫|L|² dω of the map itself (RGB sum, exact texel solid angles), for the SH
//    residual of the spectrum.
//  - cube: raw texel radiance on a 6×S×S cube (OpenGL face order, core/environment.h). Where every
//    map texel is smaller than half a cube texel, each map texel is splatted whole into the cube
//    texel its centre falls in (∫L over each cube texel is kept exactly and a one-texel light stays
//    one texel); coarser maps are resampled with 4×4 stratified bilinear samples per texel; a cube
//    of size S is copied as it is. The all-frequency lighting of any face size n ≤ S and rotation
//    comes from it through lightingCube().
#pragma once

#include <penumbra/core/environment.h>
#include <penumbra/core/sh.h>
#include <penumbra/core/sh_irradiance.h>
#include <penumbra/core/status.h>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include <string>
#include <vector>

namespace penumbra::core {

struct EnvironmentLightingSettings {
  int order = 3;                      // SH order the runtime lights with, 1..kMaxShOrder
  ShWindow window = ShWindow::kAuto;  // window applied to the order-`order` SH
  int cubeFaceSize = 64;              // S: a power of two in 1..1024
  int threads = 0;                    // projection threads (0 = all); results do not depend on it
  // Bands projected into `radiance`, order..kMaxShOrder; the rest stay zero. A game that
  // captures its sky every frame lights at `order` and projects only those bands.
  int radianceOrder = kMaxShOrder;
};

struct EnvironmentLighting {
  std::string name;                  // the environment's name (scene file), or the map's file stem
  std::string source;                // the map it came from: a file name without directories
  int order = 0;                     // of `windowed`
  std::vector<glm::dvec3> radiance;  // kMaxShOrder² RGB, unwindowed
  int radianceOrder = kMaxShOrder;   // bands of `radiance` that were projected (the rest are 0)
  WindowChoice window;               // factors: `order` entries
  std::vector<glm::dvec3> windowed;  // order² RGB
  double totalEnergy = 0;            // ∫|L|² dω, ≥ 0
  EnvironmentMap cube;               // kCube, S×S faces, finite, ≥ 0 where the map was

  int cubeFaceSize() const { return cube.cubeSize(); }
};

// Fails (invalid input, naming map.source) on an empty map, non-finite texels, an order outside
// 1..kMaxShOrder, a face size that is not a power of two in 1..1024, or a projection that
// overflows (radiance near FLT_MAX). name and source are left for the caller to set.
Expected<EnvironmentLighting> computeEnvironmentLighting(const EnvironmentMap& map,
                                                         const EnvironmentLightingSettings& s);

// Lighting given as SH alone (a game's own probe): `radiance` holds order² RGB radiance
// coefficients, used as they are (window none, the rest of the 64 zero); ∫|L|² is taken as
// Σ|L_i|² (nothing beyond the given order); the cube is the SH evaluated at each texel centre of
// a 6×S×S cube, clamped at 0. Invalid input for an order outside 1..8, a count other than
// order², non-finite values or a bad face size.
Expected<EnvironmentLighting> environmentLightingFromSh(int order,
                                                        const std::vector<glm::dvec3>& radiance,
                                                        int cubeFaceSize = 16);

// The radiance cube size programs use when they light objects with wavelet transport of face
// size up to n (0: none): max(64, 2n), so any rotation resamples from twice the resolution.
int defaultCubeFaceSize(int maxWaveletFaceSize);

// Checks the invariants above (sizes, orders, finite values, factors in [0, 1], windowed equal to
// radiance × factors within 1e-12 relative). What readers of stored lighting call.
Status validateEnvironmentLighting(const EnvironmentLighting& lighting);

// The all-frequency lighting cube: raw texel radiance on a 6×n×n cube (n a power of two) of the
// environment `cube` (a kCube map of face size S) rotated by `rotation` (a light at direction d
// moves to R·d). Identity and n = S: a copy. Identity and S a multiple of n: each texel is the
// solid-angle weighted mean of the S/n × S/n texels it covers (∫L kept exactly). Otherwise each
// texel is the solid-angle weighted mean of L(Rᵀω) over a stratified grid of max(2, 2S/n)²
// directions ω in it (nearest texel of the source): rotation resamples a cube that is already
// resampled, so it is exact only for quarter turns of an S cube lit at n = S. The one routine
// every relighter's lighting comes from.
EnvironmentMap lightingCube(const EnvironmentMap& cube, int n, const glm::dmat3& rotation);

}  // namespace penumbra::core
