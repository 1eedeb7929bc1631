// An imported scene as an in-memory pack of mesh-only objects (mesh_pack.h).
#include <penumbra/bake/mesh_pack.h>

#include <penumbra/bake/pack_writer.h>

namespace penumbra::bake {

core::Expected<runtime::PackFile> meshOnlyPack(const ImportedScene& scene) {
  if (scene.objects.empty()) return core::Status::invalid(scene.source + ": no mesh to render");
  PackBuilder builder;
  for (const MeshObject& m : scene.objects)
    if (core::Status s = builder.addObject(packObjectOf(m)); !s)
      return core::Status(s.errorClass(), scene.source + ": " + s.message());
  core::Expected<std::string> bytes = builder.serialize();
  if (!bytes) return bytes.status();
  return runtime::PackFile::fromMemory(bytes->data(), bytes->size(), scene.source);
}

}  // namespace penumbra::bake
