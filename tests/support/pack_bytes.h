// A pack as editable bytes, addressed by the documented offsets (docs/PACK_FORMAT.md): header
// chunk count at 16, table offset at 24, table CRC at 40, header CRC at 60; 32-byte table entries
// (type 0, flags 4, offset 8, size 16, CRC 24, count 28). For the corrupt-pack tests: edit, then
// fixCrcs() so the reader's content checks, not its checksums, are what refuses the bytes.
#pragma once

#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace penumbra::test {

inline std::uint32_t zlibCrc(const void* p, std::size_t n) {
  return static_cast<std::uint32_t>(
      ::crc32(::crc32(0L, Z_NULL, 0), static_cast<const Bytef*>(p), static_cast<uInt>(n)));
}

inline std::uint32_t tag(const char (&s)[5]) {
  std::uint32_t v;
  std::memcpy(&v, s, 4);
  return v;
}

struct PackBytes {
  std::string s;
  std::uint32_t u32(std::size_t off) const {
    std::uint32_t v;
    std::memcpy(&v, s.data() + off, 4);
    return v;
  }
  std::uint64_t u64(std::size_t off) const {
    std::uint64_t v;
    std::memcpy(&v, s.data() + off, 8);
    return v;
  }
  float f32(std::size_t off) const {
    float v;
    std::memcpy(&v, s.data() + off, 4);
    return v;
  }
  double f64(std::size_t off) const {
    double v;
    std::memcpy(&v, s.data() + off, 8);
    return v;
  }
  void set32(std::size_t off, std::uint32_t v) { std::memcpy(&s[off], &v, 4); }
  void set64(std::size_t off, std::uint64_t v) { std::memcpy(&s[off], &v, 8); }
  void setF32(std::size_t off, float v) { std::memcpy(&s[off], &v, 4); }
  void setF64(std::size_t off, double v) { std::memcpy(&s[off], &v, 8); }
  std::uint32_t count() const { return u32(16); }
  std::size_t entry(std::uint32_t i) const { return std::size_t(u64(24)) + 32 * i; }
  std::size_t payload(std::uint32_t i) const { return std::size_t(u64(entry(i) + 8)); }
  std::uint64_t size(std::uint32_t i) const { return u64(entry(i) + 16); }
  // Object `object`'s 256-byte record in OBJS (chunk 2 of every pack the writer makes).
  std::size_t record(std::uint32_t object) const { return payload(2) + 256 * object; }
  // The first chunk of `type`, or 0xFFFFFFFF; every chunk of it, in table order; how many.
  std::uint32_t find(std::uint32_t type) const {
    for (std::uint32_t i = 0; i < count(); ++i)
      if (u32(entry(i)) == type) return i;
    return 0xFFFFFFFFu;
  }
  std::vector<std::uint32_t> findAll(std::uint32_t type) const {
    std::vector<std::uint32_t> out;
    for (std::uint32_t i = 0; i < count(); ++i)
      if (u32(entry(i)) == type) out.push_back(i);
    return out;
  }
  std::uint32_t chunksOf(std::uint32_t type) const {
    return static_cast<std::uint32_t>(findAll(type).size());
  }
  // Recomputes every checksum that can be computed: the chunks that lie inside the bytes, the
  // table if it does, the header if there is one (truncated packs keep what they have).
  void fixCrcs() {
    if (s.size() < 64) return;
    const std::uint64_t table = u64(24), n = count();
    if (table <= s.size() && n * 32 <= s.size() - table) {
      for (std::uint32_t i = 0; i < n; ++i) {
        const std::uint64_t off = u64(entry(i) + 8), sz = u64(entry(i) + 16);
        if (off <= s.size() && sz <= s.size() - off)
          set32(entry(i) + 24, zlibCrc(s.data() + off, sz));
      }
      set32(40, zlibCrc(s.data() + table, n * 32));
    }
    set32(60, zlibCrc(s.data(), 60));
  }
};

}  // namespace penumbra::test
