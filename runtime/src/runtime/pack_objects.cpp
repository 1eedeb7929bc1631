// The object stages of the .pnb reader (docs/PACK_FORMAT.md, checks 5 and 8): every OBJS record
// bound to its VPOS, VNRM, INDX and TRSF chunks (and its WVLT and MATL) with consistent counts,
// unique names, then the contents (finite values, indices < vertex count), each shared chunk
// scanned once.
#include <penumbra/core/sh.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "runtime/pack_parser.h"

namespace penumbra::runtime {

core::Status PackParser::parseObjects(PackView& view) {
  const Chunk& objs = chunks_[objsChunk_];
  const Chunk& strs = chunks_[strsChunk_];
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
  materialChunkOf_.assign(static_cast<std::size_t>(count), {SIZE_MAX, SIZE_MAX, SIZE_MAX});
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint64_t r = objs.offset + i * stride;
    PackView::Object& o = view.objects_[i];
    PackObjectInfo& info = o.info;
    const std::uint32_t nameOffset = u32(r + pack::kObjectNameOffset),
                        nameLength = u32(r + pack::kObjectNameLength);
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
    info.vertexCount = u32(r + pack::kObjectVertexCount);
    info.triangleCount = u32(r + pack::kObjectTriangleCount);
    info.order = u32(r + pack::kObjectOrder);
    info.channels = u32(r + pack::kObjectChannels);
    const std::uint32_t storage = u32(r + pack::kObjectStorage);
    const std::uint32_t flags = u32(r + pack::kObjectFlags);
    info.albedoInTransfer = (flags & pack::kObjectFlagAlbedoInTransfer) != 0;
    std::memcpy(info.worldFromObject, d_ + r + pack::kObjectWorldFromObject,
                sizeof info.worldFromObject);
    std::memcpy(info.albedo, d_ + r + pack::kObjectAlbedo, sizeof info.albedo);
    for (double m : info.worldFromObject) {
      if (!std::isfinite(m)) return fail(owner + " has a non-finite world transform; file corrupt");
    }
    for (float a : info.albedo) {
      if (!std::isfinite(a)) return fail(owner + " has a non-finite albedo; file corrupt");
    }
    const std::uint32_t chunkPos = u32(r + pack::kObjectPositionsChunk),
                        chunkNrm = u32(r + pack::kObjectNormalsChunk),
                        chunkIdx = u32(r + pack::kObjectIndicesChunk),
                        chunkTrs = u32(r + pack::kObjectTransferChunk);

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

    if ((flags & pack::kObjectFlagWavelet) != 0) {
      if (core::Status s = parseWavelet(i, u32(r + pack::kObjectWaveletChunk), owner, o); !s) {
        return s;
      }
    }
    const std::uint32_t chunkMat = u32(r + pack::kObjectMaterialChunk);
    if ((flags & pack::kObjectFlagMaterial) != 0) {
      if (core::Status s = parseMaterial(i, chunkMat, owner, o); !s) return s;
    } else if (chunkMat != 0) {
      return fail(owner + " names chunk " + std::to_string(chunkMat) +
                  " for a material but its record's material flag is clear; file corrupt");
    }

    if (chunkTrs == pack::kNoChunk) {
      if (info.order != 0 || info.channels != 0) {
        return fail(owner + " has SH order " + std::to_string(info.order) + " and " +
                    std::to_string(info.channels) + " channels but no TRSF chunk; file corrupt");
      }
      info.storage = TransferStorage::kFloat32;
      continue;
    }
    if (info.order < 1 || info.order > std::uint32_t{core::kMaxShOrder}) {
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
    const Chunk& t = chunks_[ci];
    const pack::ElementType want = info.storage == TransferStorage::kFloat16
                                       ? pack::ElementType::kFloat16
                                       : pack::ElementType::kFloat32;
    if (t.elementType() != want) {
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
    Chunk& pos = chunks_[chunkOf_[oi][0]];
    Chunk& nrm = chunks_[chunkOf_[oi][1]];
    Chunk& idx = chunks_[chunkOf_[oi][2]];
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
    if (info.hasTexture) {
      if (core::Status s = checkMaterialContents(oi, o, owner); !s) return s;
    }
    if (!o.transfer) continue;
    Chunk& trs = chunks_[chunkOf_[oi][3]];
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

}  // namespace penumbra::runtime
