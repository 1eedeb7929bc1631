// Corrupt and adversarial .pnb packs: each targeted corruption must be rejected with its own
// message, and thousands of random mutations of a real pack (the Utah teapot) must never crash.
// The corruptions are made at the byte offsets of docs/PACK_FORMAT.md, with checksums re-fixed by
// zlib where the point is to reach a deeper check.
#include <penumbra/bake/pack_writer.h>
#include <penumbra/runtime/pack.h>

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

#include "pack_bytes.h"
#include "runtime/pack_layout.h"
#include "test_data.h"

namespace {

using penumbra::bake::PackBuilder;
using penumbra::bake::PackObject;
using penumbra::runtime::PackOptions;
using penumbra::runtime::PackView;
using penumbra::runtime::TransferStorage;
namespace pk = penumbra::runtime::pack;

using penumbra::test::zlibCrc;
using Bytes = penumbra::test::PackBytes;

// A pack as editable bytes plus the documented field offsets.

PackObject makeObject(const std::string& name, std::size_t nv, std::size_t nt, std::uint32_t order,
                      std::uint32_t channels, TransferStorage storage, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  PackObject o;
  o.name = name;
  for (std::size_t v = 0; v < nv; ++v) {
    o.positions.push_back({u(rng), u(rng), u(rng)});
    o.normals.push_back({0.f, 1.f, 0.f});
  }
  for (std::size_t t = 0; t < 3 * nt; ++t)
    o.indices.push_back(static_cast<std::uint32_t>(rng() % nv));
  o.transferOrder = order;
  o.transferChannels = channels;
  o.transferStorage = storage;
  o.transfer.resize(nv * order * order * channels);
  for (float& t : o.transfer) t = u(rng);
  return o;
}

// Objects "x" (chunks 3..6) and "y" (chunks 7..10; TRSF is chunk 10).
Bytes smallPack() {
  PackBuilder b;
  EXPECT_TRUE(b.addObject(makeObject("x", 40, 30, 3, 3, TransferStorage::kFloat32, 1)).isOk());
  EXPECT_TRUE(b.addObject(makeObject("y", 20, 10, 2, 1, TransferStorage::kFloat16, 2)).isOk());
  auto s = b.serialize();
  EXPECT_TRUE(s.hasValue());
  return {*s};
}

// Parses from a 64-byte aligned copy.
penumbra::core::Status parse(const std::string& s, const PackOptions& opts = {}) {
  std::vector<std::uint64_t> buf(s.size() / 8 + 9);
  auto* p = reinterpret_cast<unsigned char*>(buf.data());
  p += (64 - reinterpret_cast<std::uintptr_t>(p) % 64) % 64;
  if (s.size() > buf.size() * 8 - 64) return penumbra::core::Status::internal("test buffer");
  std::memcpy(p, s.data(), s.size());
  auto v = PackView::parse(p, s.size(), "t.pnb", opts);
  return v.status();
}

#define EXPECT_REJECTED(bytes, needle)                                                       \
  do {                                                                                       \
    const penumbra::core::Status st_ = parse(bytes);                                         \
    EXPECT_FALSE(st_.isOk()) << "accepted, expected: " << (needle);                          \
    EXPECT_EQ(st_.errorClass(), penumbra::core::ErrorClass::kInvalidInput) << st_.message(); \
    EXPECT_NE(st_.message().find(needle), std::string::npos) << st_.message();               \
    EXPECT_EQ(st_.message().rfind("pack t.pnb: ", 0), 0u) << st_.message();                  \
  } while (0)

TEST(PackCorrupt, IntactPackParses) {
  Bytes b = smallPack();
  EXPECT_TRUE(parse(b.s).isOk()) << parse(b.s).message();
  ASSERT_EQ(b.count(), 11u);
  EXPECT_EQ(b.u32(b.entry(10)), pk::fourcc("TRSF"));
  Bytes fixed = b;
  fixed.fixCrcs();
  EXPECT_EQ(fixed.s, b.s) << "fixCrcs must agree with the writer";
}

TEST(PackCorrupt, TruncatedAtSeveralPoints) {
  const Bytes b = smallPack();
  for (std::size_t n : {std::size_t{0}, std::size_t{7}, std::size_t{63}}) {
    EXPECT_REJECTED(b.s.substr(0, n), "shorter than the 64-byte header");
  }
  const std::size_t table = b.u64(24);
  for (std::size_t n : {std::size_t{64}, table + 40, static_cast<std::size_t>(b.payload(5)) + 3,
                        b.s.size() / 2, b.s.size() - 1}) {
    EXPECT_REJECTED(b.s.substr(0, n), "truncated");
  }
}

TEST(PackCorrupt, BadMagic) {
  Bytes b = smallPack();
  b.s[3] = 'X';
  EXPECT_REJECTED(b.s, "not a Penumbra pack: magic is \"PNMXRPAK\"");
  EXPECT_REJECTED(std::string(100, '\0'), "not a Penumbra pack");
}

TEST(PackCorrupt, WrongMajorVersionAndNewerMinor) {
  Bytes b = smallPack();
  b.set32(8, 2);
  b.fixCrcs();
  EXPECT_REJECTED(b.s, "format version 2.0 is not readable");
  Bytes m = smallPack();
  m.set32(12, 7);  // a newer minor is fine
  m.fixCrcs();
  EXPECT_TRUE(parse(m.s).isOk()) << parse(m.s).message();
}

TEST(PackCorrupt, HeaderChecksum) {
  Bytes b = smallPack();
  b.s[50] ^= 0x10;  // a reserved header byte: only the header CRC notices
  EXPECT_REJECTED(b.s, "header has checksum");
  Bytes c = smallPack();
  c.set64(32, c.u64(32));  // untouched: sanity
  c.s[60] ^= 1;
  EXPECT_REJECTED(c.s, "header has checksum");
}

TEST(PackCorrupt, FlippedPayloadByteNamesChunkAndObject) {
  Bytes b = smallPack();
  b.s[b.payload(10) + 5] ^= 0x01;
  EXPECT_REJECTED(b.s, "chunk 10 (TRSF of object 'y') has checksum 0x");
  EXPECT_REJECTED(b.s, " expected 0x");
  EXPECT_REJECTED(b.s, "; file corrupt");
  Bytes t = smallPack();
  t.s[t.entry(4) + 1] ^= 0x40;  // in the chunk table
  EXPECT_REJECTED(t.s, "chunk table has checksum");
  Bytes o = smallPack();
  o.s[o.record(1) + 9] ^= 0x01;  // object table
  EXPECT_REJECTED(o.s, "chunk 2 (OBJS) has checksum");
  // Without payload checksums the same flip in TRSF is accepted (a finite value changed)...
  Bytes q = smallPack();
  q.s[q.payload(10)] ^= 0x01;
  PackOptions noCrc;
  noCrc.verifyPayloadChecksums = false;
  EXPECT_TRUE(parse(q.s, noCrc).isOk());
  // ...but never a padding byte.
  Bytes p = smallPack();
  p.s[p.payload(3) + p.size(3)] = 1;
  EXPECT_REJECTED(p.s, "non-zero padding byte");
}

TEST(PackCorrupt, TrailingBytes) {
  Bytes b = smallPack();
  b.s += std::string(64, '\0');
  EXPECT_REJECTED(b.s, "trailing");
}

TEST(PackCorrupt, ChunkOutsideFileOrMisaligned) {
  Bytes b = smallPack();
  b.set64(b.entry(5) + 8, (b.s.size() / 64 + 10) * 64);
  b.fixCrcs();
  EXPECT_REJECTED(b.s, "chunk 5 (INDX) (offset " + std::to_string(b.payload(5)) +
                           ", 360 bytes) lies outside the " + std::to_string(b.s.size()) +
                           "-byte file");
}

TEST(PackCorrupt, OverlappingChunks) {
  Bytes b = smallPack();
  b.set64(b.entry(4) + 8, b.payload(3));  // VNRM of x onto VPOS of x
  b.fixCrcs();
  EXPECT_REJECTED(b.s, "overlap");
  Bytes t = smallPack();
  t.set64(t.entry(0) + 8, 64);  // META onto the header/table region
  t.fixCrcs();
  EXPECT_REJECTED(t.s, "overlap");
}

TEST(PackCorrupt, IndexOutOfRange) {
  Bytes b = smallPack();
  b.set32(b.payload(5) + 4 * 7, 40);  // object x has 40 vertices
  b.fixCrcs();
  EXPECT_REJECTED(b.s,
                  "object 'x': index 40 (triangle 2) is out of range, the object has 40 vertices");
}

TEST(PackCorrupt, AbsurdCounts) {
  // Counts that wrap a 32-bit product back to the true size: 4·(n + 2^30) ≡ 4n (mod 2^32).
  {
    Bytes b = smallPack();
    b.set32(b.entry(5) + 28, b.u32(b.entry(5) + 28) + (1u << 30));
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "indices (expected count × 4");
  }
  {
    Bytes b = smallPack();
    const std::uint32_t nv = b.u32(b.record(0) + 8);
    for (std::uint32_t c : {3u, 4u}) b.set32(b.entry(c) + 28, nv + (1u << 30));  // 12·2^30 ≡ 0
    b.set32(b.record(0) + 8, nv + (1u << 30));
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "vertices (expected count × 12)");
  }
  {
    Bytes b = smallPack();
    b.set32(b.record(0) + 8, 0xFFFFFFFFu);  // vertex count
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "object 'x' has 4294967295 vertices but its VPOS chunk holds 40");
  }
  {
    Bytes b = smallPack();
    b.set32(b.record(0) + 12, 0x55555556u);  // triangles: ×3 wraps to 2 in 32 bits
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "has 1431655766 triangles");
  }
  {
    Bytes b = smallPack();
    b.set32(b.record(0) + 16, 0xFFFFFFFFu);  // order: its square overflows anything
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "SH order 4294967295, outside 1..8");
  }
  {
    Bytes b = smallPack();
    b.set32(b.record(1) + 16, 4);  // order 4 where 2 was baked: sizes disagree
    b.fixCrcs();
    EXPECT_REJECTED(
        b.s, "object 'y' needs 640 transfer bytes (20 vertices × 4² coefficients × 1 channels)");
  }
  {
    Bytes b = smallPack();
    b.set32(b.record(0) + 20, 2);
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "2 transfer channels");
  }
  {
    Bytes b = smallPack();
    b.set64(b.entry(6) + 16, ~std::uint64_t{0} - 63);  // size near 2^64: offset + size wraps
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "lies outside");
  }
  {
    Bytes b = smallPack();
    b.set32(16, 0x10000000u);  // chunk count: table far past the end
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "chunk table (268435456 entries");
  }
  {
    Bytes b = smallPack();
    b.set32(b.entry(2) + 28, 3);  // 3 objects in a 2-record table
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "object table holds 512 bytes for 3 objects");
  }
}

TEST(PackCorrupt, ObjectTableReferences) {
  {
    Bytes b = smallPack();
    b.set32(b.record(1) + 0, 1000);  // name offset past STRS ("xy", 2 bytes)
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "object 1 has its name at bytes 1000+1, outside the 2-byte string chunk");
  }
  {
    Bytes b = smallPack();
    b.set32(b.record(1) + 0, 0);  // both named "x"
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "two objects are named 'x'");
  }
  {
    Bytes b = smallPack();
    b.set32(b.record(0) + 172, 99);  // positions chunk index
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "object 'x' refers to chunk 99 for its VPOS but the pack has 11 chunks");
  }
  {
    Bytes b = smallPack();
    b.set32(b.record(0) + 172, 5);  // INDX as positions
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "but that chunk is INDX");
  }
  {
    Bytes b = smallPack();
    b.set32(b.record(0) + 184, pk::kNoChunk);  // transfer removed but order kept
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "but no TRSF chunk");
  }
  {
    Bytes b = smallPack();
    b.set32(b.record(1) + 24, 0);  // says float32, chunk is float16
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "stores its transfer as float32 but its TRSF chunk is flagged otherwise");
  }
  {
    Bytes b = smallPack();
    b.set32(b.entry(3) + 4, 3);  // VPOS flagged uint32
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "chunk 3 (VPOS) has element type 3, expected 1 (float32)");
  }
  {
    Bytes b = smallPack();
    b.set32(b.entry(7), pk::fourcc("OBJS"));  // a second object table
    b.set32(b.entry(7) + 4, 0);
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "has 2 OBJS, 1 STRS and 1 META chunks");
  }
  {
    Bytes b = smallPack();
    const float nan = std::nanf("");
    std::memcpy(&b.s[b.payload(3) + 4 * 13], &nan, 4);  // vertex 4, y
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "object 'x': position of vertex 4 is not finite");
  }
  {
    Bytes b = smallPack();
    b.set32(b.payload(10) + 2, 0x7C00);  // float16 +inf in y's transfer (value 1)
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "object 'y': transfer value 1 (vertex 0) is not finite");
  }
  {
    Bytes b = smallPack();
    b.set64(b.record(0) + 32, 0x7FF0000000000000ull);  // +inf in the transform
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "non-finite world transform");
  }
  {
    Bytes b = smallPack();
    b.set64(b.entry(5) + 8, b.payload(5) + 4);
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "not a multiple of 64");
  }
}

TEST(PackCorrupt, SharedChunksAreAcceptedWhenCountsAgree) {
  PackBuilder builder;
  ASSERT_TRUE(
      builder.addObject(makeObject("a", 30, 12, 2, 3, TransferStorage::kFloat32, 1)).isOk());
  ASSERT_TRUE(
      builder.addObject(makeObject("b", 30, 12, 2, 3, TransferStorage::kFloat32, 2)).isOk());
  Bytes b{*builder.serialize()};
  for (int k = 0; k < 4; ++k) b.set32(b.record(1) + 172 + 4 * k, 3 + k);  // b reuses a's chunks
  b.fixCrcs();
  std::vector<std::uint64_t> buf(b.s.size() / 8 + 9);
  auto* p = reinterpret_cast<unsigned char*>(buf.data());
  p += (64 - reinterpret_cast<std::uintptr_t>(p) % 64) % 64;
  std::memcpy(p, b.s.data(), b.s.size());
  auto v = PackView::parse(p, b.s.size());
  ASSERT_TRUE(v.hasValue()) << v.status().message();
  EXPECT_EQ(v->positions(0).data(), v->positions(1).data());
  EXPECT_EQ(v->transferFloat32(0).data(), v->transferFloat32(1).data());
  // A shared chunk still has to fit the second record's counts.
  b.set32(b.record(1) + 8, 29);
  b.fixCrcs();
  EXPECT_REJECTED(b.s, "object 'b' has 29 vertices but its VPOS chunk holds 30");
}

// The Utah teapot as a pack: 3,644 vertices, 6,320 triangles, order-3 RGB transfer.
void teapotPack(std::string& out) {
  PENUMBRA_REQUIRE_DATA(path, "meshes/teapot.obj");
  std::ifstream f(path);
  PackObject o;
  o.name = "teapot";
  std::string line;
  while (std::getline(f, line)) {
    std::istringstream ss(line);
    std::string tag;
    ss >> tag;
    if (tag == "v") {
      glm::vec3 p;
      ss >> p.x >> p.y >> p.z;
      o.positions.push_back(p);
    } else if (tag == "f") {
      std::vector<std::uint32_t> face;
      std::string tok;
      while (ss >> tok) face.push_back(static_cast<std::uint32_t>(std::stoul(tok)) - 1);
      for (std::size_t k = 1; k + 1 < face.size(); ++k) {
        o.indices.insert(o.indices.end(), {face[0], face[k], face[k + 1]});
      }
    }
  }
  o.normals.assign(o.positions.size(), glm::vec3(0.f, 0.f, 1.f));
  o.transferOrder = 3;
  o.transferChannels = 3;
  for (std::size_t v = 0; v < o.positions.size(); ++v) {
    for (int k = 0; k < 27; ++k) o.transfer.push_back(0.1f * o.positions[v][k % 3] / (1 + k));
  }
  PackObject small = o;
  small.name = "teapot-half";
  small.transferStorage = TransferStorage::kFloat16;
  PackBuilder b;
  EXPECT_TRUE(b.addObject(std::move(o)).isOk());
  EXPECT_TRUE(b.addObject(std::move(small)).isOk());
  auto s = b.serialize();
  ASSERT_TRUE(s.hasValue());
  out = *s;
}

// Reads everything an accepted view hands out, so ASan sees any out-of-bounds span.
double touchAll(const PackView& v) {
  double sum = 0;
  for (std::size_t i = 0; i < v.objectCount(); ++i) {
    for (float x : v.positions(i)) sum += x;
    for (float x : v.normals(i)) sum += x;
    for (std::uint32_t k : v.indices(i)) sum += v.positions(i)[3 * k];
    std::vector<float> t(v.object(i).transferValueCount());
    v.copyTransferFloat32(i, t.data(), t.size());
    for (float x : t) sum += x;
    sum += v.object(i).name.size();
  }
  return sum + v.metadataJson().size();
}

// Parses `size` bytes of the (mutated) buffer in place; an accepted view is read end to end.
bool sweepParse(const unsigned char* p, std::size_t size, const PackOptions& opts) {
  auto v = PackView::parse(p, size, "sweep", opts);
  if (v.hasValue()) {
    EXPECT_TRUE(std::isfinite(touchAll(*v)));
    return true;
  }
  EXPECT_FALSE(v.status().message().empty());
  return false;
}

TEST(PackCorrupt, RandomMutationSweepNeverCrashes) {
  std::string real;
  ASSERT_NO_FATAL_FAILURE(teapotPack(real));
  ASSERT_GT(real.size(), 500000u);
  ASSERT_TRUE(parse(real).isOk()) << parse(real).message();
  // One 64-byte aligned working copy, mutated and restored in place (no per-case copies).
  std::vector<std::uint64_t> storage(real.size() / 8 + 9);
  auto* buf = reinterpret_cast<unsigned char*>(storage.data());
  buf += (64 - reinterpret_cast<std::uintptr_t>(buf) % 64) % 64;
  std::memcpy(buf, real.data(), real.size());
  const std::size_t n = real.size();
  const Bytes ref{real};
  const std::size_t objs = ref.payload(2);
  const std::size_t prefix = objs + ref.size(2);  // header, table, META, STRS, OBJS
  const std::size_t headerAndTable = ref.payload(0);

  std::mt19937_64 rng(20261212);
  PackOptions noCrc;
  noCrc.verifyPayloadChecksums = false;
  int raw = 0, rawAccepted = 0, structural = 0, structuralAccepted = 0, blind = 0,
      blindAccepted = 0;
  for (int it = 0; it < 1500; ++it) {
    // 1. Raw flips of 1..4 bytes anywhere: every byte is under a checksum or the zero-padding
    //    rule, so each must be rejected.
    const int flips = 1 + static_cast<int>(rng() % 4);
    std::vector<std::pair<std::size_t, unsigned char>> saved;
    for (int k = 0; k < flips; ++k) {
      const std::size_t at = rng() % n;
      saved.emplace_back(at, buf[at]);
      buf[at] ^= static_cast<unsigned char>(1 + rng() % 255);
    }
    if (std::memcmp(buf, real.data(), n) != 0) {
      ++raw;
      const bool ok = sweepParse(buf, n, {});
      rawAccepted += ok;
      EXPECT_FALSE(ok) << "a flipped byte went unnoticed, iteration " << it;
    }
    for (auto r = saved.rbegin(); r != saved.rend(); ++r) buf[r->first] = r->second;

    // 2. Structural fields (header, table, object records) rewritten with the checksums fixed,
    //    so that the reader's own bounds and count checks are what stand between bytes and memory.
    Bytes s{real.substr(0, prefix)};
    for (int k = 0; k < flips; ++k) {
      std::size_t at = rng() % 2 == 0 ? rng() % headerAndTable : objs + rng() % 512;
      const std::uint64_t r = rng();
      switch (rng() % 4) {
        case 0:
          s.s[at] ^= static_cast<char>(1 + r % 255);
          break;
        case 1:
          s.set32(at & ~std::size_t{3}, static_cast<std::uint32_t>(r));
          break;
        case 2:
          s.set64(at & ~std::size_t{7}, r >> (r % 64));
          break;
        default:
          s.set32(at & ~std::size_t{3}, 0xFFFFFFFFu - static_cast<std::uint32_t>(r % 4));
          break;
      }
    }
    // Re-fix the OBJS checksum (where the table now puts it, if inside), the table's and the
    // header's.
    std::memcpy(buf, s.s.data(), prefix);
    {
      Bytes full{std::string(reinterpret_cast<const char*>(buf), prefix)};
      const std::uint64_t table = full.u64(24), count = full.count();
      if (table <= prefix && count * 32 <= prefix - table) {
        for (std::uint32_t i = 0; i < count; ++i) {
          const std::uint64_t off = full.payload(i), size = full.size(i);
          if (full.u32(full.entry(i)) == pk::fourcc("OBJS") && off <= n && size <= n - off) {
            full.set32(full.entry(i) + 24, zlibCrc(buf + off, size));
          }
        }
        full.set32(40, zlibCrc(full.s.data() + table, count * 32));
      }
      full.set32(60, zlibCrc(full.s.data(), 60));
      std::memcpy(buf, full.s.data(), 64);
      if (table <= prefix && count * 32 <= prefix - table) {
        std::memcpy(buf + table, full.s.data() + table, count * 32);
      }
    }
    ++structural;
    structuralAccepted += sweepParse(buf, n, {});
    std::memcpy(buf, real.data(), prefix);

    // 3. Truncations, and payload flips with payload checksums off.
    ++blind;
    if (rng() % 3 == 0) {
      blindAccepted += sweepParse(buf, rng() % n, noCrc);
    } else {
      saved.clear();
      for (int k = 0; k < 8; ++k) {
        const std::size_t at = rng() % n;
        saved.emplace_back(at, buf[at]);
        buf[at] ^= static_cast<unsigned char>(1 + rng() % 255);
      }
      blindAccepted += sweepParse(buf, n, noCrc);
      for (auto r = saved.rbegin(); r != saved.rend(); ++r) buf[r->first] = r->second;
    }
    ASSERT_EQ(std::memcmp(buf, real.data(), n), 0) << "sweep failed to restore, iteration " << it;
  }
  std::printf(
      "sweep over a %zu-byte pack: %d raw flips (%d accepted), %d structural (%d accepted), "
      "%d unchecked/truncated (%d accepted)\n",
      n, raw, rawAccepted, structural, structuralAccepted, blind, blindAccepted);
  EXPECT_EQ(rawAccepted, 0);
  EXPECT_GT(raw, 1400);
  EXPECT_LT(structuralAccepted, structural);
}

}  // namespace
