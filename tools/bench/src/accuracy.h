// penumbra-bench accuracy: what each quality knob costs in time and what it buys in error, measured
// against a reference computed another way (brute-force quadrature, high-ray Monte Carlo, the dense
// unquantized product, a high-resolution cube, a high bounce count).
//
// Quantities: every error is the relative L2 norm ‖approx − ref‖ / ‖ref‖ over all RGB components,
// in vertex space (per-vertex exit radiance or irradiance) and in image space (the same per-vertex
// colours Gouraud-interpolated by a small CPU rasterizer into a fixed orthographic view; covered
// pixels only). Times are medians of `runs` (>= 3) repetitions: bake seconds (the offline step the
// knob changes) and frame milliseconds (the per-frame CPU runtime work the knob changes).
#pragma once

#include <penumbra/bake/scene_mesh.h>
#include <penumbra/core/environment.h>
#include <penumbra/core/sh_irradiance.h>
#include <penumbra/core/status.h>
#include <penumbra/core/wavelet_select.h>

#include <glm/vec3.hpp>

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace penumbra::bench {

// One measured setting of one knob: one CSV line.
struct AccuracyRow {
  std::string knob;   // e.g. "sh_order", "wavelet_terms:area"
  std::string value;  // the setting ("3", "1024", "hann")
  double errorVertex = 0;
  double errorImage = 0;
  double bakeSeconds = 0;
  double frameMs = 0;
  double negativeFraction = 0;  // share of vertices with a negative channel (SH ringing)
  std::size_t vertices = 0;
  std::string map, mesh;
  std::string reference;  // what the error is measured against
};

// The CSV header (units in the names: _s seconds, _ms milliseconds, rel_l2 a ratio, frac a ratio).
const char* accuracyCsvHeader();
std::string accuracyCsvLine(const AccuracyRow& row);

// ---- measurement helpers ----------------------------------------------------------------------

// ‖a − r‖ / ‖r‖ over equal-length arrays (0 when both are 0).
double relativeL2(const std::vector<double>& approx, const std::vector<double>& ref);
// Median wall time of `runs` calls of f, in seconds.
double medianSeconds(int runs, const std::function<void()>& f);

// A mesh in world space merged into one object (transforms applied), prepared (normals unit).
core::Expected<bake::MeshObject> loadBenchMesh(const std::string& path);
// Vertex-clustering decimation (uniform grid, cell size searched so the result has at most about
// `targetVertices` vertices), then prepareMesh (degenerate faces dropped, normals regenerated).
bake::MeshObject decimateMesh(const bake::MeshObject& mesh, std::size_t targetVertices);

// Fixed orthographic view of a mesh (looking along −Z then tilted, fitted to its bounds) rasterized
// once into a visibility buffer; shade() interpolates per-vertex RGB into width·height·3 doubles
// (uncovered pixels stay 0 and count in neither norm since both images have them 0).
class VertexImage {
 public:
  VertexImage(const bake::MeshObject& mesh, int width, int height);
  std::vector<double> shade(const std::vector<double>& vertexRgb) const;
  std::size_t coveredPixels() const { return covered_; }

 private:
  int width_, height_;
  std::size_t covered_ = 0;
  std::vector<int> triangle_;    // per pixel, −1 when empty
  std::vector<glm::vec3> bary_;  // per pixel
  std::vector<std::uint32_t> indices_;
};

// ---- references -------------------------------------------------------------------------------

// Energy-conserving resampling of an equirect map onto an N×N cube: each source texel's
// radiance·ΔΩ lands in the cube texel holding its direction, then is divided by that texel's exact
// solid angle. Unlike point sampling it cannot miss a single-texel light or over-weight a sun
// (requires a source finer than the cube).
core::EnvironmentMap binToCube(const core::EnvironmentMap& equirect, int n);

// Brute-force irradiance E(n) = Σ_texels L·max(n·ω, 0)·ΔΩ over every texel of `cube` (double),
// for each vertex normal: RGB per vertex.
std::vector<double> bruteForceIrradiance(const core::EnvironmentMap& cube,
                                         const std::vector<glm::vec3>& normals);

// Monte Carlo shadowed SH transfer (ρ/π)·(4π/R)·Σ V·max(n·ω,0)·Y_i(ω) with R directions of a
// spherical Fibonacci set turned by one fixed random rotation per vertex (independent of bakePrt's
// direction keying), traced with bake::RayScene. Rows of order² floats per vertex, mono.
core::Expected<std::vector<double>> referenceShadowedTransfer(const bake::MeshObject& mesh,
                                                              int order, int rays,
                                                              std::uint64_t seed);

// Per-vertex wavelet transport rows in the TEXEL domain over a 6·N² cube (wavelet_cube.h
// convention, ρ = 1): T(t) = V(ω_t)·max(n·ω_t, 0)·ΔΩ_t/π, V traced from the offset vertex along the
// texel centre direction with bake::RayScene (one ray per texel; the bench's own stand-in for
// bake/wavelet). rows × 6N² floats.
core::Expected<std::vector<float>> waveletTexelRows(const bake::MeshObject& mesh, int n);

// Dense product B_v = ρ_v · Σ_t T_v(t)·L(t) in double: RGB per vertex. `cube` has face size n.
std::vector<double> denseWaveletProduct(const std::vector<float>& rows, std::size_t count, int n,
                                        const core::EnvironmentMap& cube, const glm::vec3& albedo);

// ---- the sweep --------------------------------------------------------------------------------

struct BenchMap {
  std::string name;
  core::EnvironmentMap map;  // as loaded (equirect or cube)
  double top01Share = 0;     // share of solid-angle-weighted luminance in the brightest 0.1%
};
struct BenchMeshEntry {
  std::string name;
  bake::MeshObject mesh;  // decimated
};

struct AccuracyConfig {
  bool quick = false;
  int runs = 3;
  int threads = 0;
  std::vector<BenchMap> maps;          // SH knobs run on each
  std::vector<BenchMeshEntry> meshes;  // PRT knobs run on each; meshes[0] for the rest
  int sunMap = 0;                      // index into maps: the strongest sun (Ng 2003 comparison)
  int imageSize = 128;
  std::function<void(const std::string&)> log;  // progress lines
};

// Every knob, grouped by CSV file stem ("sh_order", "sh_window", "prt_rays", "prt_bounces",
// "wavelet_terms", "wavelet_cube", "wavelet_bits", "ng2003_sh_vs_wavelet").
struct KnobTable {
  std::string file;
  std::vector<AccuracyRow> rows;
};
core::Expected<std::vector<KnobTable>> runAccuracy(const AccuracyConfig& config);

// Individual sweeps (the tests call them on small cases).
std::vector<AccuracyRow> sweepShOrder(const BenchMap& map, const BenchMeshEntry& mesh,
                                      const VertexImage& image, core::ShWindow window,
                                      const std::vector<int>& orders, int cubeSize, int runs);
core::Expected<std::vector<AccuracyRow>> sweepPrtRays(const BenchMap& map,
                                                      const BenchMeshEntry& mesh,
                                                      const VertexImage& image,
                                                      const std::vector<int>& rays,
                                                      int referenceRays, int runs, int threads);
core::Expected<std::vector<AccuracyRow>> sweepPrtBounces(
    const BenchMap& map, const BenchMeshEntry& mesh, const VertexImage& image,
    const std::vector<int>& bounces, int referenceBounces, int rays, int runs, int threads);
// Terms per priority, bits and (when cubeSizes is non-empty) cube resolution, on rows built here.
struct WaveletSweep {
  int n = 16;
  std::vector<std::size_t> terms;
  std::vector<int> bits;  // 0 = float
  std::vector<int> cubeSizes;
  int referenceCube = 64;
  bool ng2003 = false;
  std::vector<int> shOrders;  // Ng 2003 comparison orders (terms = order²)
};
core::Expected<std::vector<KnobTable>> sweepWavelet(const BenchMap& map, const BenchMeshEntry& mesh,
                                                    const VertexImage& image,
                                                    const WaveletSweep& sweep, int runs,
                                                    int threads);

// Summary helpers: the knee of a curve (first point after which the log-log slope of error against
// the knob's time falls below `slope` in magnitude, i.e. doubling the time buys less than
// 1 − 2^−slope of error) and the cheapest setting within `target` error.
std::size_t kneeIndex(const std::vector<AccuracyRow>& curve, bool byFrame, double slope = 0.25);

}  // namespace penumbra::bench
