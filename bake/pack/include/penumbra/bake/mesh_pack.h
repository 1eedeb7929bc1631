// Imported meshes as a pack of mesh-only objects held in memory: how penumbra-render --mesh and the
// editor open a mesh that was never baked through the scene layer (penumbra/scene/scene.h), which
// lights such objects with SH irradiance (Ramamoorthi & Hanrahan 2001).
#pragma once

#include <penumbra/bake/scene_mesh.h>
#include <penumbra/core/status.h>
#include <penumbra/runtime/pack.h>

namespace penumbra::bake {

// One object per mesh (name, world transform, albedo, geometry; no transfer). Invalid input
// naming the object when the pack builder refuses it, or when there is no mesh.
core::Expected<runtime::PackFile> meshOnlyPack(const ImportedScene& scene);

}  // namespace penumbra::bake
