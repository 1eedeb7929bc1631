// All-frequency wavelet transport bake (Ng, Ramamoorthi & Hanrahan, "All-Frequency Shadows Using
// Non-linear Wavelet Lighting Approximation", SIGGRAPH 2003): one transport row per vertex of a
// hero object (geometry relighting) or per pixel of a fixed camera (image relighting), over the
// texels of a 6×N×N cube (faces and texel directions of core/environment.h), Haar-transformed per
// face, quantized and stored light-major (core/wavelet_sparse.h).
//
// Quantity per cube texel t (world directions, glTF frame), ΔΩ_t its EXACT solid angle, ω_t its
// centre direction; ΔΩ is applied here, exactly once (the lighting is raw texel radiance):
//   vertex rows  T(t) = V̄_t · max(n·ω_t, 0) · ΔΩ_t / π          (ρ = 1: the object's RGB albedo is
//                the row albedo of the WaveletTransport, B_c = ρ_c · Σ L̃_c·T̃ — mono × RGB)
//   pixel rows   T(t) = V̄_t · f(ω_t, ωo) · max(n·ω_t, 0) · ΔΩ_t, Blinn–Phong
//                f = kd/π + ks·(e+8)/(8π)·max(n·h, 0)^e, h = normalize(ω_t + ωo), ωo the direction
//                from the hit to the eye; row albedo 1 (kd, ks are grey scalars).
// V̄_t is the fraction of R rays through texel t (each jittered uniformly within the texel's
// face-coordinate square; a jittered direction below the normal's horizon is replaced by ω_t) that
// escape the scene. Texels with max(n·ω_t, 0) = 0 weigh zero and are never traced; a face whose
// four corner directions all lie below the horizon is skipped whole (n·d is linear in the face
// coordinates before normalisation, so its maximum over the face is at a corner — exact).
// Jitter is keyed by (seed, object, vertex) (pixel rows: (seed, 0xFFFFFFFF, pixel)), work is cut
// into fixed blocks and rows enter the builder in row order: byte-identical results at any thread
// count. Every object of the input occludes (one RayScene); only hero objects get rows.
#pragma once

#include <penumbra/bake/ray_scene.h>
#include <penumbra/bake/scene_mesh.h>
#include <penumbra/core/haar_rows.h>
#include <penumbra/core/status.h>
#include <penumbra/core/wavelet_sparse.h>

#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace penumbra::bake {

inline constexpr int kWaveletMinCube = 8;
inline constexpr int kWaveletMaxCube = 64;

struct WaveletBakeSettings {
  int cubeSize = 32;           // N: a power of two in 8..64 (6·N² lights)
  int raysPerTexel = 1;        // R in 1..64
  int bits = 8;                // 6, 7 or 8: signed quantization (core/wavelet_quantize.h); 0: float
  bool dither = false;         // quantization dither (off: round to nearest)
  float dropThreshold = 0.0f;  // |T̃| <= this is dropped before quantization (0 keeps all)
  std::uint64_t seed = 1;
  int threads = 0;                       // 0: TBB's default; > 0: an arena of that size
  std::vector<std::string> heroObjects;  // names; empty: every object gets rows
  RayQuery query = RayQuery::kStream;
  bool keepTexelRows = false;  // also return the unquantized texel-domain rows (tests, small bakes)
  std::size_t maxTermsPerRow = 0;  // triple product visibility: keep each row's largest (0: all)
};

// Blinn–Phong material of image relighting (grey: one scalar kd and ks).
struct WaveletMaterial {
  float kd = 0.8f;         // diffuse reflectance in [0, 1]
  float ks = 0.2f;         // specular reflectance in [0, 1] (kd + ks <= 1 for energy conservation)
  float exponent = 32.0f;  // Blinn–Phong exponent e >= 0
};

// A pinhole camera: "eye=x,y,z;target=x,y,z;fov=deg;size=WxH" (fov vertical, degrees in (0, 180);
// up = +Y unless the view is vertical, then +Z). Pixel (x, y), row 0 at the top, looks through the
// pixel centre.
struct WaveletCamera {
  glm::dvec3 eye{0.0, 0.0, 3.0};
  glm::dvec3 target{0.0};
  double fovDeg = 45.0;
  int width = 64, height = 64;
  std::string text;  // the string it was parsed from (for metadata)
};
core::Expected<WaveletCamera> parseWaveletCamera(const std::string& text);
// Unit world direction of the ray through pixel (x, y)'s centre.
glm::dvec3 cameraRayDirection(const WaveletCamera& camera, int x, int y);

struct WaveletObjectTransport {
  std::string name;
  std::uint32_t objectIndex = 0;  // in the input list
  core::WaveletTransport transport;
  std::vector<std::uint32_t> skippedRows;  // rows left zero (zero normal; pixels: no hit)
  std::vector<float> texelRows;            // keepTexelRows only: rows × 6N², texel domain, float
};

struct WaveletBakeStats {
  std::size_t rows = 0;         // vertices (or pixels) given rows
  std::size_t skippedRows = 0;  // zero-normal vertices, pixels that hit nothing
  std::size_t raysCast = 0;     // visibility rays traced
  std::size_t raysOccluded = 0;
  std::size_t texelsTraced = 0;   // texels above the horizon (R rays each)
  std::size_t texelsSkipped = 0;  // texels below the horizon, never traced
  std::size_t facesSkipped = 0;   // whole faces below the horizon
  std::size_t nonZeros = 0;       // stored non-zeros over all objects
  std::size_t matrixBytes = 0;    // core::WaveletTransport::matrixBytes over all objects
  double secondsSetup = 0;        // world transform, BVH build, texel tables
  double secondsTrace = 0;        // rays + rows + Haar (parallel)
  double secondsCompress = 0;     // sparse builder (serial, row order) incl. quantization
  double secondsTotal = 0;
};

// Phase ("trace") and completed fraction; calls may come from worker threads, never two at once.
using WaveletProgress = std::function<void(const char* phase, double fraction)>;

// Geometry relighting: rows for every vertex of every hero object. Usage error for settings out of
// range or an unknown hero name; invalid input (naming the object) for bad meshes or an albedo
// outside [0, 1]; internal error when Embree fails.
core::Expected<std::vector<WaveletObjectTransport>> bakeWaveletTransport(
    const std::vector<MeshObject>& objects, const WaveletBakeSettings& settings,
    WaveletBakeStats* stats = nullptr, const WaveletProgress& progress = {});

// Triple product (glossy) visibility of a hero (Ng, Ramamoorthi & Hanrahan 2004): per vertex the
// fraction V̄_t of each cube texel's rays that escape, with no cosine and no solid angle (the
// BRDF table, core/brdf_table.h, holds max(n·ω,0)·ΔΩ), 0 below the vertex's horizon (never
// traced: the surface itself hides it), in the global frame; Haar per face, sparsified
// (dropThreshold, maxTermsPerRow) and quantized per (vertex, face) (core/haar_rows.h).
struct TripleVisibility {
  std::string name;
  std::uint32_t objectIndex = 0;
  core::HaarRows visibility;
  std::vector<std::uint32_t> skippedRows;  // zero-normal vertices (empty rows)
  std::vector<float> texelRows;            // keepTexelRows only
};

// Rows for every vertex of every hero, with the jitter, thread and error rules of
// bakeWaveletTransport.
core::Expected<std::vector<TripleVisibility>> bakeTripleVisibility(
    const std::vector<MeshObject>& objects, const WaveletBakeSettings& settings,
    WaveletBakeStats* stats = nullptr, const WaveletProgress& progress = {});

// Image relighting: rows = width·height pixels (row y·width + x) of `camera`, material for every
// surface; hero names are ignored (everything visible is shaded). The result's name is "view".
core::Expected<WaveletObjectTransport> bakeWaveletImage(const std::vector<MeshObject>& objects,
                                                        const WaveletCamera& camera,
                                                        const WaveletMaterial& material,
                                                        const WaveletBakeSettings& settings,
                                                        WaveletBakeStats* stats = nullptr,
                                                        const WaveletProgress& progress = {});

}  // namespace penumbra::bake
