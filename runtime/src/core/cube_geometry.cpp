// Cube-map geometry in OpenGL's face order and (sc, tc, ma) table (OpenGL 4.6 core spec,
// table 8.19); exact texel solid angles from the area of a face rectangle, atan2(xy, sqrt(x^2 + y^2
// + 1)).
#include <penumbra/core/environment.h>

#include <glm/geometric.hpp>

#include <array>
#include <cassert>
#include <cmath>
#include <mutex>

namespace penumbra::core {

glm::dvec3 cubeDirection(CubeFace face, double u, double v) {
  glm::dvec3 d(0.0);
  switch (face) {
    case CubeFace::kPosX:
      d = {1.0, -v, -u};
      break;
    case CubeFace::kNegX:
      d = {-1.0, -v, u};
      break;
    case CubeFace::kPosY:
      d = {u, 1.0, v};
      break;
    case CubeFace::kNegY:
      d = {u, -1.0, -v};
      break;
    case CubeFace::kPosZ:
      d = {u, -v, 1.0};
      break;
    case CubeFace::kNegZ:
      d = {-u, -v, -1.0};
      break;
  }
  return d / std::sqrt(1.0 + u * u + v * v);
}

glm::dvec3 cubeTexelDirection(CubeFace face, int n, int i, int j) {
  assert(n > 0 && i >= 0 && i < n && j >= 0 && j < n && "cubeTexelDirection(): texel out of range");
  const double u = 2.0 * (i + 0.5) / n - 1.0;
  const double v = 2.0 * (j + 0.5) / n - 1.0;
  return cubeDirection(face, u, v);
}

namespace {
// Solid angle of the face rectangle [0, x] × [0, y] seen from the cube centre (face at distance 1).
double cornerArea(double x, double y) { return std::atan2(x * y, std::sqrt(x * x + y * y + 1.0)); }
}  // namespace

double cubeTexelSolidAngle(int n, int i, int j) {
  assert(n > 0 && i >= 0 && i < n && j >= 0 && j < n &&
         "cubeTexelSolidAngle(): texel out of range");
  const double x0 = 2.0 * i / n - 1.0, x1 = 2.0 * (i + 1) / n - 1.0;
  const double y0 = 2.0 * j / n - 1.0, y1 = 2.0 * (j + 1) / n - 1.0;
  return cornerArea(x0, y0) - cornerArea(x0, y1) - cornerArea(x1, y0) + cornerArea(x1, y1);
}

std::shared_ptr<const std::vector<double>> cubeFaceSolidAngles(int n) {
  assert(n > 0 && "cubeFaceSolidAngles(): size must be positive");
  auto make = [n] {
    auto t = std::make_shared<std::vector<double>>(std::size_t(n) * std::size_t(n));
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) (*t)[std::size_t(j) * n + i] = cubeTexelSolidAngle(n, i, j);
    return std::shared_ptr<const std::vector<double>>(std::move(t));
  };
  int level = 0;
  while (level <= 10 && (1 << level) != n) ++level;
  if (level > 10) return make();
  static std::array<std::once_flag, 11> once;
  static std::array<std::shared_ptr<const std::vector<double>>, 11> tables;
  std::call_once(once[std::size_t(level)], [&] { tables[std::size_t(level)] = make(); });
  return tables[std::size_t(level)];
}

CubeFace cubeFaceOf(const glm::dvec3& d, double* u, double* v) {
  const double ax = std::abs(d.x), ay = std::abs(d.y), az = std::abs(d.z);
  assert(ax + ay + az > 0 && "cubeFaceOf(): zero direction");
  CubeFace face;
  double sc, tc, ma;
  if (ax >= ay && ax >= az) {
    face = d.x >= 0 ? CubeFace::kPosX : CubeFace::kNegX;
    sc = d.x >= 0 ? -d.z : d.z;
    tc = -d.y;
    ma = ax;
  } else if (ay >= az) {
    face = d.y >= 0 ? CubeFace::kPosY : CubeFace::kNegY;
    sc = d.x;
    tc = d.y >= 0 ? d.z : -d.z;
    ma = ay;
  } else {
    face = d.z >= 0 ? CubeFace::kPosZ : CubeFace::kNegZ;
    sc = d.z >= 0 ? d.x : -d.x;
    tc = -d.y;
    ma = az;
  }
  if (u) *u = sc / ma;
  if (v) *v = tc / ma;
  return face;
}

}  // namespace penumbra::core
