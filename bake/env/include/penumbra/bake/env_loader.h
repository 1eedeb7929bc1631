// Loading HDR environment maps (OpenEXR, Radiance .hdr) into core::EnvironmentMap.
//
// Formats: only HDR data is accepted, recognised by magic number (OpenEXR 0x762f3101, Radiance
// "#?RADIANCE" / "#?RGBE"), never by extension. OpenEXR: scanline or tiled (the full-resolution
// level of mip-mapped files), half/float/uint, any compression OpenEXR reads (DWAA/DWAB included),
// R, G, B (alpha ignored) or Y alone (grey); data-window offsets are handled. Texel values are
// linear radiance exactly as stored (no exposure header applied).
//
// Layouts (environment.h gives the direction conventions of the result):
//  - kEquirect (2:1): kept as an equirect map; OpenEXR files with `envmap = latlong` use
//    EquirectMapping::kOpenExrLatLong (any aspect), everything else kThreeJs.
//  - kHCross (4:3) and kVCross (3:4), N = face size:
//        hcross:      [+Y]               vcross:      [+Y]
//                [-X] [+Z] [+X] [-Z]             [-X] [+Z] [+X]
//                     [-Y]                            [-Y]
//                                                     [-Z] (stored rotated 180°)
//    Every face block is an OpenGL face image as is (row 0 at t = 0), except vcross's −Z, which is
//    rotated 180° so that it folds onto −Y and +Y; the unfolded net is continuous across every
//    fold.
//  - kProbe (1:1): Debevec's angular map: for image coordinates (u, v) ∈ [−1, 1]² (u right, v up)
//    with ρ = √(u²+v²) ≤ 1, the direction is −Z turned by θ = πρ towards (u, v, 0):
//    d = (sin θ·u/ρ, sin θ·v/ρ, −cos θ) — the centre looks along −Z, the rim is +Z. It is resampled
//    into a cube of face size max(1, round(D/4)) (D the probe's side, which keeps the angular
//    resolution at the centre), each cube texel averaging 4×4 stratified bilinear probe lookups.
//  - kFaces: six files px, nx, py, ny, pz, nz (three.js naming = OpenGL +X, −X, +Y, −Y, +Z, −Z)
//  each
//    an OpenGL face image as is: either a directory holding px.hdr/px.exr … or a path pattern with
//    %s (replaced by px … nz). Faces must be square and equal-sized.
//  - kAuto: a directory or a %s pattern → faces; an OpenEXR `envmap = cube` file → OpenEXR's
//    vertical strip (+X, −X, +Y, −Y, +Z, −Z top to bottom in OpenEXR's own face orientation,
//    converted texel for texel with Imf::CubeMap); else by aspect: 2:1 equirect, 4:3 hcross,
//    3:4 vcross, 1:1 probe.
//
// Files are read through bake/io's input_file.h: only regular files (a device, FIFO or directory
// given as a map or a face is refused before it is opened), never more than their size, and inside
// the confinement root when the program set one. Sizes in headers are checked against the bytes
// present before the image is allocated (an EXR's chunk table and its codec's largest expansion;
// a Radiance file's least bytes per scanline). Luminance/chroma EXRs (Y, RY, BY) are converted to
// RGB by OpenEXR's RgbaInputFile.
//
// Errors (core::Status classes): missing, unreadable or not a regular file → kIo; not HDR,
// truncated, zero size, absurd size (> 2^28 texels or a side > 65536), fewer bytes than the
// declared size needs, wrong aspect for the layout, unequal or non-square faces, non-finite texels
// (unless replaceNonFinite), a path outside the confinement root → kInvalidInput. Every message
// names the file.
#pragma once

#include <penumbra/core/environment.h>
#include <penumbra/core/status.h>

#include <cstddef>
#include <string>

namespace penumbra::bake {

enum class EnvLayout { kAuto, kEquirect, kHCross, kVCross, kProbe, kFaces };

// Names: "auto", "equirect", "hcross", "vcross", "probe", "faces". parseEnvLayout returns false
// (and leaves *out alone) for anything else.
bool parseEnvLayout(const std::string& name, EnvLayout* out);
const char* envLayoutName(EnvLayout layout);

struct EnvLoadOptions {
  EnvLayout layout = EnvLayout::kAuto;
  bool replaceNonFinite = false;  // NaN/Inf components → 0 (counted) instead of an error
  bool clampNegative = false;     // negative components → 0 (still counted)
};

// Counts are of source texels the map is built from (a texel counts once however many of its
// components are bad); `texels` is the size of the loaded map.
struct EnvLoadStats {
  std::size_t texels = 0, nonfiniteTexels = 0, negativeTexels = 0;
  EnvLayout layout = EnvLayout::kAuto;  // the layout actually used (kFaces for OpenEXR cube strips)
  std::string format;  // e.g. "OpenEXR (half, ZIP, tiled, mip-mapped, envmap=latlong)"
};

core::Expected<core::EnvironmentMap> loadEnvironment(const std::string& path,
                                                     const EnvLoadOptions& options,
                                                     EnvLoadStats* stats = nullptr);

}  // namespace penumbra::bake
