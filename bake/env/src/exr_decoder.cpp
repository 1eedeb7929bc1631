// OpenEXR decoding through Imf::InputFile into FLOAT frame-buffer slices (RgbaInputFile would round
// to half; it is used only for luminance/chroma files, which it converts to RGB), honouring the
// data window and the `envmap` standard attribute (OpenEXR file layout, "Reading and Writing
// OpenEXR Image Files with the IlmImf Library").
#include "hdr_image_reader.h"

#include <Iex.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfRgbaFile.h>
#include <ImfStandardAttributes.h>
#include <ImfTileDescription.h>

#include <cstddef>
#include <cstring>
#include <exception>
#include <vector>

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

// The most a codec can expand its stored bytes (a bound, not a typical ratio): deflate cannot
// exceed 1032:1, OpenEXR's RLE 64:1 (a 128-byte run in 2 bytes), B44A 32 bytes from 3; PIZ's
// Huffman run codes and DWA's DC + zlib stages have no tight bound, so theirs is generous.
double maxExpansion(Imf::Compression c) {
  switch (c) {
    case Imf::NO_COMPRESSION:
      return 1.0;
    case Imf::RLE_COMPRESSION:
      return 65.0;
    case Imf::ZIPS_COMPRESSION:
    case Imf::ZIP_COMPRESSION:
      return 1100.0;
    case Imf::PXR24_COMPRESSION:
      return 1400.0;  // float → 24 bits, then deflate
    case Imf::B44_COMPRESSION:
    case Imf::B44A_COMPRESSION:
      return 12.0;
    case Imf::PIZ_COMPRESSION:
      return 4096.0;
    default:
      return double(1 << 18);
  }
}

// Counts in the header are checked against the bytes present before the image is allocated: a
// 131-byte file declaring 16384² texels used to cost 3 GB before OpenEXR noticed the pixels were
// missing. Either the chunk table shows chunks missing (isComplete), or the file is too short to
// hold the declared pixels even at its codec's largest expansion.
core::Status checkPixelsPresent(const std::string& path, const Imf::InputFile& file, std::int64_t w,
                                std::int64_t h, std::size_t fileBytes) {
  if (!file.isComplete())
    return core::Status::invalid(path + ": truncated OpenEXR file (pixel data missing)");
  double perTexel = 0;
  for (auto c = file.header().channels().begin(); c != file.header().channels().end(); ++c)
    if (c.channel().xSampling == 1 && c.channel().ySampling == 1)
      perTexel += c.channel().type == Imf::HALF ? 2.0 : 4.0;
  const double raw = double(w) * double(h) * perTexel;
  const Imf::Compression codec = file.header().compression();
  if (raw > double(fileBytes) * maxExpansion(codec))
    return core::Status::invalid(path + ": truncated OpenEXR file: " + std::to_string(w) + "x" +
                                 std::to_string(h) + " texels cannot fit in " +
                                 std::to_string(fileBytes) + " bytes of " + compressionName(codec) +
                                 " data");
  return core::Status::ok();
}

// Luminance/chroma files (Y, RY, BY: OpenEXR's "YC" encoding) through Imf::RgbaInputFile, which
// converts them to RGB; reading Y alone would give a grey map. Half precision: that is what the
// file holds.
core::Status readLuminanceChroma(const std::string& path, const std::string& bytes,
                                 core::ImageRgb& image) {
  MemoryStream stream(path, bytes);
  Imf::RgbaInputFile file(stream);
  const Imath::Box2i dw = file.dataWindow();
  const std::size_t w = static_cast<std::size_t>(image.width);
  std::vector<Imf::Rgba> row(w);
  // y stride 0: every scanline lands in the same one-row buffer.
  file.setFrameBuffer(row.data() - dw.min.x, 1, 0);
  for (int y = dw.min.y; y <= dw.max.y; ++y) {
    file.readPixels(y);
    float* out = image.rgb.data() + std::size_t(y - dw.min.y) * w * 3;
    for (std::size_t x = 0; x < w; ++x) {
      out[3 * x] = row[x].r;
      out[3 * x + 1] = row[x].g;
      out[3 * x + 2] = row[x].b;
    }
  }
  if (!file.isComplete())
    return core::Status::invalid(path + ": truncated OpenEXR file (pixel data missing)");
  return core::Status::ok();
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
  const bool chroma = !rgb && y && (channels.findChannel("RY") || channels.findChannel("BY"));
  if (!rgb && !y) {
    return core::Status::invalid(path + ": OpenEXR file has no R, G, B (or Y) channels");
  }
  if (core::Status s = checkPixelsPresent(path, file, w, h, bytes.size()); !s) return s;

  HdrImage out;
  out.image = core::ImageRgb(static_cast<int>(w), static_cast<int>(h));
  float* base = out.image.rgb.data();
  if (chroma) {
    if (core::Status s = readLuminanceChroma(path, bytes, out.image); !s) return s;
  } else {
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
  }

  out.format = std::string("OpenEXR (") + pixelTypeName((rgb ? r : y)->type) + ", " +
               compressionName(header.compression()) +
               (rgb      ? ""
                : chroma ? ", luminance/chroma"
                         : ", Y only");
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
