// Regularised linear least squares as inverse lighting needs it (Marschner & Greenberg 1997):
//   x_λ = argmin ‖Ax − b‖² + λ²‖Dx‖²
// with A tall (pixels × K), D a first-order smoothness operator given by its Gram matrix DᵀD, and λ
// chosen automatically: generalised cross-validation (Golub, Heath & Wahba 1979) — the λ minimising
// GCV(λ) = ‖Ax_λ − b‖² / (m − Σ f_i)² — or the corner of the L-curve (Hansen 1992: the point of
// largest curvature of (log ‖Ax_λ − b‖, log ‖Dx_λ‖)), or a fixed λ.
//
// How: A is never held. Its rows stream through LeastSquaresAccumulator, which reduces them block
// by block with Householder QR (Q never formed) to R (K×K) and c = Qᵀb, and adds the part of ‖b‖²
// outside A's range exactly as it goes. Then the generalised SVD of the pair (R, R_D), R_D a K×K
// square root of DᵀD, comes from the CS decomposition (Van Loan 1985; Paige & Saunders 1981):
// [R; R_D] = [Q₁; Q₂]·R_M, Q₁ = U·C·Wᵀ, Q₂·W = V·S, C² + S² = I, so that with y = Wᵀ·R_M·x the
// problem decouples into y_i = c_i·β_i / (c_i² + λ²·s_i²), β = Uᵀc, and every λ costs O(K):
// filter factors f_i = c_i² / (c_i² + λ²s_i²), residual² = Σ(1 − f_i)²β_i² + outside, Σ f_i the
// effective number of parameters. D is scaled to R's Frobenius norm inside (λ is reported in the
// caller's units).
//
// Uncertainty (cheap, reported per coefficient): σ² = residual² / (m − Σ f_i) estimates the pixel
// noise, and Cov(x_λ) = σ²·X·diag(c_i² / (c_i² + λ²s_i²)²)·Xᵀ with X = R_M⁻¹W — the spread of the
// regularised estimate under that noise, not its bias.
//
// Non-negativity (optional): Gx ≥ 0 for a constraint matrix G (the reconstructed radiance at fixed
// directions, lighting_basis.h), at the λ chosen without it. The regularised problem is
// ‖R_λx − c_λ‖² with R_λ from QR of [R; λR_D]; substituting w = R_λx − c_λ makes it the
// least-distance program min ‖w‖ s.t. (G·R_λ⁻¹)·w ≥ −G·x_λ, solved exactly through its NNLS dual
// (Lawson & Hanson 1974, ch. 23: LDP by NNLS; nnls.h).
#pragma once

#include <penumbra/core/status.h>

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace penumbra::bake {

// A reduced to its QR factor: ‖Ax − b‖² = ‖Rx − c‖² + outsideResidual2 for every x.
struct ReducedProblem {
  std::size_t columns = 0;  // K
  std::size_t rows = 0;     // m, rows streamed in
  std::vector<double> r;    // K×K row-major, upper triangular
  std::vector<double> c;    // K
  double outsideResidual2 = 0;
};

class LeastSquaresAccumulator {
 public:
  explicit LeastSquaresAccumulator(std::size_t columns);
  ~LeastSquaresAccumulator();
  LeastSquaresAccumulator(LeastSquaresAccumulator&&) noexcept;
  LeastSquaresAccumulator& operator=(LeastSquaresAccumulator&&) noexcept;

  // One row of K values and its right-hand side. Rows are reduced in the order given (blocks of
  // 512), so the result is the same bytes for the same sequence.
  void addRow(const double* row, double rhs);
  ReducedProblem finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

enum class RegularizationRule { kGcv, kLCurve, kFixed };
// "gcv", "lcurve", "fixed"; false for anything else.
bool parseRegularizationRule(const std::string& name, RegularizationRule* out);
const char* regularizationRuleName(RegularizationRule rule);

struct RegularizationOptions {
  RegularizationRule rule = RegularizationRule::kGcv;
  double lambda = 0;  // kFixed: λ >= 0
  // Non-negativity: rows × K row-major (empty: unconstrained).
  std::vector<double> constraints;
};

struct RegularizedSolution {
  std::vector<double> x;           // K
  std::vector<double> stddev;      // K, of the unconstrained regularised estimate
  double lambda = 0;               // in the caller's units (‖Dx‖ with the given DᵀD)
  double gcv = 0;                  // GCV(λ) at the chosen λ
  double residualNorm = 0;         // ‖Ax − b‖ of the returned x
  double smoothnessNorm = 0;       // ‖Dx‖ of the returned x
  double effectiveParameters = 0;  // Σ f_i
  double noiseSigma = 0;           // σ above
  // cond₂(A) = σ_max/σ_min; 0 when A is rank-deficient (σ_min <= 1e-13 σ_max): some combination
  // of coefficients is invisible in the photo.
  double conditionNumber = 0;
  double conditionRegularized = 0;  // cond₂ of [A; λD]
  std::size_t rank = 0;             // numerical rank of A (same threshold)
  // The λ scan behind the choice (ascending λ), for reports and plots.
  std::vector<double> scanLambda, scanGcv, scanResidual, scanSmoothness;
  // Non-negativity.
  bool constrained = false;           // constraints were given
  bool constraintsActive = false;     // the unconstrained x violated them, so x was projected
  std::size_t activeConstraints = 0;  // rows of Gx at 0 (within 1e-9 of max|Gx|)
  double minConstraintBefore = 0;     // min(Gx_λ) before, min(Gx) after
  double minConstraintAfter = 0;
  std::size_t nnlsIterations = 0;
};

// Usage error for a negative fixed λ or mismatched sizes; invalid input when fewer rows than
// unknowns were given (m <= K) or the right-hand side is not finite.
core::Expected<RegularizedSolution> solveRegularized(const ReducedProblem& problem,
                                                     const std::vector<double>& smoothnessGram,
                                                     const RegularizationOptions& options);

}  // namespace penumbra::bake
