// Content hashes for incremental scene bakes: core::fnv1a64 (penumbra/core/hash.h) over bytes. Same
// bytes, same hash, on every machine and run; file times never enter it.
#pragma once

#include <penumbra/core/hash.h>
#include <penumbra/core/status.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace penumbra::bake {

class ContentHash {
 public:
  ContentHash& bytes(const void* data, std::size_t size);
  // The length (8 bytes, little-endian) then the characters, so ("ab","c") ≠ ("a","bc").
  ContentHash& field(std::string_view s);
  ContentHash& u64(std::uint64_t v);  // 8 bytes, little-endian
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = core::kFnv1aOffset;
};

// FNV-1a of the file's bytes. Status::io naming the file when it cannot be read.
core::Expected<std::uint64_t> hashFile(const std::string& path);

// 16 lower-case hex digits.
std::string hashHex(std::uint64_t h);

}  // namespace penumbra::bake
