// Scene bake, stage 1: import every object of the scene (scene_bake_stages.h). One import per
// distinct (mesh, albedo, subdivision): instances reuse it.
#include "scene_bake_stages.h"

#include <penumbra/bake/import.h>

#include <sstream>

namespace penumbra::bake::detail {
namespace {

std::string partName(const SceneObject& o, const MeshObject& part, std::size_t parts) {
  return parts == 1 ? o.name : o.name + "/" + part.name;
}

}  // namespace

core::Status importObjects(BakeContext* c) {
  const SceneDesc& scene = c->scene;
  const std::string& label = scene.file;
  c->loaded.assign(scene.objects.size(), LoadedObject());
  std::map<std::string, ImportedScene> imports;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    const std::string ptr = "/objects/" + std::to_string(i);
    std::ostringstream key;
    key << o.mesh << '|' << o.subdivideTo << '|';
    if (o.albedo) key << o.albedo->x << ',' << o.albedo->y << ',' << o.albedo->z;
    auto it = imports.find(key.str());
    if (it == imports.end()) {
      ImportOptions io;
      io.prep.subdivideToVertices = o.subdivideTo;
      io.albedoOverride = o.albedo;
      core::Expected<ImportedScene> imp = importScene(o.mesh, io);
      if (!imp)
        return core::Status(imp.status().errorClass(),
                            label + ": " + ptr + "/mesh: " + imp.status().message());
      it = imports.emplace(key.str(), std::move(*imp)).first;
    }
    const ImportedScene& imp = it->second;
    LoadedObject& l = c->loaded[i];
    std::string available;
    for (std::size_t p = 0; p < imp.objects.size(); ++p) {
      const MeshObject& m = imp.objects[p];
      available += (available.empty() ? "" : ", ") + m.name;
      if (o.node && !(m.name == *o.node || m.name.rfind(*o.node + "#", 0) == 0)) continue;
      l.parts.push_back(m);
      l.prep.push_back(imp.prep[p]);
    }
    if (l.parts.empty())
      return core::Status::invalid(label + ": " + ptr + "/node: no object named '" +
                                   o.node.value_or("") + "' in " + o.mesh +
                                   " (it has: " + available.substr(0, 400) + ")");
    for (MeshObject& m : l.parts) {
      m.worldFromObject = o.transform * m.worldFromObject;
      m.name = partName(o, m, l.parts.size());
    }
    l.world = worldGeometryOf(l.parts);
    l.inputFiles = c->options.inputFilesOf ? c->options.inputFilesOf(o.mesh)
                                           : std::vector<std::string>{o.mesh};
  }
  return core::Status::ok();
}

}  // namespace penumbra::bake::detail
