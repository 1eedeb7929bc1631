// Output paths checked up front: equality with inputs and with each other by resolved path and by
// (device, inode) (stat(2)), writability of the parent directory (access(2)).
#include <penumbra/bake/output_paths.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace penumbra::bake {
namespace {

namespace fs = std::filesystem;

bool isStdout(const std::string& path) { return path.empty() || path == "-"; }

// The same file: equal resolved paths, or (both existing) the same device and inode.
bool sameFile(const std::string& a, const std::string& b) {
  std::error_code ec;
  const fs::path ra = fs::weakly_canonical(fs::absolute(a, ec), ec);
  const fs::path rb = fs::weakly_canonical(fs::absolute(b, ec), ec);
  if (!ec && ra == rb) return true;
  struct stat sa {
  }, sb{};
  return ::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 && sa.st_dev == sb.st_dev &&
         sa.st_ino == sb.st_ino;
}

// Whether writeFileAtomic can put a file at `path` (or write a device or FIFO there in place).
core::Status checkWritable(const std::string& option, const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode))
      return core::Status::io("cannot write '" + path + "' (" + option +
                              "): the path names a directory");
    if (!S_ISREG(st.st_mode)) return core::Status::ok();  // written in place
  }
  std::string dir = fs::path(path).parent_path().string();
  if (dir.empty()) dir = ".";
  if (::stat(dir.c_str(), &st) != 0)
    return core::Status::io("cannot write '" + path + "' (" + option + "): " + dir + ": " +
                            std::strerror(errno));
  if (!S_ISDIR(st.st_mode))
    return core::Status::io("cannot write '" + path + "' (" + option + "): " + dir +
                            " is not a directory");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    return core::Status::io("cannot write '" + path + "' (" + option + "): " + dir + ": " +
                            std::strerror(errno));
  return core::Status::ok();
}

}  // namespace

core::Status checkOutputPaths(const std::vector<std::string>& inputs,
                              const std::vector<NamedPath>& outputs) {
  const NamedPath* toStdout = nullptr;
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const NamedPath& o = outputs[i];
    if (o.path == "-") {
      if (toStdout)
        return core::Status::usage(o.option + " - and " + toStdout->option +
                                   " - would both write to standard output");
      toStdout = &o;
    }
    if (isStdout(o.path)) continue;
    for (const std::string& in : inputs)
      if (!in.empty() && sameFile(in, o.path))
        return core::Status::usage(o.option + " " + o.path + " names an input (" + in +
                                   "); writing it would replace what is being read");
    for (std::size_t j = 0; j < i; ++j)
      if (!isStdout(outputs[j].path) && sameFile(outputs[j].path, o.path))
        return core::Status::usage(o.option + " " + o.path + " is the same file as " +
                                   outputs[j].option + " " + outputs[j].path +
                                   " (one would overwrite the other)");
    if (core::Status s = checkWritable(o.option, o.path); !s) return s;
  }
  return core::Status::ok();
}

}  // namespace penumbra::bake
