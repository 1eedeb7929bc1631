// Parameterized re-shading (Séquin & Smyrl, "Parameterized Ray Tracing", SIGGRAPH 1989): the
// per-vertex transfer polynomial in the editable albedos, evaluated with selective update.
#include <penumbra/runtime/reshade.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>

namespace penumbra::runtime {

ReshadeView viewOf(const ReshadeData& d) {
  ReshadeView v;
  v.order = d.order;
  v.channels = d.channels;
  v.bounces = d.bounces;
  v.variables = d.variableObject.size();
  v.monomials = d.monomialParent.size();
  v.signatures = d.signatureBegin.empty() ? 0 : d.signatureBegin.size() - 1;
  v.objects = d.objectRowBegin.empty() ? 0 : d.objectRowBegin.size() - 1;
  v.rows = d.rowSignature.size();
  v.variableObject = d.variableObject.data();
  v.variableAlbedo = d.variableAlbedo.data();
  v.monomialParent = d.monomialParent.data();
  v.monomialVariable = d.monomialVariable.data();
  v.signatureBegin = d.signatureBegin.data();
  v.signatureMonomials = d.signatureMonomials.data();
  v.objectRowBegin = d.objectRowBegin.data();
  v.rowSignature = d.rowSignature.data();
  v.coefficients = d.coefficients.data();
  v.coefficientCount = d.coefficients.size();
  return v;
}

core::Status validateReshade(const ReshadeView& v) {
  const auto bad = [](const std::string& what) {
    return core::Status::invalid("re-shading expression " + what);
  };
  if (v.order < 1 || v.order > 8) return bad("has SH order " + std::to_string(v.order));
  if (v.channels != 1 && v.channels != 3)
    return bad("has " + std::to_string(v.channels) + " channels, expected 1 or 3");
  if (v.monomials < 1 || v.monomialParent[0] != kReshadeNoParent || v.monomialVariable[0] != 0)
    return bad("does not start with the constant monomial");
  if (v.monomials > 0xFFFFFFFEu || v.signatures > 0xFFFFFFFEu || v.rows > 0xFFFFFFFEu)
    return bad("has more entries than 32-bit indices reach");
  for (std::size_t e = 0; e < v.variables; ++e)
    for (int c = 0; c < 3; ++c) {
      const float a = v.variableAlbedo[3 * e + c];
      if (!(a >= 0.0f && a <= 1.0f))
        return bad("variable " + std::to_string(e) + " has an albedo outside [0, 1]");
    }
  for (std::size_t m = 1; m < v.monomials; ++m)
    if (v.monomialParent[m] >= m || v.monomialVariable[m] >= v.variables)
      return bad("monomial " + std::to_string(m) + " has a parent >= itself or a bad variable");
  if (v.signatureBegin[0] != 0) return bad("signature table does not start at 0");
  for (std::size_t s = 0; s < v.signatures; ++s) {
    const std::uint32_t b = v.signatureBegin[s], e = v.signatureBegin[s + 1];
    if (e <= b) return bad("signature " + std::to_string(s) + " is empty or decreasing");
    for (std::uint32_t k = b; k < e; ++k)
      if (v.signatureMonomials[k] >= v.monomials ||
          (k > b && v.signatureMonomials[k] <= v.signatureMonomials[k - 1]))
        return bad("signature " + std::to_string(s) + " lists monomials out of order or range");
  }
  if (v.objectRowBegin[0] != 0 || v.objectRowBegin[v.objects] != v.rows)
    return bad("object row table does not run from 0 to the row count");
  for (std::size_t o = 0; o < v.objects; ++o)
    if (v.objectRowBegin[o + 1] < v.objectRowBegin[o]) return bad("object row table decreases");
  std::uint64_t terms = 0;
  for (std::size_t r = 0; r < v.rows; ++r) {
    const std::uint32_t s = v.rowSignature[r];
    if (s >= v.signatures) return bad("row " + std::to_string(r) + " has a bad signature");
    terms += v.signatureBegin[s + 1] - v.signatureBegin[s];
    if (terms > v.coefficientCount) break;  // keeps terms · rowSize below 2^64
  }
  if (terms * v.rowSize() != v.coefficientCount)
    return bad("has " + std::to_string(v.coefficientCount) + " coefficients, its signatures need " +
               std::to_string(terms * v.rowSize()));
  for (std::size_t k = 0; k < v.coefficientCount; ++k)
    if (!std::isfinite(v.coefficients[k]))
      return bad("coefficient " + std::to_string(k) + " is not finite");
  return core::Status::ok();
}

namespace {
// CSR of pairs (key, value) sorted by key.
void buildCsr(std::size_t keys, std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs,
              std::vector<std::uint32_t>& begin, std::vector<std::uint32_t>& values) {
  std::sort(pairs.begin(), pairs.end());
  begin.assign(keys + 1, 0);
  values.resize(pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    ++begin[pairs[k].first + 1];
    values[k] = pairs[k].second;
  }
  for (std::size_t k = 0; k < keys; ++k) begin[k + 1] += begin[k];
}
}  // namespace

ReshadeEvaluator::ReshadeEvaluator(const ReshadeView& view) : view_(view) {
  const ReshadeView& v = view_;
  albedo_.resize(v.variables);
  for (std::size_t e = 0; e < v.variables; ++e)
    albedo_[e] = glm::vec3(v.variableAlbedo[3 * e], v.variableAlbedo[3 * e + 1],
                           v.variableAlbedo[3 * e + 2]);
  monomialValue_.assign(v.monomials, glm::vec3(1.0f));
  rowCoefficient_.resize(v.rows + 1);
  rowCoefficient_[0] = 0;
  for (std::size_t r = 0; r < v.rows; ++r) {
    const std::uint32_t s = v.rowSignature[r];
    rowCoefficient_[r + 1] =
        rowCoefficient_[r] +
        std::uint64_t{v.signatureBegin[s + 1] - v.signatureBegin[s]} * v.rowSize();
  }
  // Variables of each monomial's chain (deduplicated), signatures of each monomial, rows of each
  // signature.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  std::vector<std::uint32_t> chain;
  for (std::uint32_t m = 1; m < v.monomials; ++m) {
    chain.clear();
    for (std::uint32_t k = m; k != 0; k = v.monomialParent[k])
      chain.push_back(v.monomialVariable[k]);
    std::sort(chain.begin(), chain.end());
    chain.erase(std::unique(chain.begin(), chain.end()), chain.end());
    for (std::uint32_t e : chain) pairs.emplace_back(e, m);
  }
  buildCsr(v.variables, pairs, variableMonomialBegin_, variableMonomials_);
  pairs.clear();
  for (std::uint32_t s = 0; s < v.signatures; ++s)
    for (std::uint32_t k = v.signatureBegin[s]; k < v.signatureBegin[s + 1]; ++k)
      pairs.emplace_back(v.signatureMonomials[k], s);
  buildCsr(v.monomials, pairs, monomialSignatureBegin_, monomialSignatures_);
  pairs.clear();
  for (std::uint32_t r = 0; r < v.rows; ++r) pairs.emplace_back(v.rowSignature[r], r);
  buildCsr(v.signatures, pairs, signatureRowBegin_, signatureRows_);
  variableDirty_.assign(v.variables, 0);
  monomialDirty_.assign(v.monomials, 0);
  signatureDirty_.assign(v.signatures, 0);
  transfer_.assign(v.rows * std::size_t{v.order} * v.order * 3, 0.0f);
  evaluateAll();
}

std::uint32_t ReshadeEvaluator::variableObject(std::size_t variable) const {
  assert(variable < view_.variables && "ReshadeEvaluator::variableObject(): bad variable");
  return view_.variableObject[variable];
}

glm::vec3 ReshadeEvaluator::albedo(std::size_t variable) const {
  assert(variable < view_.variables && "ReshadeEvaluator::albedo(): bad variable");
  return albedo_[variable];
}

int ReshadeEvaluator::variableOf(std::uint32_t object) const {
  for (std::size_t e = 0; e < view_.variables; ++e)
    if (view_.variableObject[e] == object) return static_cast<int>(e);
  return -1;
}

core::Status ReshadeEvaluator::setAlbedo(std::size_t variable, const glm::vec3& rho) {
  if (variable >= view_.variables)
    return core::Status::invalid("re-shading variable " + std::to_string(variable) +
                                 " does not exist (" + std::to_string(view_.variables) + ")");
  for (int c = 0; c < 3; ++c)
    if (!(rho[c] >= 0.0f && rho[c] <= 1.0f))
      return core::Status::invalid("albedo channel " + std::to_string(c) + " = " +
                                   std::to_string(rho[c]) + " is outside [0, 1]");
  if (albedo_[variable] == rho) return core::Status::ok();
  albedo_[variable] = rho;
  variableDirty_[variable] = 1;
  return core::Status::ok();
}

void ReshadeEvaluator::evaluateRow(std::size_t r) {
  const ReshadeView& v = view_;
  const std::size_t n2 = std::size_t{v.order} * v.order;
  const std::uint32_t s = v.rowSignature[r];
  const float* coef = v.coefficients + rowCoefficient_[r];
  float* out = transfer_.data() + r * n2 * 3;
  std::fill(out, out + n2 * 3, 0.0f);
  for (std::uint32_t k = v.signatureBegin[s]; k < v.signatureBegin[s + 1]; ++k) {
    const glm::vec3 m = monomialValue_[v.signatureMonomials[k]];
    if (v.channels == 1) {
      for (std::size_t i = 0; i < n2; ++i) {
        out[3 * i] += coef[i] * m.r;
        out[3 * i + 1] += coef[i] * m.g;
        out[3 * i + 2] += coef[i] * m.b;
      }
    } else {
      for (std::size_t i = 0; i < n2; ++i)
        for (int c = 0; c < 3; ++c) out[3 * i + c] += coef[3 * i + c] * m[c];
    }
    coef += n2 * v.channels;
  }
}

void ReshadeEvaluator::evaluateAll() {
  for (std::size_t m = 1; m < view_.monomials; ++m)
    monomialValue_[m] =
        monomialValue_[view_.monomialParent[m]] * albedo_[view_.monomialVariable[m]];
  for (std::size_t r = 0; r < view_.rows; ++r) evaluateRow(r);
  std::fill(variableDirty_.begin(), variableDirty_.end(), 0);
}

ReshadeUpdateStats ReshadeEvaluator::update() {
  ReshadeUpdateStats st;
  changed_.clear();
  const ReshadeView& v = view_;
  bool any = false;
  for (std::size_t e = 0; e < v.variables; ++e) {
    if (!variableDirty_[e]) continue;
    any = true;
    for (std::uint32_t k = variableMonomialBegin_[e]; k < variableMonomialBegin_[e + 1]; ++k)
      monomialDirty_[variableMonomials_[k]] = 1;
    variableDirty_[e] = 0;
  }
  if (!any) return st;
  // Parents come first (parent < m), so each dirty monomial sees its parent's new value.
  for (std::size_t m = 1; m < v.monomials; ++m) {
    if (!monomialDirty_[m]) continue;
    monomialValue_[m] = monomialValue_[v.monomialParent[m]] * albedo_[v.monomialVariable[m]];
    ++st.monomialsEvaluated;
    for (std::uint32_t k = monomialSignatureBegin_[m]; k < monomialSignatureBegin_[m + 1]; ++k)
      signatureDirty_[monomialSignatures_[k]] = 1;
    monomialDirty_[m] = 0;
  }
  for (std::size_t s = 0; s < v.signatures; ++s) {
    if (!signatureDirty_[s]) continue;
    signatureDirty_[s] = 0;
    for (std::uint32_t k = signatureRowBegin_[s]; k < signatureRowBegin_[s + 1]; ++k) {
      const std::uint32_t r = signatureRows_[k];
      evaluateRow(r);
      changed_.push_back(r);
      st.termsEvaluated += v.signatureBegin[s + 1] - v.signatureBegin[s];
    }
  }
  std::sort(changed_.begin(), changed_.end());
  st.rowsEvaluated = changed_.size();
  return st;
}

}  // namespace penumbra::runtime
