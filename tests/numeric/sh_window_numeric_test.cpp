// chooseShWindow(kAuto) at every order 1..30: the windowed irradiance must be non-negative on an
// independent lat-long grid (cell centres, finer than the highest band's half period).
#include <penumbra/core/sh.h>
#include <penumbra/core/sh_irradiance.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

namespace pc = penumbra::core;

namespace {

// A sun (delta light of power 2 at `sun`) over a uniform sky of radiance 0.004: the sky lifts E so
// that wider windows than the bare delta's become acceptable, and the choice depends on the order.
std::vector<glm::dvec3> sunAndSky(int order, const glm::dvec3& sun) {
  std::vector<double> y(order * order);
  pc::shEvaluate(order, sun, y.data());
  std::vector<glm::dvec3> L(order * order);
  for (int i = 0; i < order * order; ++i) L[i] = glm::dvec3(2.0 * y[i], 1.0 * y[i], 0.5 * y[i]);
  L[0] += glm::dvec3(0.004 * 2 * std::sqrt(M_PI));
  return L;
}

double gridMin(int order, const std::vector<glm::dvec3>& e, double degrees) {
  const int nt = static_cast<int>(180 / degrees), np = 2 * nt;
  std::vector<double> y(order * order);
  double lo = 1e300;
  for (int i = 0; i < nt; ++i) {
    const double theta = (i + 0.5) * M_PI / nt;
    for (int j = 0; j < np; ++j) {
      const double phi = (j + 0.5) * 2 * M_PI / np;
      pc::shEvaluate(order,
                     glm::dvec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                                std::cos(theta)),
                     y.data());
      glm::dvec3 v(0.0);
      for (int k = 0; k < order * order; ++k) v += e[k] * y[k];
      lo = std::fmin(lo, std::fmin(v.x, std::fmin(v.y, v.z)));
    }
  }
  return lo;
}

}  // namespace

TEST(ShWindowNumeric, AutoIsNonNegativeAtEveryOrderTo30) {
  const glm::dvec3 sun = glm::dvec3(0.36, 0.48, 0.8);  // unit
  for (int order = 1; order <= 30; ++order) {
    const auto L = sunAndSky(order, sun);
    const pc::WindowChoice c = pc::chooseShWindow(pc::ShWindow::kAuto, order, L);
    const auto E = pc::irradianceFromRadiance(order, L, c.factors);
    // 2° cells to order 10 (band 10's period is 36°), 1° beyond (band 29's is 12.4°).
    const double lo = gridMin(order, E, order <= 10 ? 2.0 : 1.0);
    if (order % 5 == 0 || order <= 3) {
      std::printf("[measured] order %2d: auto %s width %.3f, min E on check grid %.3e\n", order,
                  pc::shWindowName(c.shape), c.width, lo);
    }
    EXPECT_GE(lo, 0.0) << "order " << order;
    EXPECT_GE(c.minIrradiance, 0.0) << "order " << order;
  }
}
