// Make-style dependency files (`--depfile`), so a build pipeline re-bakes when any input changes.
#pragma once

#include <penumbra/core/status.h>

#include <string>
#include <vector>

namespace penumbra::cli {

// Every file `input` reads: itself and, for .gltf, the external buffers and images its JSON
// names (data: URIs excluded). Paths are as they would be opened.
std::vector<std::string> inputFilesOf(const std::string& input);

// Writes "target: dep dep ...\n" (spaces and '#' escaped as Make expects) atomically, or to
// standard output when `depfile` is "-".
core::Status writeDepfile(const std::string& depfile, const std::string& target,
                          const std::vector<std::string>& inputs);
inline core::Status writeDepfile(const std::string& depfile, const std::string& target,
                                 const std::string& input) {
  return writeDepfile(depfile, target, inputFilesOf(input));
}

}  // namespace penumbra::cli
