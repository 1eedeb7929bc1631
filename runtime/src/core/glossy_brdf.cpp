// Lambert, normalised Blinn–Phong and GGX / Cook–Torrance (Walter, Marschner, Li & Torrance 2007,
// height-correlated Smith visibility of Heitz 2014, Schlick's Fresnel) for the triple product
// BRDF tables (Ng, Ramamoorthi & Hanrahan, SIGGRAPH 2004).
#include <penumbra/core/glossy_brdf.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace penumbra::core {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

const char* brdfModelName(BrdfModel m) {
  switch (m) {
    case BrdfModel::kLambert:
      return "lambert";
    case BrdfModel::kBlinnPhong:
      return "blinn-phong";
    case BrdfModel::kGgx:
      return "ggx";
  }
  return "unknown";
}

Status validateBrdfLobe(const BrdfLobe& lobe) {
  if (lobe.model != BrdfModel::kLambert && lobe.model != BrdfModel::kBlinnPhong &&
      lobe.model != BrdfModel::kGgx)
    return Status::invalid("BRDF model " + std::to_string(std::uint32_t(lobe.model)) +
                           " is not lambert (0), blinn-phong (1) or ggx (2)");
  for (int c = 0; c < 3; ++c)
    if (!(lobe.tint[c] >= 0.0f && lobe.tint[c] <= 1.0f))
      return Status::invalid("BRDF tint channel " + std::to_string(c) + " = " +
                             std::to_string(lobe.tint[c]) + " is outside [0, 1]");
  if (lobe.model == BrdfModel::kBlinnPhong && !(lobe.exponent >= 0.0f && lobe.exponent <= 1e4f))
    return Status::invalid("Blinn-Phong exponent " + std::to_string(lobe.exponent) +
                           " is outside [0, 10000]");
  if (lobe.model == BrdfModel::kGgx) {
    if (!(lobe.roughness >= kGgxMinRoughness && lobe.roughness <= 1.0f))
      return Status::invalid("GGX roughness " + std::to_string(lobe.roughness) + " is outside [" +
                             std::to_string(kGgxMinRoughness) + ", 1]");
    if (!(lobe.f0 >= 0.0f && lobe.f0 <= 1.0f))
      return Status::invalid("GGX f0 " + std::to_string(lobe.f0) + " is outside [0, 1]");
  }
  return Status::ok();
}

double evaluateBrdf(const BrdfLobe& lobe, const glm::dvec3& n, const glm::dvec3& l,
                    const glm::dvec3& v) {
  const double nl = glm::dot(n, l);
  if (nl <= 0.0) return 0.0;
  switch (lobe.model) {
    case BrdfModel::kLambert:
      return 1.0 / kPi;
    case BrdfModel::kBlinnPhong: {
      const glm::dvec3 s = l + v;
      const double len = glm::length(s);
      if (!(len > 0.0)) return 0.0;  // l = −v: no half vector, the lobe's value there is 0
      const double nh = std::max(0.0, glm::dot(n, s / len));
      const double e = lobe.exponent;
      return (e + 8.0) / (8.0 * kPi) * std::pow(nh, e);
    }
    case BrdfModel::kGgx: {
      const glm::dvec3 s = l + v;
      const double len = glm::length(s);
      if (!(len > 0.0)) return 0.0;
      const glm::dvec3 h = s / len;
      const double a = double(lobe.roughness) * double(lobe.roughness), a2 = a * a;
      const double nh = std::max(0.0, glm::dot(n, h));
      const double nv = std::max(0.0, glm::dot(n, v));
      const double dd = nh * nh * (a2 - 1.0) + 1.0;
      const double d = a2 / (kPi * dd * dd);
      const double vis = 0.5 / (nl * std::sqrt(nv * nv * (1.0 - a2) + a2) +
                                nv * std::sqrt(nl * nl * (1.0 - a2) + a2));
      const double vh = std::clamp(glm::dot(v, h), 0.0, 1.0);
      const double f = lobe.f0 + (1.0 - lobe.f0) * std::pow(1.0 - vh, 5.0);
      return d * vis * f;
    }
  }
  return 0.0;
}

}  // namespace penumbra::core
