// Photo and mask files for inverse lighting: HDR through bake/env's decoders, PNG masks through
// stb_image from bytes the guarded reader returned.
#include <penumbra/bake/photo_input.h>

#include <penumbra/bake/hdr_image.h>
#include <penumbra/bake/input_file.h>

#include <stb_image.h>

#include <algorithm>
#include <cstring>
#include <memory>

namespace penumbra::bake {

core::Expected<core::ImageRgb> loadPhoto(const std::string& path, std::string* format) {
  return loadHdrImage(path, format);
}

core::Expected<std::vector<std::uint8_t>> loadMask(const std::string& path, int width, int height) {
  std::vector<unsigned char> bytes;
  if (core::Status s = readInputFile(path, &bytes, std::uint64_t(1) << 30); !s) return s;
  static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::vector<std::uint8_t> mask;
  int w = 0, h = 0;
  if (bytes.size() >= 8 && std::memcmp(bytes.data(), kPng, 8) == 0) {
    int channels = 0;
    if (!stbi_info_from_memory(bytes.data(), int(bytes.size()), &w, &h, &channels) ||
        std::int64_t(w) * h > (std::int64_t(1) << 28))
      return core::Status::invalid(path + ": unreadable or absurdly large PNG mask");
    std::unique_ptr<unsigned char, void (*)(void*)> px(
        stbi_load_from_memory(bytes.data(), int(bytes.size()), &w, &h, &channels, 0),
        stbi_image_free);
    if (!px) return core::Status::invalid(path + ": cannot decode the PNG mask");
    if (w == width && h == height) {
      const int colour = channels >= 3 ? 3 : 1;
      mask.resize(std::size_t(w) * std::size_t(h));
      for (std::size_t i = 0; i < mask.size(); ++i) {
        unsigned char m = 0;
        for (int c = 0; c < colour; ++c) m = std::max(m, px.get()[i * std::size_t(channels) + c]);
        mask[i] = m >= 128;
      }
    }
  } else {
    bytes.clear();
    core::Expected<core::ImageRgb> img = loadHdrImage(path);
    if (!img)
      return core::Status(img.status().errorClass(),
                          img.status().message() + " (a mask is an 8-bit PNG or an HDR image)");
    w = img->width;
    h = img->height;
    if (w == width && h == height) {
      mask.resize(img->texels());
      for (std::size_t i = 0; i < mask.size(); ++i) {
        const float* p = &img->rgb[i * 3];
        mask[i] = std::max({p[0], p[1], p[2]}) > 0.5f;
      }
    }
  }
  if (w != width || h != height)
    return core::Status::invalid(path + ": the mask is " + std::to_string(w) + "x" +
                                 std::to_string(h) + " but the photo is " + std::to_string(width) +
                                 "x" + std::to_string(height));
  if (std::find(mask.begin(), mask.end(), 1) == mask.end())
    return core::Status::invalid(path + ": the mask excludes every pixel");
  return mask;
}

}  // namespace penumbra::bake
