// Environment maps in memory and their direction conventions. Every direction is a world direction
// in the glTF frame (right-handed, +Y up). docs/CONVENTIONS.md repeats these with figures.
//
// Equirect (lat-long), two mappings:
//  - kThreeJs (Radiance .hdr, EXR without an `envmap` attribute): for a W×H image, texel (i, j),
//    j = 0 the top row: u = (i+0.5)/W, v = 1 − (j+0.5)/H, azimuth a = 2π(u − 0.5),
//    elevation e = π(v − 0.5), d = (cos e·cos a, sin e, cos e·sin a). The image centre looks along
//    +X, the top row is +Y. Texel solid angle exactly (2π/W)(sin e_top − sin e_bottom).
//  - kOpenExrLatLong (EXR with envmap = latlong): OpenEXR's Imf::LatLongMap — pixel centres at
//    integer positions over the data window, latitude = −π(y/(H−1) − 0.5), longitude =
//    −2π(x/(W−1) − 0.5), d = (sin lon·cos lat, sin lat, cos lon·cos lat): the centre looks along
//    +Z, the first and last columns coincide. Texel solid angles are those of the cells around each
//    sample (half cells at the poles and at the duplicated seam column), summing to exactly 4π.
//
// Cube: faces in OpenGL order +X, −X, +Y, −Y, +Z, −Z, each N×N; texel (i, j) has s = (i+0.5)/N,
// t = (j+0.5)/N, image row 0 at t = 0, never mirrored; with u = 2s − 1, v = 2t − 1 (OpenGL's
// (sc, tc, ma) table inverted):
//   +X: ( 1, −v, −u)   −X: (−1, −v,  u)   +Y: ( u,  1,  v)
//   −Y: ( u, −1, −v)   +Z: ( u, −v,  1)   −Z: (−u, −v, −1)   (then normalised)
// Exact texel solid angle: difference of atan2(xy, √(x²+y²+1)) over the texel's corners.
#pragma once

#include <penumbra/core/image.h>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace penumbra::core {

enum class EquirectMapping { kThreeJs, kOpenExrLatLong };

enum class CubeFace { kPosX = 0, kNegX, kPosY, kNegY, kPosZ, kNegZ };

struct EnvironmentMap {
  enum class Kind { kEquirect, kCube };
  Kind kind = Kind::kEquirect;
  EquirectMapping mapping = EquirectMapping::kThreeJs;  // kEquirect only
  ImageRgb equirect;                                    // kEquirect
  std::array<ImageRgb, 6> faces;                        // kCube: OpenGL order, square, equal size
  std::string source;                                   // file or pattern it came from

  std::size_t texels() const;
  int cubeSize() const { return faces[0].width; }
};

// ---- equirect -------------------------------------------------------------------------------
// Direction of texel (i, j)'s centre (its sample point, for kOpenExrLatLong).
glm::dvec3 equirectTexelDirection(EquirectMapping m, int width, int height, int i, int j);
// Exact solid angle of texel (i, j) (depends on j only for kThreeJs).
double equirectTexelSolidAngle(EquirectMapping m, int width, int height, int i, int j);
// Continuous pixel coordinates of a direction: the inverse of the mapping, in the same units as
// (i + 0.5, j + 0.5) for kThreeJs and (i, j) for kOpenExrLatLong. For bilinear lookups.
glm::dvec2 equirectPixelOf(EquirectMapping m, int width, int height, const glm::dvec3& d);

// ---- cube -----------------------------------------------------------------------------------
// Unit direction through face coordinates u, v in [−1, 1] (table above).
glm::dvec3 cubeDirection(CubeFace face, double u, double v);
// Direction of texel (i, j)'s centre on an N×N face.
glm::dvec3 cubeTexelDirection(CubeFace face, int n, int i, int j);
// Exact solid angle of texel (i, j) on an N×N face (same on every face).
double cubeTexelSolidAngle(int n, int i, int j);
// Every texel's cubeTexelSolidAngle(n, i, j) at [j·N + i], bit for bit. Per-frame code needs them
// without 4N² atan2s a call: for N a power of two up to 1024 the table is made once per process
// (thread-safe) and shared; other sizes get a table of their own.
std::shared_ptr<const std::vector<double>> cubeFaceSolidAngles(int n);
// Face and u, v in [−1, 1] of a direction (OpenGL's major-axis rule; ties go to X, then Y).
CubeFace cubeFaceOf(const glm::dvec3& d, double* u, double* v);

// Bilinear radiance lookup in any environment map (nearest face for cubes, wrap in azimuth).
glm::dvec3 sampleEnvironment(const EnvironmentMap& env, const glm::dvec3& d);

// Resampling between layouts: `supersample`² jittered-free stratified samples per output texel.
EnvironmentMap equirectToCube(const EnvironmentMap& equirect, int faceSize, int supersample = 2);
EnvironmentMap cubeToEquirect(const EnvironmentMap& cube, int width, int height,
                              int supersample = 2);

}  // namespace penumbra::core
