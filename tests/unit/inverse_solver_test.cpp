// Inverse lighting's numerical core against references computed another way: NNLS against the
// best feasible subset found by enumeration, the streamed QR against the dense residual, the
// regularised solution, its GCV choice and its covariance against dense normal equations in long
// double, non-negativity against projected gradient descent, ratio relighting against hand
// arithmetic.
#include <penumbra/bake/nnls.h>
#include <penumbra/bake/ratio_relight.h>
#include <penumbra/bake/regularized_solve.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace penumbra::bake {
namespace {

using LMat = std::vector<std::vector<long double>>;

// Solves the symmetric positive definite system M x = v by Gaussian elimination with partial
// pivoting in long double (the reference path: no Eigen, no QR).
std::vector<long double> solveDense(LMat m, std::vector<long double> v) {
  const std::size_t n = v.size();
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t p = c;
    for (std::size_t r = c + 1; r < n; ++r)
      if (std::fabs(m[r][c]) > std::fabs(m[p][c])) p = r;
    std::swap(m[c], m[p]);
    std::swap(v[c], v[p]);
    for (std::size_t r = c + 1; r < n; ++r) {
      const long double f = m[r][c] / m[c][c];
      for (std::size_t k = c; k < n; ++k) m[r][k] -= f * m[c][k];
      v[r] -= f * v[c];
    }
  }
  std::vector<long double> x(n);
  for (std::size_t i = n; i-- > 0;) {
    long double s = v[i];
    for (std::size_t k = i + 1; k < n; ++k) s -= m[i][k] * x[k];
    x[i] = s / m[i][i];
  }
  return x;
}

LMat inverse(const LMat& m) {
  const std::size_t n = m.size();
  LMat inv(n, std::vector<long double>(n));
  for (std::size_t c = 0; c < n; ++c) {
    std::vector<long double> e(n, 0.0L);
    e[c] = 1;
    const std::vector<long double> col = solveDense(m, e);
    for (std::size_t r = 0; r < n; ++r) inv[r][c] = col[r];
  }
  return inv;
}

struct Problem {
  std::size_t m = 0, k = 0;
  std::vector<double> a, b, gram;  // a: m×k row-major, gram: k×k
};

// A tall ill-conditioned problem: columns with geometrically falling scales, noisy right-hand side.
Problem makeProblem(std::size_t m, std::size_t k, unsigned seed, double noise) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  Problem p;
  p.m = m;
  p.k = k;
  p.a.resize(m * k);
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = 0; j < k; ++j) p.a[i * k + j] = n01(rng) * std::pow(0.3, double(j));
  std::vector<double> x(k);
  for (std::size_t j = 0; j < k; ++j) x[j] = 1.0 / (1.0 + j);
  p.b.resize(m);
  for (std::size_t i = 0; i < m; ++i) {
    double s = 0;
    for (std::size_t j = 0; j < k; ++j) s += p.a[i * k + j] * x[j];
    p.b[i] = s + noise * n01(rng);
  }
  // First differences between neighbouring coefficients: DᵀD is the path Laplacian.
  p.gram.assign(k * k, 0.0);
  for (std::size_t j = 0; j + 1 < k; ++j) {
    p.gram[j * k + j] += 1;
    p.gram[(j + 1) * k + j + 1] += 1;
    p.gram[j * k + j + 1] -= 1;
    p.gram[(j + 1) * k + j] -= 1;
  }
  return p;
}

ReducedProblem reduce(const Problem& p) {
  LeastSquaresAccumulator acc(p.k);
  for (std::size_t i = 0; i < p.m; ++i) acc.addRow(&p.a[i * p.k], p.b[i]);
  return acc.finish();
}

// AᵀA + λ²DᵀD and Aᵀb in long double.
void normalEquations(const Problem& p, long double lambda, LMat* m, std::vector<long double>* v) {
  m->assign(p.k, std::vector<long double>(p.k, 0.0L));
  v->assign(p.k, 0.0L);
  for (std::size_t i = 0; i < p.m; ++i)
    for (std::size_t r = 0; r < p.k; ++r) {
      (*v)[r] += (long double)p.a[i * p.k + r] * p.b[i];
      for (std::size_t c = 0; c < p.k; ++c)
        (*m)[r][c] += (long double)p.a[i * p.k + r] * p.a[i * p.k + c];
    }
  for (std::size_t r = 0; r < p.k; ++r)
    for (std::size_t c = 0; c < p.k; ++c) (*m)[r][c] += lambda * lambda * p.gram[r * p.k + c];
}

// GCV(λ) from the explicit influence matrix H = A (AᵀA + λ²DᵀD)⁻¹ Aᵀ (m small).
long double denseGcv(const Problem& p, long double lambda) {
  LMat m;
  std::vector<long double> v;
  normalEquations(p, lambda, &m, &v);
  const std::vector<long double> x = solveDense(m, v);
  const LMat inv = inverse(m);
  long double res = 0, trace = 0;
  for (std::size_t i = 0; i < p.m; ++i) {
    long double fit = 0, h = 0;
    for (std::size_t c = 0; c < p.k; ++c) fit += p.a[i * p.k + c] * x[c];
    for (std::size_t r = 0; r < p.k; ++r)
      for (std::size_t c = 0; c < p.k; ++c) h += p.a[i * p.k + r] * inv[r][c] * p.a[i * p.k + c];
    res += (fit - p.b[i]) * (fit - p.b[i]);
    trace += h;
  }
  return res / ((p.m - trace) * (p.m - trace));
}

TEST(LeastSquaresAccumulator, ResidualIdentityHoldsForAnyX) {
  const Problem p = makeProblem(1500, 7, 3, 0.1);  // three blocks of 512, the last partial
  const ReducedProblem r = reduce(p);
  ASSERT_EQ(r.rows, 1500u);
  std::mt19937_64 rng(9);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<double> x(p.k);
    for (double& v : x) v = n01(rng);
    long double dense = 0, reduced = r.outsideResidual2;
    for (std::size_t i = 0; i < p.m; ++i) {
      long double s = -p.b[i];
      for (std::size_t j = 0; j < p.k; ++j) s += p.a[i * p.k + j] * x[j];
      dense += s * s;
    }
    for (std::size_t i = 0; i < p.k; ++i) {
      long double s = -r.c[i];
      for (std::size_t j = 0; j < p.k; ++j) s += r.r[i * p.k + j] * x[j];
      reduced += s * s;
    }
    EXPECT_NEAR(double(reduced / dense), 1.0, 1e-12);
  }
}

TEST(RegularizedSolve, FixedLambdaMatchesDenseNormalEquations) {
  const Problem p = makeProblem(400, 6, 5, 0.05);
  for (double lambda : {0.0, 0.01, 0.3, 5.0}) {
    RegularizationOptions o;
    o.rule = RegularizationRule::kFixed;
    o.lambda = lambda;
    auto s = solveRegularized(reduce(p), p.gram, o);
    ASSERT_TRUE(s) << s.status().message();
    LMat m;
    std::vector<long double> v;
    normalEquations(p, lambda, &m, &v);
    const std::vector<long double> x = solveDense(m, v);
    for (std::size_t j = 0; j < p.k; ++j)
      EXPECT_NEAR(s->x[j], double(x[j]), 1e-8 * (1 + std::fabs(double(x[j]))))
          << lambda << " " << j;
    EXPECT_NEAR(s->lambda, lambda, 1e-12 * (1 + lambda));
  }
}

TEST(RegularizedSolve, GcvChoiceMinimisesTheDenseGcvFunction) {
  const Problem p = makeProblem(120, 6, 11, 0.2);
  RegularizationOptions o;  // GCV
  auto s = solveRegularized(reduce(p), p.gram, o);
  ASSERT_TRUE(s) << s.status().message();
  ASSERT_GT(s->lambda, 0.0);
  const long double at = denseGcv(p, s->lambda);
  EXPECT_NEAR(double(at / s->gcv), 1.0, 1e-8);  // the reported value is GCV(λ)
  // No λ on a fine grid over eight decades does better (up to the grid's own resolution).
  for (int i = -40; i <= 40; ++i) {
    const long double l = s->lambda * std::pow(10.0L, i / 10.0L);
    EXPECT_GE(double(denseGcv(p, l)), double(at) * (1 - 1e-9)) << double(l);
  }
  EXPECT_GT(s->effectiveParameters, 1.0);
  EXPECT_LT(s->effectiveParameters, double(p.k));
}

TEST(RegularizedSolve, UncertaintyMatchesTheDenseCovariance) {
  const Problem p = makeProblem(300, 5, 17, 0.1);
  RegularizationOptions o;
  o.rule = RegularizationRule::kFixed;
  o.lambda = 0.2;
  auto s = solveRegularized(reduce(p), p.gram, o);
  ASSERT_TRUE(s);
  // Cov = σ² M⁻¹ AᵀA M⁻¹ with M = AᵀA + λ²DᵀD, σ² = ‖r‖² / (m − tr H).
  LMat m, ata;
  std::vector<long double> v;
  normalEquations(p, 0.2L, &m, &v);
  normalEquations(p, 0.0L, &ata, &v);
  const LMat inv = inverse(m);
  long double trace = 0;
  for (std::size_t r = 0; r < p.k; ++r)
    for (std::size_t c = 0; c < p.k; ++c) trace += inv[r][c] * ata[c][r];
  const long double sigma2 = (long double)s->residualNorm * s->residualNorm / (p.m - trace);
  EXPECT_NEAR(double(std::sqrt(sigma2)), s->noiseSigma, 1e-9 * s->noiseSigma);
  for (std::size_t j = 0; j < p.k; ++j) {
    long double cov = 0;
    for (std::size_t a = 0; a < p.k; ++a)
      for (std::size_t b = 0; b < p.k; ++b) cov += inv[j][a] * ata[a][b] * inv[b][j];
    EXPECT_NEAR(s->stddev[j], double(std::sqrt(sigma2 * cov)), 1e-8 * s->stddev[j]) << j;
  }
}

TEST(RegularizedSolve, LCurveCornerLiesBetweenTheExtremes) {
  const Problem p = makeProblem(200, 8, 23, 0.3);
  RegularizationOptions o;
  o.rule = RegularizationRule::kLCurve;
  auto s = solveRegularized(reduce(p), p.gram, o);
  ASSERT_TRUE(s);
  EXPECT_GT(s->lambda, s->scanLambda.front());
  EXPECT_LT(s->lambda, s->scanLambda.back());
  // Residual grows and smoothness falls monotonically along the scan (the L-curve's two arms).
  for (std::size_t i = 1; i < s->scanLambda.size(); ++i) {
    EXPECT_GE(s->scanResidual[i], s->scanResidual[i - 1] * (1 - 1e-12));
    EXPECT_LE(s->scanSmoothness[i], s->scanSmoothness[i - 1] * (1 + 1e-12));
  }
}

TEST(RegularizedSolve, NonNegativityMatchesProjectedGradientDescent) {
  // x >= 0 (G = I) on a problem whose unconstrained solution has negative entries.
  Problem p = makeProblem(200, 5, 29, 0.0);
  for (std::size_t i = 0; i < p.m; ++i) p.b[i] -= 0.8 * p.a[i * p.k + 2] + 0.3 * p.a[i * p.k + 4];
  RegularizationOptions o;
  o.rule = RegularizationRule::kFixed;
  o.lambda = 0.05;
  o.constraints.assign(p.k * p.k, 0.0);
  for (std::size_t j = 0; j < p.k; ++j) o.constraints[j * p.k + j] = 1;
  auto s = solveRegularized(reduce(p), p.gram, o);
  ASSERT_TRUE(s) << s.status().message();
  EXPECT_TRUE(s->constraintsActive);
  EXPECT_LT(s->minConstraintBefore, 0.0);
  EXPECT_GE(s->minConstraintAfter, -1e-10);
  // Reference: projected gradient on ½xᵀMx − vᵀx, step 1/‖M‖, many iterations (long double).
  LMat m;
  std::vector<long double> v;
  normalEquations(p, 0.05L, &m, &v);
  long double norm = 0;
  for (const auto& row : m)
    for (long double e : row) norm += e * e;
  const long double step = 1 / std::sqrt(norm);
  std::vector<long double> x(p.k, 0.0L);
  for (int it = 0; it < 400000; ++it)
    for (std::size_t r = 0; r < p.k; ++r) {
      long double g = -v[r];
      for (std::size_t c = 0; c < p.k; ++c) g += m[r][c] * x[c];
      x[r] = std::max(0.0L, x[r] - step * g);
    }
  for (std::size_t j = 0; j < p.k; ++j) EXPECT_NEAR(s->x[j], double(x[j]), 1e-6) << j;
  EXPECT_GE(s->activeConstraints, 1u);
}

TEST(RegularizedSolve, TooFewRowsIsInvalidInput) {
  const Problem p = makeProblem(4, 6, 1, 0.0);
  auto s = solveRegularized(reduce(p), p.gram, {});
  ASSERT_FALSE(s);
  EXPECT_EQ(s.status().errorClass(), core::ErrorClass::kInvalidInput);
  EXPECT_NE(s.status().message().find("too few pixels"), std::string::npos);
}

TEST(Nnls, MatchesTheBestFeasibleSubsetByEnumeration) {
  std::mt19937_64 rng(41);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (int trial = 0; trial < 30; ++trial) {
    const std::size_t m = 9, n = 6;
    std::vector<double> a(m * n), b(m);
    for (double& v : a) v = n01(rng);
    for (double& v : b) v = n01(rng);
    auto r = solveNnls(a, m, n, b);
    ASSERT_TRUE(r) << r.status().message();
    // Reference: every subset of free variables, unconstrained LS on it, feasible ones only.
    long double best = std::numeric_limits<long double>::infinity();
    for (unsigned mask = 0; mask < (1u << n); ++mask) {
      std::vector<std::size_t> cols;
      for (std::size_t j = 0; j < n; ++j)
        if (mask & (1u << j)) cols.push_back(j);
      std::vector<long double> z;
      if (!cols.empty()) {
        LMat g(cols.size(), std::vector<long double>(cols.size(), 0.0L));
        std::vector<long double> h(cols.size(), 0.0L);
        for (std::size_t i = 0; i < m; ++i)
          for (std::size_t p = 0; p < cols.size(); ++p) {
            h[p] += a[i * n + cols[p]] * b[i];
            for (std::size_t q = 0; q < cols.size(); ++q)
              g[p][q] += (long double)a[i * n + cols[p]] * a[i * n + cols[q]];
          }
        z = solveDense(g, h);
        bool feasible = true;
        for (long double v : z) feasible = feasible && v >= 0;
        if (!feasible) continue;
      }
      long double res = 0;
      for (std::size_t i = 0; i < m; ++i) {
        long double s = -b[i];
        for (std::size_t p = 0; p < cols.size(); ++p) s += a[i * n + cols[p]] * z[p];
        res += s * s;
      }
      best = std::min(best, res);
    }
    EXPECT_NEAR(r->residualNorm, double(std::sqrt(best)), 1e-10) << trial;
    for (double v : r->x) EXPECT_GE(v, 0.0);
  }
}

TEST(Nnls, BadSizesAreInvalidInput) {
  auto r = solveNnls({1, 2, 3}, 2, 2, {1, 2});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().errorClass(), core::ErrorClass::kInvalidInput);
}

core::ImageRgb filled(int w, int h, const glm::vec3& c) {
  core::ImageRgb img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img.set(x, y, c);
  return img;
}

TEST(RatioRelight, RatioGuardAndBackdrop) {
  core::ImageRgb photo = filled(3, 1, {2, 4, 6});
  core::ImageRgb old = filled(3, 1, {1, 2, 3});
  core::ImageRgb now = filled(3, 1, {3, 3, 3});
  old.set(1, 0, {1e-6f, 2, 3});  // red far below 1e-3 × its mean: guarded
  RatioRelightStats st;
  auto out = ratioRelight(photo, old, now, {1, 1, 0}, 1e-3, &st);
  ASSERT_TRUE(out) << out.status().message();
  EXPECT_EQ(st.covered, 2u);
  EXPECT_EQ(st.guarded, 1u);
  EXPECT_NEAR(st.threshold.x, 1e-3 * (1 + 1e-6) / 2, 1e-12);
  EXPECT_FLOAT_EQ(out->at(0, 0).x, 2 * 3 / 1.0f);
  EXPECT_FLOAT_EQ(out->at(0, 0).y, 4 * 3 / 2.0f);
  EXPECT_FLOAT_EQ(out->at(1, 0).x, 3.0f);  // the new render itself
  EXPECT_FLOAT_EQ(out->at(1, 0).z, 6 * 3 / 3.0f);
  EXPECT_FLOAT_EQ(out->at(2, 0).y, 4.0f);  // not covered: the photo
}

TEST(RatioRelight, BadInputsAreInvalid) {
  const core::ImageRgb a = filled(2, 2, {1, 1, 1}), b = filled(3, 2, {1, 1, 1});
  auto sized = ratioRelight(a, b, a, {1, 1, 1, 1}, 1e-3);
  ASSERT_FALSE(sized);
  EXPECT_NE(sized.status().message().find("2x2"), std::string::npos);
  auto none = ratioRelight(a, a, a, {0, 0, 0, 0}, 1e-3);
  ASSERT_FALSE(none);
  core::ImageRgb nan = a;
  nan.set(1, 1, {std::nanf(""), 1, 1});
  auto bad = ratioRelight(nan, a, a, {1, 1, 1, 1}, 1e-3);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.status().message().find("NaN"), std::string::npos);
  EXPECT_NE(bad.status().message().find("(1, 1)"), std::string::npos);
}

}  // namespace
}  // namespace penumbra::bake
