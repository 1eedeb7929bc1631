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

#include <glm/vec3.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace penumbra::bake {

enum class LightBasisKind { kBox, kGaussian };

struct LightBasis {
  LightBasisKind kind = LightBasisKind::kBox;
  int face = 0;                        // kBox: CubeFace order
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // kBox: texels [x0, x1) × [y0, y1) of that face
  glm::dvec3 centre{0, 1, 0};          // kGaussian: unit direction
  double sigma = 0.2;                  // kGaussian: radians, in (0, π]
  double measure = 0;                  // ∫ w dω, steradians
  double exposure = 1;                 // radiance scale of the light the image was taken under
  std::string file;                    // the image's file name (manifest), for messages
};

// w_k at direction d (unit).
double lightBasisWeight(const LightBasis& b, int cubeSize, const glm::dvec3& d);
// Σ_t w_k(ω_t)·ΔΩ_t over the cube of face size n.
double lightBasisMeasure(const LightBasis& b, int cubeSize);

struct ReflectanceField {
  int width = 0, height = 0;
  int cubeSize = 0;  // N of the direction parameterization (a power of two, 1..64)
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

// Texel-domain rows of the transport: rows = width·height pixels (row y·width + x), 6·N² texels
// each, one array per channel (rows × 6N² floats, face-major texels).
std::array<std::vector<float>, 3> reflectanceTexelRows(const ReflectanceField& field);

// The transport, one core::WaveletTransport per channel (faceSize N, rows width·height, row
// albedo 1), built from reflectanceTexelRows through the builder with `options`.
core::Expected<std::array<core::WaveletTransport, 3>> buildReflectanceTransport(
    const ReflectanceField& field, const core::WaveletBuildOptions& options);

// Relit image: pixel p's channel c = Σ_j L̃_{j,c}·T̃_{c,j}(p) over every light (all terms) of a
// kCube lighting of face size N (core::lightingCube resamples any cube to N).
core::Expected<core::ImageRgb> relightReflectance(const std::array<core::WaveletTransport, 3>& t,
                                                  int width, int height,
                                                  const core::EnvironmentMap& cube);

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

}  // namespace penumbra::bake
