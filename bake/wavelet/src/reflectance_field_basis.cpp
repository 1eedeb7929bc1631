// Light bases of reflectance fields (Masselus et al. 2003): box patches of cube faces, their rows
// and columns, and overlapping Gaussian lobes, with measures evaluated on the cube's texels.
#include <penumbra/bake/reflectance_field.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace penumbra::bake {

double lightBasisWeight(const LightBasis& b, int n, const glm::dvec3& d) {
  if (b.kind == LightBasisKind::kBox) {
    double u = 0, v = 0;
    const int face = int(core::cubeFaceOf(d, &u, &v));
    if (face != b.face) return 0.0;
    // u, v in [−1, 1]: s = (u + 1)/2 = (i + ½)/N at texel centres (environment.h).
    const int x = std::clamp(int(std::floor((u + 1.0) * 0.5 * n)), 0, n - 1);
    const int y = std::clamp(int(std::floor((v + 1.0) * 0.5 * n)), 0, n - 1);
    return x >= b.x0 && x < b.x1 && y >= b.y0 && y < b.y1 ? 1.0 : 0.0;
  }
  const double c = std::clamp(glm::dot(glm::normalize(d), b.centre), -1.0, 1.0);
  const double theta = std::acos(c);
  return std::exp(-theta * theta / (2.0 * b.sigma * b.sigma));
}

double lightBasisMeasure(const LightBasis& b, int n) {
  double sum = 0;
  if (b.kind == LightBasisKind::kBox) {
    for (int y = b.y0; y < b.y1; ++y)
      for (int x = b.x0; x < b.x1; ++x) sum += core::cubeTexelSolidAngle(n, x, y);
    return sum;
  }
  for (int f = 0; f < 6; ++f)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x)
        sum += lightBasisWeight(b, n, core::cubeTexelDirection(core::CubeFace(f), n, x, y)) *
               core::cubeTexelSolidAngle(n, x, y);
  return sum;
}

std::vector<LightBasis> patchBases(int n, int grid) {
  std::vector<LightBasis> out;
  const int s = n / grid;
  for (int f = 0; f < 6; ++f)
    for (int r = 0; r < grid; ++r)
      for (int c = 0; c < grid; ++c) {
        LightBasis b;
        b.face = f;
        b.x0 = c * s;
        b.x1 = (c + 1) * s;
        b.y0 = r * s;
        b.y1 = (r + 1) * s;
        b.measure = lightBasisMeasure(b, n);
        out.push_back(b);
      }
  return out;
}

std::vector<LightBasis> rowColumnBases(int n, int grid) {
  std::vector<LightBasis> out;
  const int s = n / grid;
  for (int f = 0; f < 6; ++f) {
    for (int r = 0; r < grid; ++r) {
      LightBasis b;
      b.face = f;
      b.x0 = 0;
      b.x1 = n;
      b.y0 = r * s;
      b.y1 = (r + 1) * s;
      b.measure = lightBasisMeasure(b, n);
      out.push_back(b);
    }
    for (int c = 0; c < grid; ++c) {
      LightBasis b;
      b.face = f;
      b.x0 = c * s;
      b.x1 = (c + 1) * s;
      b.y0 = 0;
      b.y1 = n;
      b.measure = lightBasisMeasure(b, n);
      out.push_back(b);
    }
  }
  return out;
}

std::vector<LightBasis> gaussianBases(int n, int grid, double overlap) {
  std::vector<LightBasis> out;
  for (const LightBasis& p : patchBases(n, grid)) {
    LightBasis g;
    g.kind = LightBasisKind::kGaussian;
    const double u = double(p.x0 + p.x1) / n - 1.0, v = double(p.y0 + p.y1) / n - 1.0;
    g.centre = glm::normalize(core::cubeDirection(core::CubeFace(p.face), u, v));
    // The patch's angular size: the angle whose cap has the patch's solid angle.
    g.sigma = overlap * std::sqrt(p.measure);
    g.measure = lightBasisMeasure(g, n);
    out.push_back(g);
  }
  return out;
}

}  // namespace penumbra::bake
