// Float RGB OpenEXR output (ZIP), written to a temporary file, fsync'ed and renamed into place.
#include <penumbra/bake/exr_writer.h>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>

namespace penumbra::bake {

namespace {

bool syncPath(const std::string& p, int flags) {
  const int fd = ::open(p.c_str(), flags);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  return ::close(fd) == 0 && ok;
}

}  // namespace

core::Status writeExrRgb(const std::string& path, const core::ImageRgb& image) {
  if (image.empty() || image.rgb.size() != image.texels() * 3) {
    return core::Status::invalid(path + ": cannot write an empty or inconsistent image");
  }
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  try {
    Imf::Header header(image.width, image.height);
    header.compression() = Imf::ZIP_COMPRESSION;
    header.channels().insert("R", Imf::Channel(Imf::FLOAT));
    header.channels().insert("G", Imf::Channel(Imf::FLOAT));
    header.channels().insert("B", Imf::Channel(Imf::FLOAT));
    Imf::OutputFile file(tmp.c_str(), header);
    char* base = const_cast<char*>(reinterpret_cast<const char*>(image.rgb.data()));
    const std::size_t xs = 3 * sizeof(float), ys = xs * std::size_t(image.width);
    Imf::FrameBuffer fb;
    fb.insert("R", Imf::Slice(Imf::FLOAT, base, xs, ys));
    fb.insert("G", Imf::Slice(Imf::FLOAT, base + sizeof(float), xs, ys));
    fb.insert("B", Imf::Slice(Imf::FLOAT, base + 2 * sizeof(float), xs, ys));
    file.setFrameBuffer(fb);
    file.writePixels(image.height);
  } catch (const std::exception& e) {
    std::remove(tmp.c_str());
    return core::Status::io(path + ": cannot write OpenEXR file (" + e.what() + ")");
  }
  if (!syncPath(tmp, O_RDONLY)) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    return core::Status::io(path + ": cannot flush " + tmp + " (" + why + ")");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    return core::Status::io(path + ": cannot rename " + tmp + " into place (" + why + ")");
  }
  // Make the rename itself durable; a failure here leaves a complete file, so it is not an error.
  std::string dir = std::filesystem::path(path).parent_path().string();
  syncPath(dir.empty() ? "." : dir, O_RDONLY | O_DIRECTORY);
  return core::Status::ok();
}

}  // namespace penumbra::bake
