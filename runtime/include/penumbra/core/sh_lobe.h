// Zonal BRDF lobes for glossy PRT: a lobe G(s·R) that depends only on the angle between the
// incident direction s and the reflected view direction R, as SH convolution factors (Sloan, Kautz
// & Snyder 2002, §6; Ramamoorthi & Hanrahan 2001 for the convolution theorem).
//
// Convention (docs/GLOSSY.md, tests/unit/sh_lobe_test.cpp): for a function f on the sphere with
// coefficients f_lm (sh.h basis),
//   ∫ G(s·R) f(s) ds = Σ_lm λ_l · f_lm · Y_lm(R),   λ_l = 2π ∫_{-1}^{1} G(z) P_l(z) dz
// (Funk–Hecke; P_l the Legendre polynomial, P_l(1) = 1). λ_l is what a shader multiplies band l of
// the transferred radiance by before evaluating it at R. Units: G is radiance out per radiance in
// per steradian, so λ_0 = ∫ G ds is the lobe's albedo.
//
// Lobes:
//  - Phong (Sloan 2002's glossy kernel): G(z) = (r+1)/(2π)·max(z, 0)^r, exponent r >= 0, λ_0 = 1.
//    Exact: λ_l = (r+1)·I_l with I_0 = 1/(r+1), I_1 = 1/(r+2), I_l = (r−l+2)/(r+l+1)·I_{l−2}
//    (I_l = ∫_0^1 z^r P_l(z) dz). r = 1 is the clamped cosine / π: λ = A_l/π (sh_irradiance.h).
//  - GGX at normal incidence (Walter et al. 2007, Smith G1, Fresnel 1): with the view along the
//    normal, R = n and f_r(s)·(n·s) = D(h)·G1(s)/4 is a function of z = s·R only:
//      D = α²/(π((n·h)²(α²−1)+1)²), (n·h)² = (1+z)/2, G1 = 2z/(z + √(α² + (1−α²)z²)).
//    Its λ_l are integrated numerically (composite Gauss–Legendre, graded towards z = 1 where the
//    lobe peaks; relative error below 1e-9 for α >= 0.02). Off normal incidence the true GGX lobe
//    stretches and is no longer zonal: docs/GLOSSY.md gives the error of this zonal model by view
//    angle, and phongExponentForGgx the Phong lobe closest to it.
#pragma once

#include <vector>

namespace penumbra::core {

enum class LobeKind { kPhong, kGgx };

// λ_0 … λ_{order−1} of the Phong lobe with exponent r (finite, >= 0).
std::vector<double> phongLobe(double exponent, int order);

// The GGX lobe at normal incidence, G(z) = D·G1/4 above, for roughness α in [0.02, 1].
double ggxLobeValue(double alpha, double z);
// λ_0 … λ_{order−1} of that lobe.
std::vector<double> ggxLobe(double alpha, int order);

// The Phong exponent whose λ_1 … λ_{order−1} best match the GGX lobe's normalised ones
// (λ_l/λ_0, least squares over the bands, golden-section search on log r in [0, 10⁵]): the fitted
// roughness → exponent map docs/GLOSSY.md tabulates with its residual.
double phongExponentForGgx(double alpha, int order);

// λ for `kind` and its parameter (Phong: the exponent; GGX: α).
std::vector<double> lobeFactors(LobeKind kind, double parameter, int order);

}  // namespace penumbra::core
