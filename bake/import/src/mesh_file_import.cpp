// PLY / OBJ / OFF / STL import through Penumbra's own readers (mesh_readers.h): one object per
// file, named after the file's stem, with the faces a reader dropped counted and reported.
#include "importers.h"
#include "mesh_readers.h"

#include <filesystem>

namespace penumbra::bake::detail {

void appendFan(const std::vector<std::uint32_t>& corners, MeshObject& mesh) {
  for (std::size_t i = 1; i + 1 < corners.size(); ++i)
    mesh.indices.insert(mesh.indices.end(), {corners[0], corners[i], corners[i + 1]});
}

core::Status importMeshFile(const std::string& path, const std::vector<unsigned char>& bytes,
                            MeshFormat format, ImportedScene& scene) {
  MeshObject obj;
  MeshReadResult result;
  core::Status s;
  switch (format) {
    case MeshFormat::kPly:
      s = readPly(path, bytes, obj, result);
      break;
    case MeshFormat::kObj:
      s = readObj(path, bytes, obj, result);
      break;
    case MeshFormat::kOff:
      s = readOff(path, bytes, obj, result);
      break;
    case MeshFormat::kStl:
      s = readStl(path, bytes, obj, result);
      break;
    default:
      return core::Status::internal(path + ": importMeshFile(): not a PLY/OBJ/OFF/STL format");
  }
  if (!s) return s;
  obj.name = std::filesystem::path(path).stem().string();
  if (result.dropped > 0) {
    scene.droppedFaces += result.dropped;
    scene.warnings.push_back(path + ": " + std::to_string(result.dropped) +
                             " faces dropped (a vertex index out of range, or fewer than 3 "
                             "vertices)");
  }
  scene.sourceMeshes = 1;
  scene.sourcePrimitives = 1;
  scene.objects.push_back(std::move(obj));
  return core::Status::ok();
}

}  // namespace penumbra::bake::detail
