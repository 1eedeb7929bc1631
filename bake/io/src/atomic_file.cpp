// Atomic file replacement: write a same-directory temporary, fsync it, rename(2) it over the
// target, fsync the directory (the POSIX recipe; see rename(2) and fsync(2) on durability).
// On Linux the temporary is unnamed (open(2) O_TMPFILE) until just before the rename, so a process
// killed mid-write (SIGKILL cannot be caught) leaves no stray temporary file behind.
#include <penumbra/bake/atomic_file.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <exception>
#include <filesystem>
#include <system_error>
#include <vector>

namespace penumbra::bake {
namespace {

std::string errnoText(int err) { return std::strerror(err); }

core::Status ioError(const std::string& path, const std::string& what, int err) {
  return core::Status::io("cannot write '" + path + "': " + what + ": " + errnoText(err));
}

// Directory part of `path` ("." when there is none) and the file name part.
void splitPath(const std::string& path, std::string& dir, std::string& name) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) {
    dir = ".";
    name = path;
  } else {
    dir = slash == 0 ? "/" : path.substr(0, slash);
    name = path.substr(slash + 1);
  }
}

class FdSink final : public AtomicFileSink {
 public:
  FdSink(int fd, const std::string& path) : fd_(fd), path_(path) { buffer_.reserve(kBufferSize); }

  core::Status write(const void* data, std::size_t size) override {
    if (!status_.isOk()) return status_;
    const char* bytes = static_cast<const char*>(data);
    if (buffer_.size() + size <= kBufferSize) {
      buffer_.insert(buffer_.end(), bytes, bytes + size);
    } else {
      status_ = flush();
      if (status_.isOk()) {
        if (size >= kBufferSize) {
          status_ = writeAll(bytes, size);
        } else {
          buffer_.insert(buffer_.end(), bytes, bytes + size);
        }
      }
    }
    if (status_.isOk()) written_ += size;
    return status_;
  }
  std::size_t size() const override { return written_; }

  core::Status flush() {
    if (!status_.isOk()) return status_;
    core::Status s = writeAll(buffer_.data(), buffer_.size());
    buffer_.clear();
    if (!s.isOk()) status_ = s;
    return s;
  }
  const core::Status& status() const { return status_; }

 private:
  static constexpr std::size_t kBufferSize = std::size_t{1} << 20;

  core::Status writeAll(const char* p, std::size_t n) {
    while (n > 0) {
      const ssize_t w = ::write(fd_, p, n);
      if (w < 0) {
        if (errno == EINTR) continue;
        return ioError(path_, "write failed", errno);
      }
      p += w;
      n -= static_cast<std::size_t>(w);
    }
    return core::Status::ok();
  }

  int fd_;
  const std::string& path_;
  std::vector<char> buffer_;
  std::size_t written_ = 0;
  core::Status status_;
};

// Opens a fresh temporary next to the target; O_EXCL makes the name ours alone.
int createTemp(const std::string& dir, const std::string& name, std::string& tempPath, int& err) {
  static std::atomic<unsigned> counter{0};
  for (int attempt = 0; attempt < 100; ++attempt) {
    tempPath = (dir == "/" ? std::string("/") : dir + "/") + "." + name + ".tmp." +
               std::to_string(static_cast<long>(::getpid())) + "." +
               std::to_string(counter.fetch_add(1));
    const int fd = ::open(tempPath.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) return fd;
    err = errno;
    if (err != EEXIST) return -1;
  }
  return -1;
}

// An unnamed temporary in `dir` (O_TMPFILE), or -1 where the kernel or file system lacks it or
// /proc is missing (the name is given later through /proc/self/fd).
int createUnnamedTemp(const std::string& dir) {
#ifdef O_TMPFILE
  if (::access("/proc/self/fd", X_OK) != 0) return -1;
  return ::open(dir.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666);
#else
  (void)dir;
  return -1;
#endif
}

// Links the unnamed temporary `fd` into `dir` under a fresh temporary name; 0 or an errno.
int nameUnnamedTemp(int fd, const std::string& dir, const std::string& name,
                    std::string& tempPath) {
  static std::atomic<unsigned> counter{0};
  const std::string proc = "/proc/self/fd/" + std::to_string(fd);
  for (int attempt = 0; attempt < 100; ++attempt) {
    tempPath = (dir == "/" ? std::string("/") : dir + "/") + "." + name + ".tmp." +
               std::to_string(static_cast<long>(::getpid())) + ".l" +
               std::to_string(counter.fetch_add(1));
    if (::linkat(AT_FDCWD, proc.c_str(), AT_FDCWD, tempPath.c_str(), AT_SYMLINK_FOLLOW) == 0)
      return 0;
    if (errno != EEXIST) return errno;
  }
  return EEXIST;
}

core::Status syncDirectory(const std::string& path, const std::string& dir) {
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) return ioError(path, "cannot open directory '" + dir + "' to sync it", errno);
  int rc;
  do {
    rc = ::fsync(dfd);
  } while (rc != 0 && errno == EINTR);
  const int err = errno;
  ::close(dfd);
  // Some file systems cannot sync directories (EINVAL); the rename is then as durable as it gets.
  if (rc != 0 && err != EINVAL)
    return ioError(path, "fsync of directory '" + dir + "' failed", err);
  return core::Status::ok();
}

core::Status callProducer(const std::string& path,
                          const std::function<core::Status(AtomicFileSink&)>& produce,
                          AtomicFileSink& sink) {
  try {
    return produce(sink);
  } catch (const std::exception& e) {
    return core::Status::internal("writing '" + path + "' failed: " + e.what());
  } catch (...) {
    return core::Status::internal("writing '" + path + "' failed: unknown exception");
  }
}

// What the path names now. Renaming over anything but a regular file (or a missing one) would
// replace it: a device node, a FIFO, or /dev/stdout (a link into /proc/self/fd) is written in
// place instead.
struct Target {
  enum Kind { kAtomic, kInPlace, kDirectory } kind = kAtomic;
  std::string path;  // where the atomic write goes: the request, or the file a link names
};

bool linksIntoProc(const std::string& path) {
  std::string p = path;
  for (int hop = 0; hop < 40; ++hop) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return false;
    char buf[4096];
    const ssize_t n = ::readlink(p.c_str(), buf, sizeof buf - 1);
    if (n <= 0) return false;
    std::string to(buf, static_cast<std::size_t>(n));
    if (to[0] != '/') {
      const std::size_t slash = p.find_last_of('/');
      to = (slash == std::string::npos ? std::string() : p.substr(0, slash + 1)) + to;
    }
    if (to.rfind("/proc/", 0) == 0) return true;
    p = to;
  }
  return false;
}

Target classifyTarget(const std::string& path) {
  Target t;
  t.path = path;
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) {
      t.kind = Target::kDirectory;
      return t;
    }
    if (!S_ISREG(st.st_mode) || linksIntoProc(path)) {
      t.kind = Target::kInPlace;
      return t;
    }
  }
  struct stat lst {};
  if (::lstat(path.c_str(), &lst) == 0 && S_ISLNK(lst.st_mode)) {
    std::error_code ec;
    const std::filesystem::path resolved = std::filesystem::weakly_canonical(path, ec);
    if (!ec && !resolved.empty()) t.path = resolved.string();
  }
  return t;
}

// Not atomic (nothing can be): the bytes go straight to the device, FIFO or descriptor.
core::Status writeInPlace(const std::string& path,
                          const std::function<core::Status(AtomicFileSink&)>& produce) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_TRUNC | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) return ioError(path, "cannot open", errno);
  FdSink sink(fd, path);
  core::Status s = callProducer(path, produce, sink);
  if (s.isOk()) s = sink.status();
  if (s.isOk()) s = sink.flush();
  if (s.isOk() && ::fsync(fd) != 0 && errno != EINVAL && errno != EROFS && errno != ENOTSUP)
    s = ioError(path, "fsync failed", errno);
  if (::close(fd) != 0 && s.isOk()) s = ioError(path, "close failed", errno);
  return s;
}

}  // namespace

core::Status writeFileAtomic(const std::string& requested,
                             const std::function<core::Status(AtomicFileSink&)>& produce) {
  if (requested.empty()) return core::Status::io("cannot write a file with an empty path");
  const Target target = classifyTarget(requested);
  if (target.kind == Target::kDirectory)
    return core::Status::io("cannot write '" + requested + "': the path names a directory");
  if (target.kind == Target::kInPlace) return writeInPlace(requested, produce);
  // A symbolic link is followed: the file it names is replaced and the link stays.
  const std::string& path = target.path;
  std::string dir, name;
  splitPath(path, dir, name);
  if (name.empty() || name == "." || name == "..") {
    return core::Status::io("cannot write '" + requested + "': the path names a directory");
  }

  std::string tempPath;
  int err = 0;
  int fd = createUnnamedTemp(dir);
  const bool unnamed = fd >= 0;
  if (!unnamed) fd = createTemp(dir, name, tempPath, err);
  if (fd < 0) return ioError(path, "cannot create a temporary file in '" + dir + "'", err);

  auto abandon = [&](core::Status why) {
    ::close(fd);
    if (!tempPath.empty()) ::unlink(tempPath.c_str());
    return why;
  };

  // Keep the target's permission bits when replacing it.
  struct stat old {};
  if (::stat(path.c_str(), &old) == 0 && S_ISREG(old.st_mode)) {
    ::fchmod(fd, old.st_mode & 07777);
  }

  FdSink sink(fd, path);
  const core::Status produced = callProducer(path, produce, sink);
  if (!produced.isOk()) return abandon(produced);
  if (!sink.status().isOk()) return abandon(sink.status());
  if (core::Status s = sink.flush(); !s.isOk()) return abandon(s);

  int rc;
  do {
    rc = ::fsync(fd);
  } while (rc != 0 && errno == EINTR);
  if (rc != 0) return abandon(ioError(path, "fsync failed", errno));
  if (unnamed) {
    if (const int e = nameUnnamedTemp(fd, dir, name, tempPath); e != 0) {
      tempPath.clear();
      return abandon(ioError(path, "cannot link the temporary file into '" + dir + "'", e));
    }
  }
  if (::close(fd) != 0) {
    err = errno;
    ::unlink(tempPath.c_str());
    return ioError(path, "close failed", err);
  }
  if (::rename(tempPath.c_str(), path.c_str()) != 0) {
    err = errno;
    ::unlink(tempPath.c_str());
    return ioError(path, "cannot rename the temporary file over it", err);
  }
  return syncDirectory(path, dir);
}

core::Status writeFileAtomic(const std::string& path, std::string_view bytes) {
  return writeFileAtomic(path, [bytes](AtomicFileSink& sink) { return sink.write(bytes); });
}

}  // namespace penumbra::bake
