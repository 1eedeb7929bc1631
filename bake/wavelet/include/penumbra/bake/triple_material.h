// The BRDF lobes a hero's material gets in the triple product bake (Ng, Ramamoorthi & Hanrahan
// 2004; core/glossy_brdf.h), from its glTF material where the file has one:
//   diffuse   Lambert, tint = albedo · (1 − metallic)
//   glossy    kGgx: roughness = glTF's roughnessFactor (else `roughness`), clamped to
//             [kGgxMinRoughness, 1]; f0 = 0.04·(1 − metallic) + max(albedo)·metallic (glTF 2.0
//             Appendix B's F0, taken as its largest channel), tint = the albedo's hue for metals
//             (albedo / max(albedo), mixed with white by metallic), white for dielectrics;
//             kBlinnPhong: exponent `exponent`, tint = `specular` (grey);
//             kLambert: no glossy lobe.
// Without a glTF material (PLY, OBJ, glTF's default) metallic is 0.
#pragma once

#include <penumbra/bake/scene_mesh.h>
#include <penumbra/core/glossy_brdf.h>

#include <vector>

namespace penumbra::bake {

struct TripleMaterialSettings {
  core::BrdfModel model = core::BrdfModel::kGgx;
  float roughness = 0.5f;  // kGgx without a glTF roughness
  float exponent = 64.0f;  // kBlinnPhong
  float specular = 0.2f;   // kBlinnPhong tint, in [0, 1]
};

std::vector<core::BrdfLobe> tripleLobesFor(const MeshObject& object,
                                           const TripleMaterialSettings& settings);

}  // namespace penumbra::bake
