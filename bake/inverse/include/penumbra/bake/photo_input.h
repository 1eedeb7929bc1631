// The photo and mask inputs of inverse lighting and ratio relighting, read through bake/io's
// guarded reader (regular files only, capped by their size, confined when the program asks).
//  - Photo: linear HDR, OpenEXR or Radiance .hdr (hdr_image.h), exit radiance per pixel, row 0 the
//    top row (what penumbra-render --exr writes). Non-finite values are kept: the solver refuses
//    those on pixels it uses and ignores the others.
//  - Mask: the same size as the photo; a pixel is used where the mask is "on": an 8-bit PNG
//    (grey, grey + alpha, RGB or RGBA) whose largest colour channel is >= 128, or an HDR image
//    whose largest channel is > 0.5.
#pragma once

#include <penumbra/core/image.h>
#include <penumbra/core/status.h>

#include <cstdint>
#include <string>
#include <vector>

namespace penumbra::bake {

core::Expected<core::ImageRgb> loadPhoto(const std::string& path, std::string* format = nullptr);

// width·height entries, 1 = use. Invalid input naming the file when its size differs from
// width × height (both sizes said), when it is no PNG or HDR image, or when no pixel is on.
core::Expected<std::vector<std::uint8_t>> loadMask(const std::string& path, int width, int height);

}  // namespace penumbra::bake
