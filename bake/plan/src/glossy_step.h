// The glossy step of a scene bake (scene_file.h GlossyEffect): per target part of an SH unit
// whose object asks for it, glossy transfer matrices (bake/glossy_bake.h) traced in the unit's
// ray scene and, when interreflected, gathering the unit's diffuse transfer at the hits; then
// clustered PCA (bake/cpca.h) unless clusters is 0.
#pragma once

#include <penumbra/bake/pack_glossy.h>
#include <penumbra/bake/prt_bake.h>
#include <penumbra/bake/scene_file.h>
#include <penumbra/bake/scene_plan.h>

#include <nlohmann/json.hpp>

#include <optional>
#include <vector>

namespace penumbra::bake {

struct GlossyStepResult {
  std::vector<std::optional<PackGlossy>> perTarget;  // one per target part; empty: none asked
  nlohmann::json report = nlohmann::json::array();   // per glossy part: sizes, ratio, error
  std::size_t raysCast = 0;
};

// `sceneParts` and `targets` as the unit built them (targets: indices of the target parts, in
// u.scene order, part order); `diffuse` the unit's SH transfer of every part (the gather of
// interreflected units).
core::Expected<GlossyStepResult> runGlossyStep(const SceneDesc& scene,
                                               const std::vector<LoadedObject>& loaded,
                                               const PlannedUnit& u,
                                               const std::vector<MeshObject>& sceneParts,
                                               const std::vector<std::size_t>& targets,
                                               const PrtResult& diffuse, int threads);

}  // namespace penumbra::bake
