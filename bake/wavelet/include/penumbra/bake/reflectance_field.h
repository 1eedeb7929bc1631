// Image-based relighting from reflectance fields (Masselus, Peers, Dutré & Willems, "Relighting
// with 4D Incident Light Fields", SIGGRAPH 2003; the 2D distant-light case): a stack of basis
// images of one fixed view, image k lit by basis k of the incident light, relit under a new light
// as the same matrix × lighting product as Penumbra's image relighting — no 3D model needed.
//
// Directions are those of a 6×N×N cube (core/environment.h: OpenGL face order, texel (i, j) of a
// face, exact texel solid angles ΔΩ_t). A basis is
//   box       an axis-aligned texel rectangle of one face at face size N: w_k(ω) = 1 on it, else 0
//             (the light stage's patches; the basis functions partition the sphere);
//   gaussian  w_k(ω) = exp(−θ²/(2σ²)), θ the angle between ω and the basis's centre direction
//             (overlapping smooth lobes).
// Its measure is ∫ w_k dω in steradians, evaluated on the texels (Σ_t w_k(ω_t)·ΔΩ_t). Image k is
// the view lit by radiance exposure_k · w_k(ω) from direction ω: I_k(p) = exposure_k·∫ w_k·T_p,
// T_p the pixel's reflectance function (response per unit radiance per steradian). The importer
// divides by the exposure, so `images` hold responses to unit radiance over the basis.
//
// Transport (buildReflectanceTransport): per pixel and channel, a row over the cube texels
//   T_p(t) = Σ_k I_k(p)·g_k(t),   g_k(t) = w_k(ω_t)·ΔΩ_t / Σ_t' w_k(ω_t')·W(ω_t')·ΔΩ_t'
// with W = Σ_j w_j the bases' overlap, so that B_p = Σ_t L_t·T_p(t) = Σ_k I_k(p)·c_k: for boxes
// (W = 1) c_k is the mean radiance of the new lighting over patch k; for overlapping Gaussians c_k
// is its w_k-weighted mean divided by the overlap, so Σ_k c_k·w_k reproduces a constant light
// exactly where W is constant (a smooth quasi-interpolant of L). Each row is Haar-transformed,
// thresholded and quantized by core::WaveletTransportBuilder, one transport per channel (the images
// are RGB), each with row albedo 1: channel c of pixel p is relit by transport c alone
// (relightReflectance).
//
// 4D incident light fields (the paper's projector on a gantry): the light is a function of the
// ray, not only of its direction. Rays are parameterized by where they cross the light plane — a
// parallelogram origin + u·edgeU + v·edgeV, (u, v) in [0, 1)², split into a P×P grid of cells,
// cell (a, b) at i = b·P + a covering u in [a/P, (a+1)/P), v in [b/P, (b+1)/P) — and by their
// direction ω, a cube texel as above (ω points from the scene to the light). A box basis is then
// a position patch × a direction patch: cells [cx0, cx1) × [cy0, cy1) and a texel rectangle,
// w_k(i, t) = 1 on both; rays that miss the plane carry no light. The transport row of a pixel
// has P²·6N² entries, T_p(i, t) = Σ_k I_k(p)·ΔΩ_t / (measure_k·cells_k) on the patch (cells_k
// the patch's cell count: light is averaged uniformly over the cells), so B_p = Σ_k I_k(p)·c_k
// with c_k the mean of the new light field over patch k. It is compressed with the separable
// Haar over both patch dimensions (runtime/reflectance_relight.h): the 2D Haar over the cells,
// then the cube Haar of each cell-wavelet slice through core::WaveletTransportBuilder. A 2D field
// is the case P = 1 (every basis covers the whole plane, and the plane does not matter).
//
// Row/column acquisition (the paper's O(M) speed-up, ReflectanceImportOptions::rowColumn): instead
// of the M×M patches of a face, the manifest lists its M rows and M columns (boxes spanning the
// face); patch (r, c) of pixel p is reconstructed as R_r(p)·C_c(p)/S(p) with S = (Σ_r R_r + Σ_c
// C_c)/2, exact when the pixel's response over the face is separable in the patch grid (rank 1)
// and consistent with the measured rows and columns (Σ_c patch(r, c) = R_r when Σ R = Σ C).
#pragma once

#include <penumbra/bake/scene_mesh.h>
#include <penumbra/bake/wavelet_bake.h>
#include <penumbra/core/environment.h>
#include <penumbra/core/image.h>
#include <penumbra/core/status.h>
#include <penumbra/core/wavelet_sparse.h>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace penumbra::bake {

enum class LightBasisKind { kBox, kGaussian };

struct LightBasis {
  LightBasisKind kind = LightBasisKind::kBox;
  int face = 0;                            // kBox: CubeFace order
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;      // kBox: texels [x0, x1) × [y0, y1) of that face
  glm::dvec3 centre{0, 1, 0};              // kGaussian: unit direction
  double sigma = 0.2;                      // kGaussian: radians, in (0, π]
  int cx0 = 0, cy0 = 0, cx1 = 1, cy1 = 1;  // kBox: light-plane cells [cx0, cx1) × [cy0, cy1)
  double measure = 0;                      // ∫ w dω over directions, steradians
  double exposure = 1;                     // radiance scale of the light the image was taken under
  std::string file;                        // the image's file name (manifest), for messages
};

// w_k at direction d (unit).
double lightBasisWeight(const LightBasis& b, int cubeSize, const glm::dvec3& d);
// Σ_t w_k(ω_t)·ΔΩ_t over the cube of face size n.
double lightBasisMeasure(const LightBasis& b, int cubeSize);

// The plane a 4D field's rays cross (above). Informational for import and relighting, which
// work on cells; the synthetic capture traces rays to it.
struct LightPlane {
  glm::dvec3 origin{-1.0, 2.0, -1.0};
  glm::dvec3 edgeU{2.0, 0.0, 0.0};
  glm::dvec3 edgeV{0.0, 0.0, 2.0};
};

struct ReflectanceField {
  int width = 0, height = 0;
  int cubeSize = 0;  // N of the direction parameterization (a power of two, 1..64)
  int cells = 1;     // P of the light plane's grid (a power of two, 1..16); 1: a 2D field
  LightPlane plane;
  std::vector<LightBasis> bases;
  std::vector<core::ImageRgb> images;    // per basis: response to unit radiance (exposure divided)
  std::size_t reconstructedPatches = 0;  // rowColumn: patches estimated from rows and columns
  std::size_t measuredImages = 0;        // images read
};

struct ReflectanceImportOptions {
  // The manifest lists each face's rows and columns; patches are reconstructed (see above).
  bool rowColumn = false;
  // A basis's given measure may differ from the one evaluated on the texels by this fraction.
  double measureTolerance = 1e-3;
};

// Reads DIR/manifest.json and the EXR (or Radiance) images it names (manifest format in
// docs/REFLECTANCE_FIELDS.md). Validates: every image exists and is width×height, finite; boxes
// inside their face and non-empty, Gaussians with a unit-length centre and σ in (0, π]; measures
// within measureTolerance of the evaluated ones; exposures finite and > 0; one kind of basis;
// boxes cover every texel exactly once (an overlap names both images, a hole says how many texels
// and what solid angle), Gaussians leave no texel with Σ_k w_k < 1e-3; rows and columns tile
// their face. I/O errors name the file; invalid input names the manifest entry.
core::Expected<ReflectanceField> importReflectanceField(const std::string& directory,
                                                        const ReflectanceImportOptions& options);

// Writes `field` (images multiplied back by their exposure) as DIR/manifest.json and one EXR per
// basis (named "basis_<k>.exr" unless the basis names a file). DIR must exist.
core::Status writeReflectanceField(const ReflectanceField& field, const std::string& directory);

// The transport: per slice s (P² of them; one for a 2D field) one core::WaveletTransport per
// channel (faceSize N, rows width·height, row albedo 1), built pixel by pixel from the texel rows
// above through the builder with `options` (so memory is the compressed size plus one row).
struct ReflectanceTransport {
  int cells = 1;
  int width = 0, height = 0;
  std::vector<std::array<core::WaveletTransport, 3>> slices;
};
core::Expected<ReflectanceTransport> buildReflectanceTransport(
    const ReflectanceField& field, const core::WaveletBuildOptions& options);

// Relit image under a distant kCube lighting (any face size: core::lightingCube resamples it to
// N), every term: for a 4D field the same light crosses every cell. Through
// runtime::relightReflectanceField, as penumbra-render does.
core::Expected<core::ImageRgb> relightReflectance(const ReflectanceTransport& t,
                                                  const core::EnvironmentMap& cube);
// Relit image under a 4D light field: P² kCube maps of face size N, cell i = b·P + a.
core::Expected<core::ImageRgb> relightLightField(const ReflectanceTransport& t,
                                                 const std::vector<core::EnvironmentMap>& cells);

// ---- Synthetic capture --------------------------------------------------------------------
// A known scene's reflectance field, ray traced: bakeWaveletImage's texel rows T_p(t) of `camera`
// at fine cube size `settings.cubeSize` (every texel traced with settings.raysPerTexel jittered
// rays), and each basis image I_k(p) = Σ_t w_k(ω_t)·T_p(t) — the view under unit radiance over
// basis k. `fine` (optional) receives the texel rows, the reference a direct render takes.
struct SyntheticCapture {
  ReflectanceField field;
  std::vector<float> fineRows;  // width·height × 6·Nf², mono (grey material)
  int fineCubeSize = 0;
};
core::Expected<SyntheticCapture> captureReflectanceField(const std::vector<MeshObject>& objects,
                                                         const WaveletCamera& camera,
                                                         const WaveletMaterial& material,
                                                         const WaveletBakeSettings& settings,
                                                         int basisCubeSize,
                                                         const std::vector<LightBasis>& bases);

// Bases: every texel rectangle of a `grid`×`grid` split of each face at face size n (box), or
// Gaussians centred on those patches' centre directions with σ = `overlap` × the patch's angular
// size (overlapping, smooth); measures evaluated. `rowsColumns`: each face's grid rows and
// columns instead of its patches (the O(M) acquisition).
std::vector<LightBasis> patchBases(int n, int grid);
std::vector<LightBasis> gaussianBases(int n, int grid, double overlap);
std::vector<LightBasis> rowColumnBases(int n, int grid);

// Direct render of a capture under a kCube lighting: Σ_t L_t·T_p(t) at the fine cube, in double.
core::ImageRgb directRender(const SyntheticCapture& capture, const core::EnvironmentMap& cube);

// ---- Synthetic 4D capture (incident light fields) -----------------------------------------
// A known scene lit through `plane`, ray traced: per pixel, the surface the camera sees (as in
// bakeWaveletImage), settings.raysPerTexel jittered rays per texel of the fine cube
// (settings.cubeSize) over the hemisphere of its normal, each kept when it reaches the plane
// unoccluded and weighted f·cos·ΔΩ/R (Blinn–Phong `material`). fineRows[p] holds the pixel's
// response per unit radiance on each fine (cell, texel), cell of the fineCells grid: index
// i·6·Nf² + t, increasing. The basis images are sums over it: I_k(p) = Σ w over patch k, so a
// field of bases at (basisCells, basisCubeSize) needs fineCells and Nf to be multiples of them.
struct LightFieldCapture {
  ReflectanceField field;
  int width = 0, height = 0;
  int fineCells = 0, fineCubeSize = 0;
  std::vector<std::vector<std::pair<std::uint32_t, float>>> fineRows;
};
core::Expected<LightFieldCapture> captureLightField(
    const std::vector<MeshObject>& objects, const WaveletCamera& camera,
    const WaveletMaterial& material, const WaveletBakeSettings& settings, const LightPlane& plane,
    int fineCells, int basisCells, int basisCubeSize, const std::vector<LightBasis>& bases);

// The field of other bases from the same capture's bins (no new rays): the basis images of box
// `bases` at (basisCells, basisCubeSize), which must divide the capture's fine ones.
core::Expected<ReflectanceField> lightFieldFromCapture(const LightFieldCapture& capture,
                                                       int basisCells, int basisCubeSize,
                                                       const std::vector<LightBasis>& bases);

// Box bases of a 4D field: cells in blocks of cellBlock×cellBlock (of the P×P grid) times the
// grid×grid patches of each face at face size n; measures evaluated.
std::vector<LightBasis> lightFieldBases(int cells, int cellBlock, int n, int grid);

// A 4D light given as a function: radiance along the ray crossing the plane at (u, v) in
// direction ω (unit, from the scene toward the light).
using LightFieldFunction = std::function<glm::dvec3(const glm::dvec2& uv, const glm::dvec3& dir)>;
// Its cell maps at (cells, n): the mean over a ps×ps lattice of points in each cell times a
// ds×ds lattice in each texel (an average, not a point sample: coarse maps on the same lattice
// as fine ones are their box filter).
std::vector<core::EnvironmentMap> sampleLightField(const LightFieldFunction& light, int cells,
                                                   int n, int positionSamples,
                                                   int directionSamples);
// Direct render of a 4D capture under cell maps at its fine resolution (fineCells², Nf):
// Σ_(i,t) L(i, t)·w_p(i, t), in double.
core::ImageRgb directRenderLightField(const LightFieldCapture& capture,
                                      const std::vector<core::EnvironmentMap>& fineCells);

}  // namespace penumbra::bake
