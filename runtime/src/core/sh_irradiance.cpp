// Clamped-cosine convolution of radiance SH: Ramamoorthi & Hanrahan, "An Efficient Representation
// for Irradiance Environment Maps", SIGGRAPH 2001 (the A_l of sh_irradiance.h).
#include <penumbra/core/sh.h>
#include <penumbra/core/sh_irradiance.h>

#include <cassert>
#include <cmath>

namespace penumbra::core {

double lambertZonal(int l) {
  assert(l >= 0 && "lambertZonal(): l must be >= 0");
  constexpr double kPi = 3.14159265358979323846;
  if (l == 0) return kPi;
  if (l == 1) return 2.0 * kPi / 3.0;
  if (l & 1) return 0.0;
  // c_l = l!/(2^l ((l/2)!)²) = C(l, l/2)/2^l obeys c_{l+2} = c_l·(l+1)/(l+2); no factorial
  // overflows.
  double c = 1.0;
  for (int k = 0; k < l; k += 2) c *= (k + 1.0) / (k + 2.0);
  const double sign = ((l / 2 - 1) & 1) ? -1.0 : 1.0;
  return 2.0 * kPi * sign / ((l + 2.0) * (l - 1.0)) * c;
}

std::vector<glm::dvec3> irradianceFromRadiance(int order, const std::vector<glm::dvec3>& radiance,
                                               const std::vector<double>& windowFactors) {
  assert(radiance.size() >= static_cast<std::size_t>(shCount(order)) &&
         "irradianceFromRadiance(): need order² coefficients");
  assert(windowFactors.size() >= static_cast<std::size_t>(order) &&
         "irradianceFromRadiance(): need one window factor per band");
  std::vector<glm::dvec3> out(static_cast<std::size_t>(shCount(order)));
  for (int l = 0; l < order; ++l) {
    const double k = windowFactors[l] * lambertZonal(l);
    for (int m = -l; m <= l; ++m) out[shIndex(l, m)] = k * radiance[shIndex(l, m)];
  }
  return out;
}

glm::dvec3 evaluateIrradiance(int order, const std::vector<glm::dvec3>& irradiance,
                              const glm::dvec3& n) {
  assert(irradiance.size() >= static_cast<std::size_t>(shCount(order)) &&
         "evaluateIrradiance(): need order² coefficients");
  std::vector<double> y(static_cast<std::size_t>(shCount(order)));
  shEvaluate(order, n, y.data());
  glm::dvec3 e(0.0);
  for (std::size_t i = 0; i < y.size(); ++i) e += irradiance[i] * y[i];
  return e;
}

}  // namespace penumbra::core
