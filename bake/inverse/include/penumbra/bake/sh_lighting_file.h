// Reading SH lighting back from the JSON `penumbra-bake irradiance` and `penumbra-bake
// inverse-lighting` write: "radiance_sh", order² [r, g, b] triples of radiance coefficients L_lm
// (core/sh.h basis, world directions, glTF frame; no π, no cosine), with "order" when present.
#pragma once

#include <penumbra/core/status.h>

#include <glm/vec3.hpp>

#include <string>
#include <vector>

namespace penumbra::bake {

struct ShLightingFile {
  int order = 0;
  std::vector<glm::dvec3> radiance;  // order² RGB
};

// Through bake/io's guarded reader (at most 16 MiB). Invalid input naming the file when it is not
// JSON, has no "radiance_sh" array, a count that is not a square in 1..64, an "order" that
// disagrees, or a non-finite value; kIo when it cannot be read.
core::Expected<ShLightingFile> readShLightingFile(const std::string& path);

}  // namespace penumbra::bake
