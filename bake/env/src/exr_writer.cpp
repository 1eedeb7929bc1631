// Float RGB OpenEXR output (ZIP), encoded in memory through an Imf::OStream and written with the
// one atomic writer (bake/io: O_TMPFILE or an exclusive temporary, fsync, rename).
#include <penumbra/bake/exr_writer.h>

#include <penumbra/bake/atomic_file.h>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfOutputFile.h>

#include <cstring>
#include <exception>

namespace penumbra::bake {

namespace {

// OpenEXR seeks back to fill in its line-offset table, so the file is assembled in memory.
class MemoryOStream : public Imf::OStream {
 public:
  explicit MemoryOStream(const std::string& name) : Imf::OStream(name.c_str()) {}
  void write(const char c[], int n) override {
    const std::size_t end = pos_ + static_cast<std::size_t>(n);
    if (end > bytes_.size()) bytes_.resize(end);
    std::memcpy(&bytes_[pos_], c, static_cast<std::size_t>(n));
    pos_ = end;
  }
  std::uint64_t tellp() override { return pos_; }
  void seekp(std::uint64_t pos) override { pos_ = static_cast<std::size_t>(pos); }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
  std::size_t pos_ = 0;
};

}  // namespace

core::Status writeExrRgb(const std::string& path, const core::ImageRgb& image) {
  if (image.empty() || image.rgb.size() != image.texels() * 3) {
    return core::Status::invalid(path + ": cannot write an empty or inconsistent image");
  }
  MemoryOStream stream(path);
  try {
    Imf::Header header(image.width, image.height);
    header.compression() = Imf::ZIP_COMPRESSION;
    header.channels().insert("R", Imf::Channel(Imf::FLOAT));
    header.channels().insert("G", Imf::Channel(Imf::FLOAT));
    header.channels().insert("B", Imf::Channel(Imf::FLOAT));
    Imf::OutputFile file(stream, header);
    char* base = const_cast<char*>(reinterpret_cast<const char*>(image.rgb.data()));
    const std::size_t xs = 3 * sizeof(float), ys = xs * std::size_t(image.width);
    Imf::FrameBuffer fb;
    fb.insert("R", Imf::Slice(Imf::FLOAT, base, xs, ys));
    fb.insert("G", Imf::Slice(Imf::FLOAT, base + sizeof(float), xs, ys));
    fb.insert("B", Imf::Slice(Imf::FLOAT, base + 2 * sizeof(float), xs, ys));
    file.setFrameBuffer(fb);
    file.writePixels(image.height);
  } catch (const std::exception& e) {
    return core::Status::internal(path + ": cannot encode OpenEXR (" + e.what() + ")");
  }
  return writeFileAtomic(path, stream.bytes());
}

}  // namespace penumbra::bake
