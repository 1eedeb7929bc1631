// Input files read as untrusted bytes: stat before open, O_NONBLOCK, fstat re-check, reads capped
// by the size the file says it has (see fstat(2), open(2) on O_NONBLOCK for FIFOs), and an
// optional directory tree every read must resolve into (realpath(3) semantics).
#include <penumbra/bake/input_file.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace penumbra::bake {
namespace {

namespace fs = std::filesystem;
using core::Status;

std::string& rootStorage() {
  static std::string root;
  return root;
}

const char* kindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

Status notRegular(const std::string& path, mode_t mode) {
  return Status::io(path + ": is " + kindOf(mode) + ", not a regular file");
}

Status statError(const std::string& path, int err) {
  if (err == ENOENT || err == ENOTDIR) return Status::io(path + ": no such file");
  return Status::io(path + ": cannot read: " + std::strerror(err));
}

// Reads into any contiguous byte container (std::string, std::vector<unsigned char>).
template <typename Bytes>
Status readInto(const std::string& path, Bytes* out, std::uint64_t maxBytes) {
  out->clear();
  struct stat before {};
  if (Status s = checkConfined(path); !s) return s;
  if (::stat(path.c_str(), &before) != 0) return statError(path, errno);
  if (!S_ISREG(before.st_mode)) return notRegular(path, before.st_mode);
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) return Status::io(path + ": cannot open: " + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) return Status::io(path + ": cannot stat: " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) return notRegular(path, st.st_mode);
  if (st.st_dev != before.st_dev || st.st_ino != before.st_ino)
    return Status::io(path + ": changed while being opened");
  const std::uint64_t size = static_cast<std::uint64_t>(st.st_size);
  if (size > maxBytes)
    return Status::invalid(path + ": " + std::to_string(size) + " bytes, more than the " +
                           std::to_string(maxBytes) + " this reader accepts");
  if (size > std::uint64_t(out->max_size()))
    return Status::invalid(path + ": too large to read (" + std::to_string(size) + " bytes)");
  out->resize(static_cast<std::size_t>(size));
  std::size_t done = 0;
  while (done < out->size()) {
    const ssize_t n = ::read(fd, reinterpret_cast<char*>(&(*out)[0]) + done, out->size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return Status::io(path + ": read error: " + std::strerror(errno));
    }
    if (n == 0) break;
    done += static_cast<std::size_t>(n);
  }
  if (done != out->size())
    return Status::io(path + ": shrank while being read (" + std::to_string(done) + " of " +
                      std::to_string(out->size()) + " bytes)");
  return Status::ok();
}

}  // namespace

Status setInputRoot(const std::string& dir) {
  if (dir.empty()) {
    rootStorage().clear();
    return Status::ok();
  }
  std::error_code ec;
  const fs::path canonical = fs::canonical(dir, ec);
  if (ec || !fs::is_directory(canonical, ec))
    return Status::usage("--confine " + dir + ": not an existing directory");
  rootStorage() = canonical.string();
  return Status::ok();
}

const std::string& inputRoot() { return rootStorage(); }

Status checkConfined(const std::string& path) {
  const std::string& root = rootStorage();
  if (root.empty()) return Status::ok();
  std::error_code ec;
  const fs::path resolved = fs::weakly_canonical(fs::absolute(path, ec), ec);
  if (ec) return Status::invalid(path + ": cannot resolve the path: " + ec.message());
  const std::string r = resolved.string();
  const bool inside =
      root == "/" || r == root ||
      (r.size() > root.size() && r.compare(0, root.size(), root) == 0 && r[root.size()] == '/');
  if (!inside)
    return Status::invalid(path + ": lies outside the confinement root " + root + " (resolved to " +
                           r + ")");
  return Status::ok();
}

Status checkInputFile(const std::string& path, std::uint64_t* sizeOut) {
  if (Status s = checkConfined(path); !s) return s;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return statError(path, errno);
  if (!S_ISREG(st.st_mode)) return notRegular(path, st.st_mode);
  if (sizeOut) *sizeOut = static_cast<std::uint64_t>(st.st_size);
  return Status::ok();
}

Status readInputFile(const std::string& path, std::string* out, std::uint64_t maxBytes) {
  return readInto(path, out, maxBytes);
}

Status readInputFile(const std::string& path, std::vector<unsigned char>* out,
                     std::uint64_t maxBytes) {
  return readInto(path, out, maxBytes);
}

}  // namespace penumbra::bake
