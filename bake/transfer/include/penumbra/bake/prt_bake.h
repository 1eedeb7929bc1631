// Per-vertex SH precomputed radiance transfer for diffuse surfaces: Sloan, Kautz & Snyder,
// "Precomputed Radiance Transfer for Real-Time Rendering in Dynamic, Low-Frequency Lighting
// Environments", SIGGRAPH 2002 (unshadowed, shadowed and interreflected diffuse transfer).
//
// Quantity stored: transfer vectors T (SH basis of core/sh.h, world directions, glTF frame) such
// that the vertex's diffuse exit radiance is B = Σ_i L_i·T_i, where L_i are the SH coefficients of
// the distant incident radiance L(ω) in world directions. T includes ρ/π, the clamped cosine and
// (for the shadowed and interreflected modes) visibility:
//   unshadowed     T_i = (ρ/π)·∫ max(n·ω,0)·Y_i(ω) dω = (ρ/π)·A_l·Y_i(n)   (analytic, no rays; A_l
//   from
//                  core::lambertZonal)
//   shadowed       T_i = (ρ/π)·(4π/R)·Σ_k V(ω_k)·max(n·ω_k,0)·Y_i(ω_k)     (R directions per vertex
//   over
//                  the whole sphere; only those with n·ω_k > 0 are traced, the rest weigh zero)
//   interreflected T = T⁰ + T¹ + … + T^K, T⁰ the shadowed transfer and
//                  T^b(x) = (ρ(x)/π)·(4π/R)·Σ_k (1−V(ω_k))·max(n·ω_k,0)·T^{b−1}(hit_k),
//                  T^{b−1}(hit) interpolated barycentrically over the hit triangle's vertices. Only
//                  the previous bounce is gathered (gathering the running sum counts early bounces
//                  again). Hits on the back of a surface (where the ray leaves along the hit
//                  triangle's interpolated vertex normal) occlude but carry zero light.
// n is the vertex normal, which decides the hemisphere; ρ the vertex's albedo
// (MeshObject::albedoAt: per vertex for textured objects). Materials decide what rays pass
// (ray_scene.h: single-sided surfaces from behind, MASK holes, BLEND / transmission).
#pragma once

#include <penumbra/bake/ray_scene.h>
#include <penumbra/bake/scene_mesh.h>
#include <penumbra/core/status.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace penumbra::bake {

enum class PrtMode { kUnshadowed, kShadowed, kInterreflected };

// "unshadowed", "shadowed", "interreflected"; false when the name is unknown.
bool parsePrtMode(const std::string& name, PrtMode* out);
const char* prtModeName(PrtMode mode);

// Which R directions a vertex uses.
enum class PrtDirections {
  kRotatedFibonacci,  // the spherical Fibonacci set turned by vertexRotation(seed, object, vertex):
                      // errors decorrelate between neighbours (noise instead of banding)
  kSharedFibonacci,   // the same set for every vertex; Y_i(ω_k) is evaluated once for all
};

struct PrtSettings {
  int order = 3;  // SH bands, 2..8 (order² coefficients)
  PrtMode mode = PrtMode::kShadowed;
  int bounces = 1;  // interreflected only: K >= 0 (0 gives the shadowed transfer)
  int rays = 256;   // R directions per vertex over the whole sphere, >= 1
  std::uint64_t seed = 1;
  bool rgb = false;  // force three channels; otherwise one channel when every albedo is grey
  int threads = 0;   // 0: TBB's default (honours tbb::global_control); > 0: an arena of that size
  PrtDirections directions = PrtDirections::kRotatedFibonacci;
  RayQuery query = RayQuery::kStream;
  // Interreflected only: start the bounces from the unshadowed transfer instead of the shadowed one
  // (light reaches every vertex; bounce rays still come from the visibility pass). This is the
  // white-furnace configuration for validating the bounce operator inside closed geometry; real
  // bakes leave it false.
  bool unshadowedDirect = false;
  // Objects whose vertices are baked (non-zero entries); empty: all. The others only occlude and
  // their rows stay zero. Ignored by kInterreflected, whose bounces need every object's transfer.
  std::vector<std::uint8_t> bakeObjects;
  // Of the baked objects, only vertices [first, second) of object o when o <
  // bakeVertexRanges.size() (a sharded bake's vertex block); the other rows stay zero. Every
  // vertex's row depends only on its own inputs, so a row is the same bytes whichever range baked
  // it. Ignored by kInterreflected.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> bakeVertexRanges;
};

// Per object: vertexCount rows of order²·channels floats. Row v, coefficient i, channel c is
// transfer[v·order²·channels + i·channels + c] (RGB interleaved per coefficient).
struct PrtObjectTransfer {
  std::string name;
  // true: T includes the object's own ρ/π as above. false (MeshObject::albedoPerFragment: a
  // base-colour texture): T is baked for ρ = 1 at the receiver — (1/π)·cosine·visibility plus the
  // bounces, whose light already carries the albedos of the surfaces it bounced off — and the
  // runtime multiplies by ρ per fragment (texture × baseColorFactor).
  bool albedoInTransfer = true;
  std::vector<float> transfer;
  std::vector<std::uint32_t> skippedVertices;  // rows left zero: the normal was zero or not finite
                                               // (e.g. vertices no face uses)
};

struct PrtResult {
  int order = 0;
  int channels = 0;  // 1 (mono) or 3 (RGB)
  PrtMode mode = PrtMode::kShadowed;
  std::vector<PrtObjectTransfer> objects;  // same order as the input
};

struct PrtStats {
  std::size_t vertices = 0;         // over all objects
  std::size_t skippedVertices = 0;  // zero or non-finite normal
  std::size_t raysCast = 0;         // directions with n·ω > 0 that were traced
  std::size_t raysOccluded = 0;
  std::size_t hitsStored = 0;    // front-face hits kept for the bounces
  std::size_t backFaceHits = 0;  // occluded by the back of a surface (carry no light)
  int channels = 0;
  double secondsSetup = 0;       // world transform, normals, BVH build
  double secondsVisibility = 0;  // direct (unshadowed/shadowed) pass
  std::vector<double> secondsPerBounce;
};

// Called with the phase ("visibility", "bounce 1", …) and its completed fraction in [0, 1]. Calls
// may come from worker threads but never two at once.
using PrtProgress = std::function<void(const char* phase, double fraction)>;

// Bakes every vertex of every object; objects occlude each other (one scene). Results are
// byte-identical at any thread count. Usage error for settings out of range; invalid input (naming
// the object and element) for non-finite positions or transforms, bad indices, a normal count that
// differs from the position count, or an albedo outside [0, 1]; internal error when Embree fails.
core::Expected<PrtResult> bakePrt(const std::vector<MeshObject>& objects,
                                  const PrtSettings& settings, PrtStats* stats = nullptr,
                                  const PrtProgress& progress = {});

}  // namespace penumbra::bake
