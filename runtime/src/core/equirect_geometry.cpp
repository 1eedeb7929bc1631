// Equirectangular (lat-long) geometry: three.js's equirect mapping and OpenEXR's Imf::LatLongMap
// (ImfEnvmap.h), with exact texel solid angles (2π/W)(sin e_top − sin e_bottom) per cell.
#include <penumbra/core/environment.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cassert>
#include <cmath>

namespace penumbra::core {

namespace {
constexpr double kPi = 3.14159265358979323846;

// OpenEXR latitude of (continuous) row y: +π/2 at row 0, −π/2 at row H−1.
double exrLatitude(int height, double y) {
  return height > 1 ? -kPi * (y / (height - 1) - 0.5) : 0.0;
}
double exrLongitude(int width, double x) {
  return width > 1 ? -2.0 * kPi * (x / (width - 1) - 0.5) : 0.0;
}
}  // namespace

glm::dvec3 equirectTexelDirection(EquirectMapping m, int width, int height, int i, int j) {
  assert(width > 0 && height > 0 && i >= 0 && i < width && j >= 0 && j < height &&
         "equirectTexelDirection(): texel out of range");
  if (m == EquirectMapping::kThreeJs) {
    const double u = (i + 0.5) / width;
    const double v = 1.0 - (j + 0.5) / height;
    const double a = 2.0 * kPi * (u - 0.5);
    const double e = kPi * (v - 0.5);
    return {std::cos(e) * std::cos(a), std::sin(e), std::cos(e) * std::sin(a)};
  }
  const double lat = exrLatitude(height, j);
  const double lon = exrLongitude(width, i);
  return {std::sin(lon) * std::cos(lat), std::sin(lat), std::cos(lon) * std::cos(lat)};
}

double equirectTexelSolidAngle(EquirectMapping m, int width, int height, int i, int j) {
  assert(width > 0 && height > 0 && i >= 0 && i < width && j >= 0 && j < height &&
         "equirectTexelSolidAngle(): texel out of range");
  if (m == EquirectMapping::kThreeJs) {
    const double eTop = kPi * (0.5 - double(j) / height);
    const double eBottom = kPi * (0.5 - double(j + 1) / height);
    return (2.0 * kPi / width) * (std::sin(eTop) - std::sin(eBottom));
  }
  // The cell around sample (i, j): half a cell at the poles and at the first and last columns,
  // which are the same meridian.
  double dLon = 2.0 * kPi;
  if (width > 1) dLon = (i == 0 || i == width - 1 ? 0.5 : 1.0) * 2.0 * kPi / (width - 1);
  double band = 2.0;
  if (height > 1) {
    const double top = std::min(kPi / 2, exrLatitude(height, j - 0.5));
    const double bottom = std::max(-kPi / 2, exrLatitude(height, j + 0.5));
    band = std::sin(top) - std::sin(bottom);
  }
  return dLon * band;
}

glm::dvec2 equirectPixelOf(EquirectMapping m, int width, int height, const glm::dvec3& dIn) {
  const glm::dvec3 d = glm::normalize(dIn);
  const double sinE = std::clamp(d.y, -1.0, 1.0);
  if (m == EquirectMapping::kThreeJs) {
    const double a = std::atan2(d.z, d.x);
    const double e = std::asin(sinE);
    const double u = a / (2.0 * kPi) + 0.5;
    const double v = e / kPi + 0.5;
    return {u * width, (1.0 - v) * height};
  }
  const double lat = std::asin(sinE);
  const double lon = std::atan2(d.x, d.z);
  const double x = width > 1 ? (0.5 - lon / (2.0 * kPi)) * (width - 1) : 0.0;
  const double y = height > 1 ? (0.5 - lat / kPi) * (height - 1) : 0.0;
  return {x, y};
}

}  // namespace penumbra::core
