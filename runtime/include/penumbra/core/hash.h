// The one hash function of Penumbra: 64-bit FNV-1a (Fowler, Noll & Vo; offset basis
// 14695981039346656037, prime 1099511628211) over bytes. Stable on every machine and run: content
// hashes of incremental bakes (bake/plan content_hash.h) and lighting fingerprints use it.
#pragma once

#include <cstddef>
#include <cstdint>

namespace penumbra::core {

inline constexpr std::uint64_t kFnv1aOffset = 14695981039346656037ull;

// Continues the hash `h` over `size` bytes at `data` (start with kFnv1aOffset).
inline std::uint64_t fnv1a64(const void* data, std::size_t size, std::uint64_t h = kFnv1aOffset) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

// The same xor-and-multiply step over whole 64-bit words (the tail bytes one by one): for
// in-memory fingerprints of large arrays (runtime/lighting_spectrum.h), never for anything
// written, whose hashes stay fnv1a64's. Depends on the machine's byte order.
inline std::uint64_t fnv1a64Words(const void* data, std::size_t size,
                                  std::uint64_t h = kFnv1aOffset) {
  const auto* p = static_cast<const unsigned char*>(data);
  std::size_t i = 0;
  for (; i + 8 <= size; i += 8) {
    std::uint64_t w;
    __builtin_memcpy(&w, p + i, 8);
    h ^= w;
    h *= 1099511628211ull;
  }
  return fnv1a64(p + i, size - i, h);
}

}  // namespace penumbra::core
