// Writing linear RGB images as OpenEXR: 32-bit float R, G, B channels, ZIP compression, no envmap
// attribute (so a reader maps an equirect result with three.js's mapping, environment.h).
#pragma once

#include <penumbra/core/image.h>
#include <penumbra/core/status.h>

#include <string>

namespace penumbra::bake {

// Encoded in memory and written with writeFileAtomic (atomic_file.h): `path` holds either its old
// content or the whole new image, and no temporary file is left behind. Failures → Status::io
// naming the path; an empty image → Status::invalid.
core::Status writeExrRgb(const std::string& path, const core::ImageRgb& image);

}  // namespace penumbra::bake
