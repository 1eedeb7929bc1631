// Relighting a reflectance field (Masselus, Peers, Dutré & Willems, "Relighting with 4D Incident
// Light Fields", SIGGRAPH 2003) from its per-pixel wavelet transports, the way penumbra-bake
// imports it (bake/reflectance_field.h, docs/REFLECTANCE_FIELDS.md).
//
// 2D (distant light): three transports, one per channel, rows = the view's pixels, lights = the
// 6·N² cube Haar coefficients; pixel p's channel c = Σ_j L̃_{j,c}·T̃_{c,j}(p).
//
// 4D (incident light field): the light L(i, t) is given per position cell i of a P×P grid on the
// light plane (row-major, cell (a, b) at i = b·P + a) and per cube texel t: the radiance arriving
// from direction ω_t along a ray that crossed the plane in cell i. The transform is separable:
// the cube Haar per cell (core/wavelet_cube.h) and then, per cube coefficient j, the 2D Haar over
// the cells (core/haar2d.h, non-standard, orthonormal), so L̃(s, j) is indexed by a cell wavelet s
// and a cube wavelet j. The transport was built with the same transform; slice s holds the
// three channel transports of cell wavelet s, and B_c(p) = Σ_s Σ_j L̃_c(s, j)·T̃_{c,s,j}(p).
// Both transforms are orthonormal, so with every term this equals the texel-domain product. A 2D
// field is the 4D one with P = 1.
//
// Pack layout: per-pixel wavelet objects NAME.r, NAME.g, NAME.b (2D) or NAME.s<k>.r/.g/.b for
// k = 0..P²−1 (4D), all of one face size and one view size.
//
// Every term is used (no selection): a field's transports are small, and the relit image is
// then exact up to quantization. Slices are summed in increasing s, channels independently, so
// the image is the same bytes at any thread count; a GPU product (gl::WaveletComputeRelighter)
// with the same coefficients gives the same bytes per slice, hence the same image.
#pragma once

#include <penumbra/core/environment.h>
#include <penumbra/core/image.h>
#include <penumbra/core/job_system.h>
#include <penumbra/core/status.h>
#include <penumbra/core/wavelet_cube.h>
#include <penumbra/core/wavelet_sparse.h>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace penumbra::runtime {

class PackView;

struct ReflectanceFieldObjects {
  std::string name;           // NAME
  int cells = 1;              // P: 1 for a 2D field
  int faceSize = 0;           // N
  int width = 0, height = 0;  // the view
  // Per slice s (P² of them), the pack objects of channels r, g, b.
  std::vector<std::array<std::size_t, 3>> slices;
};

// The reflectance field of `pack` (its per-pixel wavelet objects named as above). Invalid input
// when the pack holds other objects, a channel or slice is missing, the slice count is not P² for
// a power of two P in 1..16, or the objects disagree in face size or view.
core::Expected<ReflectanceFieldObjects> findReflectanceField(const PackView& pack);

// The lighting's coefficients: one kCube map of face size N per cell (cells.size() == P², P a
// power of two; one map for 2D). Result[s] = the cube wavelets of cell wavelet s. Invalid input
// for a wrong count or face size, a non-cube map or a non-finite texel.
core::Expected<std::vector<core::CubeWaveletsRgb>> lightFieldWavelets(
    const std::vector<core::EnvironmentMap>& cells, int faceSize);

// A separable 4D light: `cube` (a distant light) through a pattern over the light plane,
// L(i, ω) = pattern_i·cube(ω), P² cells (cell (a, b) at b·P + a). The pattern is an image with
// (u, v) = ((x + ½)/W, (y + ½)/H), row 0 at v = 0; pattern_i is its mean over the pixels whose
// centres fall in cell i, or the pixel under the cell's centre when none does (a pattern smaller
// than the grid). A window's shadow or a projector slide. Invalid input for a negative or
// non-finite pattern value or an empty pattern.
core::Expected<std::vector<core::EnvironmentMap>> patternLightField(
    const core::EnvironmentMap& cube, const core::ImageRgb& pattern, int cells);

// The relit image (width·height·3 floats, row 0 at the top, linear RGB) from the slices'
// transports (slices[s][c], all rows = width·height, face size N) and lightFieldWavelets' output.
// jobs: null = core::defaultJobSystem().
core::Status relightReflectanceField(
    const std::vector<std::array<core::WaveletTransportView, 3>>& slices,
    const std::vector<core::CubeWaveletsRgb>& lighting, float* rgbOut,
    core::JobSystem* jobs = nullptr);

// The transports of `objects` in `pack`, read in place (the pack must outlive them).
std::vector<std::array<core::WaveletTransportView, 3>> reflectanceFieldViews(
    const PackView& pack, const ReflectanceFieldObjects& objects);

}  // namespace penumbra::runtime
