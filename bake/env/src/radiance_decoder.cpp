// Radiance RGBE (.hdr) decoding through stb_image's callback API; a read past the end of the data
// (stb substitutes zeros there) marks the file as truncated.
#include "hdr_image_reader.h"

#include <stb_image.h>

#include <algorithm>
#include <cstring>
#include <memory>

namespace penumbra::bake::detail {

namespace {

struct MemoryReader {
  const std::string* bytes;
  std::size_t pos = 0;
  bool pastEnd = false;

  static int read(void* user, char* data, int size) {
    auto* r = static_cast<MemoryReader*>(user);
    const std::size_t left = r->bytes->size() - r->pos;
    if (left == 0 && size > 0) {
      r->pastEnd = true;
      return 0;
    }
    const std::size_t n = std::min<std::size_t>(left, static_cast<std::size_t>(std::max(size, 0)));
    std::memcpy(data, r->bytes->data() + r->pos, n);
    r->pos += n;
    return static_cast<int>(n);
  }
  static void skip(void* user, int n) {
    auto* r = static_cast<MemoryReader*>(user);
    if (n < 0) {
      r->pos -= std::min<std::size_t>(r->pos, static_cast<std::size_t>(-static_cast<long long>(n)));
    } else {
      r->pos = std::min(r->bytes->size(), r->pos + static_cast<std::size_t>(n));
    }
  }
  static int eof(void* user) {
    auto* r = static_cast<MemoryReader*>(user);
    return r->pos >= r->bytes->size() ? 1 : 0;
  }
};

const stbi_io_callbacks kCallbacks = {&MemoryReader::read, &MemoryReader::skip, &MemoryReader::eof};

}  // namespace

core::Expected<HdrImage> decodeRadiance(const std::string& path, const std::string& bytes) {
  int w = 0, h = 0, comp = 0;
  {
    MemoryReader info{&bytes};
    if (!stbi_info_from_callbacks(&kCallbacks, &info, &w, &h, &comp)) {
      return core::Status::invalid(path + ": bad Radiance .hdr header (" + stbi_failure_reason() +
                                   ")");
    }
  }
  if (core::Status s = checkImageSize(path, w, h); !s) return s;
  MemoryReader reader{&bytes};
  std::unique_ptr<float, void (*)(void*)> data(
      stbi_loadf_from_callbacks(&kCallbacks, &reader, &w, &h, &comp, 3), &stbi_image_free);
  if (!data) {
    return core::Status::invalid(path + ": corrupt Radiance .hdr (" + stbi_failure_reason() + ")");
  }
  if (reader.pastEnd) {
    return core::Status::invalid(path + ": truncated Radiance .hdr (pixel data ends early)");
  }
  HdrImage out;
  out.image = core::ImageRgb(w, h);
  std::memcpy(out.image.rgb.data(), data.get(), out.image.rgb.size() * sizeof(float));
  out.format = "Radiance HDR (RGBE)";
  return out;
}

}  // namespace penumbra::bake::detail
