// Real spherical harmonics: the basis every Penumbra file, shader and API uses.
//
// Convention (docs/CONVENTIONS.md, tested in tests/unit/sh_basis_test.cpp):
//  - real, orthonormal on the unit sphere: ∫ Y_i Y_j dω = δ_ij;
//  - band l = 0..order-1, m = -l..l, flat index i = l(l+1)+m, so an `order`-band set has order²
//    coefficients (order 3 = 9 coefficients, order 8 = 64);
//  - Condon–Shortley phase included (Sloan's "Stupid SH Tricks", DirectXMath, Filament, Unity):
//      Y_0,0  = 1/(2√π)
//      Y_1,-1 = -√(3/4π)·y     Y_1,0 = √(3/4π)·z     Y_1,1 = -√(3/4π)·x
//    For m > 0: Y_l,m = √2·K_l^m·P_l^m(z)·cos(mφ); m < 0: √2·K_l^|m|·P_l^|m|(z)·sin(|m|φ); m = 0:
//    K_l^0·P_l^0(z), with P_l^m the associated Legendre functions *including* (−1)^m, φ = atan2(y,
//    x), K_l^m = √((2l+1)/(4π)·(l−m)!/(l+m)!).
//  - Directions are world directions as they are (glTF frame: right-handed, +Y up); no axis swap.
#pragma once

#include <glm/vec3.hpp>

#include <cstddef>

namespace penumbra::core {

// The highest SH order (bands) any Penumbra file, shader or API takes: 8 bands, 64 coefficients.
// Every other limit on the order (pack records, lighting, GL programs) is this one.
inline constexpr int kMaxShOrder = 8;
constexpr int kMaxFastShOrder = 5;  // closed forms exist for bands l <= 4

constexpr int shIndex(int l, int m) { return l * (l + 1) + m; }
constexpr int shCount(int order) { return order * order; }
// Band of flat index i (i = l(l+1)+m).
int shBand(int i);

// All order² basis values at the unit direction d, in double, by the stable three-term
// recurrences for P_l^m (no factorials, no powers of sin θ beyond the sectoral recurrence), so it
// stays accurate to l = 30 and beyond (tests/numeric). `out` holds order² doubles. d must be unit
// length (asserted loosely); order >= 1.
void shEvaluate(int order, const glm::dvec3& d, double* out);

// The float hot path: closed-form polynomials for order <= kMaxFastShOrder, the double recurrence
// (rounded to float) beyond. `out` holds order² floats.
void shEvaluate(int order, const glm::vec3& d, float* out);

// Σ_i c_i Y_i(d) for one channel.
double shReconstruct(int order, const double* coeffs, const glm::dvec3& d);

}  // namespace penumbra::core
