// The .pnb pack writer (docs/PACK_FORMAT.md): a deterministic layout, zeroed padding, zlib CRC-32s,
// streamed through the atomic file writer.
#include <penumbra/bake/atomic_file.h>
#include <penumbra/bake/pack_writer.h>
#include <penumbra/core/sh.h>

#include <Imath/half.h>
#include <zlib.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>

#include "pack_chunks.h"
#include "runtime/pack_layout.h"

namespace penumbra::bake {

static_assert(sizeof(glm::vec3) == 12, "glm::vec3 must be three packed floats");

namespace pk = runtime::pack;
using pack_chunks::ChunkSpec;
using pack_chunks::put32;
using pack_chunks::put64;

namespace {

// Pass the previous result as `start` to continue over several pieces (zlib's CRC of nothing is 0).
std::uint32_t zcrc(const void* data, std::size_t size, std::uint32_t start = 0) {
  uLong crc = start;
  const Bytef* p = static_cast<const Bytef*>(data);
  while (size > 0) {  // zlib takes uInt lengths
    const uInt n = static_cast<uInt>(std::min<std::size_t>(size, 1u << 30));
    crc = ::crc32(crc, p, n);
    p += n;
    size -= n;
  }
  return static_cast<std::uint32_t>(crc);
}

std::uint64_t alignUp(std::uint64_t v) {
  return (v + pk::kAlignment - 1) / pk::kAlignment * pk::kAlignment;
}

using Emit = std::function<core::Status(const void*, std::size_t)>;

// The writer refuses what the reader would reject, so a bake never produces an unreadable pack.
core::Status checkWavelet(const PackObject& o, const std::string& who) {
  const core::WaveletTransport& t = o.wavelet;
  const auto bad = [&](const std::string& what) {
    return core::Status::invalid(who + ": wavelet transport " + what);
  };
  const int n = t.faceSize;
  if (n < 1 || n > 1024 || (n & (n - 1)) != 0)
    return bad("face size " + std::to_string(n) + " is not a power of two in 1..1024");
  const std::uint64_t lights = 6ull * std::uint64_t(n) * std::uint64_t(n);
  if (o.waveletRows == WaveletRows::kVertices) {
    if (t.rows != o.positions.size() || o.imageWidth != 0 || o.imageHeight != 0)
      return bad("has " + std::to_string(t.rows) + " rows for " +
                 std::to_string(o.positions.size()) + " vertices");
  } else {
    if (o.imageWidth == 0 || o.imageHeight == 0 ||
        std::uint64_t{o.imageWidth} * o.imageHeight != t.rows)
      return bad("has " + std::to_string(t.rows) + " rows for a " + std::to_string(o.imageWidth) +
                 "x" + std::to_string(o.imageHeight) + " image");
  }
  if (t.quantized && (t.bits < 6 || t.bits > 8))
    return bad("has " + std::to_string(t.bits) + " bits, expected 6..8");
  const std::uint64_t runs = t.runBlock.size(), nnz = t.rowInBlock.size();
  if (runs >= 0xFFFFFFFFull || nnz > 0xFFFFFFFFull || lights + 1 > 0xFFFFFFFFull)
    return bad("has too many runs or non-zeros for the format's 32-bit chunk counts");
  if (t.lightRunBegin.size() != lights + 1 || t.runNnzBegin.size() != runs + 1 ||
      (t.quantized ? t.runScale.size() != runs || t.qvalue.size() != nnz || !t.fvalue.empty()
                   : !t.runScale.empty() || t.fvalue.size() != nnz || !t.qvalue.empty()) ||
      t.columnNorm.size() != lights || t.albedo.size() != std::size_t{t.rows} * 3)
    return bad("arrays have inconsistent sizes");
  if (t.lightRunBegin.front() != 0 || t.lightRunBegin.back() != runs ||
      t.runNnzBegin.front() != 0 || t.runNnzBegin.back() != nnz)
    return bad("offset tables do not start at 0 and end at the array sizes");
  const std::uint64_t blocks =
      (std::uint64_t{t.rows} + core::kWaveletBlockRows - 1) / core::kWaveletBlockRows;
  for (std::uint64_t j = 0; j < lights; ++j) {
    if (t.lightRunBegin[j + 1] < t.lightRunBegin[j]) return bad("light run table decreases");
    for (std::uint64_t h = t.lightRunBegin[j]; h < t.lightRunBegin[j + 1]; ++h) {
      if (t.runBlock[h] >= blocks || (h > t.lightRunBegin[j] && t.runBlock[h] <= t.runBlock[h - 1]))
        return bad("run " + std::to_string(h) + " has a bad block");
      const std::uint64_t e0 = t.runNnzBegin[h], e1 = t.runNnzBegin[h + 1];
      const std::uint64_t rows = std::min<std::uint64_t>(
          core::kWaveletBlockRows, t.rows - std::uint64_t{t.runBlock[h]} * core::kWaveletBlockRows);
      if (e1 <= e0 || e1 > nnz || e1 - e0 > rows)
        return bad("run " + std::to_string(h) + " is empty or too long");
      for (std::uint64_t e = e0; e < e1; ++e)
        if (t.rowInBlock[e] >= rows || (e > e0 && t.rowInBlock[e] <= t.rowInBlock[e - 1]))
          return bad("non-zero " + std::to_string(e) + " has a bad in-block row");
      if (t.quantized && !(std::isfinite(t.runScale[h]) && t.runScale[h] > 0.0f))
        return bad("run " + std::to_string(h) + " has a scale that is not finite and > 0");
    }
  }
  const int q = t.quantized ? (1 << (t.bits - 1)) - 1 : 0;
  for (std::int8_t v : t.qvalue)
    if (v == 0 || v < -q || v > q) return bad("holds a quantized value outside ±Q or zero");
  for (float v : t.fvalue)
    if (!std::isfinite(v)) return bad("holds a non-finite value");
  for (float v : t.columnNorm)
    if (!std::isfinite(v) || v < 0.0f)
      return bad("holds a column norm that is not finite and >= 0");
  for (float v : t.albedo)
    if (!std::isfinite(v)) return bad("holds a non-finite row albedo");
  return core::Status::ok();
}

}  // namespace

core::Status PackBuilder::addObject(PackObject o) {
  const std::string who = "pack object '" + o.name + "'";
  if (o.name.empty()) return core::Status::invalid("pack object with an empty name");
  if (o.name.find('\0') != std::string::npos) {
    return core::Status::invalid(who + ": the name contains a NUL byte");
  }
  if (o.name.size() > std::numeric_limits<std::uint32_t>::max()) {
    return core::Status::invalid(who + ": name too long");
  }
  for (const Stored& s : objects_) {
    if (s.object.name == o.name) return core::Status::invalid(who + ": the name is used twice");
  }
  const std::size_t nv = o.positions.size();
  if (nv > std::numeric_limits<std::uint32_t>::max()) {
    return core::Status::invalid(who + ": " + std::to_string(nv) + " vertices, at most 2^32-1");
  }
  if (o.normals.size() != nv) {
    return core::Status::invalid(who + ": " + std::to_string(o.normals.size()) + " normals for " +
                                 std::to_string(nv) + " positions");
  }
  if (o.indices.size() % 3 != 0 ||
      o.indices.size() / 3 > std::numeric_limits<std::uint32_t>::max()) {
    return core::Status::invalid(who + ": " + std::to_string(o.indices.size()) +
                                 " indices, not a triangle list of fewer than 2^32 triangles");
  }
  for (std::size_t k = 0; k < o.indices.size(); ++k) {
    if (o.indices[k] >= nv) {
      return core::Status::invalid(who + ": index " + std::to_string(o.indices[k]) + " (triangle " +
                                   std::to_string(k / 3) + ") >= vertex count " +
                                   std::to_string(nv));
    }
  }
  for (std::size_t v = 0; v < nv; ++v) {
    for (int c = 0; c < 3; ++c) {
      if (!std::isfinite(o.positions[v][c]) || !std::isfinite(o.normals[v][c])) {
        return core::Status::invalid(who + ": vertex " + std::to_string(v) +
                                     " has a non-finite position or normal");
      }
    }
  }
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) {
      if (!std::isfinite(o.worldFromObject[c][r])) {
        return core::Status::invalid(who + ": non-finite world transform");
      }
    }
  }
  for (int c = 0; c < 3; ++c) {
    if (!std::isfinite(o.albedo[c])) return core::Status::invalid(who + ": non-finite albedo");
  }

  Stored stored;
  if (o.transferOrder == 0) {
    if (o.transferChannels != 0 || !o.transfer.empty()) {
      return core::Status::invalid(who + ": transfer values or channels given with SH order 0");
    }
  } else {
    if (o.transferOrder > std::uint32_t{core::kMaxShOrder}) {
      return core::Status::invalid(who + ": SH order " + std::to_string(o.transferOrder) +
                                   ", the pack stores orders 1..8");
    }
    if (o.transferChannels != 1 && o.transferChannels != 3) {
      return core::Status::invalid(who + ": " + std::to_string(o.transferChannels) +
                                   " transfer channels, expected 1 or 3");
    }
    const std::size_t row = std::size_t{o.transferOrder} * o.transferOrder * o.transferChannels;
    if (o.transfer.size() != nv * row) {
      return core::Status::invalid(who + ": " + std::to_string(o.transfer.size()) +
                                   " transfer values, expected " + std::to_string(nv) +
                                   " vertices × " + std::to_string(row));
    }
    for (std::size_t k = 0; k < o.transfer.size(); ++k) {
      if (!std::isfinite(o.transfer[k])) {
        return core::Status::invalid(who + ": transfer value " + std::to_string(k) + " (vertex " +
                                     std::to_string(k / row) + ") is not finite");
      }
    }
    if (o.transferStorage == TransferStorage::kFloat16) {
      stored.transferHalf.resize(o.transfer.size());
      for (std::size_t k = 0; k < o.transfer.size(); ++k) {
        const Imath::half h(o.transfer[k]);
        if (!h.isFinite()) {
          return core::Status::invalid(who + ": transfer value " + std::to_string(o.transfer[k]) +
                                       " (vertex " + std::to_string(k / row) +
                                       ") is outside float16's range (65504); store float32");
        }
        stored.transferHalf[k] = h.bits();
      }
      o.transfer.clear();
      o.transfer.shrink_to_fit();
    }
  }
  if (o.hasWavelet) {
    if (core::Status s = checkWavelet(o, who); !s) return s;
  }
  if (core::Status s = pack_chunks::checkMaterial(o, who); !s) return s;
  if (core::Status s = pack_chunks::checkGlossy(o, who); !s) return s;
  if (core::Status s = pack_chunks::checkTriple(o, who); !s) return s;
  stored.object = std::move(o);
  objects_.push_back(std::move(stored));
  return core::Status::ok();
}

core::Status PackBuilder::setReshade(runtime::ReshadeData reshade) {
  if (core::Status s = runtime::validateReshade(runtime::viewOf(reshade)); !s) return s;
  reshade_ = std::move(reshade);
  return core::Status::ok();
}

core::Status PackBuilder::setMetadataJson(const std::string& json) {
  const nlohmann::json doc = nlohmann::json::parse(json, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded() || !doc.is_object()) {
    return core::Status::invalid("pack metadata is not a JSON object");
  }
  metadataSource_ = json;
  return core::Status::ok();
}

namespace {

core::Status emitPack(const std::vector<ChunkSpec>& chunksIn, std::uint32_t minor,
                      const Emit& emit) {
  std::vector<ChunkSpec> chunks = chunksIn;
  const std::uint64_t tableSize = chunks.size() * pk::kChunkEntrySize;
  std::uint64_t cursor = alignUp(pk::kHeaderSize + tableSize);
  for (ChunkSpec& c : chunks) {
    c.offset = cursor;
    c.crc = zcrc(c.data, c.size, zcrc(c.prefix, c.prefixSize));
    cursor = alignUp(cursor + c.payloadSize());
  }
  const std::uint64_t fileSize =
      chunks.empty() ? cursor : chunks.back().offset + chunks.back().payloadSize();

  std::string table(tableSize, '\0');
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    const std::size_t e = i * pk::kChunkEntrySize;
    put32(table, e + pk::kEntryType, chunks[i].type);
    put32(table, e + pk::kEntryFlags, static_cast<std::uint32_t>(chunks[i].element));
    put64(table, e + pk::kEntryOffset, chunks[i].offset);
    put64(table, e + pk::kEntrySize, chunks[i].payloadSize());
    put32(table, e + pk::kEntryCrc, chunks[i].crc);
    put32(table, e + pk::kEntryCount, chunks[i].count);
  }
  std::string header(pk::kHeaderSize, '\0');
  std::memcpy(&header[pk::kHeaderMagic], pk::kMagic, 8);
  put32(header, pk::kHeaderVersionMajor, pk::kVersionMajor);
  put32(header, pk::kHeaderVersionMinor, minor);
  put32(header, pk::kHeaderChunkCount, static_cast<std::uint32_t>(chunks.size()));
  put32(header, pk::kHeaderFlags, 0);
  put64(header, pk::kHeaderTableOffset, pk::kHeaderSize);
  put64(header, pk::kHeaderFileSize, fileSize);
  put32(header, pk::kHeaderTableCrc, zcrc(table.data(), table.size()));
  put32(header, pk::kHeaderCrc, zcrc(header.data(), pk::kHeaderCrc));

  static const char kZeros[pk::kAlignment] = {};
  std::uint64_t written = 0;
  auto write = [&](const void* p, std::size_t n) {
    written += n;
    return n == 0 ? core::Status::ok() : emit(p, n);
  };
  auto padTo = [&](std::uint64_t off) {
    const std::size_t n = static_cast<std::size_t>(off - written);
    return write(kZeros, n);
  };
  if (core::Status s = write(header.data(), header.size()); !s) return s;
  if (core::Status s = write(table.data(), table.size()); !s) return s;
  for (const ChunkSpec& c : chunks) {
    if (core::Status s = padTo(c.offset); !s) return s;
    if (core::Status s = write(c.prefix, c.prefixSize); !s) return s;
    if (core::Status s = write(c.data, c.size); !s) return s;
  }
  return core::Status::ok();
}

}  // namespace

core::Status PackBuilder::stream(
    const std::function<core::Status(const void*, std::size_t)>& emit) const {
  nlohmann::json meta = nlohmann::json::parse(metadataSource_, nullptr, false);
  if (meta.is_discarded() || !meta.is_object()) {
    return core::Status::invalid("pack metadata is not a JSON object");
  }
  nlohmann::json list = nlohmann::json::array();
  std::string strings;
  std::string records(objects_.size() * pk::kObjectRecordSize, '\0');
  std::vector<ChunkSpec> chunks;
  std::vector<std::string> waveletHeaders;
  waveletHeaders.reserve(objects_.size());
  pack_chunks::MaterialStorage materials;
  std::deque<std::string> glossyHeaders;  // 1.5: GLSH payloads
  pack_chunks::TripleStorage triples;     // 1.6: TVIS, TMAT, TLOB payloads
  bool anyWavelet = false, anyMaterial = false;
  // Fixed first three chunks; object chunks follow in object order.
  chunks.push_back({pk::kChunkMeta, pk::ElementType::kBytes, 0, nullptr, 0});
  chunks.push_back({pk::kChunkStrings, pk::ElementType::kBytes, 0, nullptr, 0});
  chunks.push_back({pk::kChunkObjects, pk::ElementType::kBytes,
                    static_cast<std::uint32_t>(objects_.size()), nullptr, records.size()});
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    const PackObject& o = objects_[i].object;
    const std::vector<std::uint16_t>& half = objects_[i].transferHalf;
    const auto nv = static_cast<std::uint32_t>(o.positions.size());
    const auto nt = static_cast<std::uint32_t>(o.indices.size() / 3);
    const std::size_t r = i * pk::kObjectRecordSize;
    put32(records, r + pk::kObjectNameOffset, static_cast<std::uint32_t>(strings.size()));
    put32(records, r + pk::kObjectNameLength, static_cast<std::uint32_t>(o.name.size()));
    strings += o.name;
    put32(records, r + pk::kObjectVertexCount, nv);
    put32(records, r + pk::kObjectTriangleCount, nt);
    put32(records, r + pk::kObjectOrder, o.transferOrder);
    put32(records, r + pk::kObjectChannels, o.transferChannels);
    put32(records, r + pk::kObjectStorage,
          o.transferOrder == 0 ? 0u : static_cast<std::uint32_t>(o.transferStorage));
    const bool material = pack_chunks::writesMaterial(o.material);
    const std::uint32_t flags = (o.albedoInTransfer ? pk::kObjectFlagAlbedoInTransfer : 0u) |
                                (o.hasWavelet ? pk::kObjectFlagWavelet : 0u) |
                                (material ? pk::kObjectFlagMaterial : 0u);
    put32(records, r + pk::kObjectFlags, flags);
    for (int c = 0; c < 4; ++c) {
      for (int row = 0; row < 4; ++row) {
        const double m = o.worldFromObject[c][row];
        std::memcpy(&records[r + pk::kObjectWorldFromObject + 8 * (4 * c + row)], &m, 8);
      }
    }
    for (int c = 0; c < 3; ++c) {
      const float a = o.albedo[c];
      std::memcpy(&records[r + pk::kObjectAlbedo + 4 * c], &a, 4);
    }
    const auto first = static_cast<std::uint32_t>(chunks.size());
    put32(records, r + pk::kObjectPositionsChunk, first);
    put32(records, r + pk::kObjectNormalsChunk, first + 1);
    put32(records, r + pk::kObjectIndicesChunk, first + 2);
    put32(records, r + pk::kObjectTransferChunk, o.transferOrder == 0 ? pk::kNoChunk : first + 3);
    chunks.push_back({pk::kChunkPositions, pk::ElementType::kFloat32, nv, o.positions.data(),
                      o.positions.size() * sizeof(glm::vec3)});
    chunks.push_back({pk::kChunkNormals, pk::ElementType::kFloat32, nv, o.normals.data(),
                      o.normals.size() * sizeof(glm::vec3)});
    chunks.push_back({pk::kChunkIndices, pk::ElementType::kUint32,
                      static_cast<std::uint32_t>(o.indices.size()), o.indices.data(),
                      o.indices.size() * sizeof(std::uint32_t)});
    if (o.transferOrder != 0) {
      if (o.transferStorage == TransferStorage::kFloat16) {
        chunks.push_back({pk::kChunkTransfer, pk::ElementType::kFloat16, nv, half.data(),
                          half.size() * sizeof(std::uint16_t)});
      } else {
        chunks.push_back({pk::kChunkTransfer, pk::ElementType::kFloat32, nv, o.transfer.data(),
                          o.transfer.size() * sizeof(float)});
      }
    }
    nlohmann::json waveletJson = nullptr;
    if (o.hasWavelet) {
      anyWavelet = true;
      const core::WaveletTransport& t = o.wavelet;
      const std::uint32_t hIndex = static_cast<std::uint32_t>(chunks.size());
      put32(records, r + pk::kObjectWaveletChunk, hIndex);
      waveletHeaders.emplace_back(pk::kWaveletHeaderSize, '\0');
      std::string& h = waveletHeaders.back();
      const std::uint64_t lights = t.lightRunBegin.size() - 1;
      put32(h, pk::kWvltLayout, pk::kWaveletLayoutVersion);
      put32(h, pk::kWvltFaceSize, static_cast<std::uint32_t>(t.faceSize));
      put32(h, pk::kWvltRows, t.rows);
      put32(h, pk::kWvltRowKind, static_cast<std::uint32_t>(o.waveletRows));
      put32(h, pk::kWvltWidth, o.imageWidth);
      put32(h, pk::kWvltHeight, o.imageHeight);
      put32(h, pk::kWvltValueType, t.quantized ? pk::kWaveletValueInt8 : pk::kWaveletValueFloat32);
      put32(h, pk::kWvltBits, t.quantized ? static_cast<std::uint32_t>(t.bits) : 0u);
      put32(h, pk::kWvltFlags, o.waveletDithered ? pk::kWaveletFlagDithered : 0u);
      put32(h, pk::kWvltBlockRows, static_cast<std::uint32_t>(core::kWaveletBlockRows));
      put64(h, pk::kWvltLights, lights);
      put64(h, pk::kWvltRuns, t.runBlock.size());
      put64(h, pk::kWvltNonZeros, t.rowInBlock.size());
      chunks.push_back({pk::kChunkWavelet, pk::ElementType::kBytes, 1, h.data(), h.size()});
      std::uint32_t next = hIndex + 1;
      const auto u32n = [](std::size_t v) { return static_cast<std::uint32_t>(v); };
      const auto add = [&](std::size_t slot, pk::ElementType et, std::size_t count,
                           const void* data, std::size_t bytes) {
        put32(h, pk::kWvltChunks + 4 * slot, next++);
        chunks.push_back({pk::kWaveletArrayTypes[slot], et, u32n(count), data, bytes});
      };
      add(0, pk::ElementType::kUint64, t.lightRunBegin.size(), t.lightRunBegin.data(),
          t.lightRunBegin.size() * 8);
      add(1, pk::ElementType::kUint32, t.runBlock.size(), t.runBlock.data(), t.runBlock.size() * 4);
      if (t.quantized) {
        add(pk::kWaveletSlotScales, pk::ElementType::kFloat32, t.runScale.size(), t.runScale.data(),
            t.runScale.size() * 4);
      } else {
        put32(h, pk::kWvltChunks + 4 * pk::kWaveletSlotScales, pk::kNoChunk);
      }
      add(3, pk::ElementType::kUint64, t.runNnzBegin.size(), t.runNnzBegin.data(),
          t.runNnzBegin.size() * 8);
      add(4, pk::ElementType::kBytes, t.rowInBlock.size(), t.rowInBlock.data(),
          t.rowInBlock.size());
      if (t.quantized) {
        add(pk::kWaveletSlotValues, pk::ElementType::kInt8, t.qvalue.size(), t.qvalue.data(),
            t.qvalue.size());
      } else {
        add(pk::kWaveletSlotValues, pk::ElementType::kFloat32, t.fvalue.size(), t.fvalue.data(),
            t.fvalue.size() * 4);
      }
      add(6, pk::ElementType::kFloat32, t.columnNorm.size(), t.columnNorm.data(),
          t.columnNorm.size() * 4);
      add(7, pk::ElementType::kFloat32, t.albedo.size(), t.albedo.data(), t.albedo.size() * 4);
      waveletJson = {{"cubeSize", t.faceSize},
                     {"rows", o.waveletRows == WaveletRows::kPixels ? "pixels" : "vertices"},
                     {"rowCount", t.rows},
                     {"values", t.quantized ? "int8" : "float32"},
                     {"bits", t.quantized ? t.bits : 0},
                     {"dithered", o.waveletDithered},
                     {"runs", t.runBlock.size()},
                     {"nonZeros", t.rowInBlock.size()}};
      if (o.waveletRows == WaveletRows::kPixels)
        waveletJson["image"] = {o.imageWidth, o.imageHeight};
    }
    nlohmann::json materialJson = nullptr;
    if (material) {
      anyMaterial = true;
      put32(records, r + pk::kObjectMaterialChunk, static_cast<std::uint32_t>(chunks.size()));
      materialJson = pack_chunks::appendMaterial(o, materials, chunks);
    }
    list.push_back({{"name", o.name},
                    {"vertices", nv},
                    {"triangles", nt},
                    {"shOrder", o.transferOrder},
                    {"channels", o.transferChannels},
                    {"storage", o.transferOrder == 0                             ? "none"
                                : o.transferStorage == TransferStorage::kFloat16 ? "float16"
                                                                                 : "float32"},
                    {"albedoInTransfer", o.albedoInTransfer}});
    if (o.hasWavelet) list.back()["wavelet"] = waveletJson;
    if (material) list.back()["material"] = materialJson;
    if (o.glossy) list.back()["glossy"] = pack_chunks::appendGlossy(o, i, glossyHeaders, chunks);
    if (o.triple) list.back()["triple"] = pack_chunks::appendTriple(o, i, triples, chunks);
  }
  // 1.2: the environment and the scene manifest, after every object's chunks.
  pack_chunks::StringTable stringTable(strings);
  std::string environmentHeader;
  std::array<std::string, 5> sceneStorage;
  nlohmann::json environmentJson, sceneJson;
  if (environment_) {
    environmentJson = pack_chunks::appendEnvironment(environment_->lighting, environment_->cube,
                                                     stringTable, environmentHeader, chunks);
  }
  if (scene_) sceneJson = pack_chunks::appendScene(*scene_, stringTable, sceneStorage, chunks);
  // 1.4: the re-shading expression, last.
  std::string reshadeHeader;
  nlohmann::json reshadeJson;
  if (reshade_) {
    std::vector<std::uint64_t> vertices;
    for (const Stored& s : objects_) vertices.push_back(s.object.positions.size());
    if (core::Status s = pack_chunks::checkReshade(*reshade_, vertices); !s) return s;
    reshadeJson = pack_chunks::appendReshade(*reshade_, reshadeHeader, chunks);
  }
  const std::uint32_t minor = reshade_                 ? pk::kVersionMinorReshade
                              : anyMaterial            ? pk::kVersionMinorMaterial
                              : environment_ || scene_ ? pk::kVersionMinorScene
                              : anyWavelet             ? pk::kVersionMinorWavelet
                                                       : pk::kVersionMinorBase;
  // 1.5: glossy transfer, whatever else the pack holds.
  bool anyGlossy = false;
  for (const Stored& st : objects_) anyGlossy = anyGlossy || st.object.glossy.has_value();
  // 1.6: triple product data, whatever else the pack holds.
  bool anyTriple = false;
  for (const Stored& st : objects_) anyTriple = anyTriple || st.object.triple.has_value();
  const std::uint32_t stamped = anyTriple   ? pk::kVersionMinorTriple
                                : anyGlossy ? pk::kVersionMinorGlossy
                                            : minor;

  if (chunks.size() > std::numeric_limits<std::uint32_t>::max() ||
      strings.size() > std::numeric_limits<std::uint32_t>::max()) {
    return core::Status::invalid(
        "pack has too many objects or names for the format's 32-bit counts");
  }
  meta["pack"] = {{"format", "penumbra-pnb"},
                  {"version", std::to_string(pk::kVersionMajor) + "." + std::to_string(stamped)},
                  {"transferLayout", "(vertex*order^2 + k)*channels + c, k = l(l+1)+m"},
                  {"shBasis", "real orthonormal, Condon-Shortley phase included"},
                  {"transferQuantity", "exit radiance B = sum_k L_k T_k, T includes rho/pi"},
                  {"objects", list}};
  if (anyWavelet) {
    meta["pack"]["waveletLayout"] =
        "light-major runs of 256-row blocks (core/wavelet_sparse.h); value = qvalue*runScale";
    meta["pack"]["waveletQuantity"] =
        "B_c = albedo_c(row) * sum_j Ltilde_{j,c} Ttilde_j, Ttilde = Haar(V max(n.w,0) dOmega/pi)";
  }
  if (environment_) meta["pack"]["environment"] = environmentJson;
  if (scene_) meta["pack"]["scene"] = sceneJson;
  if (reshade_) meta["pack"]["reshade"] = reshadeJson;
  std::string metaText;
  try {
    metaText = meta.dump(2);
  } catch (const std::exception& e) {
    return core::Status::invalid(std::string("pack metadata cannot be written as JSON: ") +
                                 e.what());
  }
  chunks[0].data = metaText.data();
  chunks[0].size = metaText.size();
  chunks[0].count = static_cast<std::uint32_t>(metaText.size());
  if (metaText.size() > std::numeric_limits<std::uint32_t>::max()) {
    return core::Status::invalid("pack metadata is larger than 4 GiB");
  }
  chunks[1].data = strings.data();
  chunks[1].size = strings.size();
  chunks[1].count = static_cast<std::uint32_t>(strings.size());
  chunks[2].data = records.data();
  return emitPack(chunks, stamped, emit);
}

core::Expected<std::string> PackBuilder::serialize() const {
  std::string out;
  core::Status s = stream([&out](const void* p, std::size_t n) {
    out.append(static_cast<const char*>(p), n);
    return core::Status::ok();
  });
  if (!s) return s;
  return out;
}

core::Status PackBuilder::write(const std::string& path) const {
  return writeFileAtomic(path, [this](AtomicFileSink& sink) {
    return stream([&sink](const void* p, std::size_t n) { return sink.write(p, n); });
  });
}

}  // namespace penumbra::bake
