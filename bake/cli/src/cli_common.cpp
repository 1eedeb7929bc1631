// Error reporting, JSON/text/pack output and progress shared by every penumbra-bake subcommand.
#include "cli_common.h"

#include "depfile.h"

#include <penumbra/bake/atomic_file.h>
#include <penumbra/bake/content_hash.h>
#include <penumbra/bake/input_file.h>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#ifndef PENUMBRA_REVISION
#define PENUMBRA_REVISION "unknown"
#endif

namespace penumbra::cli {

namespace fs = std::filesystem;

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
