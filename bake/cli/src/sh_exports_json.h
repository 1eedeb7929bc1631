// The SH lighting JSON shared by `penumbra-bake irradiance` and `penumbra-bake inverse-lighting`:
// the basis convention block and the same lighting as Filament, Unity and three.js read it
// (core/sh_convert.h, docs/CONVENTIONS.md "Exports to other engines").
#pragma once

#include <penumbra/core/sh_convert.h>

#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include <vector>

namespace penumbra::cli {

// "basis", "frame", "radiance_sh" and "irradiance_sh": what the coefficients mean.
nlohmann::json shConventionJson();

// Every export labelled with its engine's API, quantity and frame. `radiance` and `irradiance`
// hold at least 9 RGB coefficients; `unwindowed` and no rotation make cmgen's own output
// comparable. For MapReading::kOther the engines place nothing (identity) and the frame text says
// why: `unplacedReason`.
nlohmann::json exportsJson(core::MapReading reading, const std::vector<glm::dvec3>& radiance,
                           const std::vector<glm::dvec3>& irradiance, bool unwindowed,
                           double rotateYDeg,
                           const char* unplacedReason = "no engine tool reads an angular probe");

}  // namespace penumbra::cli
