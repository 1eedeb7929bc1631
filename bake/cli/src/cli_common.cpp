// Error reporting, output checks and JSON output shared by every penumbra-bake subcommand.
#include "cli_common.h"

#include "depfile.h"

#include <penumbra/bake/atomic_file.h>
#include <penumbra/bake/content_hash.h>
#include <penumbra/bake/input_file.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <system_error>

#ifndef PENUMBRA_REVISION
#define PENUMBRA_REVISION "unknown"
#endif

namespace penumbra::cli {
namespace {

namespace fs = std::filesystem;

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

// Whether writeFileAtomic can put a file at `path` (or write the device/FIFO there in place).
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

int reportFailure(const core::Status& status) {
  std::string line = status.message();
  for (char& c : line)
    if (c == '\n') c = ' ';  // one line, whatever a library put in its message
  std::fprintf(stderr, "penumbra-bake: %s\n", line.c_str());
  return status.isOk() ? 0 : status.exitCode();
}

const char* versionText() { return "penumbra-bake " PENUMBRA_VERSION " (" PENUMBRA_REVISION ")"; }

core::Status writeText(const std::string& path, const std::string& text) {
  if (isStdout(path)) {
    std::cout << text;
    std::cout.flush();
    if (!std::cout) return core::Status::io("cannot write to standard output");
    return core::Status::ok();
  }
  return bake::writeFileAtomic(path, text);
}

core::Status writeJson(const nlohmann::json& doc, const std::string& path) {
  return writeText(path, doc.dump(2) + "\n");
}

core::Status checkOutputs(const std::vector<std::string>& inputs,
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

core::Status writePack(const bake::PackBuilder& pack, const std::string& path) {
  if (path != "-") return pack.write(path);
  core::Expected<std::string> bytes = pack.serialize();
  if (!bytes) return bytes.status();
  return writeText(path, *bytes);
}

nlohmann::json rgbArray(const std::vector<glm::dvec3>& values) {
  nlohmann::json out = nlohmann::json::array();
  for (const glm::dvec3& v : values) out.push_back({v.x, v.y, v.z});
  return out;
}

ProgressLine::ProgressLine(std::string prefix, bool quiet)
    : prefix_(std::move(prefix)),
      quiet_(quiet),
      tty_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()) {}

void ProgressLine::update(const char* phase, double fraction) {
  if (quiet_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const double now = secondsSince(start_);
  const bool done = fraction >= 1.0;
  if (!done && now - last_ < (tty_ ? 0.2 : 5.0)) return;
  last_ = now;
  char left[48] = "";
  if (!done && fraction >= 0.01)
    std::snprintf(left, sizeof left, ", ~%.0f s left", now * (1.0 - fraction) / fraction);
  std::fprintf(stderr, "%s%s: %-12s %5.1f%%  %7.1f s%s%s", tty_ ? "\r" : "", prefix_.c_str(), phase,
               100 * fraction, now, left, (done || !tty_) ? "\n" : "\033[K");
  std::fflush(stderr);
}

core::Expected<bake::ImportedScene> importForBake(const std::string& mesh, std::size_t subdivideTo,
                                                  const std::vector<double>& albedo) {
  bake::ImportOptions options;
  options.prep.subdivideToVertices = subdivideTo;
  if (!albedo.empty()) {
    if (albedo.size() != 3) return core::Status::usage("--albedo takes R,G,B");
    for (double a : albedo)
      if (!(a >= 0 && a <= 1)) return core::Status::usage("--albedo components must lie in [0, 1]");
    options.albedoOverride = glm::vec3(albedo[0], albedo[1], albedo[2]);
  }
  return bake::importScene(mesh, options);
}

void warnDroppedFaces(const bake::ImportedScene& scene) {
  if (scene.droppedFaces == 0) return;
  std::fprintf(stderr,
               "penumbra-bake: warning: %s: %zu faces dropped (a vertex index out of "
               "range, or fewer than 3 vertices)\n",
               scene.source.c_str(), scene.droppedFaces);
}

nlohmann::json sourceJson(const std::string& input) {
  const fs::path base = fs::path(input).parent_path();
  bake::ContentHash hash;
  for (const std::string& file : inputFilesOf(input)) {
    std::string bytes;
    if (!bake::readInputFile(file, &bytes)) continue;  // the bake read it; a race at worst
    hash.field(fs::path(file).lexically_relative(base.empty() ? fs::path(".") : base).string());
    hash.bytes(bytes.data(), bytes.size());
  }
  return {{"name", fs::path(input).filename().string()}, {"fnv1a64", bake::hashHex(hash.value())}};
}

double secondsSince(const std::chrono::steady_clock::time_point& start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace penumbra::cli
