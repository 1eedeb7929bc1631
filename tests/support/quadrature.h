// Reference quadrature for tests: independent of everything under test.
#pragma once

#include <cmath>
#include <vector>

namespace penumbra::test {

// Gauss–Legendre nodes and weights on [−1, 1] by Newton's method on P_n, in long double; exact for
// polynomials of degree <= 2n − 1.
inline void gaussLegendre(int n, std::vector<long double>* x, std::vector<long double>* w) {
  x->resize(n);
  w->resize(n);
  for (int i = 0; i < n; ++i) {
    long double t = std::cos(3.141592653589793238462643383279502884L * (i + 0.75L) / (n + 0.5L));
    for (int it = 0; it < 100; ++it) {
      long double p0 = 1, p1 = t;
      for (int k = 2; k <= n; ++k) {
        const long double p2 = ((2 * k - 1) * t * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      const long double dp = n * (t * p1 - p0) / (t * t - 1);
      const long double dt = p1 / dp;
      t -= dt;
      if (std::fabs(dt) < 1e-19L) {
        (*x)[i] = t;
        (*w)[i] = 2 / ((1 - t * t) * dp * dp);
        break;
      }
    }
  }
}

}  // namespace penumbra::test
