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

#include <penumbra/bake/cpca.h>
#include <penumbra/bake/glossy_bake.h>
#include <penumbra/bake/prt_bake.h>
#include <penumbra/bake/scene_mesh.h>
#include <penumbra/bake/triple_material.h>
#include <penumbra/bake/wavelet_bake.h>
#include <penumbra/core/brdf_table.h>
#include <penumbra/core/environment.h>
#include <penumbra/core/sh_irradiance.h>
#include <penumbra/core/status.h>
#include <penumbra/core/wavelet_select.h>
#include <penumbra/runtime/glossy_transfer.h>

#include <glm/mat3x3.hpp>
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
  std::string scene;      // scene name (--scene), "default" for the built-in assets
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
  // World to view rotation of the fixed view (the viewer looks along −Z of the view frame): the
  // glossy sweep takes its eye direction from it so that its image error is of the view it shades.
  static glm::dmat3 viewRotation();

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
// (requires a source finer than the cube). `rotation` turns the map: the radiance a source texel
// shows in direction ω lands in direction rotation·ω.
core::EnvironmentMap binToCube(const core::EnvironmentMap& equirect, int n,
                               const glm::dmat3& rotation = glm::dmat3(1.0));

// `count` rotations for averaging an error over where a small light falls in the cube grids: the
// identity, then uniformly random rotations from a fixed seed (the same at every run).
std::vector<glm::dmat3> lightingRotations(int count);

// Brute-force irradiance E(n) = Σ_texels L·max(n·ω, 0)·ΔΩ over every texel of `cube` (double),
// for each vertex normal: RGB per vertex.
std::vector<double> bruteForceIrradiance(const core::EnvironmentMap& cube,
                                         const std::vector<glm::vec3>& normals);

// Monte Carlo shadowed SH transfer (ρ/π)·(4π/R)·Σ V·max(n·ω,0)·Y_i(ω) with R directions of a
// spherical Fibonacci set turned by one fixed random rotation per vertex (independent of bakePrt's
// direction keying), traced with bake::RayScene. Rows of order² floats per vertex, mono.
// `occluders` (world space) shadow the rays too.
core::Expected<std::vector<double>> referenceShadowedTransfer(
    const bake::MeshObject& mesh, int order, int rays, std::uint64_t seed,
    const std::vector<bake::MeshObject>& occluders = {});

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
  bake::MeshObject mesh;  // decimated, world space (worldFromObject identity), name = `name`
  // Objects that shadow it and bounce light onto it (--scene: the other objects of its planner
  // component, decimated, world space); baked alongside, only `mesh`'s rows are measured.
  std::vector<bake::MeshObject> occluders;
  int waveletCube = 0;  // the scene's all-frequency cube N for this hero (0: the run's default)
};

// The project's wavelet bake (bake/wavelet: jittered rays per texel, horizon culling) of `entry`
// as the hero with its occluders, one object's transport; keepTexelRows also returns the
// unquantized texel-domain rows (the dense reference's input).
core::Expected<bake::WaveletObjectTransport> bakeWaveletRows(const BenchMeshEntry& entry, int n,
                                                             int raysPerTexel, int bits,
                                                             bool keepTexelRows, int threads);

struct AccuracyConfig {
  bool quick = false;
  int runs = 3;
  int threads = 0;
  std::vector<BenchMap> maps;          // SH knobs run on each
  std::vector<BenchMeshEntry> meshes;  // PRT knobs run on each
  bool shOnEveryMesh = false;          // SH irradiance knobs on each mesh (else meshes[0] only)
  std::vector<std::size_t> heroes;     // indices into meshes: the wavelet knobs run on each
  int sunMap = 0;                      // index into maps: the strongest sun (Ng 2003 comparison)
  std::string scene = "default";       // the CSVs' scene column
  int imageSize = 128;
  std::function<void(const std::string&)> log;  // progress lines
};

// Every knob, grouped by CSV file stem ("sh_order", "sh_window", "prt_rays", "prt_bounces",
// "wavelet_terms", "wavelet_bits", "wavelet_cube", "wavelet_rays_per_texel",
// "ng2003_sh_vs_wavelet", "inverse_lighting", "glossy", "triple", "triple_vs_glossy_sh",
// "light_field").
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
// Terms per priority, bits and (when cubeSizes is non-empty) cube resolution and rays per texel,
// on rows from bakeWaveletRows. Terms, bits and Ng 2003 are measured against the dense product of
// the same bake's texel rows; cube resolution (one curve per cubeRays value) and rays per texel
// (at n) against the dense product of a referenceCube bake with referenceRays jittered rays.
struct WaveletSweep {
  int n = 16;
  int raysPerTexel = 1;  // the bake's R for terms, bits and Ng 2003 (the planner's: 1)
  std::vector<std::size_t> terms;
  std::vector<int> bits;  // 0 = float
  std::vector<int> cubeSizes;
  std::vector<int> cubeRays = {1};      // one wavelet_cube curve per R
  std::vector<int> raysPerTexelValues;  // wavelet_rays_per_texel at n (needs cubeSizes)
  int referenceCube = 64;
  int referenceRays = 8;
  // Cube and rays-per-texel errors are the mean over this many turns of the map
  // (lightingRotations): one sun's error depends on where it falls within the texels of each N.
  int lightRotations = 8;
  bool ng2003 = false;
  std::vector<int> shOrders;  // Ng 2003 comparison orders (terms = order²)
};
core::Expected<std::vector<KnobTable>> sweepWavelet(const BenchMap& map, const BenchMeshEntry& mesh,
                                                    const VertexImage& image,
                                                    const WaveletSweep& sweep, int runs,
                                                    int threads);

// Inverse lighting (bake/inverse): recovered SH against the map's for each transfer mode, order
// and noise level (a fraction of the mean pixel). errorVertex: the coefficients' relative L2;
// errorImage: the fit against the noise-free photo over the used pixels; bakeSeconds: building the
// operator (transfer bake + rays); frameMs: the solve (QR, GSVD, GCV). `vertices` holds the used
// pixels.
struct InverseSweep {
  std::vector<bake::PrtMode> modes = {bake::PrtMode::kUnshadowed, bake::PrtMode::kShadowed};
  std::vector<int> orders = {2, 3, 4, 6, 8};
  std::vector<double> noise = {0.0, 0.001, 0.01, 0.1};
  int rays = 256;
  int imageSize = 96;
};
core::Expected<std::vector<AccuracyRow>> sweepInverseLighting(const BenchMap& map,
                                                              const BenchMeshEntry& mesh,
                                                              const InverseSweep& sweep, int runs,
                                                              int threads);

// Glossy PRT (bake/glossy_bake.h, bake/cpca.h, runtime/glossy_transfer.h): shadowed transfer
// matrices at SH order n, whole or as clustered PCA with K clusters and N vectors. The error is
// of the glossy exit radiance specular ⊙ Σ λ_l t_i Y_i(R) (glossyExitRadiance, the material's
// zonal lobe) at every vertex facing the VertexImage's viewer, R the view direction reflected
// about the normal; other vertices are 0 in both. Knobs:
//   glossy_order     whole matrices at each order, against the referenceOrder bake (same rays and
//                    seed, so an order-n matrix is the top-left block of the reference's: the
//                    curve is the SH truncation of transfer, lighting and lobe, not ray noise)
//   glossy_clusters  K at `order`, N = clustersVectors, against the whole matrices at `order`
//   glossy_vectors   N at `order`, K = vectorsClusters, against the same
// bakeSeconds: bakeGlossy (+ compressCpca); frameMs: the per-frame CPU runtime work, the CPCA
// projection plus every vertex's transferred radiance, or the whole per-vertex products (the lobe
// and the evaluation at R, the same n² work for both, are left out, as penumbra-benchmark-glossy
// does). `value` carries the storage (GlossyTransferView::storedBytes), "K=64 (0.62 MB)", since
// the CSV has no column for it.
struct GlossySweep {
  std::vector<int> orders = {3, 4, 5, 6};
  int referenceOrder = bake::kMaxGlossyOrder;
  int order = 4;
  std::vector<int> clusters = {1, 4, 16, 64, 256};
  int clustersVectors = 8;
  std::vector<int> vectors = {0, 1, 2, 4, 8, 16};
  int vectorsClusters = 64;
  // int16 is what packs hold by default (scene file "weights"); float32 keeps CPCA's guarantees
  // exact (non-increasing in K and N, exact at full rank) for the tests.
  bake::CpcaWeights weights = bake::CpcaWeights::kInt16;
  int rays = 256;
  runtime::GlossyMaterial material;  // Phong, exponent 16
};
core::Expected<std::vector<AccuracyRow>> sweepGlossy(const BenchMap& map,
                                                     const BenchMeshEntry& mesh,
                                                     const VertexImage& image,
                                                     const GlossySweep& sweep, int runs,
                                                     int threads);

// Triple product (bake::bakeTripleVisibility, core/brdf_table.h, runtime::TripleRelighter) on
// `mesh` decimated to maxVertices, cube n, the material's tripleLobesFor lobes, a far eye along
// the VertexImage's view (facing vertices only; the others are 0 in every curve). File "triple":
//   triple_lighting_terms    K lighting terms (0 = all) per frame, kArea priority
//   triple_visibility_terms  bake maxTermsPerRow (0 = all) per vertex, float rows
//   triple_brdf_terms        HaarRowsOptions::maxTerms per BRDF table entry (0 = all)
// each against the all-terms float product (the brute-force texel sum Σ L·V·ρ̃). File
// "triple_vs_glossy_sh" (compareSh): per SH order, the shadowed glossy SH whole matrices and the
// triple product with 8-bit visibility truncated to the same bytes per vertex, both shading the SH
// path's Phong lobe (the triple through a table of it) under the map binned to the cube, against
// a brute-force texel sum with the exact normal and view. bakeSeconds: the bake (+ table build);
// frameMs: relight, or the SH per-vertex products. `value` carries the storage.
struct TripleSweep {
  int n = 16;
  int raysPerTexel = 1;
  std::size_t maxVertices = 500;
  std::vector<std::size_t> lightingTerms = {10, 30, 100, 300, 0};
  std::vector<std::size_t> visibilityTerms = {16, 64, 256, 0};
  std::vector<std::size_t> brdfTerms = {8, 32, 128, 0};
  core::BrdfTableLayout layout;  // faceSize is set to n
  bake::TripleMaterialSettings material;
  int imageSize = 96;
  bool compareSh = true;
  std::vector<int> shOrders = {3, 4, 5};
  int shRays = 256;
  runtime::GlossyMaterial shMaterial;  // Phong, exponent 16
};
core::Expected<std::vector<KnobTable>> sweepTriple(const BenchMap& map, const BenchMeshEntry& mesh,
                                                   const TripleSweep& sweep, int runs, int threads);

// 4D incident light fields (accuracy_light_field.cpp): the mesh on a floor under a plane, relit
// by a projector above the plane (a light whose direction depends on where a ray crosses it), a
// width×height view captured once at fineCells² cells × the fineCube cube. Knobs:
// light_field_cells (P, with grid² direction patches per face of `cube`; P = 1 is a 2D field)
// and light_field_bits (at bitsCells). Error: relative L2 over the pixels against the direct
// render of the capture's bins; bake_s: building the transport (the import), frame_ms: relighting
// with every term.
struct LightFieldSweep {
  int width = 48, height = 36;
  int fineCells = 16, fineCube = 16, raysPerTexel = 1;
  int cube = 8, grid = 4;
  // 16 cells measured once: 0.0717 against 8's 0.0696 at 5× the build time — the 96 direction
  // patches limit it by then (docs/ACCURACY.md), so the run stops at 8.
  std::vector<int> cells = {1, 2, 4, 8};
  std::vector<int> bits = {6, 7, 8, 0};
  int bitsCells = 4;
};
core::Expected<std::vector<AccuracyRow>> sweepLightField(const BenchMeshEntry& mesh,
                                                         const LightFieldSweep& sweep, int runs,
                                                         int threads);

// Summary helpers: the knee of a curve (first point after which the log-log slope of error against
// the knob's time falls below `slope` in magnitude, i.e. doubling the time buys less than
// 1 − 2^−slope of error) and the cheapest setting within `target` error.
std::size_t kneeIndex(const std::vector<AccuracyRow>& curve, bool byFrame, double slope = 0.25);

}  // namespace penumbra::bench
