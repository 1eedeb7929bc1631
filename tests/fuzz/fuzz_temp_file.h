// A per-process scratch file under /dev/shm (tmpfs, so no disk I/O per input) for fuzz targets
// whose code under test takes a path.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace penumbra::fuzz {

// Writes `data` to /dev/shm/penumbra-fuzz-<tag>-<pid><suffix> (the system temp dir when /dev/shm
// is missing) and returns the path; the same path is reused for every input of the process.
inline std::string writeScratch(const char* tag, const char* suffix, const std::uint8_t* data,
                                std::size_t size) {
  static const std::string dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
  const std::string path = dir + "/penumbra-fuzz-" + tag + "-" + std::to_string(getpid()) + suffix;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) __builtin_trap();  // the harness itself is broken: make it loud
  if (size > 0 && std::fwrite(data, 1, size, f) != size) __builtin_trap();
  std::fclose(f);
  return path;
}

}  // namespace penumbra::fuzz
