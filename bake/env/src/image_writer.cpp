// PNG (stb_image_write) and OpenEXR (float RGB) output of rendered images.
#include <penumbra/bake/image_writer.h>

#include <penumbra/bake/atomic_file.h>
#include <penumbra/bake/exr_writer.h>

#include <stb_image_write.h>

namespace penumbra::bake {
namespace {

void appendBytes(void* context, void* data, int size) {
  static_cast<std::string*>(context)->append(static_cast<const char*>(data), std::size_t(size));
}

}  // namespace

core::Status writePngRgb8(const std::string& path, int width, int height,
                          const std::vector<std::uint8_t>& rgb) {
  if (width <= 0 || height <= 0 || rgb.size() != std::size_t(width) * std::size_t(height) * 3)
    return core::Status::invalid(path + ": image size does not match its pixels");
  std::string bytes;
  if (!stbi_write_png_to_func(appendBytes, &bytes, width, height, 3, rgb.data(), width * 3))
    return core::Status::internal(path + ": PNG encoding failed");
  return writeFileAtomic(path, bytes);
}

core::Status writeLinearExrRgba(const std::string& path, int width, int height,
                                const std::vector<float>& rgba) {
  if (width <= 0 || height <= 0 || rgba.size() != std::size_t(width) * std::size_t(height) * 4)
    return core::Status::invalid(path + ": image size does not match its pixels");
  core::ImageRgb img(width, height);
  for (std::size_t i = 0; i < img.texels(); ++i)
    for (int c = 0; c < 3; ++c) img.rgb[i * 3 + std::size_t(c)] = rgba[i * 4 + std::size_t(c)];
  return writeExrRgb(path, img);
}

}  // namespace penumbra::bake
