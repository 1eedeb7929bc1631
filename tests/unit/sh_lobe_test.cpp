// Zonal BRDF lobes (core/sh_lobe.h): Phong against Ramamoorthi & Hanrahan's published Lambert
// factors (r = 1), brute-force long-double quadrature and the large-exponent Gaussian limit; GGX
// against its closed form at α = 1 and a 2-D quadrature of the vector-form BRDF; the Phong fit
// against a grid search. Prints the fit table docs/GLOSSY.md quotes.
#include <penumbra/core/sh_lobe.h>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

namespace penumbra::core {
namespace {

constexpr long double kPiL = 3.141592653589793238462643383279502884L;

long double legendreL(int l, long double z) {
  long double p0 = 1, p1 = z;
  if (l == 0) return p0;
  for (int k = 2; k <= l; ++k) {
    const long double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
    p0 = p1;
    p1 = p2;
  }
  return p1;
}

TEST(ShLobe, PhongExponentOneIsLambertOverPi) {
  // Ramamoorthi & Hanrahan 2001: A_0 = π, A_1 = 2π/3, A_2 = π/4, A_3 = 0, A_4 = −π/24, A_6 = π/64.
  const std::vector<double> lambda = phongLobe(1.0, 7);
  const double expected[7] = {1, 2.0 / 3, 0.25, 0, -1.0 / 24, 0, 1.0 / 64};
  for (int l = 0; l < 7; ++l) EXPECT_NEAR(lambda[l], expected[l], 1e-15) << "l = " << l;
}

TEST(ShLobe, PhongMatchesBruteForceQuadrature) {
  for (double r : {0.0, 2.5, 7.5, 32.0, 100.0}) {
    const std::vector<double> lambda = phongLobe(r, 8);
    for (int l = 0; l < 8; ++l) {
      // Midpoint rule in long double on (r+1)·∫_0^1 z^r P_l(z) dz.
      constexpr int kSteps = 40000;
      long double s = 0;
      for (int k = 0; k < kSteps; ++k) {
        const long double z = (k + 0.5L) / kSteps;
        s += std::pow(z, (long double)r) * legendreL(l, z);
      }
      const double ref = double((r + 1) * s / kSteps);
      EXPECT_NEAR(lambda[l], ref, 2e-8 * (r + 1)) << "r = " << r << ", l = " << l;
    }
  }
}

TEST(ShLobe, PhongApproachesTheGaussianLimit) {
  // Ramamoorthi & Hanrahan 2001 (frequency-space analysis): λ_l ≈ exp(−l²/2r) for large r.
  const std::vector<double> lambda = phongLobe(2000.0, 8);
  for (int l = 0; l < 8; ++l) EXPECT_NEAR(lambda[l], std::exp(-l * l / 4000.0), 2e-3) << l;
}

TEST(ShLobe, GgxRoughnessOneHasTheClosedFormAlbedo) {
  // α = 1: D = 1/π, G1 = 2z/(1+z), so λ_0 = 2π∫ z/(2π(1+z)) dz = 1 − ln 2, and
  // λ_1 = ∫ z²/(1+z) dz = ln 2 − 1/2.
  const std::vector<double> lambda = ggxLobe(1.0, 2);
  EXPECT_NEAR(lambda[0], 1 - std::log(2.0), 1e-12);
  EXPECT_NEAR(lambda[1], std::log(2.0) - 0.5, 1e-12);
}

// f_r(l, v = n)·(n·l) in vector form: D(h)·G1(l)·G1(v)/(4 (n·l)(n·v))·(n·l), h = normalize(l + v).
long double ggxVector(long double alpha, const glm::dvec3& l) {
  const glm::dvec3 n(0, 0, 1), v = n;
  if (l.z <= 0) return 0;
  const glm::dvec3 h = glm::normalize(l + v);
  const long double a2 = alpha * alpha, nh = h.z;
  const long double den = nh * nh * (a2 - 1) + 1;
  const long double d = a2 / (kPiL * den * den);
  auto g1 = [&](long double c) { return 2 * c / (c + std::sqrt(a2 + (1 - a2) * c * c)); };
  return d * g1(l.z) * g1(v.z) / (4 * l.z * v.z) * l.z;
}

TEST(ShLobe, GgxMatchesTwoDimensionalQuadratureOfTheBrdf) {
  for (double alpha : {0.1, 0.3, 0.6}) {
    const std::vector<double> lambda = ggxLobe(alpha, 6);
    // Midpoint rule over the hemisphere in (θ, φ); the lobe is zonal, so few φ steps suffice but
    // the integrand is evaluated as a general function of the direction.
    constexpr int kTheta = 20000, kPhi = 8;
    std::vector<long double> ref(6, 0.0L);
    for (int i = 0; i < kTheta; ++i) {
      const long double th = (i + 0.5L) * (kPiL / 2) / kTheta;
      for (int j = 0; j < kPhi; ++j) {
        const long double ph = (j + 0.5L) * 2 * kPiL / kPhi;
        const glm::dvec3 l(double(std::sin(th) * std::cos(ph)), double(std::sin(th) * std::sin(ph)),
                           double(std::cos(th)));
        const long double f =
            ggxVector(alpha, l) * std::sin(th) * (kPiL / 2 / kTheta) * (2 * kPiL / kPhi);
        for (int b = 0; b < 6; ++b) ref[b] += f * legendreL(b, std::cos(th));
      }
    }
    for (int b = 0; b < 6; ++b)
      EXPECT_NEAR(lambda[b], double(ref[b]), 2e-6) << "α = " << alpha << ", l = " << b;
  }
}

TEST(ShLobe, PhongFitToGgxIsTheLeastSquaresMinimum) {
  std::printf("alpha  fitted-r  (2/a^2-2)/4  relative-residual\n");
  for (double alpha : {0.1, 0.2, 0.3, 0.5, 0.8}) {
    const int order = 6;
    const double r = phongExponentForGgx(alpha, order);
    const std::vector<double> g = ggxLobe(alpha, order);
    const auto cost = [&](double x) {
      const std::vector<double> p = phongLobe(x, order);
      double e = 0;
      for (int l = 1; l < order; ++l) e += (p[l] - g[l] / g[0]) * (p[l] - g[l] / g[0]);
      return e;
    };
    double best = 0, bestCost = 1e300;
    for (double x = 0; x < 2000; x += 0.01)
      if (cost(x) < bestCost) {
        bestCost = cost(x);
        best = x;
      }
    EXPECT_NEAR(r, best, 0.02 + 1e-3 * best) << "α = " << alpha;
    double norm = 0;
    for (int l = 1; l < order; ++l) norm += g[l] / g[0] * g[l] / g[0];
    std::printf("%.2f  %8.3f  %10.3f  %.2e\n", alpha, r, (2 / (alpha * alpha) - 2) / 4,
                std::sqrt(cost(r) / norm));
  }
}

}  // namespace
}  // namespace penumbra::core
