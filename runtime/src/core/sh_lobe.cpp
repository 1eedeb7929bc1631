// Zonal BRDF lobes as SH convolution factors (Sloan, Kautz & Snyder 2002, §6): Phong by its exact
// Legendre-moment recurrence, GGX at normal incidence (Walter et al. 2007) by graded quadrature.
#include <penumbra/core/sh_lobe.h>

#include <array>
#include <cassert>
#include <cmath>

namespace penumbra::core {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kGaussPoints = 24;

struct GaussLegendre {
  std::array<double, kGaussPoints> x{}, w{};  // on [-1, 1]
  GaussLegendre() {
    // Newton on P_n from the Chebyshev guesses: converges to double precision in a few steps.
    for (int i = 0; i < kGaussPoints; ++i) {
      double z = std::cos(kPi * (i + 0.75) / (kGaussPoints + 0.5)), dp = 1;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1, p1 = z;
        for (int k = 2; k <= kGaussPoints; ++k) {
          const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = kGaussPoints * (z * p1 - p0) / (z * z - 1);
        const double dz = p1 / dp;
        z -= dz;
        if (std::fabs(dz) < 1e-16) break;
      }
      x[std::size_t(i)] = z;
      w[std::size_t(i)] = 2 / ((1 - z * z) * dp * dp);
    }
  }
};

const GaussLegendre& gauss() {
  static const GaussLegendre g;
  return g;
}

// P_0(z) … P_{n−1}(z) by Bonnet's recurrence.
void legendre(int n, double z, double* p) {
  p[0] = 1;
  if (n > 1) p[1] = z;
  for (int l = 2; l < n; ++l) p[l] = ((2 * l - 1) * z * p[l - 1] - (l - 1) * p[l - 2]) / l;
}

}  // namespace

std::vector<double> phongLobe(double r, int order) {
  assert(order >= 1 && std::isfinite(r) && r >= 0 && "core::phongLobe(): bad exponent or order");
  std::vector<double> moment(static_cast<std::size_t>(order));  // I_l = ∫_0^1 z^r P_l(z) dz
  moment[0] = 1 / (r + 1);
  if (order > 1) moment[1] = 1 / (r + 2);
  for (int l = 2; l < order; ++l)
    moment[std::size_t(l)] = (r - l + 2) / (r + l + 1) * moment[std::size_t(l - 2)];
  for (double& m : moment) m *= r + 1;
  return moment;
}

double ggxLobeValue(double alpha, double z) {
  if (!(z > 0)) return 0;
  const double a2 = alpha * alpha;
  const double nh2 = 0.5 * (1 + z);
  const double den = nh2 * (a2 - 1) + 1;
  const double d = a2 / (kPi * den * den);
  const double g1 = 2 * z / (z + std::sqrt(a2 + (1 - a2) * z * z));
  return d * g1 / 4;
}

std::vector<double> ggxLobe(double alpha, int order) {
  assert(order >= 1 && alpha >= 0.02 && alpha <= 1 && "core::ggxLobe(): α outside [0.02, 1]");
  const GaussLegendre& g = gauss();
  std::vector<double> lambda(static_cast<std::size_t>(order), 0.0), p(lambda.size());
  // Intervals [1 − 2^−k, 1 − 2^−(k+1)] of z: the lobe's width in 1 − z is about α², so every
  // scale down to 2^−60 gets its own panel.
  for (int k = 0; k <= 60; ++k) {
    const double a = 1 - std::ldexp(1.0, -k), b = k == 60 ? 1.0 : 1 - std::ldexp(1.0, -(k + 1));
    const double half = 0.5 * (b - a), mid = 0.5 * (a + b);
    for (int i = 0; i < kGaussPoints; ++i) {
      const double z = mid + half * g.x[std::size_t(i)];
      const double f = ggxLobeValue(alpha, z) * half * g.w[std::size_t(i)];
      legendre(order, z, p.data());
      for (int l = 0; l < order; ++l) lambda[std::size_t(l)] += f * p[std::size_t(l)];
    }
  }
  for (double& v : lambda) v *= 2 * kPi;
  return lambda;
}

double phongExponentForGgx(double alpha, int order) {
  const std::vector<double> target = ggxLobe(alpha, order);
  const auto cost = [&](double u) {
    const std::vector<double> p = phongLobe(std::expm1(u), order);
    double e = 0;
    for (int l = 1; l < order; ++l) {
      const double d = p[std::size_t(l)] - target[std::size_t(l)] / target[0];
      e += d * d;
    }
    return e;
  };
  const double phi = 0.5 * (std::sqrt(5.0) - 1);
  double lo = 0, hi = std::log1p(1e5);
  double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo);
  double f1 = cost(x1), f2 = cost(x2);
  for (int it = 0; it < 200 && hi - lo > 1e-12; ++it) {
    if (f1 < f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - phi * (hi - lo);
      f1 = cost(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + phi * (hi - lo);
      f2 = cost(x2);
    }
  }
  return std::expm1(0.5 * (lo + hi));
}

std::vector<double> lobeFactors(LobeKind kind, double parameter, int order) {
  return kind == LobeKind::kPhong ? phongLobe(parameter, order) : ggxLobe(parameter, order);
}

}  // namespace penumbra::core
