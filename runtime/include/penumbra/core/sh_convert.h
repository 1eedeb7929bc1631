// Converters from Penumbra's SH (sh.h basis, Condon–Shortley phase) to the layouts other code uses.
// Each converter takes *irradiance* coefficients E_lm (sh_irradiance.h: E(n) = Σ E_lm Y_lm(n), no
// 1/π) unless it says otherwise, and states what it returns. Tested against published formulas in
// tests/unit/sh_convert_test.cpp.
#pragma once

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <array>
#include <vector>

namespace penumbra::core {

// Ramamoorthi–Hanrahan 2001 / OpenGL Shading Language book convention: the same magnitudes with
// every odd-m coefficient negated (their basis omits the Condon–Shortley phase). Works on any
// coefficient set of order² entries (radiance or irradiance). In that convention RH01's
// quadratic form E(n) = c1 L22 (x²−y²) + c3 L20 z² + c4 L00 − c5 L20
//   + 2c1 (L2−2 xy + L21 xz + L2−1 yz) + 2c2 (L11 x + L1−1 y + L10 z)
// (c1 = 0.429043, c2 = 0.511664, c3 = 0.743125, c4 = 0.886227, c5 = 0.247708) applies to the
// *radiance* coefficients converted by this function.
std::vector<glm::dvec3> toRamamoorthiHanrahan(const std::vector<glm::dvec3>& coeffs);

// Filament's pre-scaled irradiance layout (cmgen's "SH irradiance", IndirectLight::Builder
// ::irradiance(3, sh)): 9 RGB values f_i = E_i · K_i / π, K_i the basis constant of Y_i without
// its polynomial, so Filament's shader evaluates diffuse = Σ f_i · poly_i(n) and multiplies by the
// albedo only (the 1/π is inside). Order-3 input (9 entries) required.
std::array<glm::dvec3, 9> toFilamentIrradiance(const std::vector<glm::dvec3>& irradiance);

// Unity's ShadeSH9 constants (unity_SHAr, SHAg, SHAb, SHBr, SHBg, SHBb, SHC) from 9 irradiance
// coefficients; Unity's SH include the 1/π, so ShadeSH9(n) = E(n)/π:
//   x1 = dot(SHA, (n, 1)), x2 = dot(SHB, n.xyzz * n.yzzx), x3 = SHC.rgb · (n.x² − n.y²).
struct UnityShConstants {
  glm::dvec4 shAr, shAg, shAb, shBr, shBg, shBb, shC;
};
UnityShConstants toUnity(const std::vector<glm::dvec3>& irradiance);

}  // namespace penumbra::core
