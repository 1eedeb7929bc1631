// 64-bit FNV-1a (Fowler, Noll & Vo; IETF draft-eastlake-fnv) over bytes and files.
#include <penumbra/bake/content_hash.h>

#include <penumbra/core/hash.h>

#include <cstdio>
#include <fstream>
#include <vector>

namespace penumbra::bake {

ContentHash& ContentHash::bytes(const void* data, std::size_t size) {
  h_ = core::fnv1a64(data, size, h_);
  return *this;
}

ContentHash& ContentHash::u64(std::uint64_t v) {
  unsigned char b[8];
  for (int i = 0; i < 8; ++i) b[i] = static_cast<unsigned char>(v >> (8 * i));
  return bytes(b, 8);
}

ContentHash& ContentHash::field(std::string_view s) {
  u64(s.size());
  return bytes(s.data(), s.size());
}

core::Expected<std::uint64_t> hashFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return core::Status::io(path + ": cannot open for hashing");
  ContentHash h;
  std::vector<char> buf(1 << 16);
  while (in) {
    in.read(buf.data(), std::streamsize(buf.size()));
    h.bytes(buf.data(), std::size_t(in.gcount()));
  }
  if (in.bad()) return core::Status::io(path + ": read error while hashing");
  return h.value();
}

std::string hashHex(std::uint64_t h) {
  char s[17];
  std::snprintf(s, sizeof s, "%016llx", static_cast<unsigned long long>(h));
  return s;
}

}  // namespace penumbra::bake
