// Internal: the per-format importers behind importScene(). Each appends raw (unprepared) objects.
#pragma once

#include <penumbra/bake/scene_mesh.h>
#include <penumbra/core/status.h>

#include <string>
#include <vector>

namespace penumbra::bake::detail {

enum class MeshFormat { kUnknown, kGltfJson, kGlb, kPly, kObj, kOff, kStl };

// `bytes` is the whole file (already read by the caller).
core::Status importGltf(const std::string& path, const std::vector<unsigned char>& bytes,
                        bool binary, ImportedScene& scene);

// `format` is one of kPly, kObj, kOff, kStl (Penumbra's own readers, mesh_readers.h).
core::Status importMeshFile(const std::string& path, const std::vector<unsigned char>& bytes,
                            MeshFormat format, ImportedScene& scene);

}  // namespace penumbra::bake::detail
