// What an artist needs to be told about the scene in front of them (docs/EDITOR.md, "Warnings"):
// the bake's own warnings (receivers too coarse for their shadows, dropped faces, ...; from
// scene_report.json), packs older than the files they were baked from (modification times of
// scene_manifest.json's unit inputs), objects whose path misses the error budget, and a loaded
// map's non-finite or negative texels (replaced or clamped on load, so what is drawn is not what
// the file holds).
#pragma once

#include "object_errors.h"

#include <penumbra/bake/env_loader.h>
#include <penumbra/scene/scene.h>

#include <string>
#include <vector>

namespace penumbra::editor {

struct Warning {
  std::string kind;  // "bake", "stale", "budget", "map"
  std::string text;
};

// Warnings of a baked scene directory that do not change while it is open: the bake's report and
// stale packs. Unreadable or malformed reports are warnings themselves, never errors.
std::vector<Warning> bakedSceneWarnings(const std::string& directory);
// Objects whose drawn path misses the chooser's error budget as of the last update(), by their
// own estimate (object_errors.h) where there is one, else the chooser's model.
std::vector<Warning> budgetWarnings(const scene::Scene& scene,
                                    const std::vector<ObjectError>& errors);
// A loaded map's texels that the loader changed.
std::vector<Warning> mapWarnings(const std::string& path, const bake::EnvLoadStats& stats);

}  // namespace penumbra::editor
