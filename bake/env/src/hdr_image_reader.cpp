// HDR file recognition by magic number (OpenEXR 0x762f3101, Radiance "#?RADIANCE"/"#?RGBE") and
// the size limits every decoder applies before allocating.
#include "hdr_image_reader.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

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

core::Expected<std::string> readFile(const std::string& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) return core::Status::io(path + ": cannot open: " + std::strerror(errno));
  std::string bytes;
  char buf[1 << 16];
  for (;;) {
    const std::size_t n = std::fread(buf, 1, sizeof buf, f.get());
    bytes.append(buf, n);
    if (n < sizeof buf) break;
  }
  if (std::ferror(f.get())) return core::Status::io(path + ": read error: " + std::strerror(errno));
  return bytes;
}

bool startsWith(const std::string& s, const char* prefix) {
  return s.compare(0, std::strlen(prefix), prefix) == 0;
}

}  // namespace

core::Expected<HdrImage> readHdrImage(const std::string& path) {
  auto bytes = readFile(path);
  if (!bytes) return bytes.status();
  const std::string& b = *bytes;
  if (b.empty())
    return core::Status::invalid(path + ": empty file (expected OpenEXR or Radiance .hdr)");
  static const char kExrMagic[4] = {0x76, 0x2f, 0x31, 0x01};
  if (b.size() >= 4 && std::memcmp(b.data(), kExrMagic, 4) == 0) return decodeExr(path, b);
  if (startsWith(b, "#?RADIANCE") || startsWith(b, "#?RGBE")) return decodeRadiance(path, b);
  return core::Status::invalid(path + ": not an HDR image (expected OpenEXR or Radiance .hdr)");
}

}  // namespace penumbra::bake::detail
