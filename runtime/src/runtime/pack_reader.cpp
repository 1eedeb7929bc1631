// Validating reader of the .pnb pack format (docs/PACK_FORMAT.md). Every offset, size and count is
// checked against the buffer before it is used, in 64-bit arithmetic that cannot overflow, so that
// adversarial bytes (tests/fuzz/pack_reader_fuzz.cpp) yield an error, never an out-of-bounds read.
#include <penumbra/runtime/pack.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

namespace penumbra::runtime {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "the pack reader assumes a little-endian host");
static_assert(sizeof(float) == 4 && sizeof(double) == 8, "IEEE float and double expected");

namespace {

std::string hex32(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08x", v);
  return buf;
}

// A fourcc as text, non-printable bytes escaped.
std::string typeName(std::uint32_t type) {
  std::string s;
  for (int i = 0; i < 4; ++i) {
    const unsigned char c = static_cast<unsigned char>(type >> (8 * i));
    if (c >= 0x20 && c < 0x7F) {
      s += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      s += buf;
    }
  }
  return s;
}

std::string quoteBytes(const unsigned char* p, std::size_t n) {
  std::string s = "\"";
  for (std::size_t i = 0; i < n; ++i) {
    if (p[i] >= 0x20 && p[i] < 0x7F && p[i] != '"') {
      s += static_cast<char>(p[i]);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", p[i]);
      s += buf;
    }
  }
  return s + "\"";
}

struct ChunkEntry {
  std::uint32_t type = 0;
  std::uint32_t flags = 0;
  std::uint64_t offset = 0;
  std::uint64_t size = 0;
  std::uint32_t crc = 0;
  std::uint32_t count = 0;
  std::string owner;  // "object 'name'" once an object references it, for messages
  bool crcChecked = false;
  // Contents are scanned once per chunk even when many records share it (no quadratic blow-up).
  bool contentChecked = false;
  std::uint32_t maxIndex = 0;  // INDX: the largest index, once scanned
};

pack::ElementType elementType(const ChunkEntry& c) {
  return static_cast<pack::ElementType>(c.flags & pack::kElementTypeMask);
}

}  // namespace

// Does the parsing; a friend of PackView so it can fill the private object list.
class PackParser {
 public:
  PackParser(const unsigned char* data, std::size_t size, std::string_view label,
             const PackOptions& options)
      : d_(data), n_(size), label_(label), options_(options) {}

  core::Expected<PackView> run();

 private:
  core::Status fail(const std::string& what) const {
    return core::Status::invalid("pack " + label_ + ": " + what);
  }
  std::uint32_t u32(std::uint64_t off) const {
    std::uint32_t v;
    std::memcpy(&v, d_ + off, 4);
    return v;
  }
  std::uint64_t u64(std::uint64_t off) const {
    std::uint64_t v;
    std::memcpy(&v, d_ + off, 8);
    return v;
  }
  std::string chunkLabel(std::size_t i) const {
    const ChunkEntry& c = chunks_[i];
    std::string s = "chunk " + std::to_string(i) + " (" + typeName(c.type);
    if (!c.owner.empty()) s += " of " + c.owner;
    return s + ")";
  }

  core::Status parseHeader();
  core::Status parseChunkTable();
  core::Status checkOverlaps();
  core::Status verifyCrc(std::size_t i);
  core::Status parseObjects(PackView& view);
  core::Status bindChunk(std::uint32_t index, std::uint32_t expectedType, const std::string& owner,
                         std::size_t& chunkOut);
  core::Status checkContents(const PackView& view);
  core::Status parseWavelet(std::size_t object, std::uint32_t headerChunk, const std::string& owner,
                            PackView::Object& o);
  core::Status checkWaveletContents(std::size_t object, const PackView::Object& o,
                                    const std::string& owner);

  const unsigned char* d_;
  std::size_t n_;
  std::string label_;
  PackOptions options_;

  std::uint32_t versionMajor_ = 0, versionMinor_ = 0;
  std::uint32_t chunkCount_ = 0;
  std::uint64_t tableOffset_ = 0;
  std::vector<ChunkEntry> chunks_;
  std::vector<std::array<std::size_t, 4>> chunkOf_;         // per object: VPOS VNRM INDX TRSF chunk
  std::vector<std::array<std::size_t, 9>> waveletChunkOf_;  // per object: WVLT + the 8 arrays
  std::size_t objsChunk_ = 0, strsChunk_ = 0, metaChunk_ = SIZE_MAX;
};

core::Status PackParser::parseHeader() {
  if (n_ < pack::kHeaderSize) {
    return fail("file is " + std::to_string(n_) + " bytes, shorter than the 64-byte header; " +
                "truncated or not a pack");
  }
  if (std::memcmp(d_, pack::kMagic, 8) != 0) {
    return fail("not a Penumbra pack: magic is " + quoteBytes(d_, 8) + ", expected \"PNMBRPAK\"");
  }
  versionMajor_ = u32(8);
  versionMinor_ = u32(12);
  if (versionMajor_ != pack::kVersionMajor) {
    return fail("format version " + std::to_string(versionMajor_) + "." +
                std::to_string(versionMinor_) + " is not readable by this runtime (reads " +
                std::to_string(pack::kVersionMajor) +
                ".x); rebake it with a matching penumbra-bake");
  }
  const std::uint32_t headerCrc = pack::crc32(d_, 60);
  if (headerCrc != u32(60)) {
    return fail("header has checksum " + hex32(headerCrc) + " expected " + hex32(u32(60)) +
                "; file corrupt");
  }
  const std::uint64_t fileSize = u64(32);
  if (fileSize > n_) {
    return fail("truncated: the header says " + std::to_string(fileSize) + " bytes, only " +
                std::to_string(n_) + " present");
  }
  if (fileSize < n_) {
    return fail("has " + std::to_string(n_) + " bytes but the header says " +
                std::to_string(fileSize) + "; trailing garbage or a bad copy");
  }
  chunkCount_ = u32(16);
  tableOffset_ = u64(24);
  return core::Status::ok();
}

core::Status PackParser::parseChunkTable() {
  const std::uint64_t tableSize = std::uint64_t{chunkCount_} * pack::kChunkEntrySize;
  if (tableOffset_ < pack::kHeaderSize || tableOffset_ % pack::kAlignment != 0 ||
      tableOffset_ > n_ || tableSize > n_ - tableOffset_) {
    return fail("chunk table (" + std::to_string(chunkCount_) + " entries at offset " +
                std::to_string(tableOffset_) + ") lies outside the " + std::to_string(n_) +
                "-byte file or is not 64-byte aligned; file corrupt");
  }
  const std::uint32_t tableCrc =
      pack::crc32(d_ + tableOffset_, static_cast<std::size_t>(tableSize));
  if (tableCrc != u32(40)) {
    return fail("chunk table has checksum " + hex32(tableCrc) + " expected " + hex32(u32(40)) +
                "; file corrupt");
  }
  chunks_.resize(chunkCount_);
  std::size_t objsCount = 0, strsCount = 0, metaCount = 0;
  for (std::size_t i = 0; i < chunkCount_; ++i) {
    const std::uint64_t e = tableOffset_ + i * pack::kChunkEntrySize;
    ChunkEntry& c = chunks_[i];
    c.type = u32(e);
    c.flags = u32(e + 4);
    c.offset = u64(e + 8);
    c.size = u64(e + 16);
    c.crc = u32(e + 24);
    c.count = u32(e + 28);
    if (c.offset % pack::kAlignment != 0) {
      return fail(chunkLabel(i) + " starts at offset " + std::to_string(c.offset) +
                  ", not a multiple of 64; file corrupt");
    }
    if (c.offset < pack::kHeaderSize || c.offset > n_ || c.size > n_ - c.offset) {
      return fail(chunkLabel(i) + " (offset " + std::to_string(c.offset) + ", " +
                  std::to_string(c.size) + " bytes) lies outside the " + std::to_string(n_) +
                  "-byte file; truncated or corrupt");
    }
    const pack::ElementType et = elementType(c);
    auto sizeMismatch = [&](int bytesPerElement) {
      return fail(chunkLabel(i) + " holds " + std::to_string(c.size) + " bytes for " +
                  std::to_string(c.count) + " elements of " + std::to_string(bytesPerElement) +
                  " bytes; file corrupt");
    };
    auto wrongType = [&](const char* expected) {
      return fail(chunkLabel(i) + " has element type " + std::to_string(c.flags & 0xFFu) +
                  ", expected " + expected + "; file corrupt");
    };
    switch (c.type) {
      case pack::kChunkMeta:
      case pack::kChunkStrings:
      case pack::kChunkObjects:
        if (et != pack::ElementType::kBytes) return wrongType("0 (bytes)");
        break;
      case pack::kChunkPositions:
      case pack::kChunkNormals:
        if (et != pack::ElementType::kFloat32) return wrongType("1 (float32)");
        if (c.size != std::uint64_t{c.count} * 12) {
          return fail(chunkLabel(i) + " holds " + std::to_string(c.size) + " bytes for " +
                      std::to_string(c.count) + " vertices (expected count × 12); file corrupt");
        }
        break;
      case pack::kChunkIndices:
        if (et != pack::ElementType::kUint32) return wrongType("3 (uint32)");
        if (c.size != std::uint64_t{c.count} * 4 || c.count % 3 != 0) {
          return fail(chunkLabel(i) + " holds " + std::to_string(c.size) + " bytes for " +
                      std::to_string(c.count) +
                      " indices (expected count × 4, count a multiple of 3); file corrupt");
        }
        break;
      case pack::kChunkTransfer:
        if (et != pack::ElementType::kFloat32 && et != pack::ElementType::kFloat16) {
          return wrongType("1 (float32) or 2 (float16)");
        }
        break;
      case pack::kChunkWavelet:
        if (et != pack::ElementType::kBytes) return wrongType("0 (bytes)");
        if (c.size != pack::kWaveletHeaderSize || c.count != 1) {
          return fail(chunkLabel(i) + " holds " + std::to_string(c.size) + " bytes, count " +
                      std::to_string(c.count) + " (expected one 128-byte header); file corrupt");
        }
        break;
      case pack::kChunkWaveletRuns:
      case pack::kChunkWaveletNnz:
        if (et != pack::ElementType::kUint64) return wrongType("4 (uint64)");
        if (c.size != std::uint64_t{c.count} * 8) return sizeMismatch(8);
        break;
      case pack::kChunkWaveletBlocks:
        if (et != pack::ElementType::kUint32) return wrongType("3 (uint32)");
        if (c.size != std::uint64_t{c.count} * 4) return sizeMismatch(4);
        break;
      case pack::kChunkWaveletScales:
      case pack::kChunkWaveletNorms:
      case pack::kChunkWaveletAlbedo:
        if (et != pack::ElementType::kFloat32) return wrongType("1 (float32)");
        if (c.size != std::uint64_t{c.count} * 4) return sizeMismatch(4);
        break;
      case pack::kChunkWaveletIndices:
        if (et != pack::ElementType::kBytes) return wrongType("0 (bytes)");
        if (c.size != c.count) return sizeMismatch(1);
        break;
      case pack::kChunkWaveletValues:
        if (et == pack::ElementType::kInt8) {
          if (c.size != c.count) return sizeMismatch(1);
        } else if (et == pack::ElementType::kFloat32) {
          if (c.size != std::uint64_t{c.count} * 4) return sizeMismatch(4);
        } else {
          return wrongType("5 (int8) or 1 (float32)");
        }
        break;
      default:
        break;  // unknown chunk types (a newer minor version) are bounds- and CRC-checked only
    }
    if ((c.type == pack::kChunkMeta || c.type == pack::kChunkStrings) && c.count != c.size) {
      return fail(chunkLabel(i) + " says " + std::to_string(c.count) + " bytes but holds " +
                  std::to_string(c.size) + "; file corrupt");
    }
    if (c.type == pack::kChunkObjects) {
      ++objsCount;
      objsChunk_ = i;
    } else if (c.type == pack::kChunkStrings) {
      ++strsCount;
      strsChunk_ = i;
    } else if (c.type == pack::kChunkMeta) {
      ++metaCount;
      metaChunk_ = i;
    }
  }
  if (objsCount != 1 || strsCount != 1 || metaCount > 1) {
    return fail("has " + std::to_string(objsCount) + " OBJS, " + std::to_string(strsCount) +
                " STRS and " + std::to_string(metaCount) +
                " META chunks; expected exactly one OBJS and STRS and at most one META");
  }
  return core::Status::ok();
}

core::Status PackParser::checkOverlaps() {
  struct Range {
    std::uint64_t begin, end;
    std::size_t chunk;  // SIZE_MAX: header, SIZE_MAX - 1: chunk table
  };
  std::vector<Range> ranges;
  ranges.reserve(chunks_.size() + 2);
  ranges.push_back({0, pack::kHeaderSize, SIZE_MAX});
  const std::uint64_t tableSize = std::uint64_t{chunkCount_} * pack::kChunkEntrySize;
  if (tableSize > 0) ranges.push_back({tableOffset_, tableOffset_ + tableSize, SIZE_MAX - 1});
  for (std::size_t i = 0; i < chunks_.size(); ++i) {
    if (chunks_[i].size > 0) {
      ranges.push_back({chunks_[i].offset, chunks_[i].offset + chunks_[i].size, i});
    }
  }
  std::sort(ranges.begin(), ranges.end(), [](const Range& a, const Range& b) {
    return a.begin != b.begin ? a.begin < b.begin : a.chunk < b.chunk;
  });
  auto name = [&](std::size_t c) {
    if (c == SIZE_MAX) return std::string("the header");
    if (c == SIZE_MAX - 1) return std::string("the chunk table");
    return chunkLabel(c);
  };
  for (std::size_t k = 1; k < ranges.size(); ++k) {
    if (ranges[k].begin < ranges[k - 1].end) {
      return fail(name(ranges[k - 1].chunk) + " and " + name(ranges[k].chunk) +
                  " overlap; file corrupt");
    }
  }
  // Padding must be zero: then every byte of the file is covered by a checksum or by this check.
  std::uint64_t cursor = 0;
  for (std::size_t k = 0; k <= ranges.size(); ++k) {
    const std::uint64_t gapEnd = k < ranges.size() ? ranges[k].begin : n_;
    for (std::uint64_t b = cursor; b < gapEnd; ++b) {
      if (d_[b] != 0) {
        return fail("non-zero padding byte at offset " + std::to_string(b) + "; file corrupt");
      }
    }
    if (k < ranges.size()) cursor = std::max(cursor, ranges[k].end);
  }
  return core::Status::ok();
}

core::Status PackParser::verifyCrc(std::size_t i) {
  ChunkEntry& c = chunks_[i];
  if (c.crcChecked || !options_.verifyPayloadChecksums) return core::Status::ok();
  const std::uint32_t crc = pack::crc32(d_ + c.offset, static_cast<std::size_t>(c.size));
  if (crc != c.crc) {
    return fail(chunkLabel(i) + " has checksum " + hex32(crc) + " expected " + hex32(c.crc) +
                "; file corrupt");
  }
  c.crcChecked = true;
  return core::Status::ok();
}

core::Status PackParser::bindChunk(std::uint32_t index, std::uint32_t expectedType,
                                   const std::string& owner, std::size_t& chunkOut) {
  if (index >= chunks_.size()) {
    return fail(owner + " refers to chunk " + std::to_string(index) + " for its " +
                typeName(expectedType) + " but the pack has " + std::to_string(chunks_.size()) +
                " chunks; file corrupt");
  }
  ChunkEntry& c = chunks_[index];
  if (c.type != expectedType) {
    return fail(owner + " refers to chunk " + std::to_string(index) + " for its " +
                typeName(expectedType) + " but that chunk is " + typeName(c.type) +
                "; file corrupt");
  }
  if (c.owner.empty()) c.owner = owner;
  chunkOut = index;
  return core::Status::ok();
}

core::Status PackParser::parseObjects(PackView& view) {
  const ChunkEntry& objs = chunks_[objsChunk_];
  const ChunkEntry& strs = chunks_[strsChunk_];
  const std::uint64_t count = objs.count;
  if (count == 0 ? objs.size != 0
                 : (objs.size % count != 0 || objs.size / count < pack::kObjectRecordSize ||
                    (objs.size / count) % 8 != 0)) {
    return fail("object table holds " + std::to_string(objs.size) + " bytes for " +
                std::to_string(count) +
                " objects (expected a multiple of 8 bytes per object, at least 256); file corrupt");
  }
  const std::uint64_t stride = count == 0 ? pack::kObjectRecordSize : objs.size / count;
  view.objects_.resize(static_cast<std::size_t>(count));
  chunkOf_.assign(static_cast<std::size_t>(count), {0, 0, 0, 0});
  waveletChunkOf_.assign(static_cast<std::size_t>(count), {});
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint64_t r = objs.offset + i * stride;
    PackView::Object& o = view.objects_[i];
    PackObjectInfo& info = o.info;
    const std::uint32_t nameOffset = u32(r), nameLength = u32(r + 4);
    if (nameLength == 0 || std::uint64_t{nameOffset} + nameLength > strs.size) {
      return fail("object " + std::to_string(i) + " has its name at bytes " +
                  std::to_string(nameOffset) + "+" + std::to_string(nameLength) + ", outside the " +
                  std::to_string(strs.size) + "-byte string chunk (or empty)" + "; file corrupt");
    }
    info.name =
        std::string_view(reinterpret_cast<const char*>(d_ + strs.offset + nameOffset), nameLength);
    if (info.name.find('\0') != std::string_view::npos) {
      return fail("object " + std::to_string(i) + " has a NUL byte in its name; file corrupt");
    }
    const std::string owner = "object '" + std::string(info.name) + "'";
    info.vertexCount = u32(r + 8);
    info.triangleCount = u32(r + 12);
    info.order = u32(r + 16);
    info.channels = u32(r + 20);
    const std::uint32_t storage = u32(r + 24);
    const std::uint32_t flags = u32(r + 28);
    info.albedoInTransfer = (flags & pack::kObjectAlbedoInTransfer) != 0;
    std::memcpy(info.worldFromObject, d_ + r + 32, sizeof info.worldFromObject);
    std::memcpy(info.albedo, d_ + r + 160, sizeof info.albedo);
    for (double m : info.worldFromObject) {
      if (!std::isfinite(m)) return fail(owner + " has a non-finite world transform; file corrupt");
    }
    for (float a : info.albedo) {
      if (!std::isfinite(a)) return fail(owner + " has a non-finite albedo; file corrupt");
    }
    const std::uint32_t chunkPos = u32(r + 172), chunkNrm = u32(r + 176), chunkIdx = u32(r + 180),
                        chunkTrs = u32(r + 184);

    std::size_t ci = 0;
    if (core::Status s = bindChunk(chunkPos, pack::kChunkPositions, owner, ci); !s) return s;
    if (chunks_[ci].count != info.vertexCount) {
      return fail(owner + " has " + std::to_string(info.vertexCount) + " vertices but its VPOS " +
                  "chunk holds " + std::to_string(chunks_[ci].count) + "; file corrupt");
    }
    o.positions = reinterpret_cast<const float*>(d_ + chunks_[ci].offset);
    chunkOf_[i][0] = ci;
    if (core::Status s = bindChunk(chunkNrm, pack::kChunkNormals, owner, ci); !s) return s;
    if (chunks_[ci].count != info.vertexCount) {
      return fail(owner + " has " + std::to_string(info.vertexCount) + " vertices but its VNRM " +
                  "chunk holds " + std::to_string(chunks_[ci].count) + "; file corrupt");
    }
    o.normals = reinterpret_cast<const float*>(d_ + chunks_[ci].offset);
    chunkOf_[i][1] = ci;
    if (core::Status s = bindChunk(chunkIdx, pack::kChunkIndices, owner, ci); !s) return s;
    if (chunks_[ci].count != std::uint64_t{info.triangleCount} * 3) {
      return fail(owner + " has " + std::to_string(info.triangleCount) +
                  " triangles but its INDX chunk holds " + std::to_string(chunks_[ci].count) +
                  " indices; file corrupt");
    }
    o.indices = reinterpret_cast<const std::uint32_t*>(d_ + chunks_[ci].offset);
    chunkOf_[i][2] = ci;

    if ((flags & pack::kObjectWavelet) != 0) {
      if (core::Status s = parseWavelet(i, u32(r + 188), owner, o); !s) return s;
    }

    if (chunkTrs == pack::kNoChunk) {
      if (info.order != 0 || info.channels != 0) {
        return fail(owner + " has SH order " + std::to_string(info.order) + " and " +
                    std::to_string(info.channels) + " channels but no TRSF chunk; file corrupt");
      }
      info.storage = TransferStorage::kFloat32;
      continue;
    }
    if (info.order < 1 || info.order > pack::kMaxOrder) {
      return fail(owner + " has SH order " + std::to_string(info.order) +
                  ", outside 1..8; file corrupt");
    }
    if (info.channels != 1 && info.channels != 3) {
      return fail(owner + " has " + std::to_string(info.channels) +
                  " transfer channels, expected 1 or 3; file corrupt");
    }
    if (storage > 1) {
      return fail(owner + " has transfer storage " + std::to_string(storage) +
                  ", expected 0 (float32) or 1 (float16); file corrupt");
    }
    info.storage = static_cast<TransferStorage>(storage);
    if (core::Status s = bindChunk(chunkTrs, pack::kChunkTransfer, owner, ci); !s) return s;
    const ChunkEntry& t = chunks_[ci];
    const pack::ElementType want = info.storage == TransferStorage::kFloat16
                                       ? pack::ElementType::kFloat16
                                       : pack::ElementType::kFloat32;
    if (elementType(t) != want) {
      return fail(owner + " stores its transfer as " +
                  (want == pack::ElementType::kFloat16 ? "float16" : "float32") +
                  " but its TRSF chunk is flagged otherwise; file corrupt");
    }
    // vertexCount < 2^32, row size <= 192, bytes <= 4: the product stays below 2^42.
    const std::uint64_t bytes = std::uint64_t{info.vertexCount} * info.transferRowSize() *
                                (want == pack::ElementType::kFloat16 ? 2 : 4);
    if (t.count != info.vertexCount || t.size != bytes) {
      return fail(owner + " needs " + std::to_string(bytes) + " transfer bytes (" +
                  std::to_string(info.vertexCount) + " vertices × " + std::to_string(info.order) +
                  "² coefficients × " + std::to_string(info.channels) +
                  " channels) but its TRSF chunk holds " + std::to_string(t.size) + " bytes for " +
                  std::to_string(t.count) + " vertices; file corrupt");
    }
    o.transfer = d_ + t.offset;
    chunkOf_[i][3] = ci;
  }

  // Unique names: findObject() and the editor address objects by name.
  std::vector<std::string_view> names;
  names.reserve(view.objects_.size());
  for (const auto& o : view.objects_) names.push_back(o.info.name);
  std::sort(names.begin(), names.end());
  const auto dup = std::adjacent_find(names.begin(), names.end());
  if (dup != names.end()) {
    return fail("two objects are named '" + std::string(*dup) + "'; file corrupt");
  }
  return core::Status::ok();
}

core::Status PackParser::checkContents(const PackView& view) {
  for (std::size_t oi = 0; oi < view.objects_.size(); ++oi) {
    const PackView::Object& o = view.objects_[oi];
    const PackObjectInfo& info = o.info;
    const std::string owner = "object '" + std::string(info.name) + "'";
    const std::size_t nv = info.vertexCount;
    ChunkEntry& pos = chunks_[chunkOf_[oi][0]];
    ChunkEntry& nrm = chunks_[chunkOf_[oi][1]];
    ChunkEntry& idx = chunks_[chunkOf_[oi][2]];
    if (!pos.contentChecked) {
      for (std::size_t k = 0; k < 3 * nv; ++k) {
        if (!std::isfinite(o.positions[k])) {
          return fail(owner + ": position of vertex " + std::to_string(k / 3) +
                      " is not finite; file corrupt");
        }
      }
      pos.contentChecked = true;
    }
    if (!nrm.contentChecked) {
      for (std::size_t k = 0; k < 3 * nv; ++k) {
        if (!std::isfinite(o.normals[k])) {
          return fail(owner + ": normal of vertex " + std::to_string(k / 3) +
                      " is not finite; file corrupt");
        }
      }
      nrm.contentChecked = true;
    }
    const std::size_t ni = std::size_t{info.triangleCount} * 3;
    if (!idx.contentChecked) {
      std::uint32_t m = 0;
      for (std::size_t k = 0; k < ni; ++k) m = std::max(m, o.indices[k]);
      idx.maxIndex = m;
      idx.contentChecked = true;
    }
    if (ni > 0 && idx.maxIndex >= info.vertexCount) {
      std::size_t k = 0;
      while (o.indices[k] < info.vertexCount) ++k;  // the first offender, for the message
      return fail(owner + ": index " + std::to_string(o.indices[k]) + " (triangle " +
                  std::to_string(k / 3) + ") is out of range, the object has " +
                  std::to_string(info.vertexCount) + " vertices; file corrupt");
    }
    if (info.hasWavelet) {
      if (core::Status s = checkWaveletContents(oi, o, owner); !s) return s;
    }
    if (!o.transfer) continue;
    ChunkEntry& trs = chunks_[chunkOf_[oi][3]];
    if (trs.contentChecked) continue;
    const std::size_t nt = info.transferValueCount();
    const std::size_t row = info.transferRowSize();
    if (info.storage == TransferStorage::kFloat32) {
      const float* t = static_cast<const float*>(o.transfer);
      for (std::size_t k = 0; k < nt; ++k) {
        if (!std::isfinite(t[k])) {
          return fail(owner + ": transfer value " + std::to_string(k) + " (vertex " +
                      std::to_string(k / row) + ") is not finite; file corrupt");
        }
      }
    } else {
      const std::uint16_t* t = static_cast<const std::uint16_t*>(o.transfer);
      for (std::size_t k = 0; k < nt; ++k) {
        if ((t[k] & 0x7C00u) == 0x7C00u) {
          return fail(owner + ": transfer value " + std::to_string(k) + " (vertex " +
                      std::to_string(k / row) + ") is not finite; file corrupt");
        }
      }
    }
    trs.contentChecked = true;
  }
  return core::Status::ok();
}

// 1.1 wavelet transport: the WVLT header and its eight arrays (docs/PACK_FORMAT.md). Sizes are
// bound here; the run structure is walked in checkWaveletContents.
core::Status PackParser::parseWavelet(std::size_t object, std::uint32_t headerChunk,
                                      const std::string& owner, PackView::Object& o) {
  std::size_t hc = 0;
  if (core::Status s = bindChunk(headerChunk, pack::kChunkWavelet, owner, hc); !s) return s;
  const std::uint64_t h = chunks_[hc].offset;
  PackWaveletInfo& w = o.wavelet;
  const std::string who = owner + "'s wavelet transport";
  const std::uint32_t layout = u32(h);
  if (layout != pack::kWaveletLayoutVersion) {
    return fail(who + " has layout version " + std::to_string(layout) + ", expected " +
                std::to_string(pack::kWaveletLayoutVersion) + "; file corrupt");
  }
  w.faceSize = u32(h + 4);
  w.rows = u32(h + 8);
  const std::uint32_t rowKind = u32(h + 12);
  w.width = u32(h + 16);
  w.height = u32(h + 20);
  const std::uint32_t valueType = u32(h + 24);
  w.bits = u32(h + 28);
  const std::uint32_t flags = u32(h + 32);
  const std::uint32_t blockRows = u32(h + 36);
  w.lights = u64(h + 40);
  w.runs = u64(h + 48);
  w.nonZeros = u64(h + 56);
  const std::uint32_t n = w.faceSize;
  if (n < 1 || n > 1024 || (n & (n - 1)) != 0) {
    return fail(who + " has cube face size " + std::to_string(n) +
                ", not a power of two in 1..1024; file corrupt");
  }
  if (w.lights != 6ull * n * n) {
    return fail(who + " has " + std::to_string(w.lights) + " lights for face size " +
                std::to_string(n) + " (expected 6·N²); file corrupt");
  }
  if (rowKind == 0) {
    w.rowKind = WaveletRows::kVertices;
    if (w.rows != o.info.vertexCount || w.width != 0 || w.height != 0) {
      return fail(who + " has " + std::to_string(w.rows) + " vertex rows but the object has " +
                  std::to_string(o.info.vertexCount) + " vertices; file corrupt");
    }
  } else if (rowKind == 1) {
    w.rowKind = WaveletRows::kPixels;
    if (w.width == 0 || w.height == 0 || std::uint64_t{w.width} * w.height != w.rows) {
      return fail(who + " has " + std::to_string(w.rows) + " pixel rows for a " +
                  std::to_string(w.width) + "x" + std::to_string(w.height) +
                  " image; file corrupt");
    }
  } else {
    return fail(who + " has row kind " + std::to_string(rowKind) +
                ", expected 0 (vertices) or 1 (pixels); file corrupt");
  }
  if (valueType > 1) {
    return fail(who + " has value type " + std::to_string(valueType) +
                ", expected 0 (float32) or 1 (int8); file corrupt");
  }
  w.quantized = valueType == 1;
  if (w.quantized ? (w.bits < 6 || w.bits > 8) : w.bits != 0) {
    return fail(who + " has " + std::to_string(w.bits) + " bits for " +
                (w.quantized ? "int8 values (expected 6..8)" : "float values (expected 0)") +
                "; file corrupt");
  }
  w.dithered = (flags & 1u) != 0;
  if (blockRows != static_cast<std::uint32_t>(core::kWaveletBlockRows)) {
    return fail(who + " has blocks of " + std::to_string(blockRows) + " rows, expected 256" +
                "; file corrupt");
  }
  const std::uint32_t kTypes[8] = {pack::kChunkWaveletRuns,    pack::kChunkWaveletBlocks,
                                   pack::kChunkWaveletScales,  pack::kChunkWaveletNnz,
                                   pack::kChunkWaveletIndices, pack::kChunkWaveletValues,
                                   pack::kChunkWaveletNorms,   pack::kChunkWaveletAlbedo};
  const std::uint64_t kCounts[8] = {
      w.lights + 1, w.runs,   w.quantized ? w.runs : 0, w.runs + 1, w.nonZeros,
      w.nonZeros,   w.lights, std::uint64_t{w.rows} * 3};
  waveletChunkOf_[object][0] = hc;
  for (int k = 0; k < 8; ++k) {
    const std::uint32_t index = u32(h + 64 + 4 * std::uint64_t(k));
    if (k == 2 && !w.quantized) {
      if (index != pack::kNoChunk) {
        return fail(who + " has float values but names a WSCL chunk; file corrupt");
      }
      waveletChunkOf_[object][k + 1] = SIZE_MAX;
      continue;
    }
    std::size_t ci = 0;
    if (core::Status s = bindChunk(index, kTypes[k], owner, ci); !s) return s;
    if (chunks_[ci].count != kCounts[k]) {
      return fail(who + ": its " + typeName(kTypes[k]) + " chunk holds " +
                  std::to_string(chunks_[ci].count) + " elements, expected " +
                  std::to_string(kCounts[k]) + "; file corrupt");
    }
    if (k == 5 && elementType(chunks_[ci]) !=
                      (w.quantized ? pack::ElementType::kInt8 : pack::ElementType::kFloat32)) {
      return fail(who + ": its WVAL chunk's element type does not match the header's value type" +
                  "; file corrupt");
    }
    o.wv[k] = d_ + chunks_[ci].offset;
    waveletChunkOf_[object][k + 1] = ci;
  }
  for (int k = 0; k < 32; ++k) {
    if (d_[h + 96 + k] != 0) {
      return fail(who + " has non-zero reserved header bytes; file corrupt");
    }
  }
  o.info.hasWavelet = true;
  return core::Status::ok();
}

core::Status PackParser::checkWaveletContents(std::size_t object, const PackView::Object& o,
                                              const std::string& ownerName) {
  ChunkEntry& header = chunks_[waveletChunkOf_[object][0]];
  if (header.contentChecked) return core::Status::ok();
  const PackWaveletInfo& w = o.wavelet;
  const std::string who = ownerName + "'s wavelet transport";
  auto rd64 = [](const unsigned char* p, std::uint64_t k) {
    std::uint64_t v;
    std::memcpy(&v, p + 8 * k, 8);
    return v;
  };
  auto rd32 = [](const unsigned char* p, std::uint64_t k) {
    std::uint32_t v;
    std::memcpy(&v, p + 4 * k, 4);
    return v;
  };
  auto rdf = [](const unsigned char* p, std::uint64_t k) {
    float v;
    std::memcpy(&v, p + 4 * k, 4);
    return v;
  };
  const unsigned char *lrb = o.wv[0], *blk = o.wv[1], *scl = o.wv[2], *nzb = o.wv[3],
                      *idx = o.wv[4], *val = o.wv[5], *nrm = o.wv[6], *alb = o.wv[7];
  const std::uint64_t blocks =
      (std::uint64_t{w.rows} + core::kWaveletBlockRows - 1) / core::kWaveletBlockRows;
  if (rd64(lrb, 0) != 0 || rd64(lrb, w.lights) != w.runs) {
    return fail(who + ": light run table starts at " + std::to_string(rd64(lrb, 0)) +
                " and ends at " + std::to_string(rd64(lrb, w.lights)) + ", expected 0 and " +
                std::to_string(w.runs) + " runs; file corrupt");
  }
  if (rd64(nzb, 0) != 0 || rd64(nzb, w.runs) != w.nonZeros) {
    return fail(who + ": run offsets start at " + std::to_string(rd64(nzb, 0)) + " and end at " +
                std::to_string(rd64(nzb, w.runs)) + ", expected 0 and " +
                std::to_string(w.nonZeros) + " non-zeros; file corrupt");
  }
  const int q = w.quantized ? (1 << (w.bits - 1)) - 1 : 0;
  for (std::uint64_t j = 0; j < w.lights; ++j) {
    const std::uint64_t h0 = rd64(lrb, j), h1 = rd64(lrb, j + 1);
    if (h1 < h0 || h1 > w.runs) {
      return fail(who + ": light " + std::to_string(j) + " has runs " + std::to_string(h0) + ".." +
                  std::to_string(h1) + ", not increasing within " + std::to_string(w.runs) +
                  "; file corrupt");
    }
    std::uint64_t prevBlock = 0;
    for (std::uint64_t h = h0; h < h1; ++h) {
      const std::uint32_t b = rd32(blk, h);
      if (b >= blocks || (h > h0 && b <= prevBlock)) {
        return fail(who + ": run " + std::to_string(h) + " of light " + std::to_string(j) +
                    " is for block " + std::to_string(b) + " (" + std::to_string(blocks) +
                    " blocks, increasing per light); file corrupt");
      }
      prevBlock = b;
      const std::uint64_t e0 = rd64(nzb, h), e1 = rd64(nzb, h + 1);
      const std::uint64_t blockRows = std::min<std::uint64_t>(
          core::kWaveletBlockRows,
          std::uint64_t{w.rows} - std::uint64_t{b} * core::kWaveletBlockRows);
      if (e1 <= e0 || e1 > w.nonZeros || e1 - e0 > blockRows) {
        return fail(who + ": run " + std::to_string(h) + " spans non-zeros " + std::to_string(e0) +
                    ".." + std::to_string(e1) + " (1.." + std::to_string(blockRows) +
                    " expected, within " + std::to_string(w.nonZeros) + "); file corrupt");
      }
      for (std::uint64_t e = e0; e < e1; ++e) {
        if (idx[e] >= blockRows || (e > e0 && idx[e] <= idx[e - 1])) {
          return fail(who + ": non-zero " + std::to_string(e) + " has in-block row " +
                      std::to_string(idx[e]) + " (block of " + std::to_string(blockRows) +
                      " rows, increasing within a run); file corrupt");
        }
      }
      if (w.quantized) {
        const float s = rdf(scl, h);
        if (!std::isfinite(s) || !(s > 0.0f)) {
          return fail(who + ": run " + std::to_string(h) + " has scale " + std::to_string(s) +
                      ", expected finite and > 0; file corrupt");
        }
      }
    }
  }
  for (std::uint64_t e = 0; e < w.nonZeros; ++e) {
    if (w.quantized) {
      const int v = static_cast<std::int8_t>(val[e]);
      if (v == 0 || v < -q || v > q) {
        return fail(who + ": value " + std::to_string(e) + " is " + std::to_string(v) +
                    ", outside ±" + std::to_string(q) + " or zero; file corrupt");
      }
    } else if (!std::isfinite(rdf(val, e))) {
      return fail(who + ": value " + std::to_string(e) + " is not finite; file corrupt");
    }
  }
  for (std::uint64_t j = 0; j < w.lights; ++j) {
    const float v = rdf(nrm, j);
    if (!std::isfinite(v) || v < 0.0f) {
      return fail(who + ": column norm " + std::to_string(j) + " is " + std::to_string(v) +
                  ", expected finite and >= 0; file corrupt");
    }
  }
  for (std::uint64_t k = 0; k < std::uint64_t{w.rows} * 3; ++k) {
    if (!std::isfinite(rdf(alb, k))) {
      return fail(who + ": albedo of row " + std::to_string(k / 3) + " is not finite" +
                  "; file corrupt");
    }
  }
  header.contentChecked = true;
  return core::Status::ok();
}

core::Expected<PackView> PackParser::run() {
  if (reinterpret_cast<std::uintptr_t>(d_) % 4 != 0) {
    return core::Status::usage("pack " + label_ +
                               ": the buffer must be 4-byte aligned (64 recommended)");
  }
  if (n_ > 0 && !d_) return core::Status::usage("pack " + label_ + ": null buffer");
  if (core::Status s = parseHeader(); !s) return s;
  if (core::Status s = parseChunkTable(); !s) return s;
  if (core::Status s = checkOverlaps(); !s) return s;
  // The chunks the object table is made of first, so a flipped byte in them reads as corruption.
  if (core::Status s = verifyCrc(objsChunk_); !s) return s;
  if (core::Status s = verifyCrc(strsChunk_); !s) return s;
  if (metaChunk_ != SIZE_MAX) {
    if (core::Status s = verifyCrc(metaChunk_); !s) return s;
  }
  PackView view;
  if (core::Status s = parseObjects(view); !s) return s;
  for (std::size_t i = 0; i < chunks_.size(); ++i) {
    if (core::Status s = verifyCrc(i); !s) return s;
  }
  if (core::Status s = checkContents(view); !s) return s;
  if (metaChunk_ != SIZE_MAX) {
    const ChunkEntry& m = chunks_[metaChunk_];
    view.metadata_ = std::string_view(reinterpret_cast<const char*>(d_ + m.offset),
                                      static_cast<std::size_t>(m.size));
  }
  view.versionMajor_ = versionMajor_;
  view.versionMinor_ = versionMinor_;
  view.size_ = n_;
  return view;
}

core::Expected<PackView> PackView::parse(const void* data, std::size_t size, std::string_view label,
                                         const PackOptions& options) {
  return PackParser(static_cast<const unsigned char*>(data), size, label, options).run();
}

std::optional<std::size_t> PackView::findObject(std::string_view name) const {
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    if (objects_[i].info.name == name) return i;
  }
  return std::nullopt;
}

Span<float> PackView::positions(std::size_t i) const {
  return {at(i).positions, std::size_t{at(i).info.vertexCount} * 3};
}

Span<float> PackView::normals(std::size_t i) const {
  return {at(i).normals, std::size_t{at(i).info.vertexCount} * 3};
}

Span<std::uint32_t> PackView::indices(std::size_t i) const {
  return {at(i).indices, std::size_t{at(i).info.triangleCount} * 3};
}

Span<float> PackView::transferFloat32(std::size_t i) const {
  const Object& o = at(i);
  if (!o.transfer || o.info.storage != TransferStorage::kFloat32) return {};
  return {static_cast<const float*>(o.transfer), o.info.transferValueCount()};
}

Span<std::uint16_t> PackView::transferFloat16Bits(std::size_t i) const {
  const Object& o = at(i);
  if (!o.transfer || o.info.storage != TransferStorage::kFloat16) return {};
  return {static_cast<const std::uint16_t*>(o.transfer), o.info.transferValueCount()};
}

void PackView::copyTransferFloat32(std::size_t i, float* out, std::size_t outCount) const {
  const Object& o = at(i);
  const std::size_t n = o.info.transferValueCount();
  assert(outCount == n && "PackView::copyTransferFloat32(): buffer size != transferValueCount()");
  (void)outCount;
  if (n == 0) return;
  assert(out && "PackView::copyTransferFloat32(): null buffer");
  if (o.info.storage == TransferStorage::kFloat32) {
    std::memcpy(out, o.transfer, n * sizeof(float));
  } else {
    const std::uint16_t* h = static_cast<const std::uint16_t*>(o.transfer);
    for (std::size_t k = 0; k < n; ++k) out[k] = pack::halfToFloat(h[k]);
  }
}

PackView::WaveletArrays PackView::waveletArrays(std::size_t i) const {
  const Object& o = at(i);
  WaveletArrays a;
  if (!o.info.hasWavelet) return a;
  const PackWaveletInfo& w = o.wavelet;
  const auto n = [](std::uint64_t v) { return static_cast<std::size_t>(v); };
  a.lightRunBegin = {reinterpret_cast<const std::uint64_t*>(o.wv[0]), n(w.lights + 1)};
  a.runBlock = {reinterpret_cast<const std::uint32_t*>(o.wv[1]), n(w.runs)};
  if (w.quantized) a.runScale = {reinterpret_cast<const float*>(o.wv[2]), n(w.runs)};
  a.runNnzBegin = {reinterpret_cast<const std::uint64_t*>(o.wv[3]), n(w.runs + 1)};
  a.rowInBlock = {o.wv[4], n(w.nonZeros)};
  if (w.quantized) {
    a.qvalue = {reinterpret_cast<const std::int8_t*>(o.wv[5]), n(w.nonZeros)};
  } else {
    a.fvalue = {reinterpret_cast<const float*>(o.wv[5]), n(w.nonZeros)};
  }
  a.columnNorm = {reinterpret_cast<const float*>(o.wv[6]), n(w.lights)};
  a.albedo = {reinterpret_cast<const float*>(o.wv[7]), n(std::uint64_t{w.rows} * 3)};
  return a;
}

core::WaveletTransport PackView::copyWaveletTransport(std::size_t i) const {
  core::WaveletTransport t;
  const Object& o = at(i);
  if (!o.info.hasWavelet) return t;
  const WaveletArrays a = waveletArrays(i);
  t.faceSize = static_cast<int>(o.wavelet.faceSize);
  t.rows = o.wavelet.rows;
  t.quantized = o.wavelet.quantized;
  t.bits = o.wavelet.quantized ? static_cast<int>(o.wavelet.bits) : 8;
  t.lightRunBegin.assign(a.lightRunBegin.begin(), a.lightRunBegin.end());
  t.runBlock.assign(a.runBlock.begin(), a.runBlock.end());
  t.runScale.assign(a.runScale.begin(), a.runScale.end());
  t.runNnzBegin.assign(a.runNnzBegin.begin(), a.runNnzBegin.end());
  t.rowInBlock.assign(a.rowInBlock.begin(), a.rowInBlock.end());
  t.qvalue.assign(a.qvalue.begin(), a.qvalue.end());
  t.fvalue.assign(a.fvalue.begin(), a.fvalue.end());
  t.columnNorm.assign(a.columnNorm.begin(), a.columnNorm.end());
  t.albedo.assign(a.albedo.begin(), a.albedo.end());
  return t;
}

}  // namespace penumbra::runtime
