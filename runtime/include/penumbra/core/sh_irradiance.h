// Irradiance from radiance SH: the clamped-cosine convolution and windowing against ringing.
// Ramamoorthi & Hanrahan, "An Efficient Representation for Irradiance Environment Maps", SIGGRAPH
// 2001.
//
// Units: L_lm are coefficients of radiance L(ω) (sh.h basis). Irradiance
//   E(n) = ∫ L(ω) max(n·ω, 0) dω = Σ_lm A_l · L_lm · Y_lm(n),
// with A_0 = π, A_1 = 2π/3, A_2 = π/4, A_l = 0 for odd l > 1 and, for even l >= 2,
//   A_l = 2π · (−1)^(l/2 − 1) / ((l + 2)(l − 1)) · l! / (2^l · ((l/2)!)²).
// Diffuse exit radiance is B(n) = (ρ/π)·E(n). No 1/π is folded into E here.
#pragma once

#include <glm/vec3.hpp>

#include <string>
#include <vector>

namespace penumbra::core {

// A_l above, for any l >= 0 (computed by a ratio recurrence, stable for large l).
double lambertZonal(int l);

enum class ShWindow { kNone, kHann, kLanczos, kAuto };

// "none", "hann", "lanczos", "auto"; false when the name is unknown.
bool parseShWindow(const std::string& name, ShWindow* out);
const char* shWindowName(ShWindow w);

// Per-band window factors w_l (l = 0..order-1) for a window of width `width` (> 0; the factor is
// h(l / width), h(0) = 1, h(1) = 0):
//   Hann:    h(x) = (1 + cos(πx)) / 2 for x < 1, else 0
//   Lanczos: h(x) = sinc(x) = sin(πx)/(πx) for x < 1, else 0
// kNone gives all ones. The conventional width is `order` (the first dropped band is zeroed).
std::vector<double> shWindowFactors(ShWindow w, int order, double width);

// Result of choosing a window for a set of RGB radiance coefficients.
struct WindowChoice {
  ShWindow mode = ShWindow::kNone;   // what was asked for
  ShWindow shape = ShWindow::kNone;  // the shape used (kAuto resolves to kHann shape, or kNone)
  double width = 0;                  // 0 when no window was applied
  std::vector<double> factors;       // w_l, l = 0..order-1
  double minIrradiance = 0;  // min over the check sphere of the windowed E (per channel min)
};

// kAuto: the weakest window keeping the reconstructed irradiance non-negative over the sphere —
// the largest Hann width (bisection on width; width → ∞ is no window) such that min over a dense
// spherical Fibonacci set of normals of each channel's windowed E(n) is >= 0. Works for any order.
// When the unwindowed E is already non-negative no window is applied. Other modes apply their
// window with width = order. `radiance` holds order² RGB coefficients L_lm.
WindowChoice chooseShWindow(ShWindow mode, int order, const std::vector<glm::dvec3>& radiance);

// E_lm = w_l · A_l · L_lm for RGB coefficient sets of order² entries.
std::vector<glm::dvec3> irradianceFromRadiance(int order, const std::vector<glm::dvec3>& radiance,
                                               const std::vector<double>& windowFactors);

// E(n) for one colour channel set (order² RGB irradiance coefficients): Σ E_lm Y_lm(n).
glm::dvec3 evaluateIrradiance(int order, const std::vector<glm::dvec3>& irradiance,
                              const glm::dvec3& n);

}  // namespace penumbra::core
