// Rotation of real SH coefficients by a 3×3 rotation, any order.
// Ivanic & Ruedenberg, "Rotation Matrices for Real Spherical Harmonics. Direct Determination by
// Recursion", J. Phys. Chem. 100 (1996) 6342, with the corrections in J. Phys. Chem. A 102 (1998)
// 9099.
//
// Meaning: for a function f with coefficients c (basis of sh.h), ShRotation(order, R).apply(c)
// gives the coefficients of g(ω) = f(Rᵀω), i.e. f carried along by R: a light at direction d
// before is at R·d after. Rotation never mixes bands, so it is stored as one (2l+1)² block per
// band.
#pragma once

#include <glm/mat3x3.hpp>

#include <vector>

namespace penumbra::core {

class ShRotation {
 public:
  // R must be a proper rotation (orthonormal, det +1); checked loosely by assertion.
  ShRotation(int order, const glm::dmat3& R);

  int order() const { return order_; }
  // Block of band l, (2l+1)×(2l+1), row-major: out[l² + a] = Σ_b block(l)[a(2l+1)+b]·in[l² + b].
  const double* block(int l) const { return blocks_.data() + offsets_[l]; }
  // out = rotated in; order² values each. In place (out == in) is allowed: a band at a time is
  // copied to scratch first. Stride lets RGB triples be rotated (stride 3, one call per channel).
  void apply(const double* in, double* out, int stride = 1) const;
  void apply(const float* in, float* out, int stride = 1) const;

 private:
  int order_;
  std::vector<double> blocks_;
  std::vector<std::size_t> offsets_;
};

}  // namespace penumbra::core
