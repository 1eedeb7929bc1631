// Radiance RGBE (.hdr) decoding through stb_image's callback API; a read past the end of the data
// (stb substitutes zeros there) marks the file as truncated.
#include "hdr_image_reader.h"

#include <stb_image.h>

#include <algorithm>
#include <cstdio>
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
      // stb would read zeros from here on, and a zero RLE count never advances its scanline loop.
      // 0xFF bytes always advance it (a 127-texel run, or a flat texel) or make it fail, so the
      // decode ends within the image size; the result is discarded anyway.
      r->pastEnd = true;
      std::memset(data, 0xFF, static_cast<std::size_t>(size));
      return size;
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

// The header lines up to the blank line, then "-Y H +X W" (the only orientation stb reads). Parsed
// here so that a truncated header is reported before stb reads past the end.
bool parseHeader(const std::string& b, long long* w, long long* h, std::string* why) {
  std::size_t pos = 0;
  for (;;) {
    const std::size_t eol = b.find('\n', pos);
    if (eol == std::string::npos) {
      *why = "header ends before its blank line";
      return false;
    }
    const bool blank = eol == pos;
    pos = eol + 1;
    if (blank) break;
  }
  const std::size_t eol = b.find('\n', pos);
  if (eol == std::string::npos) {
    *why = "header ends before the resolution line";
    return false;
  }
  const std::string line = b.substr(pos, eol - pos);
  char y[3] = {}, x[3] = {};
  if (std::sscanf(line.c_str(), "%2s %lld %2s %lld", y, h, x, w) != 4 || std::string(y) != "-Y" ||
      std::string(x) != "+X") {
    *why = "unsupported resolution line '" + line.substr(0, 40) + "' (expected -Y H +X W)";
    return false;
  }
  return true;
}

}  // namespace

core::Expected<HdrImage> decodeRadiance(const std::string& path, const std::string& bytes) {
  long long hw = 0, hh = 0;
  std::string why;
  if (!parseHeader(bytes, &hw, &hh, &why)) {
    return core::Status::invalid(path + ": bad or truncated Radiance .hdr header (" + why + ")");
  }
  if (core::Status s = checkImageSize(path, hw, hh); !s) return s;
  int w = static_cast<int>(hw), h = static_cast<int>(hh), comp = 0;
  // The least a scanline can take: flat RGBE is 4 bytes a texel; an RLE scanline (widths 8..32767)
  // is a 4-byte marker and, per channel, runs of at most 127 texels in 2 bytes. Checked before stb
  // allocates the image, so a short file cannot claim a map many times its size.
  const std::uint64_t flat = 4 * std::uint64_t(hw);
  const std::uint64_t rle =
      hw >= 8 && hw < 32768 ? 4 + 4 * 2 * ((std::uint64_t(hw) + 126) / 127) : flat;
  if (bytes.size() < std::uint64_t(hh) * std::min(flat, rle)) {
    return core::Status::invalid(path + ": truncated Radiance .hdr (" +
                                 std::to_string(bytes.size()) + " bytes for " + std::to_string(w) +
                                 "x" + std::to_string(h) + ")");
  }
  MemoryReader reader{&bytes};
  std::unique_ptr<float, void (*)(void*)> data(
      stbi_loadf_from_callbacks(&kCallbacks, &reader, &w, &h, &comp, 3), &stbi_image_free);
  if (reader.pastEnd) {
    return core::Status::invalid(path + ": truncated Radiance .hdr (pixel data ends early)");
  }
  if (!data) {
    return core::Status::invalid(path + ": corrupt Radiance .hdr (" + stbi_failure_reason() + ")");
  }
  HdrImage out;
  out.image = core::ImageRgb(w, h);
  std::memcpy(out.image.rgb.data(), data.get(), out.image.rgb.size() * sizeof(float));
  out.format = "Radiance HDR (RGBE)";
  return out;
}

}  // namespace penumbra::bake::detail
