// Lawson & Hanson's NNLS (1974, ch. 23), with each passive-set least-squares problem solved by a
// column-pivoting Householder QR (Eigen) rather than their updated Givens factorisation: the
// problems here have few rows, so refactoring is cheap and simpler to keep exact.
#include <penumbra/bake/nnls.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

namespace penumbra::bake {

core::Expected<NnlsResult> solveNnls(const std::vector<double>& a, std::size_t m, std::size_t n,
                                     const std::vector<double>& b) {
  if (a.size() != m * n || b.size() != m || m == 0 || n == 0)
    return core::Status::invalid("solveNnls(): a is " + std::to_string(a.size()) + " values, b " +
                                 std::to_string(b.size()) + ", for " + std::to_string(m) + "x" +
                                 std::to_string(n));
  for (double v : a)
    if (!std::isfinite(v)) return core::Status::invalid("solveNnls(): non-finite matrix entry");
  for (double v : b)
    if (!std::isfinite(v)) return core::Status::invalid("solveNnls(): non-finite right-hand side");
  using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const Eigen::Map<const Mat> A(a.data(), Eigen::Index(m), Eigen::Index(n));
  const Eigen::Map<const Eigen::VectorXd> B(b.data(), Eigen::Index(m));
  const double norm1 = A.cwiseAbs().colwise().sum().maxCoeff();
  const double tol = 10 * std::numeric_limits<double>::epsilon() * norm1 * double(std::max(m, n));

  Eigen::VectorXd x = Eigen::VectorXd::Zero(Eigen::Index(n));
  std::vector<char> passive(n, 0);
  // Variables whose passive solution came out non-positive on entry (rounding only: in exact
  // arithmetic a variable with w_j > 0 enters positive); skipped until x next changes.
  std::vector<char> blocked(n, 0);
  NnlsResult out;
  const std::size_t maxOuter = 3 * n + 10;
  Eigen::VectorXd w = A.transpose() * (B - A * x);
  for (;;) {
    // The most promising zero variable; done when none would lower the residual.
    Eigen::Index t = -1;
    double best = tol;
    for (std::size_t j = 0; j < n; ++j)
      if (!passive[j] && !blocked[j] && w[Eigen::Index(j)] > best)
        best = w[Eigen::Index(j)], t = Eigen::Index(j);
    if (t < 0) break;
    if (++out.iterations > maxOuter)
      return core::Status::internal("solveNnls(): no convergence in " + std::to_string(maxOuter) +
                                    " steps");
    passive[std::size_t(t)] = 1;
    for (bool first = true;; first = false) {
      std::vector<Eigen::Index> cols;
      for (std::size_t j = 0; j < n; ++j)
        if (passive[j]) cols.push_back(Eigen::Index(j));
      Eigen::MatrixXd Ap(Eigen::Index(m), Eigen::Index(cols.size()));
      for (std::size_t k = 0; k < cols.size(); ++k) Ap.col(Eigen::Index(k)) = A.col(cols[k]);
      const Eigen::VectorXd zp = Ap.colPivHouseholderQr().solve(B);
      bool feasible = true;
      for (Eigen::Index k = 0; k < zp.size(); ++k) feasible = feasible && zp[k] > 0;
      if (first) {
        const auto at = std::find(cols.begin(), cols.end(), t) - cols.begin();
        if (!(zp[at] > 0)) {
          passive[std::size_t(t)] = 0;
          blocked[std::size_t(t)] = 1;
          break;
        }
      }
      if (feasible) {
        std::fill(blocked.begin(), blocked.end(), 0);
        x.setZero();
        for (std::size_t k = 0; k < cols.size(); ++k) x[cols[k]] = zp[Eigen::Index(k)];
        break;
      }
      // Step from x towards z as far as the first passive variable reaching zero allows.
      double alpha = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < cols.size(); ++k) {
        const double z = zp[Eigen::Index(k)], xv = x[cols[k]];
        if (z <= 0) alpha = std::min(alpha, xv / (xv - z));
      }
      for (std::size_t k = 0; k < cols.size(); ++k)
        x[cols[k]] += alpha * (zp[Eigen::Index(k)] - x[cols[k]]);
      std::fill(blocked.begin(), blocked.end(), 0);
      bool dropped = false;
      for (std::size_t k = 0; k < cols.size(); ++k)
        if (x[cols[k]] <= tol) {
          x[cols[k]] = 0;
          passive[std::size_t(cols[k])] = 0;
          dropped = true;
        }
      if (!dropped) break;  // rounding: alpha hit no variable exactly; accept the step
    }
    w = A.transpose() * (B - A * x);
  }
  out.x.assign(x.data(), x.data() + x.size());
  out.residualNorm = (A * x - B).norm();
  for (double v : out.x) out.passive += v > 0;
  return out;
}

}  // namespace penumbra::bake
