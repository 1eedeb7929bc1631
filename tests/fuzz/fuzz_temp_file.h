// A per-process scratch file under /dev/shm (tmpfs, so no disk I/O per input) for fuzz targets
// whose code under test takes a path.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace penumbra::fuzz {

// The scratch files of this process, removed when it exits (libFuzzer ends with exit()), so a
// fuzz run leaves /dev/shm and /tmp as it found them.
struct ScratchFiles {
  std::vector<std::string> paths;
  ~ScratchFiles() {
    for (const std::string& p : paths) std::remove(p.c_str());
  }
};

// Writes `data` to /dev/shm/penumbra-fuzz-<tag>-<pid><suffix> (the system temp dir when /dev/shm
// is missing) and returns the path; the same path is reused for every input of the process.
inline std::string writeScratch(const char* tag, const char* suffix, const std::uint8_t* data,
                                std::size_t size) {
  static const std::string dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
  static ScratchFiles made;
  const std::string path = dir + "/penumbra-fuzz-" + tag + "-" + std::to_string(getpid()) + suffix;
  if (std::find(made.paths.begin(), made.paths.end(), path) == made.paths.end())
    made.paths.push_back(path);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) __builtin_trap();  // the harness itself is broken: make it loud
  if (size > 0 && std::fwrite(data, 1, size, f) != size) __builtin_trap();
  std::fclose(f);
  return path;
}

}  // namespace penumbra::fuzz
