// One HDR image without a layout (hdr_image.h): the environment loader's decoders, exposed for
// photographs and masks.
#include <penumbra/bake/hdr_image.h>

#include "hdr_image_reader.h"

namespace penumbra::bake {

core::Expected<core::ImageRgb> loadHdrImage(const std::string& path, std::string* format) {
  core::Expected<detail::HdrImage> read = detail::readHdrImage(path);
  if (!read) return read.status();
  if (format) *format = read->format;
  return std::move(read->image);
}

}  // namespace penumbra::bake
