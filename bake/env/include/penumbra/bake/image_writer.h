// Writing rendered images: 8-bit sRGB PNG (stb_image_write) and linear float OpenEXR
// (exr_writer.h), both atomically (temporary file + rename, bake/io atomic_file.h).
#pragma once

#include <penumbra/core/image.h>
#include <penumbra/core/status.h>

#include <cstdint>
#include <string>
#include <vector>

namespace penumbra::bake {

// `rgb`: width·height·3 bytes, row 0 the top row, already display-encoded (gl::toneMapToSrgb8).
core::Status writePngRgb8(const std::string& path, int width, int height,
                          const std::vector<std::uint8_t>& rgb);

// RGBA floats (row 0 the top row) as a linear RGB EXR; alpha is dropped, nothing is scaled.
core::Status writeLinearExrRgba(const std::string& path, int width, int height,
                                const std::vector<float>& rgba);

}  // namespace penumbra::bake
