// penumbra-render --mesh builtin:sphere: a UV sphere of radius 1 at the origin with exact unit
// normals, for checks against closed forms.
#pragma once

#include <penumbra/bake/scene_mesh.h>

namespace penumbra::render {

bake::ImportedScene builtinSphere(int rings, int segments, const glm::vec3& albedo);

}  // namespace penumbra::render
