// HDR file recognition by magic number (OpenEXR 0x762f3101, Radiance "#?RADIANCE"/"#?RGBE") and
// the size limits every decoder applies before allocating; files are read through bake/io's
// input_file.h (regular files only, confined when the program asks).
#include "hdr_image_reader.h"

#include <penumbra/bake/input_file.h>

#include <cstring>

namespace penumbra::bake::detail {

core::Status checkImageSize(const std::string& path, std::int64_t width, std::int64_t height) {
  if (width <= 0 || height <= 0) {
    return core::Status::invalid(path + ": image has zero size (" + std::to_string(width) + "x" +
                                 std::to_string(height) + ")");
  }
  if (width > kMaxSide || height > kMaxSide || width * height > kMaxTexels) {
    return core::Status::invalid(path + ": absurd image size " + std::to_string(width) + "x" +
                                 std::to_string(height) +
                                 " (limits: 65536 texels a side, 2^28 texels in all)");
  }
  return core::Status::ok();
}

namespace {

bool startsWith(const std::string& s, const char* prefix) {
  return s.compare(0, std::strlen(prefix), prefix) == 0;
}

}  // namespace

core::Expected<HdrImage> readHdrImage(const std::string& path) {
  // A device, FIFO or directory is refused before it is opened (it would be read forever).
  std::string b;
  if (core::Status s = readInputFile(path, &b); !s) return s;
  if (b.empty())
    return core::Status::invalid(path + ": empty file (expected OpenEXR or Radiance .hdr)");
  static const char kExrMagic[4] = {0x76, 0x2f, 0x31, 0x01};
  if (b.size() >= 4 && std::memcmp(b.data(), kExrMagic, 4) == 0) return decodeExr(path, b);
  if (startsWith(b, "#?RADIANCE") || startsWith(b, "#?RGBE")) return decodeRadiance(path, b);
  return core::Status::invalid(path + ": not an HDR image (expected OpenEXR or Radiance .hdr)");
}

}  // namespace penumbra::bake::detail
