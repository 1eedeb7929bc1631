// libFuzzer entry for the scene file parser (bake/plan scene_file.h): arbitrary bytes must give a
// scene or a Status, never a crash, an exception or an assertion.
#include <penumbra/bake/scene_file.h>

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  penumbra::core::Expected<penumbra::bake::SceneDesc> scene =
      penumbra::bake::parseScene(text, "/fuzz/scene.json");
  if (scene) {
    // Parsed scenes satisfy what the planner relies on.
    if (scene->objects.empty() || scene->environments.empty()) __builtin_trap();
    for (const auto& o : scene->objects)
      if (o.name.empty() || o.mesh.empty() || (o.effects.allFrequency && !o.hero)) __builtin_trap();
  } else if (scene.status().message().empty()) {
    __builtin_trap();
  }
  return 0;
}
