// Scene import: glTF 2.0 (.gltf JSON with external/embedded buffers, .glb,
// KHR_draco_mesh_compression) through tinygltf, and PLY / OBJ / OFF / STL through OpenMesh IO.
// Produces MeshObjects in glTF's frame (right-handed, +Y up, metres; other formats are taken as
// given) — see scene_mesh.h.
#pragma once

#include <penumbra/bake/mesh_prep.h>
#include <penumbra/bake/scene_mesh.h>
#include <penumbra/core/status.h>

#include <glm/vec3.hpp>

#include <map>
#include <optional>
#include <string>

namespace penumbra::bake {

struct ImportOptions {
  // Run prepareMesh on every object (recommended; bakes assume prepared meshes).
  bool prepare = true;
  PrepOptions prep;
  // Albedo (linear ρ). Precedence: albedoByName[object name] > albedoOverride > the file's
  // material (glTF: baseColorFactor.rgb, and per vertex × the base-colour texture filtered over
  // the vertex's area, MeshObject::vertexAlbedo; other formats: MeshObject's default 0.8). An
  // override is the whole ρ: it drops the texture.
  std::map<std::string, glm::vec3> albedoByName;
  std::optional<glm::vec3> albedoOverride;
};

// Imports every triangle mesh of `path`. The format is chosen by extension and confirmed by the
// file's first bytes (GLB magic "glTF", JSON '{', "ply", "OFF", "solid"/binary STL, OBJ text).
//
// glTF: walks the default scene (scene 0 when none is named; all parentless nodes when there are
// no scenes) and emits one MeshObject per node × primitive with the node's world transform
// (matrix, or T·R·S, accumulated down the hierarchy), its material (doubleSided, alphaMode and
// alphaCutoff, baseColorFactor, the base-colour texture with KHR_texture_transform and its
// TEXCOORD set, KHR_materials_transmission's factor; quantized attributes of
// KHR_mesh_quantization read as their normalized values) and, for skinned meshes, the skin
// applied in the file's node pose (scene_mesh.h). TRIANGLES, TRIANGLE_STRIP and TRIANGLE_FAN
// are imported (strips and fans become lists); POINTS and LINE* primitives are skipped and counted
// in ImportedScene::skippedPrimitives.
//
// Errors: missing/unreadable file → Status::io; wrong magic, truncated or malformed data (bad
// JSON, accessor out of its buffer, index >= vertex count, failed Draco decode, NaN/Inf position,
// node cycle), or no triangle left after preparation → Status::invalid. Messages name the file
// and, where it applies, the mesh and primitive. No exception escapes.
core::Expected<ImportedScene> importScene(const std::string& path, const ImportOptions& options);

}  // namespace penumbra::bake
