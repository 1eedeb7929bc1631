// The container stages of the .pnb reader (docs/PACK_FORMAT.md, checks 1 to 4 and 6): header,
// chunk table, overlaps and padding, CRC-32s, binding a record's chunk index to its chunk and its
// strings to STRS; then run(), which puts every stage in order.
#include <algorithm>
#include <cstdio>
#include <cstring>

#include "runtime/pack_parser.h"

namespace penumbra::runtime {

std::string PackParser::hex32(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08x", v);
  return buf;
}

std::string PackParser::typeName(std::uint32_t type) {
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

std::string PackParser::quoteBytes(const unsigned char* p, std::size_t n) {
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

std::string PackParser::chunkLabel(std::size_t i) const {
  const Chunk& c = chunks_[i];
  std::string s = "chunk " + std::to_string(i) + " (" + typeName(c.type);
  if (!c.owner.empty()) s += " of " + c.owner;
  return s + ")";
}

core::Status PackParser::parseHeader() {
  if (n_ < pack::kHeaderSize) {
    return fail("file is " + std::to_string(n_) + " bytes, shorter than the 64-byte header; " +
                "truncated or not a pack");
  }
  if (std::memcmp(d_ + pack::kHeaderMagic, pack::kMagic, 8) != 0) {
    return fail("not a Penumbra pack: magic is " + quoteBytes(d_ + pack::kHeaderMagic, 8) +
                ", expected \"PNMBRPAK\"");
  }
  versionMajor_ = u32(pack::kHeaderVersionMajor);
  versionMinor_ = u32(pack::kHeaderVersionMinor);
  if (versionMajor_ != pack::kVersionMajor) {
    return fail("format version " + std::to_string(versionMajor_) + "." +
                std::to_string(versionMinor_) + " is not readable by this runtime (reads " +
                std::to_string(pack::kVersionMajor) +
                ".x); rebake it with a matching penumbra-bake");
  }
  const std::uint32_t headerCrc = pack::crc32(d_, pack::kHeaderCrc);
  if (headerCrc != u32(pack::kHeaderCrc)) {
    return fail("header has checksum " + hex32(headerCrc) + " expected " +
                hex32(u32(pack::kHeaderCrc)) + "; file corrupt");
  }
  const std::uint64_t fileSize = u64(pack::kHeaderFileSize);
  if (fileSize > n_) {
    return fail("truncated: the header says " + std::to_string(fileSize) + " bytes, only " +
                std::to_string(n_) + " present");
  }
  if (fileSize < n_) {
    return fail("has " + std::to_string(n_) + " bytes but the header says " +
                std::to_string(fileSize) + "; trailing garbage or a bad copy");
  }
  chunkCount_ = u32(pack::kHeaderChunkCount);
  tableOffset_ = u64(pack::kHeaderTableOffset);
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
  if (tableCrc != u32(pack::kHeaderTableCrc)) {
    return fail("chunk table has checksum " + hex32(tableCrc) + " expected " +
                hex32(u32(pack::kHeaderTableCrc)) + "; file corrupt");
  }
  chunks_.resize(chunkCount_);
  std::size_t objsCount = 0, strsCount = 0, metaCount = 0, envCount = 0, sceneCount = 0;
  for (std::size_t i = 0; i < chunkCount_; ++i) {
    const std::uint64_t e = tableOffset_ + i * pack::kChunkEntrySize;
    Chunk& c = chunks_[i];
    c.type = u32(e + pack::kEntryType);
    c.flags = u32(e + pack::kEntryFlags);
    c.offset = u64(e + pack::kEntryOffset);
    c.size = u64(e + pack::kEntrySize);
    c.crc = u32(e + pack::kEntryCrc);
    c.count = u32(e + pack::kEntryCount);
    if (c.offset % pack::kAlignment != 0) {
      return fail(chunkLabel(i) + " starts at offset " + std::to_string(c.offset) +
                  ", not a multiple of 64; file corrupt");
    }
    if (c.offset < pack::kHeaderSize || c.offset > n_ || c.size > n_ - c.offset) {
      return fail(chunkLabel(i) + " (offset " + std::to_string(c.offset) + ", " +
                  std::to_string(c.size) + " bytes) lies outside the " + std::to_string(n_) +
                  "-byte file; truncated or corrupt");
    }
    const pack::ElementType et = c.elementType();
    auto sizeMismatch = [&](int bytesPerElement) {
      return fail(chunkLabel(i) + " holds " + std::to_string(c.size) + " bytes for " +
                  std::to_string(c.count) + " elements of " + std::to_string(bytesPerElement) +
                  " bytes; file corrupt");
    };
    auto wrongType = [&](const char* expected) {
      return fail(chunkLabel(i) + " has element type " +
                  std::to_string(c.flags & pack::kElementTypeMask) + ", expected " + expected +
                  "; file corrupt");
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
      case pack::kChunkEnvironment:
        if (et != pack::ElementType::kBytes) return wrongType("0 (bytes)");
        if (c.size != pack::kEnvhSize || c.count != 1) {
          return fail(chunkLabel(i) + " holds " + std::to_string(c.size) + " bytes, count " +
                      std::to_string(c.count) + " (expected one 128-byte header); file corrupt");
        }
        break;
      case pack::kChunkEnvironmentRadiance:
      case pack::kChunkEnvironmentWindowed:
        if (et != pack::ElementType::kFloat64) return wrongType("6 (float64)");
        if (c.size != std::uint64_t{c.count} * pack::kShCoefficientBytes) return sizeMismatch(24);
        break;
      case pack::kChunkEnvironmentWindow:
        if (et != pack::ElementType::kFloat64) return wrongType("6 (float64)");
        if (c.size != std::uint64_t{c.count} * 8) return sizeMismatch(8);
        break;
      case pack::kChunkEnvironmentCube:
        if (et != pack::ElementType::kFloat32) return wrongType("1 (float32)");
        if (c.size != std::uint64_t{c.count} * pack::kCubeTexelBytes) return sizeMismatch(12);
        break;
      case pack::kChunkScene:
        if (et != pack::ElementType::kBytes) return wrongType("0 (bytes)");
        if (c.size != pack::kScnhSize || c.count != 1) {
          return fail(chunkLabel(i) + " holds " + std::to_string(c.size) + " bytes, count " +
                      std::to_string(c.count) + " (expected one 64-byte header); file corrupt");
        }
        break;
      case pack::kChunkMaterial:
        if (et != pack::ElementType::kBytes) return wrongType("0 (bytes)");
        if (c.size != pack::kMatlSize || c.count != 1) {
          return fail(chunkLabel(i) + " holds " + std::to_string(c.size) + " bytes, count " +
                      std::to_string(c.count) + " (expected one 64-byte record); file corrupt");
        }
        break;
      case pack::kChunkTexcoords:
        if (et != pack::ElementType::kFloat32) return wrongType("1 (float32)");
        if (c.size != std::uint64_t{c.count} * pack::kTexcoordBytes) return sizeMismatch(8);
        break;
      case pack::kChunkImage:
        // The header's width and height are checked against the size where an object binds it.
        if (et != pack::ElementType::kBytes) return wrongType("0 (bytes)");
        if (c.size < pack::kImgeHeaderSize || c.count != 1) {
          return fail(chunkLabel(i) + " holds " + std::to_string(c.size) + " bytes, count " +
                      std::to_string(c.count) +
                      " (expected one image of at least a 16-byte header); file corrupt");
        }
        break;
      case pack::kChunkSceneUnits:
      case pack::kChunkSceneEnvironments:
      case pack::kChunkSceneObjects:
      case pack::kChunkSceneParts: {
        if (et != pack::ElementType::kBytes) return wrongType("0 (bytes)");
        const std::size_t record = c.type == pack::kChunkSceneUnits          ? pack::kSuntSize
                                   : c.type == pack::kChunkSceneEnvironments ? pack::kSenvSize
                                   : c.type == pack::kChunkSceneObjects      ? pack::kSobjSize
                                                                             : pack::kSprtSize;
        if (c.size != std::uint64_t{c.count} * record) {
          return fail(chunkLabel(i) + " holds " + std::to_string(c.size) + " bytes for " +
                      std::to_string(c.count) + " records of " + std::to_string(record) +
                      " bytes; file corrupt");
        }
        break;
      }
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
    } else if (c.type == pack::kChunkEnvironment) {
      ++envCount;
      envChunk_ = i;
    } else if (c.type == pack::kChunkScene) {
      ++sceneCount;
      sceneChunk_ = i;
    } else if (c.type == pack::kChunkReshade) {
      if (reshadeChunk_ != SIZE_MAX) return fail("has two RSHH chunks; expected at most one");
      reshadeChunk_ = i;
    }
  }
  if (objsCount != 1 || strsCount != 1 || metaCount > 1) {
    return fail("has " + std::to_string(objsCount) + " OBJS, " + std::to_string(strsCount) +
                " STRS and " + std::to_string(metaCount) +
                " META chunks; expected exactly one OBJS and STRS and at most one META");
  }
  if (envCount > 1 || sceneCount > 1) {
    return fail("has " + std::to_string(envCount) + " ENVH and " + std::to_string(sceneCount) +
                " SCNH chunks; expected at most one environment and one scene manifest");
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
  Chunk& c = chunks_[i];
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
  Chunk& c = chunks_[index];
  if (c.type != expectedType) {
    return fail(owner + " refers to chunk " + std::to_string(index) + " for its " +
                typeName(expectedType) + " but that chunk is " + typeName(c.type) +
                "; file corrupt");
  }
  if (c.owner.empty()) c.owner = owner;
  chunkOut = index;
  return core::Status::ok();
}

core::Status PackParser::readString(std::uint64_t field, bool required, const std::string& who,
                                    const char* what, std::string_view& out) const {
  const Chunk& strs = chunks_[strsChunk_];
  const std::uint32_t offset = u32(field + pack::kStringOffset);
  const std::uint32_t length = u32(field + pack::kStringLength);
  if ((required && length == 0) || std::uint64_t{offset} + length > strs.size) {
    return fail(who + " has its " + what + " at bytes " + std::to_string(offset) + "+" +
                std::to_string(length) + ", outside the " + std::to_string(strs.size) +
                "-byte string chunk (or empty); file corrupt");
  }
  if (length == 0 && offset != 0) {
    return fail(who + " has an empty " + what + " at offset " + std::to_string(offset) +
                " (empty strings are at 0); file corrupt");
  }
  out = std::string_view(reinterpret_cast<const char*>(d_ + strs.offset + offset), length);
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
  // The chunks the tables are made of first, so a flipped byte in them reads as corruption (the
  // scene's record tables are verified by parseScene once it has found them).
  for (std::size_t i : {objsChunk_, strsChunk_, metaChunk_, envChunk_, sceneChunk_}) {
    if (i == SIZE_MAX) continue;
    if (core::Status s = verifyCrc(i); !s) return s;
  }
  PackView view;
  if (core::Status s = parseObjects(view); !s) return s;
  if (core::Status s = parseEnvironment(view); !s) return s;
  if (core::Status s = parseScene(view); !s) return s;
  for (std::size_t i = 0; i < chunks_.size(); ++i) {
    if (core::Status s = verifyCrc(i); !s) return s;
  }
  if (core::Status s = checkContents(view); !s) return s;
  if (core::Status s = checkEnvironmentContents(view); !s) return s;
  if (core::Status s = parseReshade(view); !s) return s;
  if (core::Status s = parseGlossy(view); !s) return s;
  if (core::Status s = parseTriple(view); !s) return s;
  if (metaChunk_ != SIZE_MAX) {
    const Chunk& m = chunks_[metaChunk_];
    view.metadata_ = std::string_view(reinterpret_cast<const char*>(d_ + m.offset),
                                      static_cast<std::size_t>(m.size));
  }
  view.headerCrc_ = u32(pack::kHeaderCrc);
  view.versionMajor_ = versionMajor_;
  view.versionMinor_ = versionMinor_;
  view.size_ = n_;
  return view;
}

core::Expected<PackView> PackView::parse(const void* data, std::size_t size, std::string_view label,
                                         const PackOptions& options) {
  return PackParser(static_cast<const unsigned char*>(data), size, label, options).run();
}

}  // namespace penumbra::runtime
