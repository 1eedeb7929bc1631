// Debevec's angular light-probe map (https://www.pauldebevec.com/Probes/: (u, v) = (Dx·r, Dy·r),
// r = acos(−Dz)/(π·√(Dx² + Dy²)), centre looking along −Z) resampled into a cube by supersampling.
#include "env_layouts.h"

#include <algorithm>
#include <cmath>

namespace penumbra::bake::detail {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kSupersample = 4;

glm::dvec3 bilinear(const core::ImageRgb& img, double x, double y) {
  x = std::clamp(x - 0.5, 0.0, double(img.width - 1));
  y = std::clamp(y - 0.5, 0.0, double(img.height - 1));
  const int x0 = std::min(static_cast<int>(x), img.width - 1),
            y0 = std::min(static_cast<int>(y), img.height - 1);
  const int x1 = std::min(x0 + 1, img.width - 1), y1 = std::min(y0 + 1, img.height - 1);
  const double tx = x - x0, ty = y - y0;
  const glm::dvec3 a = glm::dvec3(img.at(x0, y0)) * (1 - tx) + glm::dvec3(img.at(x1, y0)) * tx;
  const glm::dvec3 b = glm::dvec3(img.at(x0, y1)) * (1 - tx) + glm::dvec3(img.at(x1, y1)) * tx;
  return a * (1 - ty) + b * ty;
}

}  // namespace

int probeFaceSize(int probeSide) {
  return std::max(1, static_cast<int>(std::lround(probeSide / 4.0)));
}

std::array<core::ImageRgb, 6> resampleProbe(const core::ImageRgb& probe) {
  const int n = probeFaceSize(probe.width);
  const double side = probe.width;
  std::array<core::ImageRgb, 6> faces;
  for (int f = 0; f < 6; ++f) {
    faces[f] = core::ImageRgb(n, n);
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        glm::dvec3 sum(0.0);
        for (int b = 0; b < kSupersample; ++b) {
          for (int a = 0; a < kSupersample; ++a) {
            const double u = 2.0 * (i + (a + 0.5) / kSupersample) / n - 1.0;
            const double v = 2.0 * (j + (b + 0.5) / kSupersample) / n - 1.0;
            const glm::dvec3 d = core::cubeDirection(static_cast<core::CubeFace>(f), u, v);
            // Angle from −Z and the azimuth around it (atan2 keeps +Z, the rim, finite).
            const double rho = std::acos(std::clamp(-d.z, -1.0, 1.0)) / kPi;
            const double phi = std::atan2(d.y, d.x);
            const double pu = rho * std::cos(phi), pv = rho * std::sin(phi);
            sum += bilinear(probe, (pu + 1.0) * 0.5 * side, (1.0 - pv) * 0.5 * side);
          }
        }
        faces[f].set(i, j, glm::vec3(sum / double(kSupersample * kSupersample)));
      }
    }
  }
  return faces;
}

}  // namespace penumbra::bake::detail
