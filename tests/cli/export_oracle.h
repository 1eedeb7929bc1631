// The other engines' own tools the export tests compare Penumbra with
// (tests/cli/export_*_test.cpp): Filament's cmgen (Debian libfilament-tools) and node with the npm
// packages three and gltf-validator (build.sh installs them under build/node).
// tests/cli/export_oracles.cmake passes their paths. A missing oracle skips a test on a developer's
// machine and fails it under CI (CI=true), where build.sh has installed them: an export test never
// passes without its oracle.
#pragma once

#include "run_process.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace penumbra::test {

inline bool runningUnderCi() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string(ci) == "true";
}

inline std::string nodeModule(const std::string& package) {
  return std::string(PENUMBRA_NODE_MODULES) + "/" + package + "/package.json";
}

// `node tools/oracles/<script> <args>` with the project's node_modules.
inline ProcessResult runNodeOracle(const std::string& script, const std::string& args) {
  return runCommand("PENUMBRA_NODE_MODULES=" + shellQuote(PENUMBRA_NODE_MODULES) + " " +
                    shellQuote(PENUMBRA_NODE) + " " +
                    shellQuote(std::string(PENUMBRA_ORACLES) + "/" + script) + " " + args);
}

}  // namespace penumbra::test

// Skips the test when `path` does not exist, fails it under CI=true.
#define PENUMBRA_REQUIRE_ORACLE(path, what)                                               \
  do {                                                                                    \
    const std::string oraclePath_ = (path);                                               \
    if (!std::filesystem::exists(oraclePath_)) {                                          \
      if (::penumbra::test::runningUnderCi())                                             \
        FAIL() << "oracle missing under CI: " << (what) << " (" << oraclePath_            \
               << "); ./build.sh deps installs it";                                       \
      GTEST_SKIP() << "oracle missing: " << (what) << " (" << oraclePath_                 \
                   << "); ./build.sh deps installs it, and CI=true makes this a failure"; \
    }                                                                                     \
  } while (0)

// node and both npm packages.
#define PENUMBRA_REQUIRE_NODE_ORACLES()                                                            \
  do {                                                                                             \
    PENUMBRA_REQUIRE_ORACLE(PENUMBRA_NODE, "node (Debian nodejs)");                                \
    PENUMBRA_REQUIRE_ORACLE(::penumbra::test::nodeModule("three"), "npm three");                   \
    PENUMBRA_REQUIRE_ORACLE(::penumbra::test::nodeModule("gltf-validator"), "npm gltf-validator"); \
  } while (0)
