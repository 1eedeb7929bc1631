// Internal: building cube maps from the image layouts of env_loader.h.
#pragma once

#include <penumbra/core/environment.h>

#include <array>

namespace penumbra::bake::detail {

// The cross's face size must already be checked (hcross: W = 4N, H = 3N; vcross: W = 3N, H = 4N).
std::array<core::ImageRgb, 6> cutHorizontalCross(const core::ImageRgb& cross);
std::array<core::ImageRgb, 6> cutVerticalCross(const core::ImageRgb& cross);
// OpenEXR's envmap=cube vertical strip (W = N, H = 6N) into OpenGL faces, by Imf::CubeMap.
std::array<core::ImageRgb, 6> convertExrCubeStrip(const core::ImageRgb& strip);
// Debevec angular map (square) resampled into a cube (env_loader.h).
std::array<core::ImageRgb, 6> resampleProbe(const core::ImageRgb& probe);
int probeFaceSize(int probeSide);

}  // namespace penumbra::bake::detail
