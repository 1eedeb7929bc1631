// Streaming QR, the GSVD of (R, R_D) by the CS decomposition, λ by GCV or the L-curve, and
// non-negativity by least-distance programming through NNLS (regularized_solve.h).
#include <penumbra/bake/regularized_solve.h>

#include <penumbra/bake/nnls.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

namespace penumbra::bake {
namespace {

using Mat = Eigen::MatrixXd;
using Vec = Eigen::VectorXd;
using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
constexpr Eigen::Index kBlockRows = 512;
constexpr double kRankTolerance = 1e-13;

// What every λ needs: the decoupled problem in GSVD coordinates.
struct Gsvd {
  Vec c, s, beta;  // K each
  Mat x;           // R_M⁻¹·W: x = X·y
  double outside = 0;
  double rows = 0;
  double dScale = 1;  // R_D was multiplied by this before the decomposition
};

struct Point {
  double lambda = 0, residual2 = 0, smooth2 = 0, dof = 0, gcv = 0;
};

// λ in the scaled problem's units.
Point evaluate(const Gsvd& g, double lambda) {
  Point p;
  p.lambda = lambda;
  const double l2 = lambda * lambda;
  for (Eigen::Index i = 0; i < g.c.size(); ++i) {
    const double c2 = g.c[i] * g.c[i], den = c2 + l2 * g.s[i] * g.s[i];
    const double f = den > 0 ? c2 / den : 0;
    const double y = den > 0 ? g.c[i] * g.beta[i] / den : 0;
    p.residual2 += (1 - f) * (1 - f) * g.beta[i] * g.beta[i];
    p.smooth2 += g.s[i] * g.s[i] * y * y;
    p.dof += f;
  }
  p.residual2 += g.outside;
  const double free = g.rows - p.dof;
  p.gcv = free > 0 ? p.residual2 / (free * free) : std::numeric_limits<double>::infinity();
  return p;
}

Vec solutionAt(const Gsvd& g, double lambda) {
  Vec y(g.c.size());
  const double l2 = lambda * lambda;
  for (Eigen::Index i = 0; i < g.c.size(); ++i) {
    const double den = g.c[i] * g.c[i] + l2 * g.s[i] * g.s[i];
    y[i] = den > 0 ? g.c[i] * g.beta[i] / den : 0;
  }
  return g.x * y;
}

// Golden-section refinement of `score` in log λ between two grid neighbours.
template <class F>
double refine(double lo, double hi, F score) {
  double a = std::log(lo), b = std::log(hi);
  const double r = (std::sqrt(5.0) - 1) / 2;
  double x1 = b - r * (b - a), x2 = a + r * (b - a);
  double f1 = score(std::exp(x1)), f2 = score(std::exp(x2));
  for (int it = 0; it < 60; ++it) {
    if (f1 <= f2) {
      b = x2, x2 = x1, f2 = f1;
      x1 = b - r * (b - a), f1 = score(std::exp(x1));
    } else {
      a = x1, x1 = x2, f1 = f2;
      x2 = a + r * (b - a), f2 = score(std::exp(x2));
    }
  }
  return std::exp(0.5 * (a + b));
}

}  // namespace

struct LeastSquaresAccumulator::Impl {
  Eigen::Index k = 0;
  std::size_t rows = 0;
  Mat r;         // K×K
  Vec c;         // K
  RowMat block;  // buffered rows
  Vec rhs;
  Eigen::Index used = 0;
  double outside = 0;

  void flush() {
    if (used == 0) return;
    Mat stack(k + used, k);
    stack.topRows(k) = r;
    stack.bottomRows(used) = block.topRows(used);
    Vec b(k + used);
    b.head(k) = c;
    b.tail(used) = rhs.head(used);
    Eigen::HouseholderQR<Mat> qr(stack);
    b.applyOnTheLeft(qr.householderQ().adjoint());
    r = qr.matrixQR().topRows(k).triangularView<Eigen::Upper>();
    c = b.head(k);
    outside += b.tail(used).squaredNorm();
    used = 0;
  }
};

LeastSquaresAccumulator::LeastSquaresAccumulator(std::size_t columns)
    : impl_(std::make_unique<Impl>()) {
  impl_->k = Eigen::Index(columns);
  impl_->r = Mat::Zero(impl_->k, impl_->k);
  impl_->c = Vec::Zero(impl_->k);
  impl_->block.resize(kBlockRows, impl_->k);
  impl_->rhs.resize(kBlockRows);
}
LeastSquaresAccumulator::~LeastSquaresAccumulator() = default;
LeastSquaresAccumulator::LeastSquaresAccumulator(LeastSquaresAccumulator&&) noexcept = default;
LeastSquaresAccumulator& LeastSquaresAccumulator::operator=(LeastSquaresAccumulator&&) noexcept =
    default;

void LeastSquaresAccumulator::addRow(const double* row, double rhs) {
  Impl& m = *impl_;
  for (Eigen::Index j = 0; j < m.k; ++j) m.block(m.used, j) = row[j];
  m.rhs[m.used] = rhs;
  ++m.rows;
  if (++m.used == kBlockRows) m.flush();
}

ReducedProblem LeastSquaresAccumulator::finish() {
  Impl& m = *impl_;
  m.flush();
  ReducedProblem p;
  p.columns = std::size_t(m.k);
  p.rows = m.rows;
  p.r.resize(std::size_t(m.k * m.k));
  for (Eigen::Index i = 0; i < m.k; ++i)
    for (Eigen::Index j = 0; j < m.k; ++j) p.r[std::size_t(i * m.k + j)] = m.r(i, j);
  p.c.assign(m.c.data(), m.c.data() + m.k);
  p.outsideResidual2 = m.outside;
  return p;
}

bool parseRegularizationRule(const std::string& name, RegularizationRule* out) {
  if (name == "gcv") return *out = RegularizationRule::kGcv, true;
  if (name == "lcurve") return *out = RegularizationRule::kLCurve, true;
  if (name == "fixed") return *out = RegularizationRule::kFixed, true;
  return false;
}

const char* regularizationRuleName(RegularizationRule rule) {
  switch (rule) {
    case RegularizationRule::kGcv:
      return "gcv";
    case RegularizationRule::kLCurve:
      return "lcurve";
    case RegularizationRule::kFixed:
      return "fixed";
  }
  return "?";
}

core::Expected<RegularizedSolution> solveRegularized(const ReducedProblem& problem,
                                                     const std::vector<double>& gram,
                                                     const RegularizationOptions& options) {
  const Eigen::Index k = Eigen::Index(problem.columns);
  if (k == 0 || problem.r.size() != std::size_t(k * k) || problem.c.size() != std::size_t(k) ||
      gram.size() != std::size_t(k * k))
    return core::Status::usage("solveRegularized(): sizes do not match K = " + std::to_string(k));
  if (options.rule == RegularizationRule::kFixed && !(options.lambda >= 0))
    return core::Status::usage("solveRegularized(): a fixed lambda must be >= 0");
  if (!options.constraints.empty() && options.constraints.size() % std::size_t(k) != 0)
    return core::Status::usage("solveRegularized(): constraint matrix is not rows x K");
  if (problem.rows <= problem.columns)
    return core::Status::invalid(std::to_string(problem.rows) + " equations for " +
                                 std::to_string(problem.columns) +
                                 " unknowns: the photo shows too few pixels of the model");
  for (double v : problem.c)
    if (!std::isfinite(v)) return core::Status::invalid("the photo's pixel values are not finite");
  if (!std::isfinite(problem.outsideResidual2))
    return core::Status::invalid("the photo's pixel values are not finite");

  const Eigen::Map<const RowMat> rmap(problem.r.data(), k, k);
  const Mat R = rmap;
  const Vec c = Eigen::Map<const Vec>(problem.c.data(), k);

  // R_D = Λ^½·Vᵀ from DᵀD = V·Λ·Vᵀ (DᵀD is only positive semi-definite), scaled to ‖R‖_F.
  const Mat G = Eigen::Map<const RowMat>(gram.data(), k, k);
  Eigen::SelfAdjointEigenSolver<Mat> eig(0.5 * (G + G.transpose()));
  Mat RD =
      eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal() * eig.eigenvectors().transpose();
  const double rNorm = R.norm(), dNorm = RD.norm();
  Gsvd g;
  g.dScale = dNorm > 0 && rNorm > 0 ? rNorm / dNorm : 1.0;
  RD *= g.dScale;
  g.outside = problem.outsideResidual2;
  g.rows = double(problem.rows);

  RegularizedSolution out;
  {
    Eigen::JacobiSVD<Mat> svd(R);
    const Vec sv = svd.singularValues();
    const double smax = sv.size() ? sv[0] : 0;
    for (Eigen::Index i = 0; i < sv.size(); ++i) out.rank += sv[i] > kRankTolerance * smax;
    out.conditionNumber = out.rank == std::size_t(k) && sv[k - 1] > 0 ? smax / sv[k - 1] : 0.0;
  }

  // CS decomposition of [R; R_D]. When A and D share a null vector (nothing in the photo or the
  // smoothness sees it) a ridge of 1e-10·‖R‖ keeps R_M invertible; that vector is then set to 0.
  Mat M(2 * k, k);
  M.topRows(k) = R;
  M.bottomRows(k) = RD;
  Eigen::HouseholderQR<Mat> qrM(M);
  Mat RM = qrM.matrixQR().topRows(k).triangularView<Eigen::Upper>();
  double dmax = 0, dmin = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < k; ++i) {
    dmax = std::max(dmax, std::abs(RM(i, i)));
    dmin = std::min(dmin, std::abs(RM(i, i)));
  }
  if (!(dmin > kRankTolerance * dmax)) {
    Mat M2(3 * k, k);
    M2.topRows(2 * k) = M;
    M2.bottomRows(k) = Mat::Identity(k, k) * (1e-10 * std::max(rNorm, 1e-300));
    M = M2;
    RD = M.bottomRows(2 * k);
    qrM.compute(M);
    RM = qrM.matrixQR().topRows(k).triangularView<Eigen::Upper>();
  }
  const Mat Q = qrM.householderQ() * Mat::Identity(M.rows(), k);
  const Mat Q1 = Q.topRows(k), Q2 = Q.bottomRows(M.rows() - k);
  Eigen::JacobiSVD<Mat> cs(Q1, Eigen::ComputeFullU | Eigen::ComputeFullV);
  g.c = cs.singularValues();
  g.s = (Q2 * cs.matrixV()).colwise().norm().transpose();
  g.beta = cs.matrixU().transpose() * c;
  g.x = RM.triangularView<Eigen::Upper>().solve(cs.matrixV());

  // λ: the scan covers where the filter factors turn over (λ·s_i ≈ c_i), two decades either side.
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for (Eigen::Index i = 0; i < k; ++i)
    if (g.c[i] > 1e-14 && g.s[i] > 1e-14) {
      lo = std::min(lo, g.c[i] / g.s[i]);
      hi = std::max(hi, g.c[i] / g.s[i]);
    }
  if (!(hi > 0)) lo = hi = 1.0;
  lo *= 1e-2;
  hi *= 1e2;
  constexpr int kScan = 161;
  std::vector<Point> scan(kScan);
  for (int i = 0; i < kScan; ++i)
    scan[std::size_t(i)] = evaluate(g, lo * std::pow(hi / lo, double(i) / (kScan - 1)));
  for (const Point& p : scan) {
    out.scanLambda.push_back(p.lambda * g.dScale);
    out.scanGcv.push_back(p.gcv);
    out.scanResidual.push_back(std::sqrt(p.residual2));
    out.scanSmoothness.push_back(std::sqrt(p.smooth2) / g.dScale);
  }

  double lambda = 0;  // scaled units
  if (options.rule == RegularizationRule::kFixed) {
    lambda = options.lambda / g.dScale;
  } else if (options.rule == RegularizationRule::kGcv) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < scan.size(); ++i)
      if (scan[i].gcv < scan[best].gcv) best = i;
    const double a = scan[best == 0 ? 0 : best - 1].lambda;
    const double b = scan[std::min(best + 1, scan.size() - 1)].lambda;
    lambda = a < b ? refine(a, b, [&](double l) { return evaluate(g, l).gcv; }) : a;
  } else {
    // Largest curvature of (log ρ, log η) against t = log λ, by central differences.
    std::size_t best = 1;
    double bestK = -std::numeric_limits<double>::infinity();
    const double h = std::log(hi / lo) / (kScan - 1);
    auto rho = [&](std::size_t i) { return 0.5 * std::log(std::max(scan[i].residual2, 1e-300)); };
    auto eta = [&](std::size_t i) { return 0.5 * std::log(std::max(scan[i].smooth2, 1e-300)); };
    for (std::size_t i = 1; i + 1 < scan.size(); ++i) {
      const double r1 = (rho(i + 1) - rho(i - 1)) / (2 * h),
                   e1 = (eta(i + 1) - eta(i - 1)) / (2 * h);
      const double r2 = (rho(i + 1) - 2 * rho(i) + rho(i - 1)) / (h * h);
      const double e2 = (eta(i + 1) - 2 * eta(i) + eta(i - 1)) / (h * h);
      const double den = std::pow(r1 * r1 + e1 * e1, 1.5);
      const double kappa = den > 0 ? (r1 * e2 - r2 * e1) / den : 0;
      if (kappa > bestK) bestK = kappa, best = i;
    }
    lambda = scan[best].lambda;
  }

  const Point chosen = evaluate(g, lambda);
  Vec x = solutionAt(g, lambda);
  out.lambda = lambda * g.dScale;
  out.gcv = chosen.gcv;
  out.effectiveParameters = chosen.dof;
  const double free = g.rows - chosen.dof;
  out.noiseSigma = free > 0 ? std::sqrt(chosen.residual2 / free) : 0;
  out.stddev.assign(std::size_t(k), 0.0);
  {
    Vec var(k);
    const double l2 = lambda * lambda;
    for (Eigen::Index i = 0; i < k; ++i) {
      const double den = g.c[i] * g.c[i] + l2 * g.s[i] * g.s[i];
      const double q = den > 0 ? g.c[i] / den : 0;
      var[i] = out.noiseSigma * out.noiseSigma * q * q;
    }
    for (Eigen::Index r = 0; r < k; ++r)
      out.stddev[std::size_t(r)] =
          std::sqrt((g.x.row(r).array().square() * var.transpose().array()).sum());
  }
  {
    Mat S(k + RD.rows(), k);
    S.topRows(k) = R;
    S.bottomRows(RD.rows()) = lambda * RD;
    Eigen::JacobiSVD<Mat> svd(S);
    const Vec sv = svd.singularValues();
    out.conditionRegularized = sv[k - 1] > 0 ? sv[0] / sv[k - 1] : 0.0;
  }

  if (!options.constraints.empty()) {
    out.constrained = true;
    const Eigen::Index rows = Eigen::Index(options.constraints.size()) / k;
    const Eigen::Map<const RowMat> Gc(options.constraints.data(), rows, k);
    const Vec gx = Gc * x;
    out.minConstraintBefore = gx.minCoeff();
    const double scale = std::max(gx.cwiseAbs().maxCoeff(), 1e-300);
    if (out.minConstraintBefore < -1e-12 * scale) {
      out.constraintsActive = true;
      // R_λ, c_λ: QR of [R; λR_D] with right-hand side [c; 0].
      Mat S(k + RD.rows(), k);
      S.topRows(k) = R;
      S.bottomRows(RD.rows()) = lambda * RD;
      Eigen::HouseholderQR<Mat> qr(S);
      const Mat Rl = qr.matrixQR().topRows(k).triangularView<Eigen::Upper>();
      // E = G·R_λ⁻¹ (rows×K), through R_λᵀ·Eᵀ = Gᵀ.
      const Mat Et = Rl.transpose().triangularView<Eigen::Lower>().solve(Mat(Gc.transpose()));
      // NNLS dual of min ‖w‖ s.t. E·w >= f, f = −G·x_λ: min ‖[Eᵀ; fᵀ]u − e_{K+1}‖, u >= 0.
      std::vector<double> a(std::size_t((k + 1) * rows));
      for (Eigen::Index i = 0; i < k; ++i)
        for (Eigen::Index j = 0; j < rows; ++j) a[std::size_t(i * rows + j)] = Et(i, j);
      for (Eigen::Index j = 0; j < rows; ++j) a[std::size_t(k * rows + j)] = -gx[j];
      std::vector<double> e(std::size_t(k + 1), 0.0);
      e[std::size_t(k)] = 1.0;
      core::Expected<NnlsResult> nn = solveNnls(a, std::size_t(k + 1), std::size_t(rows), e);
      if (!nn) return nn.status();
      out.nnlsIterations = nn->iterations;
      const Eigen::Map<const RowMat> A(a.data(), k + 1, rows);
      const Vec u = Eigen::Map<const Vec>(nn->x.data(), rows);
      const Vec r = A * u - Eigen::Map<const Vec>(e.data(), k + 1);
      if (!(std::abs(r[k]) > 1e-14))
        return core::Status::internal("non-negativity: the least-distance dual is degenerate");
      const Vec w = -r.head(k) / r[k];
      x += Rl.triangularView<Eigen::Upper>().solve(w);
    }
    const Vec after = Gc * x;
    out.minConstraintAfter = after.minCoeff();
    const double tol = 1e-9 * std::max(after.cwiseAbs().maxCoeff(), 1e-300);
    for (Eigen::Index j = 0; j < rows; ++j) out.activeConstraints += after[j] <= tol;
  }

  out.x.assign(x.data(), x.data() + k);
  out.residualNorm = std::sqrt((R * x - c).squaredNorm() + problem.outsideResidual2);
  out.smoothnessNorm = (RD.topRows(k) * x).norm() / g.dScale;
  return out;
}

}  // namespace penumbra::bake
