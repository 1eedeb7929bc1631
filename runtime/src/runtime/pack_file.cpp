// Opening a .pnb pack from disk: a read-only private mmap(2) so that pages load on first use and
// are shared between processes, with a plain read into an aligned heap buffer where mapping fails.
#include <penumbra/runtime/pack.h>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <new>

#include "runtime/pack_layout.h"

namespace penumbra::runtime {

struct PackFile::Storage {
  void* mapped = nullptr;  // from mmap, or null
  std::size_t size = 0;
  struct AlignedDelete {
    void operator()(unsigned char* p) const {
      ::operator delete[](p, std::align_val_t(pack::kAlignment));
    }
  };
  std::unique_ptr<unsigned char[], AlignedDelete> heap;

  const void* data() const { return mapped ? mapped : static_cast<const void*>(heap.get()); }
  ~Storage() {
    if (mapped) ::munmap(mapped, size);
  }
};

namespace {

core::Status ioError(const std::string& path, const std::string& what, int err) {
  return core::Status::io("pack " + path + ": " + what + ": " + std::strerror(err));
}

}  // namespace

PackFile::PackFile(std::unique_ptr<Storage> storage, PackView view, std::string path)
    : storage_(std::move(storage)), view_(std::move(view)), path_(std::move(path)) {}
PackFile::PackFile(PackFile&& other) noexcept = default;
PackFile& PackFile::operator=(PackFile&& other) noexcept = default;
PackFile::~PackFile() = default;

bool PackFile::isMapped() const { return storage_ && storage_->mapped; }

core::Expected<PackFile> PackFile::open(const std::string& path, const PackOptions& options) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return ioError(path, "cannot open", errno);
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    return ioError(path, "cannot stat", err);
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    return core::Status::io("pack " + path + ": not a regular file");
  }
  auto storage = std::make_unique<Storage>();
  storage->size = static_cast<std::size_t>(st.st_size);
  if (storage->size > 0) {
    void* p = ::mmap(nullptr, storage->size, PROT_READ, MAP_PRIVATE, fd, 0);
    if (p != MAP_FAILED) storage->mapped = p;
  }
  if (!storage->mapped && storage->size > 0) {
    unsigned char* buf = static_cast<unsigned char*>(
        ::operator new[](storage->size, std::align_val_t(pack::kAlignment), std::nothrow));
    if (!buf) {
      ::close(fd);
      return core::Status::io("pack " + path + ": cannot allocate " +
                              std::to_string(storage->size) + " bytes to read it");
    }
    storage->heap.reset(buf);
    std::size_t done = 0;
    while (done < storage->size) {
      const ssize_t r = ::read(fd, buf + done, storage->size - done);
      if (r < 0 && errno == EINTR) continue;
      if (r < 0) {
        const int err = errno;
        ::close(fd);
        return ioError(path, "read failed", err);
      }
      if (r == 0) break;  // shrank while reading: the parser reports the truncation
      done += static_cast<std::size_t>(r);
    }
    storage->size = done;
  }
  ::close(fd);  // a mapping outlives its descriptor

  // An empty file still goes through the parser for its message; any aligned address will do.
  alignas(pack::kAlignment) static const unsigned char kEmpty[pack::kAlignment] = {};
  const void* data = storage->size > 0 ? storage->data() : kEmpty;
  core::Expected<PackView> view = PackView::parse(data, storage->size, path, options);
  if (!view) return view.status();
  return PackFile(std::move(storage), std::move(view).value(), path);
}

core::Expected<PackFile> PackFile::fromMemory(const void* data, std::size_t size, std::string label,
                                              const PackOptions& options) {
  auto storage = std::make_unique<Storage>();
  alignas(pack::kAlignment) static const unsigned char kEmpty[pack::kAlignment] = {};
  if (size > 0) {
    unsigned char* buf = static_cast<unsigned char*>(
        ::operator new[](size, std::align_val_t(pack::kAlignment), std::nothrow));
    if (!buf)
      return core::Status::io("pack " + label + ": cannot allocate " + std::to_string(size) +
                              " bytes");
    std::memcpy(buf, data, size);
    storage->heap.reset(buf);
    storage->size = size;
  }
  core::Expected<PackView> view =
      PackView::parse(size > 0 ? storage->data() : kEmpty, size, label, options);
  if (!view) return view.status();
  return PackFile(std::move(storage), std::move(view).value(), std::move(label));
}

}  // namespace penumbra::runtime
