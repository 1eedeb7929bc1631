// libFuzzer entry point for scene import (bake/import): glTF JSON, GLB and
// KHR_draco_mesh_compression through importScene, preparation included. The input goes to a scratch
// file because importScene takes a path; its first bytes pick .glb ("glTF" magic) or .gltf, so both
// readers are reached.
#include "fuzz_temp_file.h"

#include <penumbra/bake/import.h>

#include <cmath>
#include <cstring>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  const std::string path = penumbra::fuzz::writeScratch("gltf", glb ? ".glb" : ".gltf", data, size);
  penumbra::bake::ImportOptions options;
  auto scene = penumbra::bake::importScene(path, options);
  if (!scene) {
    // Every failure carries a message naming the file.
    if (scene.status().message().empty()) __builtin_trap();
    return 0;
  }
  // An accepted scene must honour scene_mesh.h: indices in range, one unit normal per position.
  for (const auto& m : scene->objects) {
    if (m.normals.size() != m.positions.size() || m.indices.size() % 3 != 0) __builtin_trap();
    for (std::uint32_t i : m.indices)
      if (i >= m.positions.size()) __builtin_trap();
    for (const auto& p : m.positions)
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) __builtin_trap();
  }
  return 0;
}
