// Non-negative least squares: Lawson & Hanson, "Solving Least Squares Problems" (1974), ch. 23,
// algorithm NNLS (active set: columns enter the passive set by the largest gradient, a step is cut
// back to the boundary whenever the passive solution leaves the feasible set).
#pragma once

#include <penumbra/core/status.h>

#include <cstddef>
#include <vector>

namespace penumbra::bake {

struct NnlsResult {
  std::vector<double> x;    // n values >= 0
  double residualNorm = 0;  // ‖Ax − b‖₂
  std::size_t iterations = 0;
  std::size_t passive = 0;  // entries of x > 0 at the end
};

// argmin ‖Ax − b‖₂ subject to x >= 0, A m×n row-major (a.size() = m·n), b m values. The KKT
// conditions hold at the result up to rounding: x >= 0, w = Aᵀ(b − Ax) <= tol, w_j = 0 where
// x_j > 0. Invalid input for mismatched sizes or non-finite values; internal error when the
// iteration limit (3n outer steps) is reached.
core::Expected<NnlsResult> solveNnls(const std::vector<double>& a, std::size_t m, std::size_t n,
                                     const std::vector<double>& b);

}  // namespace penumbra::bake
