// BRDF lobes of the all-frequency glossy path (Ng, Ramamoorthi & Hanrahan 2004 tabulate the
// cosine-weighted BRDF in the global frame; brdf_table.h). Directions are unit world vectors: n the
// surface normal, l towards the light, v towards the eye; f_r(l → v) in 1/sr, no cosine inside.
//
//   kLambert     f = 1/π
//   kBlinnPhong  f = (e + 8)/(8π) · max(n·h, 0)^e,  h = normalize(l + v)  (the normalisation of
//                Akenine-Möller et al., "Real-Time Rendering"; the same lobe as wavelet_bake.h's
//                image relighting)
//   kGgx         f = D·Vis·F (Walter et al. 2007; glTF 2.0 Appendix B): α = roughness²,
//                D = α² / (π((n·h)²(α² − 1) + 1)²), the height-correlated Smith visibility
//                Vis = 0.5 / (n·l·√((n·v)²(1 − α²) + α²) + n·v·√((n·l)²(1 − α²) + α²)) with
//                n·v clamped at 0 (finite at grazing views), and Schlick's
//                F = f0 + (1 − f0)(1 − v·h)⁵ with a scalar f0.
// A lobe's RGB `tint` multiplies its mono table (per-material colour: the base colour of a
// Lambert lobe, the specular colour over f0 of a GGX lobe); f_r is 0 when n·l <= 0.
#pragma once

#include <penumbra/core/status.h>

#include <glm/vec3.hpp>

#include <cstdint>

namespace penumbra::core {

enum class BrdfModel : std::uint32_t { kLambert = 0, kBlinnPhong = 1, kGgx = 2 };
const char* brdfModelName(BrdfModel m);  // "lambert", "blinn-phong", "ggx"

inline constexpr float kGgxMinRoughness = 0.05f;  // α >= 0.0025: sharper lobes fall between texels

struct BrdfLobe {
  BrdfModel model = BrdfModel::kLambert;
  float exponent = 32.0f;  // kBlinnPhong: e in [0, 10⁴]
  float roughness = 0.5f;  // kGgx: perceptual roughness in [kGgxMinRoughness, 1]
  float f0 = 0.04f;        // kGgx: reflectance at normal incidence in [0, 1]
  glm::vec3 tint{1.0f};    // linear RGB in [0, 1] per channel

  bool viewDependent() const { return model != BrdfModel::kLambert; }
};

// Parameters in range and finite (the message names the field).
Status validateBrdfLobe(const BrdfLobe& lobe);

// f_r for unit n, l, v.
double evaluateBrdf(const BrdfLobe& lobe, const glm::dvec3& n, const glm::dvec3& l,
                    const glm::dvec3& v);

}  // namespace penumbra::core
