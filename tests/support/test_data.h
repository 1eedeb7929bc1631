// Where the tests find real data (../shared/data, MANIFEST.txt there lists it). A test that needs
// a file calls requireDataFile(): a missing file is a failure, never a silent skip.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace penumbra::test {

inline std::string dataPath(const std::string& relative) {
  return std::string(PENUMBRA_DATA_DIR) + "/" + relative;
}

// Fails the current test (fatally) when the file is missing.
#define PENUMBRA_REQUIRE_DATA(path_var, relative)                    \
  const std::string path_var = ::penumbra::test::dataPath(relative); \
  ASSERT_TRUE(std::filesystem::exists(path_var))                     \
      << "test data missing: " << path_var << " (set -DPENUMBRA_DATA_DIR to shared/data)"

}  // namespace penumbra::test
