// Per-vertex SH transfer matrices for glossy surfaces: Sloan, Kautz & Snyder, "Precomputed Radiance
// Transfer for Real-Time Rendering in Dynamic, Low-Frequency Lighting Environments", SIGGRAPH 2002,
// §6 (glossy transfer). Rays, offsets, direction sets and the interreflection gather are those of
// prt_bake.h.
//
// Quantity stored: a matrix M per vertex mapping the SH coefficients L_j of distant incident
// radiance (core/sh.h basis, the bake frame = world directions at bake time, glTF frame, as the
// diffuse transfer) to the SH coefficients of the vertex's *transferred incident radiance*
//   L'(s) = Σ_i (M·L)_i Y_i(s),
// the light that arrives at the vertex from direction s after the scene has shadowed and
// reflected it, restricted to the hemisphere above the vertex normal n (H_n(s) = 1 when n·s > 0).
// No cosine and no BRDF are inside M: the runtime convolves L' with the BRDF's zonal lobe
// (core/sh_lobe.h) and evaluates it at the reflected view direction (runtime/glossy.h):
//   unshadowed     M_ij = ∫ H_n(s) Y_i(s) Y_j(s) ds = (Rot_n · Z · Rot_nᵀ)_ij   (analytic: Z the
//                  hemisphere matrix about +z by exact Gauss–Legendre quadrature, Rot_n the SH
//                  rotation taking +z to n; no rays)
//   shadowed       M_ij = (4π/R)·Σ_k H_n(ω_k)·V(ω_k)·Y_i(ω_k)·Y_j(ω_k)   (symmetric)
//   interreflected M += (4π/R)·Σ_{k: hit} H_n(ω_k)·Y_i(ω_k)·T_j(hit_k), T the diffuse transfer of
//                  the hit point (prt_bake.h, ρ of the hit surface inside, interpolated
//                  barycentrically): light that has bounced off other surfaces arrives as their
//                  diffuse exit radiance. The surfaces it bounces off are treated as diffuse
//                  (their own glossiness is not followed). With `bounces` K the hit points'
//                  transfer carries K − 1 bounces, so the glossy receiver sees K.
// Index order: value (v, i, j, c) = matrices[((v·n² + i)·n² + j)·channels + c] — row i the
// transferred-radiance coefficient, column j the lighting coefficient, RGB interleaved innermost
// (docs/CONVENTIONS.md "Glossy transfer matrices"). Channels: 1 unless interreflected light is
// coloured (an albedo that is not grey) or `rgb` is set; the receiver's own albedo is never in M.
#pragma once

#include <penumbra/bake/prt_bake.h>
#include <penumbra/bake/scene_mesh.h>
#include <penumbra/core/status.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace penumbra::bake {

inline constexpr int kMinGlossyOrder = 2;
inline constexpr int kMaxGlossyOrder = 6;  // 1296 coefficients per channel and vertex

struct GlossySettings {
  int order = 4;  // kMinGlossyOrder..kMaxGlossyOrder
  PrtMode mode = PrtMode::kShadowed;
  int bounces = 1;  // interreflected: K >= 1 bounces reach the receiver
  int rays = 256;   // directions per vertex over the whole sphere (only n·ω > 0 are traced)
  std::uint64_t seed = 1;
  bool rgb = false;  // three channels even when every albedo is grey
  int threads = 0;   // as PrtSettings
  // Objects that get matrices (non-zero entries); empty: all. The others occlude and reflect.
  std::vector<std::uint8_t> bakeObjects;
  // Interreflected: the diffuse transfer of every object at `order` or higher to gather at the
  // hits (bakePrt's result with K − 1 bounces, or the scene bake's own). Null: baked here.
  const PrtResult* diffuse = nullptr;
};

struct GlossyObjectTransfer {
  std::string name;
  bool baked = false;                          // false: not in bakeObjects, matrices empty
  std::vector<float> matrices;                 // vertices × n²·n²·channels, index order above
  std::vector<std::uint32_t> skippedVertices;  // zero or non-finite normal: matrix left zero
};

struct GlossyResult {
  int order = 0;
  int channels = 0;
  PrtMode mode = PrtMode::kShadowed;
  std::vector<GlossyObjectTransfer> objects;  // same order as the input
};

struct GlossyStats {
  std::size_t vertices = 0;  // that got matrices
  std::size_t raysCast = 0, raysOccluded = 0, hitsGathered = 0;
  double secondsDiffuse = 0;  // bakePrt for the gather (interreflected, when not given)
  double secondsMatrices = 0;
};

// Bakes matrices for the chosen objects of one scene (all objects occlude each other). Byte-
// identical at any thread count. Usage error for settings out of range; the input errors of
// bakePrt; invalid input when a given diffuse transfer does not match the objects or its order is
// lower than `order`.
core::Expected<GlossyResult> bakeGlossy(const std::vector<MeshObject>& objects,
                                        const GlossySettings& settings,
                                        GlossyStats* stats = nullptr);

// The unshadowed hemisphere matrix about the unit normal n (n² × n², row-major, i·n² + j), the
// analytic form the unshadowed mode stores: for tests and references.
std::vector<double> hemisphereTransferMatrix(int order, const glm::dvec3& n);

}  // namespace penumbra::bake
