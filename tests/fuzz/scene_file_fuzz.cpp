// libFuzzer entry point for scene files (bake/plan, docs/SCENE.md): parseScene on arbitrary text.
// It parses in memory; the scene file name only anchors relative paths and names messages.
#include <penumbra/bake/scene_file.h>

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto scene = penumbra::bake::parseScene(text, "/fuzz/scene.json");
  if (!scene) {
    if (scene.status().message().empty()) __builtin_trap();
    return 0;
  }
  // An accepted scene names its objects and environments and resolves every path.
  for (const auto& o : scene->objects)
    if (o.name.empty() || o.mesh.empty()) __builtin_trap();
  for (const auto& e : scene->environments)
    if (e.name.empty() || e.path.empty()) __builtin_trap();
  return 0;
}
