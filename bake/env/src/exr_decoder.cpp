// OpenEXR decoding through Imf::InputFile into FLOAT frame-buffer slices (RgbaInputFile would round
// to half), honouring the data window and the `envmap` standard attribute.
#include "hdr_image_reader.h"

#include <Iex.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfStandardAttributes.h>
#include <ImfTileDescription.h>

#include <cstring>
#include <exception>

namespace penumbra::bake::detail {

namespace {

class MemoryStream : public Imf::IStream {
 public:
  MemoryStream(const std::string& name, const std::string& bytes)
      : Imf::IStream(name.c_str()), bytes_(bytes) {}
  bool read(char c[], int n) override {
    if (n < 0 || pos_ + static_cast<std::uint64_t>(n) > bytes_.size()) {
      throw Iex::InputExc("unexpected end of file");
    }
    std::memcpy(c, bytes_.data() + pos_, static_cast<std::size_t>(n));
    pos_ += static_cast<std::uint64_t>(n);
    return pos_ < bytes_.size();
  }
  std::uint64_t tellg() override { return pos_; }
  void seekg(std::uint64_t pos) override { pos_ = pos; }

 private:
  const std::string& bytes_;
  std::uint64_t pos_ = 0;
};

const char* compressionName(Imf::Compression c) {
  switch (c) {
    case Imf::NO_COMPRESSION:
      return "uncompressed";
    case Imf::RLE_COMPRESSION:
      return "RLE";
    case Imf::ZIPS_COMPRESSION:
      return "ZIPS";
    case Imf::ZIP_COMPRESSION:
      return "ZIP";
    case Imf::PIZ_COMPRESSION:
      return "PIZ";
    case Imf::PXR24_COMPRESSION:
      return "PXR24";
    case Imf::B44_COMPRESSION:
      return "B44";
    case Imf::B44A_COMPRESSION:
      return "B44A";
    case Imf::DWAA_COMPRESSION:
      return "DWAA";
    case Imf::DWAB_COMPRESSION:
      return "DWAB";
    default:
      return "unknown compression";
  }
}

const char* pixelTypeName(Imf::PixelType t) {
  switch (t) {
    case Imf::HALF:
      return "half";
    case Imf::FLOAT:
      return "float";
    case Imf::UINT:
      return "uint";
    default:
      return "?";
  }
}

core::Expected<HdrImage> decode(const std::string& path, const std::string& bytes) {
  MemoryStream stream(path, bytes);
  Imf::InputFile file(stream);
  const Imf::Header& header = file.header();
  const Imath::Box2i dw = header.dataWindow();
  const std::int64_t w = std::int64_t(dw.max.x) - dw.min.x + 1;
  const std::int64_t h = std::int64_t(dw.max.y) - dw.min.y + 1;
  if (core::Status s = checkImageSize(path, w, h); !s) return s;

  const Imf::ChannelList& channels = header.channels();
  const Imf::Channel* r = channels.findChannel("R");
  const Imf::Channel* g = channels.findChannel("G");
  const Imf::Channel* b = channels.findChannel("B");
  const Imf::Channel* y = channels.findChannel("Y");
  const bool rgb = r && g && b;
  if (!rgb && !y) {
    return core::Status::invalid(path + ": OpenEXR file has no R, G, B (or Y) channels");
  }

  HdrImage out;
  out.image = core::ImageRgb(static_cast<int>(w), static_cast<int>(h));
  float* base = out.image.rgb.data();
  const std::size_t xStride = 3 * sizeof(float);
  const std::size_t yStride = xStride * static_cast<std::size_t>(w);
  Imf::FrameBuffer fb;
  if (rgb) {
    fb.insert("R", Imf::Slice::Make(Imf::FLOAT, base + 0, dw, xStride, yStride));
    fb.insert("G", Imf::Slice::Make(Imf::FLOAT, base + 1, dw, xStride, yStride));
    fb.insert("B", Imf::Slice::Make(Imf::FLOAT, base + 2, dw, xStride, yStride));
  } else {
    fb.insert("Y", Imf::Slice::Make(Imf::FLOAT, base, dw, xStride, yStride));
  }
  file.setFrameBuffer(fb);
  file.readPixels(dw.min.y, dw.max.y);
  if (!file.isComplete()) {
    return core::Status::invalid(path + ": truncated OpenEXR file (pixel data missing)");
  }
  if (!rgb) {
    for (std::size_t t = 0; t < out.image.texels(); ++t) {
      base[3 * t + 1] = base[3 * t + 2] = base[3 * t];
    }
  }

  out.format = std::string("OpenEXR (") + pixelTypeName((rgb ? r : y)->type) + ", " +
               compressionName(header.compression()) + (rgb ? "" : ", Y only");
  if (header.hasTileDescription()) {
    const Imf::TileDescription td = header.tileDescription();
    out.format += ", tiled";
    if (td.mode == Imf::MIPMAP_LEVELS) out.format += ", mip-mapped";
    if (td.mode == Imf::RIPMAP_LEVELS) out.format += ", rip-mapped";
  }
  if (Imf::hasEnvmap(header)) {
    const Imf::Envmap e = Imf::envmap(header);
    if (e == Imf::ENVMAP_LATLONG) {
      out.envmap = ExrEnvmap::kLatLong;
      out.format += ", envmap=latlong";
    } else if (e == Imf::ENVMAP_CUBE) {
      out.envmap = ExrEnvmap::kCube;
      out.format += ", envmap=cube";
    }
  }
  out.format += ")";
  return out;
}

}  // namespace

core::Expected<HdrImage> decodeExr(const std::string& path, const std::string& bytes) {
  try {
    return decode(path, bytes);
  } catch (const std::exception& e) {
    // The bytes were read; anything OpenEXR rejects is a problem with the file's content.
    return core::Status::invalid(path + ": corrupt or truncated OpenEXR file (" + e.what() + ")");
  }
}

}  // namespace penumbra::bake::detail
