// Rotations of distant lighting. Meaning everywhere in Penumbra (sh_rotation.h, Lighting, the
// lighting cube): the environment is carried along by R, a light at direction d moves to R·d.
#pragma once

#include <glm/mat3x3.hpp>

namespace penumbra::core {

// Right-handed rotation about +Y by `degrees` (glTF frame): +Z turns towards +X. What every
// `--rotate-y DEG` option and every turning sky in a sample means.
glm::dmat3 rotationAboutY(double degrees);

// Orthonormal with determinant +1, each within `tolerance`.
bool isProperRotation(const glm::dmat3& m, double tolerance = 1e-6);

}  // namespace penumbra::core
