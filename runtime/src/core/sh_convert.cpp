// Layout converters from sh.h's basis to Ramamoorthi–Hanrahan 2001 (no Condon–Shortley phase),
// Filament's pre-scaled irradiance (cmgen / IndirectLight) and Unity's ShadeSH9 constants.
#include <penumbra/core/sh.h>
#include <penumbra/core/sh_convert.h>

#include <cassert>

namespace penumbra::core {
namespace {

constexpr double kInvPi = 0.31830988618379067154;

// Signed constants K_i with Y_i(n) = K_i·poly_i(n) for Filament's polynomial list
// (1, y, z, x, yx, yz, 3z²−1, zx, x²−y²); the sign is sh.h's Condon–Shortley phase.
constexpr double kBand3Constants[9] = {
    0.28209479177387814347,                                                    // 1/(2√π)
    -0.48860251190291992159, 0.48860251190291992159, -0.48860251190291992159,  // √(3/4π)
    1.0925484305920790705,   -1.0925484305920790705,                           // √(15/4π)
    0.31539156525252000603,                                                    // √(5/16π)
    -1.0925484305920790705,  0.54627421529603953527,                           // √(15/16π)
};

}  // namespace

std::vector<glm::dvec3> toRamamoorthiHanrahan(const std::vector<glm::dvec3>& coeffs) {
  std::vector<glm::dvec3> out(coeffs);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const int l = shBand(static_cast<int>(i));
    const int m = static_cast<int>(i) - l * (l + 1);
    if (m & 1) out[i] = -out[i];  // & 1 is also true for odd negative m
  }
  return out;
}

std::array<glm::dvec3, 9> toFilamentIrradiance(const std::vector<glm::dvec3>& irradiance) {
  assert(irradiance.size() == 9 && "toFilamentIrradiance(): order-3 input (9 entries) required");
  std::array<glm::dvec3, 9> f;
  for (int i = 0; i < 9; ++i) f[i] = irradiance[i] * (kBand3Constants[i] * kInvPi);
  return f;
}

UnityShConstants toUnity(const std::vector<glm::dvec3>& irradiance) {
  assert(irradiance.size() == 9 && "toUnity(): order-3 input (9 entries) required");
  // Start from Filament's layout (Σ f_i poly_i(n) = E(n)/π) and regroup the monomials the way
  // ShadeSH9 multiplies them: 3z²−1 splits into 3·zz (SHB.z) and −1 (SHA.w).
  const std::array<glm::dvec3, 9> f = toFilamentIrradiance(irradiance);
  UnityShConstants u;
  glm::dvec4* a[3] = {&u.shAr, &u.shAg, &u.shAb};
  glm::dvec4* b[3] = {&u.shBr, &u.shBg, &u.shBb};
  for (int c = 0; c < 3; ++c) {
    *a[c] = glm::dvec4(f[3][c], f[1][c], f[2][c], f[0][c] - f[6][c]);
    *b[c] = glm::dvec4(f[4][c], f[5][c], 3.0 * f[6][c], f[7][c]);
  }
  u.shC = glm::dvec4(f[8].x, f[8].y, f[8].z, 1.0);  // .w is not read by ShadeSH9
  return u;
}

}  // namespace penumbra::core
