// Internal: one HDR image file (OpenEXR or Radiance) into linear RGB floats, before any layout.
#pragma once

#include <penumbra/core/image.h>
#include <penumbra/core/status.h>

#include <cstdint>
#include <string>

namespace penumbra::bake::detail {

enum class ExrEnvmap { kNone, kLatLong, kCube };

struct HdrImage {
  core::ImageRgb image;
  ExrEnvmap envmap = ExrEnvmap::kNone;
  std::string format;
};

constexpr std::int64_t kMaxSide = 65536;
constexpr std::int64_t kMaxTexels = std::int64_t(1) << 28;

// Zero and absurd sizes → Status::invalid naming `path`.
core::Status checkImageSize(const std::string& path, std::int64_t width, std::int64_t height);

// Reads the file, recognises it by magic number and decodes it.
core::Expected<HdrImage> readHdrImage(const std::string& path);

core::Expected<HdrImage> decodeExr(const std::string& path, const std::string& bytes);
core::Expected<HdrImage> decodeRadiance(const std::string& path, const std::string& bytes);

}  // namespace penumbra::bake::detail
