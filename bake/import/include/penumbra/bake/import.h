// Scene import: glTF 2.0 (.gltf JSON with external/embedded buffers, .glb,
// KHR_draco_mesh_compression) through tinygltf, and PLY / OBJ / OFF / STL through Penumbra's own
// readers.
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
// PLY / OBJ / OFF / STL: one object named after the file's stem. Every count the file states is
// checked against the bytes present before anything is allocated; polygons are fanned; a face
// with an index out of range or fewer than three vertices is dropped, counted in
// ImportedScene::droppedFaces and named in a warning.
//
// Hostile input (docs/RELIABILITY.md): files are read through bake/io's input_file.h — regular
// files only, never more than their size, inside the confinement root when the program set one
// (setInputRoot). glTF URIs may name any file the process can read, relative ones above the
// asset's directory included (legal glTF; shared texture folders); confinement is how a pipeline
// baking untrusted content stops that. glTF JSON may nest at most 256 levels; the node hierarchy
// must be a forest (a node reached twice is an error, not an instance); at most 100 000 mesh
// primitive instances and 2^24 instanced vertices; a mesh's world transform must be finite,
// non-singular and scale by 1e-30..1e30.
//
// Errors: missing/unreadable file, or not a regular file → Status::io; wrong magic, truncated or
// malformed data (bad JSON, accessor out of its buffer, glTF index >= vertex count, failed Draco
// decode, NaN/Inf position, node cycle or DAG, degenerate transform, a limit above), a path
// outside the confinement root, or no triangle left after preparation → Status::invalid.
// Messages name the file and, where it applies, the mesh and primitive. No exception escapes.
core::Expected<ImportedScene> importScene(const std::string& path, const ImportOptions& options);

}  // namespace penumbra::bake
