// Error reporting and JSON output shared by every penumbra-bake subcommand.
#include "cli_common.h"

#include <penumbra/bake/atomic_file.h>

#include <chrono>
#include <cstdio>
#include <iostream>

#include <unistd.h>

namespace penumbra::cli {

int reportFailure(const core::Status& status) {
  std::fprintf(stderr, "penumbra-bake: %s\n", status.message().c_str());
  return status.isOk() ? 0 : status.exitCode();
}

core::Status writeJson(const nlohmann::json& doc, const std::string& path) {
  const std::string text = doc.dump(2) + "\n";
  if (path.empty()) {
    std::cout << text;
    std::cout.flush();
    if (!std::cout) return core::Status::io("cannot write to standard output");
    return core::Status::ok();
  }
  return bake::writeFileAtomic(path, text);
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
  std::fprintf(stderr, "%s%s: %-12s %5.1f%%  %7.1f s%s", tty_ ? "\r" : "", prefix_.c_str(), phase,
               100 * fraction, now, (done || !tty_) ? "\n" : "");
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

double secondsSince(const std::chrono::steady_clock::time_point& start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace penumbra::cli
