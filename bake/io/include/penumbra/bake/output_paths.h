// What a program will write, checked before any work starts, so a bake never runs for minutes to
// fail on its output, and an output never silently replaces an input or another output.
#pragma once

#include <penumbra/core/status.h>

#include <string>
#include <vector>

namespace penumbra::bake {

struct NamedPath {
  std::string option;  // how the user gave it, for messages: "-o", "--report", "--exr"
  std::string path;    // "" (not given) and "-" (standard output) are never files
};

// Status::usage when an output names an input (writing it would replace what is being read) or
// the same file as another output (one would silently win), or when two outputs are "-";
// Status::io when an output cannot be written: it is a directory, or its parent is missing, not
// a directory or not writable. Paths are compared resolved (symbolic links, "..") and, where both
// exist, by device and inode. Empty entries are skipped.
core::Status checkOutputPaths(const std::vector<std::string>& inputs,
                              const std::vector<NamedPath>& outputs);

}  // namespace penumbra::bake
