// The lobes of a hero's material for the triple product BRDF tables (glTF 2.0 Appendix B's
// metallic-roughness model reduced to a Lambert and a GGX lobe; Ng, Ramamoorthi & Hanrahan 2004).
#include <penumbra/bake/triple_material.h>

#include <algorithm>

namespace penumbra::bake {

std::vector<core::BrdfLobe> tripleLobesFor(const MeshObject& object,
                                           const TripleMaterialSettings& settings) {
  const float metallic = object.material.metallicRoughness ? object.material.metallic : 0.0f;
  const glm::vec3 albedo = glm::clamp(object.albedo, glm::vec3(0.0f), glm::vec3(1.0f));
  std::vector<core::BrdfLobe> lobes;
  core::BrdfLobe diffuse;
  diffuse.model = core::BrdfModel::kLambert;
  diffuse.tint = albedo * (1.0f - metallic);
  lobes.push_back(diffuse);
  if (settings.model == core::BrdfModel::kLambert) return lobes;
  core::BrdfLobe glossy;
  glossy.model = settings.model;
  if (settings.model == core::BrdfModel::kBlinnPhong) {
    glossy.exponent = settings.exponent;
    glossy.tint = glm::vec3(std::clamp(settings.specular, 0.0f, 1.0f));
  } else {
    const float r =
        object.material.metallicRoughness ? object.material.roughness : settings.roughness;
    glossy.roughness = std::clamp(r, core::kGgxMinRoughness, 1.0f);
    const float peak = std::max({albedo.x, albedo.y, albedo.z});
    glossy.f0 = 0.04f * (1.0f - metallic) + peak * metallic;
    const glm::vec3 hue = peak > 0.0f ? albedo / peak : glm::vec3(1.0f);
    glossy.tint = glm::vec3(1.0f) * (1.0f - metallic) + hue * metallic;
  }
  lobes.push_back(glossy);
  return lobes;
}

}  // namespace penumbra::bake
