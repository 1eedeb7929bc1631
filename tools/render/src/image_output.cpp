// PNG (stb_image_write, sRGB after tone mapping) and OpenEXR (float RGB) output of renders.
#include "image_output.h"

#include <penumbra/bake/atomic_file.h>
#include <penumbra/bake/exr_writer.h>

#include <stb_image_write.h>

namespace penumbra::render {
namespace {

void appendBytes(void* context, void* data, int size) {
  static_cast<std::string*>(context)->append(static_cast<const char*>(data), std::size_t(size));
}

}  // namespace

core::Status writePng(const std::string& path, const gl::RgbaImage& linear,
                      const gl::ToneMapSettings& toneMap) {
  const std::vector<std::uint8_t> rgb = gl::toneMapToSrgb8(linear, toneMap);
  std::string bytes;
  if (!stbi_write_png_to_func(appendBytes, &bytes, linear.width, linear.height, 3, rgb.data(),
                              linear.width * 3)) {
    return core::Status::internal(path + ": PNG encoding failed");
  }
  return bake::writeFileAtomic(path, bytes);
}

core::Status writeLinearExr(const std::string& path, const gl::RgbaImage& linear) {
  core::ImageRgb img(linear.width, linear.height);
  for (std::size_t i = 0; i < img.texels(); ++i) {
    for (int c = 0; c < 3; ++c)
      img.rgb[i * 3 + std::size_t(c)] = linear.rgba[i * 4 + std::size_t(c)];
  }
  return bake::writeExrRgb(path, img);
}

}  // namespace penumbra::render
