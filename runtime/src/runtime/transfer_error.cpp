// Estimated error of an object's drawn SH PRT exit radiance from its own transfer
// (transfer_error.h: the exact truncation and the modelled tail beyond the baked order).
#include <penumbra/runtime/transfer_error.h>

#include <penumbra/core/sh.h>

#include <glm/ext/scalar_constants.hpp>

#include <algorithm>
#include <cmath>

namespace penumbra::runtime {

ShTransferError estimateShTransferError(const PrtObject& o, const std::vector<glm::vec3>& drawn,
                                        const std::vector<glm::vec3>& full) {
  const int order = o.order;
  const std::size_t n = std::size_t(core::shCount(order));
  const std::size_t nd = std::min(drawn.size(), n);
  const std::size_t nf = std::min(full.size(), n);
  const std::size_t row = n * std::size_t(o.channels);
  const glm::dvec3 scale(o.outputScale());
  const double pi = glm::pi<double>();
  const double y00 = 0.5 / std::sqrt(pi);

  // Mean per-coefficient lighting energy of bands `order` and `order` + 1 (the highest band the
  // lighting holds stands in for those beyond it).
  const int bands = int(std::sqrt(double(full.size()) + 0.5));
  auto bandEnergy = [&](int l) {
    l = std::min(l, bands - 1);
    glm::dvec3 e(0.0);
    for (int m = -l; m <= l; ++m) {
      const glm::dvec3 c(full[std::size_t(l * l + l + m)]);
      e += c * c;
    }
    return e / double(2 * l + 1);
  };
  const glm::dvec3 lambda =
      bands > 0 ? 0.5 * (bandEnergy(order) + bandEnergy(order + 1)) : glm::dvec3(0.0);

  double diff2 = 0, ref2 = 0, tail2 = 0;
  for (std::size_t v = 0; v < o.vertexCount(); ++v) {
    const float* t = &o.transfer[v * row];
    for (int c = 0; c < 3; ++c) {
      const int tc = o.channels == 3 ? c : 0;
      auto coef = [&](std::size_t k) { return double(t[k * std::size_t(o.channels) + tc]); };
      double bd = 0, bn = 0, energy = 0;
      for (std::size_t k = 0; k < n; ++k) {
        const double tk = coef(k);
        if (k < nd) bd += double(drawn[k][c]) * tk;
        if (k < nf) bn += double(full[k][c]) * tk;
        energy += tk * tk;
      }
      bd *= scale[c];
      bn *= scale[c];
      diff2 += (bd - bn) * (bd - bn);
      ref2 += bn * bn;
      const double a = o.albedoInTransfer ? std::max(double(o.albedo[c]), 1e-6) : 1.0;
      const double missing = std::max(0.0, 2.0 * a * coef(0) / (3.0 * pi * y00) - energy);
      tail2 += scale[c] * scale[c] * missing * lambda[c];
    }
  }
  ShTransferError e;
  if (ref2 <= 0) return e;
  e.truncation = std::sqrt(diff2 / ref2);
  e.tail = std::sqrt(tail2 / ref2);
  e.total = std::hypot(e.truncation, e.tail);
  e.reference = std::sqrt(ref2 / double(std::max<std::size_t>(o.vertexCount() * 3, 1)));
  return e;
}

double relativeL2Difference(const float* a, const float* b, std::size_t count) {
  double d2 = 0, r2 = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const double d = double(a[i]) - double(b[i]);
    d2 += d * d;
    r2 += double(b[i]) * double(b[i]);
  }
  if (r2 <= 0) return d2 > 0 ? 1.0 : 0.0;
  return std::sqrt(d2 / r2);
}

}  // namespace penumbra::runtime
