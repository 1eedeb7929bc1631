// The triple product stage of the .pnb reader (docs/PACK_FORMAT.md, "Triple product (1.6)"): every
// TVIS bound to its object, its TMAT and that material's TLOBs, each with its Haar-rows arrays
// (core/haar_rows.h) checked against its header and scanned once (Ng, Ramamoorthi & Hanrahan
// 2004). Runs after every payload CRC has been verified.
#include <penumbra/core/brdf_table.h>
#include <penumbra/core/glossy_brdf.h>

#include <cmath>
#include <cstring>
#include <map>
#include <string>

#include "runtime/pack_parser.h"

namespace penumbra::runtime {

static_assert(static_cast<std::uint32_t>(core::BrdfModel::kLambert) == 0 &&
              static_cast<std::uint32_t>(core::BrdfModel::kGgx) == 2);

core::Status PackParser::bindHaarRows(const std::string& who, std::uint64_t chunkField,
                                      int faceSize, std::uint32_t rows, std::uint32_t valueType,
                                      std::uint32_t bits, std::uint64_t nonZeros,
                                      core::HaarRowsView& out) {
  if (valueType != pack::kHaarValueFloat32 && valueType != pack::kHaarValueInt8) {
    return fail(who + " has value type " + std::to_string(valueType) +
                ", expected 0 (float32) or 1 (int8); file corrupt");
  }
  const bool quantized = valueType == pack::kHaarValueInt8;
  if (quantized ? (bits < 6 || bits > 8) : bits != 0) {
    return fail(who + " has " + std::to_string(bits) + " bits for " +
                (quantized ? "int8 values (expected 6..8)" : "float values (expected 0)") +
                "; file corrupt");
  }
  if (nonZeros > 0xFFFFFFFFull) {
    return fail(who + " has " + std::to_string(nonZeros) +
                " non-zeros, more than a chunk can count; file corrupt");
  }
  const std::uint64_t faces = std::uint64_t{rows} * 6;
  struct Want {
    bool present;
    pack::ElementType type;
    std::uint64_t count, bytes;
  };
  const Want want[pack::kHaarArrayCount] = {
      {true, pack::ElementType::kUint64, faces + 1, (faces + 1) * 8},
      {quantized, pack::ElementType::kFloat32, faces, faces * 4},
      {true, pack::ElementType::kUint16, nonZeros, nonZeros * 2},
      {true, quantized ? pack::ElementType::kInt8 : pack::ElementType::kFloat32, nonZeros,
       nonZeros * (quantized ? 1 : 4)}};
  const unsigned char* arrays[pack::kHaarArrayCount] = {};
  for (std::size_t k = 0; k < pack::kHaarArrayCount; ++k) {
    const std::uint32_t index = u32(chunkField + 4 * k);
    const std::string slot = typeName(pack::kHaarArrayTypes[k]);
    if (!want[k].present) {
      if (index != pack::kNoChunk) {
        return fail(who + " has float values but names a " + slot + " chunk; file corrupt");
      }
      continue;
    }
    if (want[k].count > 0xFFFFFFFFull) {
      return fail(who + " has " + std::to_string(rows) + " rows, more than a chunk can count" +
                  "; file corrupt");
    }
    std::size_t ai = 0;
    if (core::Status s = bindChunk(index, pack::kHaarArrayTypes[k], who, ai); !s) return s;
    const Chunk& a = chunks_[ai];
    if (a.elementType() != want[k].type || a.count != want[k].count || a.size != want[k].bytes) {
      return fail(who + ": its " + slot + " chunk holds " + std::to_string(a.size) + " bytes for " +
                  std::to_string(a.count) + " elements of type " +
                  std::to_string(a.flags & pack::kElementTypeMask) + ", expected " +
                  std::to_string(want[k].bytes) + " bytes for " + std::to_string(want[k].count) +
                  " of type " + std::to_string(static_cast<std::uint32_t>(want[k].type)) +
                  "; file corrupt");
    }
    arrays[k] = d_ + a.offset;
  }
  // Contents. Chunks are 64-byte aligned and the buffer 4-byte aligned; u64 reads go through
  // memcpy, the rest are naturally aligned.
  auto begin = [&](std::uint64_t k) {
    std::uint64_t v;
    std::memcpy(&v, arrays[0] + 8 * k, 8);
    return v;
  };
  const std::uint64_t faceN = std::uint64_t(faceSize) * std::uint64_t(faceSize);
  const int q = quantized ? (1 << (bits - 1)) - 1 : 0;
  const auto* index = reinterpret_cast<const std::uint16_t*>(arrays[2]);
  const auto* scale = reinterpret_cast<const float*>(arrays[1]);
  if (begin(0) != 0 || begin(faces) != nonZeros) {
    return fail(who + ": face offsets start at " + std::to_string(begin(0)) + " and end at " +
                std::to_string(begin(faces)) + ", expected 0 and " + std::to_string(nonZeros) +
                "; file corrupt");
  }
  for (std::uint64_t k = 0; k < faces; ++k) {
    const std::uint64_t e0 = begin(k), e1 = begin(k + 1);
    if (e1 < e0 || e1 > nonZeros) {
      return fail(who + ": row " + std::to_string(k / 6) + " face " + std::to_string(k % 6) +
                  " spans non-zeros " + std::to_string(e0) + ".." + std::to_string(e1) +
                  ", not increasing within " + std::to_string(nonZeros) + "; file corrupt");
    }
    for (std::uint64_t e = e0; e < e1; ++e) {
      if (index[e] >= faceN || (e > e0 && index[e] <= index[e - 1])) {
        return fail(who + ": non-zero " + std::to_string(e) + " has in-face index " +
                    std::to_string(index[e]) + " (" + std::to_string(faceN) +
                    " per face, increasing within a face); file corrupt");
      }
    }
    if (quantized) {
      const float s = scale[k];
      if (e1 > e0 ? !(std::isfinite(s) && s > 0.0f) : s != 0.0f) {
        return fail(who + ": row " + std::to_string(k / 6) + " face " + std::to_string(k % 6) +
                    " has scale " + std::to_string(s) +
                    " (finite and > 0 with non-zeros, 0 without); file corrupt");
      }
    }
  }
  for (std::uint64_t e = 0; e < nonZeros; ++e) {
    if (quantized) {
      const int v = static_cast<std::int8_t>(arrays[3][e]);
      if (v == 0 || v < -q || v > q) {
        return fail(who + ": value " + std::to_string(e) + " is " + std::to_string(v) +
                    ", outside ±" + std::to_string(q) + " or zero; file corrupt");
      }
    } else {
      float v;
      std::memcpy(&v, arrays[3] + 4 * e, 4);
      if (!std::isfinite(v)) {
        return fail(who + ": value " + std::to_string(e) + " is not finite; file corrupt");
      }
    }
  }
  out.faceSize = faceSize;
  out.rows = rows;
  out.quantized = quantized;
  out.bits = quantized ? int(bits) : 0;
  out.nonZeros = std::size_t(nonZeros);
  out.faceBegin = reinterpret_cast<const std::uint64_t*>(arrays[0]);
  out.faceScale = quantized ? scale : nullptr;
  out.index = index;
  out.qvalue = quantized ? reinterpret_cast<const std::int8_t*>(arrays[3]) : nullptr;
  out.fvalue = quantized ? nullptr : reinterpret_cast<const float*>(arrays[3]);
  return core::Status::ok();
}

core::Status PackParser::parseTriple(PackView& view) {
  view.triple_.assign(view.objects_.size(), PackView::TripleView{});
  std::map<std::size_t, TripleMaterialView> materials;  // by TMAT chunk, parsed once
  for (std::size_t ci = 0; ci < chunks_.size(); ++ci) {
    if (chunks_[ci].type != pack::kChunkTripleVisibility) continue;
    const Chunk& hc = chunks_[ci];
    std::string who = "triple product visibility (chunk " + std::to_string(ci) + ")";
    if (hc.elementType() != pack::ElementType::kBytes || hc.size != pack::kTvisSize ||
        hc.count != 1) {
      return fail(who + " is not one 64-byte TVIS header; file corrupt");
    }
    const std::uint64_t h = hc.offset;
    if (u32(h + pack::kTvisLayout) != pack::kTvisLayoutVersion) {
      return fail(who + " has layout version " + std::to_string(u32(h + pack::kTvisLayout)) +
                  ", expected " + std::to_string(pack::kTvisLayoutVersion) + "; file corrupt");
    }
    const std::uint32_t object = u32(h + pack::kTvisObject);
    if (object >= view.objects_.size()) {
      return fail(who + " names object " + std::to_string(object) + " but the pack has " +
                  std::to_string(view.objects_.size()) + "; file corrupt");
    }
    const PackObjectInfo& info = view.objects_[object].info;
    who = "object '" + std::string(info.name) + "''s triple product visibility";
    PackView::TripleView& t = view.triple_[object];
    if (t.visibility.faceSize > 0) return fail(who + " is given twice; file corrupt");
    if (u32(h + pack::kTvisReserved0) != 0) {
      return fail(who + " has non-zero reserved header bytes; file corrupt");
    }
    for (std::size_t k = pack::kTvisReserved; k < pack::kTvisSize; ++k) {
      if (d_[h + k] != 0) return fail(who + " has non-zero reserved header bytes; file corrupt");
    }
    const std::uint32_t n = u32(h + pack::kTvisFaceSize), rows = u32(h + pack::kTvisRows);
    if (n < 1 || n > pack::kTripleMaxFace || (n & (n - 1)) != 0) {
      return fail(who + " has cube face size " + std::to_string(n) +
                  ", not a power of two in 1..256; file corrupt");
    }
    if (rows != info.vertexCount) {
      return fail(who + " has " + std::to_string(rows) + " rows but the object has " +
                  std::to_string(info.vertexCount) + " vertices; file corrupt");
    }
    core::HaarRowsView vis;
    if (core::Status s =
            bindHaarRows(who, h + pack::kTvisChunks, int(n), rows, u32(h + pack::kTvisValueType),
                         u32(h + pack::kTvisBits), u64(h + pack::kTvisNonZeros), vis);
        !s)
      return s;
    // Its material: parsed the first time an object names it.
    std::size_t mc = 0;
    if (core::Status s =
            bindChunk(u32(h + pack::kTvisMaterial), pack::kChunkTripleMaterial, who, mc);
        !s)
      return s;
    auto found = materials.find(mc);
    if (found == materials.end()) {
      const Chunk& m = chunks_[mc];
      const std::string mwho = "triple product material (chunk " + std::to_string(mc) + ")";
      if (m.elementType() != pack::ElementType::kBytes || m.size != pack::kTmatSize ||
          m.count != 1) {
        return fail(mwho + " is not one 64-byte TMAT record; file corrupt");
      }
      const std::uint64_t mh = m.offset;
      if (u32(mh + pack::kTmatLayout) != pack::kTmatLayoutVersion) {
        return fail(mwho + " has layout version " + std::to_string(u32(mh + pack::kTmatLayout)) +
                    ", expected " + std::to_string(pack::kTmatLayoutVersion) + "; file corrupt");
      }
      for (std::size_t k = pack::kTmatReserved; k < pack::kTmatSize; ++k) {
        if (d_[mh + k] != 0) {
          return fail(mwho + " has non-zero reserved bytes; file corrupt");
        }
      }
      TripleMaterialView mat;
      mat.layout.faceSize = int(u32(mh + pack::kTmatFaceSize));
      mat.layout.normalFaceSize = int(u32(mh + pack::kTmatNormalFaceSize));
      mat.layout.viewFaceSize = int(u32(mh + pack::kTmatViewFaceSize));
      if (u32(mh + pack::kTmatFaceSize) > pack::kTripleMaxFace ||
          u32(mh + pack::kTmatNormalFaceSize) > 64 || u32(mh + pack::kTmatViewFaceSize) > 64) {
        return fail(mwho + " has sizes out of range; file corrupt");
      }
      if (core::Status s = core::validateBrdfTableLayout(mat.layout); !s) {
        return fail(mwho + ": " + s.message() + "; file corrupt");
      }
      const std::uint32_t lobes = u32(mh + pack::kTmatLobeCount);
      if (lobes < 1 || lobes > pack::kTripleMaxLobes) {
        return fail(mwho + " has " + std::to_string(lobes) + " lobes, expected 1..4; file corrupt");
      }
      for (std::uint32_t l = 0; l < pack::kTripleMaxLobes; ++l) {
        const std::uint32_t li = u32(mh + pack::kTmatLobes + 4 * l);
        if (l >= lobes) {
          if (li != pack::kNoChunk) {
            return fail(mwho + " names lobe slot " + std::to_string(l) + " beyond its " +
                        std::to_string(lobes) + " lobes; file corrupt");
          }
          continue;
        }
        const std::string lwho = mwho + "'s lobe " + std::to_string(l);
        std::size_t lc = 0;
        if (core::Status s = bindChunk(li, pack::kChunkTripleLobe, mwho, lc); !s) return s;
        const Chunk& lr = chunks_[lc];
        if (lr.elementType() != pack::ElementType::kBytes || lr.size != pack::kTlobSize ||
            lr.count != 1) {
          return fail(lwho + " is not one 64-byte TLOB record; file corrupt");
        }
        const std::uint64_t lh = lr.offset;
        core::BrdfLobe lobe;
        const std::uint32_t model = u32(lh + pack::kTlobModel);
        lobe.model = static_cast<core::BrdfModel>(model);
        std::memcpy(&lobe.exponent, d_ + lh + pack::kTlobExponent, 4);
        std::memcpy(&lobe.roughness, d_ + lh + pack::kTlobRoughness, 4);
        std::memcpy(&lobe.f0, d_ + lh + pack::kTlobF0, 4);
        std::memcpy(&lobe.tint[0], d_ + lh + pack::kTlobTint, 12);
        if (core::Status s = core::validateBrdfLobe(lobe); !s) {
          return fail(lwho + ": " + s.message() + "; file corrupt");
        }
        const std::uint64_t entries =
            core::brdfNormalSlots(mat.layout) * core::brdfViewSlots(mat.layout, lobe);
        if (u32(lh + pack::kTlobEntries) != entries) {
          return fail(lwho + " has " + std::to_string(u32(lh + pack::kTlobEntries)) +
                      " entries, its layout " + std::to_string(entries) + "; file corrupt");
        }
        core::HaarRowsView table;
        if (core::Status s =
                bindHaarRows(lwho, lh + pack::kTlobChunks, mat.layout.faceSize,
                             std::uint32_t(entries), u32(lh + pack::kTlobValueType),
                             u32(lh + pack::kTlobBits), u64(lh + pack::kTlobNonZeros), table);
            !s)
          return s;
        mat.lobes.push_back(lobe);
        mat.tables.push_back(table);
      }
      found = materials.emplace(mc, std::move(mat)).first;
    }
    if (found->second.layout.faceSize != int(n)) {
      return fail(who + " is on a " + std::to_string(n) + "-texel cube but its material's tables " +
                  "on " + std::to_string(found->second.layout.faceSize) + "; file corrupt");
    }
    t.visibility = vis;
    t.material = found->second;
  }
  return core::Status::ok();
}

}  // namespace penumbra::runtime
