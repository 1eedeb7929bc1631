// Resampling between equirect and cube layouts: each output texel averages supersample² stratified
// bilinear lookups placed on a regular grid inside the texel (in the output's own coordinates).
#include <penumbra/core/environment.h>

#include "parallel_rows.h"

#include <cassert>
#include <cmath>

namespace penumbra::core {

EnvironmentMap equirectToCube(const EnvironmentMap& equirect, int faceSize, int supersample) {
  assert(equirect.kind == EnvironmentMap::Kind::kEquirect &&
         "equirectToCube(): not an equirect map");
  assert(faceSize > 0 && supersample > 0 && "equirectToCube(): bad size");
  EnvironmentMap cube;
  cube.kind = EnvironmentMap::Kind::kCube;
  cube.source = equirect.source;
  for (auto& f : cube.faces) f = ImageRgb(faceSize, faceSize);
  const int ss = supersample;
  const double inv = 1.0 / (double(ss) * ss);
  const std::size_t rows = std::size_t(6) * std::size_t(faceSize);
  detail::forEachBlock(rows, 0, [&](std::size_t row) {
    const int face = static_cast<int>(row / std::size_t(faceSize));
    const int j = static_cast<int>(row % std::size_t(faceSize));
    ImageRgb& img = cube.faces[face];
    for (int i = 0; i < faceSize; ++i) {
      glm::dvec3 sum(0.0);
      for (int b = 0; b < ss; ++b) {
        const double v = 2.0 * (j + (b + 0.5) / ss) / faceSize - 1.0;
        for (int a = 0; a < ss; ++a) {
          const double u = 2.0 * (i + (a + 0.5) / ss) / faceSize - 1.0;
          sum += sampleEnvironment(equirect, cubeDirection(static_cast<CubeFace>(face), u, v));
        }
      }
      img.set(i, j, glm::vec3(sum * inv));
    }
  });
  return cube;
}

EnvironmentMap cubeToEquirect(const EnvironmentMap& cube, int width, int height, int supersample) {
  assert(cube.kind == EnvironmentMap::Kind::kCube && "cubeToEquirect(): not a cube map");
  assert(width > 0 && height > 0 && supersample > 0 && "cubeToEquirect(): bad size");
  constexpr double kPi = 3.14159265358979323846;
  EnvironmentMap eq;
  eq.kind = EnvironmentMap::Kind::kEquirect;
  eq.mapping = EquirectMapping::kThreeJs;
  eq.source = cube.source;
  eq.equirect = ImageRgb(width, height);
  const int ss = supersample;
  const double inv = 1.0 / (double(ss) * ss);
  detail::forEachBlock(std::size_t(height), 0, [&](std::size_t row) {
    const int j = static_cast<int>(row);
    for (int i = 0; i < width; ++i) {
      glm::dvec3 sum(0.0);
      for (int b = 0; b < ss; ++b) {
        const double v = 1.0 - (j + (b + 0.5) / ss) / height;
        const double e = kPi * (v - 0.5);
        for (int a = 0; a < ss; ++a) {
          const double u = (i + (a + 0.5) / ss) / width;
          const double az = 2.0 * kPi * (u - 0.5);
          const glm::dvec3 d(std::cos(e) * std::cos(az), std::sin(e), std::cos(e) * std::sin(az));
          sum += sampleEnvironment(cube, d);
        }
      }
      eq.equirect.set(i, j, glm::vec3(sum * inv));
    }
  });
  return eq;
}

}  // namespace penumbra::core
