// The buffer behind prt_transfer.glsl's uniform block PenumbraPrtLighting (std140): what an engine
// fills to light one PRT object in its own programs, and what gl::PrtShading uploads per draw.
#pragma once

#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace penumbra::gl {

struct PrtLightingBlock {
  float lighting[64][4] = {};  // RGB radiance SH in the bake frame (runtime/lighting.h); w = 0
  float outputScale[4] = {1, 1, 1, 0};    // PrtMeshBuffers::outputScale()
  std::int32_t layout[4] = {0, 0, 0, 0};  // x: ceil(order²/4), y: channels
};
static_assert(sizeof(PrtLightingBlock) == 64 * 16 + 16 + 16,
              "std140 layout of PenumbraPrtLighting");
static_assert(offsetof(PrtLightingBlock, outputScale) == 1024,
              "std140 offset of penumbraOutputScale");
static_assert(offsetof(PrtLightingBlock, layout) == 1040, "std140 offset of penumbraLayout");

// The GLSL text of penumbra/gl/prt_transfer.glsl (also installed as a file), for engines that
// assemble their shader sources in code.
const char* prtTransferGlsl();

}  // namespace penumbra::gl
