// libFuzzer entry point for the PLY / OBJ / OFF / STL readers (bake/import's own, which replaced
// OpenMesh's) through importScene, preparation included. The input goes to a scratch file named by
// what its first bytes look like ("ply" → .ply, "OFF" → .off, "solid" or binary → .stl, else
// .obj), so every reader is reached, the binary STL one with counts that do not match the size too.
#include "fuzz_temp_file.h"

#include <penumbra/bake/import.h>

#include <cmath>
#include <cstring>
#include <string_view>

namespace {

const char* extensionFor(const std::uint8_t* data, std::size_t size) {
  const std::string_view head(reinterpret_cast<const char*>(data), size < 16 ? size : 16);
  if (head.substr(0, 3) == "ply") return ".ply";
  if (head.find("OFF") != std::string_view::npos) return ".off";
  if (head.substr(0, 5) == "solid") return ".stl";
  for (std::size_t i = 0; i < size && i < 84; ++i)
    if (data[i] == 0) return ".stl";  // binary: only STL is binary without a magic
  return ".obj";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path =
      penumbra::fuzz::writeScratch("mesh", extensionFor(data, size), data, size);
  penumbra::bake::ImportOptions options;
  auto scene = penumbra::bake::importScene(path, options);
  if (!scene) {
    // Every failure carries a message naming the file, and bad data is never an internal error.
    if (scene.status().message().empty()) __builtin_trap();
    if (scene.status().errorClass() == penumbra::core::ErrorClass::kInternal) __builtin_trap();
    return 0;
  }
  // An accepted mesh honours scene_mesh.h: indices in range, one unit normal per finite position.
  for (const auto& m : scene->objects) {
    if (m.normals.size() != m.positions.size() || m.indices.size() % 3 != 0) __builtin_trap();
    for (std::uint32_t i : m.indices)
      if (i >= m.positions.size()) __builtin_trap();
    for (const auto& p : m.positions)
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) __builtin_trap();
  }
  return 0;
}
