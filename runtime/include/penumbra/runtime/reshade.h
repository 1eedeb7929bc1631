// Parameterized re-shading (Séquin & Smyrl, "Parameterized Ray Tracing", SIGGRAPH 1989): the bake
// stores, per vertex, the SH transfer as an expression in the albedos that may still change, so an
// edit re-evaluates the expression instead of re-tracing (bake/reshade_bake.h writes it).
//
// For diffuse interreflected PRT (prt_bake.h) the transfer of bounce b at a vertex is a sum over
// paths of b hits, each weighted by the albedo of the surface it bounced off, times the receiver's
// own ρ/π. With uniform albedos ρ_e (RGB) on E editable objects the exit transfer is a polynomial:
//
//   T_{i,c}(v) = Σ_t C_{t,i,c}(v) · M_{t,c},   M_t = Π_e ρ_{e,c}^{k_{t,e}}   (monomials, degree
//                                                                            <= bounces + 1)
//
// with every fixed albedo, the geometry, the cosines and the visibility folded into the
// coefficients C. Sub-expressions are shared as the paper shares expression trees:
// - each monomial is stored once for the whole pack as its parent times one albedo
//   (M_m = M_parent(m) ⊙ ρ_variable(m), parent(m) < m, M_0 = 1), so an edit costs one RGB multiply
//   per monomial, whatever the number of vertices that use it;
// - the list of monomials a vertex uses (its signature) is stored once per distinct list; vertices
//   hold a signature index and their coefficients.
//
// Coefficients: per row (vertex), per term of its signature in order, order²·channels floats,
// value (term·order² + i)·channels + c (channels 1: the same coefficient for r, g, b). The
// evaluated transfer is always RGB: (v·order² + i)·3 + c, the pack's TRSF layout with 3 channels,
// B = Σ_i L_i T_i (DESIGN.md units: T includes ρ/π, the cosine and visibility).
//
// Selective update (the paper's flags): setAlbedo() marks the monomials whose expression involves
// that albedo, and update() re-evaluates only the rows whose signature contains a marked monomial.
#pragma once

#include <penumbra/core/status.h>

#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace penumbra::runtime {

inline constexpr std::uint32_t kReshadeNoParent = 0xFFFFFFFFu;

// The expression as arrays owned by someone else (a ReshadeData, or a pack mapped in memory:
// PackView::reshade()). Counts are those of ReshadeData; the reader validated every index.
struct ReshadeView {
  std::uint32_t order = 0;     // SH order n, 1..8
  std::uint32_t channels = 1;  // coefficient channels, 1 or 3
  std::uint32_t bounces = 0;   // interreflection bounces baked
  std::size_t variables = 0, monomials = 0, signatures = 0, objects = 0, rows = 0;
  const std::uint32_t* variableObject = nullptr;      // variables: pack object index
  const float* variableAlbedo = nullptr;              // variables · 3: ρ the bake used
  const std::uint32_t* monomialParent = nullptr;      // monomials (entry 0: kReshadeNoParent)
  const std::uint32_t* monomialVariable = nullptr;    // monomials (entry 0: 0, unused)
  const std::uint32_t* signatureBegin = nullptr;      // signatures + 1
  const std::uint32_t* signatureMonomials = nullptr;  // signatureBegin[signatures]
  const std::uint32_t* objectRowBegin = nullptr;      // objects + 1: rows of pack object o
  const std::uint32_t* rowSignature = nullptr;        // rows
  const float* coefficients = nullptr;                // Σ_rows |signature|·order²·channels
  std::size_t coefficientCount = 0;

  std::size_t rowSize() const { return std::size_t{order} * order * channels; }
};

// The same, owning its arrays (what the bake builds and the pack writer takes).
struct ReshadeData {
  std::uint32_t order = 0, channels = 1, bounces = 0;
  std::vector<std::uint32_t> variableObject;
  std::vector<float> variableAlbedo;
  std::vector<std::uint32_t> monomialParent, monomialVariable;
  std::vector<std::uint32_t> signatureBegin, signatureMonomials;
  std::vector<std::uint32_t> objectRowBegin, rowSignature;
  std::vector<float> coefficients;
};
ReshadeView viewOf(const ReshadeData& data);

// Every structural rule the pack reader enforces (bake and reader run the same routine): order
// 1..8, channels 1 or 3, monomial 0 the constant and every other one's parent < itself with a
// variable < variables, signatures non-empty with strictly increasing monomials, row ranges
// monotone from 0 to rows, row signatures in range, the coefficient count matching the signatures
// (64-bit, no overflow), finite coefficients and albedos. Messages say what is wrong.
core::Status validateReshade(const ReshadeView& view);

// What one update() did.
struct ReshadeUpdateStats {
  std::size_t monomialsEvaluated = 0;
  std::size_t rowsEvaluated = 0;
  std::size_t termsEvaluated = 0;
};

// Evaluates a validated expression (the arrays must outlive the evaluator). Used from one thread.
class ReshadeEvaluator {
 public:
  // Starts from the albedos the bake used; every row is evaluated once.
  explicit ReshadeEvaluator(const ReshadeView& view);

  std::size_t variables() const { return view_.variables; }
  std::uint32_t variableObject(std::size_t variable) const;
  glm::vec3 albedo(std::size_t variable) const;
  // Variable of pack object `object`, or -1 when it is not editable.
  int variableOf(std::uint32_t object) const;

  // A new albedo for a variable (invalid input outside [0, 1] per channel or not finite). Nothing
  // is evaluated until update().
  core::Status setAlbedo(std::size_t variable, const glm::vec3& rho);
  // Re-evaluates the monomials that involve a changed albedo and the rows that use one of them.
  ReshadeUpdateStats update();
  // Rows changed by the last update(), increasing (global rows: object o's vertex v is row
  // objectRowBegin[o] + v).
  const std::vector<std::uint32_t>& changedRows() const { return changed_; }

  // The evaluated RGB transfer: rows · order² · 3 floats, row r at r·order²·3.
  const std::vector<float>& transfer() const { return transfer_; }
  std::uint32_t objectRowBegin(std::uint32_t object) const { return view_.objectRowBegin[object]; }

  // Everything from scratch (the reference for the selective update; also after many edits).
  void evaluateAll();

 private:
  void evaluateRow(std::size_t row);

  ReshadeView view_;
  std::vector<glm::vec3> albedo_;
  std::vector<glm::vec3> monomialValue_;
  std::vector<std::uint64_t> rowCoefficient_;  // rows + 1: first coefficient of each row
  // Which monomials involve each variable (the monomial's expression contains it), and which
  // signatures contain each monomial, and which rows have each signature: the paper's flags.
  std::vector<std::uint32_t> variableMonomialBegin_, variableMonomials_;
  std::vector<std::uint32_t> monomialSignatureBegin_, monomialSignatures_;
  std::vector<std::uint32_t> signatureRowBegin_, signatureRows_;
  std::vector<std::uint8_t> variableDirty_, monomialDirty_, signatureDirty_;
  std::vector<float> transfer_;
  std::vector<std::uint32_t> changed_;
};

}  // namespace penumbra::runtime
