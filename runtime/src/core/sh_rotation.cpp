// Real SH rotation by recursion on bands: Ivanic & Ruedenberg, J. Phys. Chem. 100 (1996) 6342,
// with the corrections of J. Phys. Chem. A 102 (1998) 9099.
#include <penumbra/core/sh_rotation.h>

#include <cassert>
#include <cmath>
#include <cstdlib>

namespace penumbra::core {
namespace {

// The recursion is written for real harmonics without the Condon–Shortley phase; sh.h's basis is
// that one times (−1)^m per function, so each block is conjugated by diag((−1)^m) at the end.
class Builder {
 public:
  Builder(std::vector<double>& blocks, const std::vector<std::size_t>& offsets)
      : blocks_(blocks), offsets_(offsets) {}

  // Element (m, n) of band l's block, m, n in −l..l.
  double& at(int l, int m, int n) {
    return blocks_[offsets_[l] + static_cast<std::size_t>((m + l) * (2 * l + 1) + (n + l))];
  }
  double r1(int i, int j) { return at(1, i, j); }

  // The P function of Ivanic–Ruedenberg (1998 form): contracts band 1 with band l−1.
  double p(int i, int l, int a, int b) {
    if (b == l) return r1(i, 1) * at(l - 1, a, l - 1) - r1(i, -1) * at(l - 1, a, -l + 1);
    if (b == -l) return r1(i, 1) * at(l - 1, a, -l + 1) + r1(i, -1) * at(l - 1, a, l - 1);
    return r1(i, 0) * at(l - 1, a, b);
  }

  void band(int l) {
    for (int m = -l; m <= l; ++m) {
      for (int n = -l; n <= l; ++n) {
        const int am = std::abs(m);
        const double d0 = m == 0 ? 1.0 : 0.0;
        const double denom =
            std::abs(n) == l ? (2.0 * l) * (2.0 * l - 1.0) : double(l + n) * (l - n);
        const double u = std::sqrt(double(l + m) * (l - m) / denom);
        const double v =
            0.5 * std::sqrt((1.0 + d0) * (l + am - 1.0) * (l + am) / denom) * (1.0 - 2.0 * d0);
        const double w = -0.5 * std::sqrt((l - am - 1.0) * (l - am) / denom) * (1.0 - d0);
        double value = 0.0;
        // A zero coefficient can pair with an out-of-band index: skip rather than read it.
        if (u != 0.0) value += u * p(0, l, m, n);
        if (v != 0.0) value += v * termV(l, m, n);
        if (w != 0.0) value += w * termW(l, m, n);
        at(l, m, n) = value;
      }
    }
  }

 private:
  double termV(int l, int m, int n) {
    if (m == 0) return p(1, l, 1, n) + p(-1, l, -1, n);
    if (m > 0) {
      const double d1 = m == 1 ? 1.0 : 0.0;
      return p(1, l, m - 1, n) * std::sqrt(1.0 + d1) - p(-1, l, -m + 1, n) * (1.0 - d1);
    }
    const double d1 = m == -1 ? 1.0 : 0.0;
    return p(1, l, m + 1, n) * (1.0 - d1) + p(-1, l, -m - 1, n) * std::sqrt(1.0 + d1);
  }
  double termW(int l, int m, int n) {
    if (m > 0) return p(1, l, m + 1, n) + p(-1, l, -m - 1, n);
    return p(1, l, m - 1, n) - p(-1, l, -m + 1, n);
  }

  std::vector<double>& blocks_;
  const std::vector<std::size_t>& offsets_;
};

template <typename T>
void applyBlocks(const ShRotation& rot, const T* in, T* out, int stride) {
  double scratch[2 * 64 + 1];
  std::vector<double> big;
  for (int l = 0; l < rot.order(); ++l) {
    const int n = 2 * l + 1;
    double* tmp = scratch;
    if (n > static_cast<int>(sizeof(scratch) / sizeof(double))) {
      big.resize(n);
      tmp = big.data();
    }
    const std::size_t base = static_cast<std::size_t>(l) * l;
    // Copy the band first so that out == in works.
    for (int b = 0; b < n; ++b) tmp[b] = static_cast<double>(in[(base + b) * stride]);
    const double* m = rot.block(l);
    for (int a = 0; a < n; ++a) {
      double sum = 0.0;
      for (int b = 0; b < n; ++b) sum += m[a * n + b] * tmp[b];
      out[(base + a) * stride] = static_cast<T>(sum);
    }
  }
}

}  // namespace

ShRotation::ShRotation(int order, const glm::dmat3& R) : order_(order) {
  assert(order >= 1 && "ShRotation(): order must be >= 1");
#ifndef NDEBUG
  const glm::dmat3 rtr = glm::transpose(R) * R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      assert(std::abs(rtr[i][j] - (i == j ? 1.0 : 0.0)) < 1e-6 &&
             "ShRotation(): R must be orthonormal");
  assert(std::abs(glm::determinant(R) - 1.0) < 1e-6 && "ShRotation(): R must have det +1");
#endif

  offsets_.resize(order);
  std::size_t total = 0;
  for (int l = 0; l < order; ++l) {
    offsets_[l] = total;
    total += static_cast<std::size_t>(2 * l + 1) * (2 * l + 1);
  }
  blocks_.assign(total, 0.0);
  blocks_[0] = 1.0;
  if (order == 1) return;

  Builder b(blocks_, offsets_);
  // Band 1 functions are ∝ (y, z, x) without the phase; g(ω) = f(Rᵀω) maps their coefficients by
  // R itself in that ordering. glm is column-major: R[col][row].
  const int axis[3] = {1, 2, 0};
  for (int a = 0; a < 3; ++a)
    for (int c = 0; c < 3; ++c) b.at(1, a - 1, c - 1) = R[axis[c]][axis[a]];
  for (int l = 2; l < order; ++l) b.band(l);

  for (int l = 1; l < order; ++l)
    for (int m = -l; m <= l; ++m)
      for (int n = -l; n <= l; ++n)
        if ((m + n) & 1) b.at(l, m, n) = -b.at(l, m, n);
}

void ShRotation::apply(const double* in, double* out, int stride) const {
  applyBlocks(*this, in, out, stride);
}

void ShRotation::apply(const float* in, float* out, int stride) const {
  applyBlocks(*this, in, out, stride);
}

}  // namespace penumbra::core
