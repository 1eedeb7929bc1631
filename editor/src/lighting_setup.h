// The lighting an artist sets up in the editor, saved to and loaded from the scene file's
// "lighting" object (docs/SCENE.md) so it goes back into the build pipeline with the scene:
//   "lighting": {"environment": "sunrise", "rotation_y_deg": 30, "exposure_ev": 0.5,
//                "tone": "aces", "overrides": {"wuson": "sh 3", "hero": "wavelet 200"}}
// or "map": "path.exr" instead of "environment" (a map the editor loaded; relative to the scene
// file). Saving rewrites the scene file atomically (bake/io atomic_file.h) with every other key
// kept, in its order; only "lighting" is the editor's. penumbra-bake validates the object and
// does not let it change what is baked (it is not part of any unit's hash).
#pragma once

#include <penumbra/core/status.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace penumbra::editor {

struct LightingSetup {
  std::string environment;  // a baked environment's name, or
  std::string map;          // a map file (as written in the scene file)
  double rotationYDeg = 0, exposureEv = 0;
  std::string tone = "aces";  // aces | reinhard | clamp
  // Drawable name → "default" | "auto" | "sh N" | "wavelet K".
  std::vector<std::pair<std::string, std::string>> overrides;
};

// The scene file's "lighting", or nullopt when it has none. I/O error when unreadable; invalid
// input naming the file and key for a malformed object.
core::Expected<std::optional<LightingSetup>> readLightingSetup(const std::string& sceneFile);
// Replaces (or adds) "lighting" in the scene file, keeping the rest; the file must exist and be
// a regular JSON file holding an object.
core::Status writeLightingSetup(const std::string& sceneFile, const LightingSetup& setup);

}  // namespace penumbra::editor
