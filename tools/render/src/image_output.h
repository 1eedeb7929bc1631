// penumbra-render's outputs: a tone-mapped 8-bit sRGB PNG and a linear float EXR, both written
// atomically (temporary file + rename).
#pragma once

#include <penumbra/core/status.h>
#include <penumbra/gl/framebuffer.h>
#include <penumbra/gl/tone_map.h>

#include <string>

namespace penumbra::render {

core::Status writePng(const std::string& path, const gl::RgbaImage& linear,
                      const gl::ToneMapSettings& toneMap);
// Linear exit radiance (RGB, alpha dropped), no exposure applied.
core::Status writeLinearExr(const std::string& path, const gl::RgbaImage& linear);

}  // namespace penumbra::render
