// Error reporting and JSON output shared by every penumbra-bake subcommand.
#include "cli_common.h"

#include <penumbra/bake/atomic_file.h>

#include <chrono>
#include <cstdio>
#include <iostream>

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

double secondsSince(const std::chrono::steady_clock::time_point& start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace penumbra::cli
