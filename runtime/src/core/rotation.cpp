// The one rotation-about-Y helper and the proper-rotation check (rotation.h).
#include <penumbra/core/rotation.h>

#include <glm/matrix.hpp>

#include <cmath>

namespace penumbra::core {

glm::dmat3 rotationAboutY(double degrees) {
  const double a = degrees * 3.14159265358979323846 / 180.0, c = std::cos(a), s = std::sin(a);
  return glm::dmat3(glm::dvec3(c, 0, -s), glm::dvec3(0, 1, 0), glm::dvec3(s, 0, c));
}

bool isProperRotation(const glm::dmat3& m, double tolerance) {
  const glm::dmat3 e = glm::transpose(m) * m - glm::dmat3(1.0);
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r)
      if (!(std::abs(e[c][r]) <= tolerance)) return false;
  return std::abs(glm::determinant(m) - 1.0) <= tolerance;
}

}  // namespace penumbra::core
