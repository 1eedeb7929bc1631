// Reading one HDR image as it is, with no environment layout: a photograph, a mask. The same
// decoders as env_loader.h (OpenEXR or Radiance .hdr recognised by magic number, never by
// extension; half/float/uint EXR channels, any compression OpenEXR reads; R, G, B or Y alone),
// through bake/io's input_file.h (regular files only, never more than their size, confined when
// the program asks), with the same size limits checked before anything is allocated.
//
// Values are linear as stored (no exposure applied) and may be negative, NaN or infinite: the
// caller decides what those mean. Row 0 is the image's top row (core/image.h).
#pragma once

#include <penumbra/core/image.h>
#include <penumbra/core/status.h>

#include <string>

namespace penumbra::bake {

// Errors as env_loader.h's: missing or not a regular file → kIo; not HDR, truncated, zero or
// absurd size → kInvalidInput, naming the file. `format` (optional) receives a description such
// as "OpenEXR (float, ZIP, scanline)".
core::Expected<core::ImageRgb> loadHdrImage(const std::string& path, std::string* format = nullptr);

}  // namespace penumbra::bake
