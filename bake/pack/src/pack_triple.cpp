// The 1.6 triple product chunks of the .pnb writer (docs/PACK_FORMAT.md "Triple product"): TVIS
// naming its object and its material's TMAT, the material's TLOB per lobe, each with THFB THSC
// THIX THVL (core/haar_rows.h); checked as the reader checks them (Ng, Ramamoorthi & Hanrahan
// 2004).
#include <penumbra/bake/pack_triple.h>

#include <cmath>
#include <cstring>
#include <string>

#include "pack_chunks.h"
#include "runtime/pack_layout.h"

namespace penumbra::bake::pack_chunks {

namespace pk = runtime::pack;

namespace {

core::Status checkRows(const core::HaarRows& r, int faceSize, std::uint64_t rows,
                       const std::string& who) {
  const auto bad = [&](const std::string& what) { return core::Status::invalid(who + " " + what); };
  if (r.faceSize != faceSize)
    return bad("is on a " + std::to_string(r.faceSize) + "-texel cube, expected " +
               std::to_string(faceSize));
  if (r.rows != rows)
    return bad("has " + std::to_string(r.rows) + " rows, expected " + std::to_string(rows));
  if (r.quantized && (r.bits < 6 || r.bits > 8))
    return bad("has " + std::to_string(r.bits) + " bits, expected 6..8");
  const std::uint64_t faces = rows * 6, nnz = r.index.size();
  if (nnz > 0xFFFFFFFFull || faces + 1 > 0xFFFFFFFFull)
    return bad("has too many rows or non-zeros for the format's 32-bit chunk counts");
  if (r.faceBegin.size() != faces + 1 ||
      (r.quantized ? r.faceScale.size() != faces || r.qvalue.size() != nnz || !r.fvalue.empty()
                   : !r.faceScale.empty() || r.fvalue.size() != nnz || !r.qvalue.empty()))
    return bad("arrays have inconsistent sizes");
  if (r.faceBegin.front() != 0 || r.faceBegin.back() != nnz)
    return bad("face offsets do not start at 0 and end at the non-zero count");
  const std::uint64_t faceN = std::uint64_t(faceSize) * std::uint64_t(faceSize);
  for (std::uint64_t k = 0; k < faces; ++k) {
    const std::uint64_t e0 = r.faceBegin[k], e1 = r.faceBegin[k + 1];
    if (e1 < e0 || e1 > nnz) return bad("face offsets decrease");
    for (std::uint64_t e = e0; e < e1; ++e)
      if (r.index[e] >= faceN || (e > e0 && r.index[e] <= r.index[e - 1]))
        return bad("non-zero " + std::to_string(e) + " has a bad in-face index");
    if (r.quantized && (e1 > e0 ? !(std::isfinite(r.faceScale[k]) && r.faceScale[k] > 0.0f)
                                : r.faceScale[k] != 0.0f))
      return bad("row " + std::to_string(k / 6) + " face " + std::to_string(k % 6) +
                 " has a scale that is not finite and > 0 (or not 0 when empty)");
  }
  const int q = r.quantized ? (1 << (r.bits - 1)) - 1 : 0;
  for (std::int8_t v : r.qvalue)
    if (v == 0 || v < -q || v > q) return bad("holds a quantized value outside ±Q or zero");
  for (float v : r.fvalue)
    if (!std::isfinite(v)) return bad("holds a non-finite value");
  return core::Status::ok();
}

std::uint32_t u32n(std::size_t v) { return static_cast<std::uint32_t>(v); }

// THFB THSC THIX THVL of `r`, their chunk indices written at `field` of `header`.
void appendRows(const core::HaarRows& r, std::string& header, std::size_t field,
                std::vector<ChunkSpec>& chunks) {
  std::uint32_t next = u32n(chunks.size());
  auto add = [&](std::size_t slot, pk::ElementType et, std::size_t count, const void* data,
                 std::size_t bytes) {
    put32(header, field + 4 * slot, next++);
    chunks.push_back({pk::kHaarArrayTypes[slot], et, u32n(count), data, bytes});
  };
  add(0, pk::ElementType::kUint64, r.faceBegin.size(), r.faceBegin.data(), r.faceBegin.size() * 8);
  if (r.quantized)
    add(pk::kHaarSlotScale, pk::ElementType::kFloat32, r.faceScale.size(), r.faceScale.data(),
        r.faceScale.size() * 4);
  else
    put32(header, field + 4 * pk::kHaarSlotScale, pk::kNoChunk);
  add(2, pk::ElementType::kUint16, r.index.size(), r.index.data(), r.index.size() * 2);
  if (r.quantized)
    add(3, pk::ElementType::kInt8, r.qvalue.size(), r.qvalue.data(), r.qvalue.size());
  else
    add(3, pk::ElementType::kFloat32, r.fvalue.size(), r.fvalue.data(), r.fvalue.size() * 4);
}

nlohmann::json rowsJson(const core::HaarRows& r) {
  return {{"rows", r.rows},
          {"values", r.quantized ? "int8" : "float32"},
          {"bits", r.quantized ? r.bits : 0},
          {"nonZeros", r.index.size()},
          {"bytes", r.bytes()}};
}

}  // namespace

core::Status checkTriple(const PackObject& o, const std::string& who) {
  if (!o.triple) return core::Status::ok();
  const PackTriple& t = *o.triple;
  const std::string tw = who + ": triple product";
  if (!t.material) return core::Status::invalid(tw + " has no material");
  const PackTripleMaterial& m = *t.material;
  if (core::Status s = core::validateBrdfTableLayout(m.layout); !s)
    return core::Status::invalid(tw + " material: " + s.message());
  if (m.lobes.empty() || m.lobes.size() > pk::kTripleMaxLobes)
    return core::Status::invalid(tw + " material has " + std::to_string(m.lobes.size()) +
                                 " lobes, expected 1..4");
  for (std::size_t l = 0; l < m.lobes.size(); ++l) {
    const core::BrdfTable& table = m.lobes[l];
    const std::string lw = tw + " material lobe " + std::to_string(l);
    if (core::Status s = core::validateBrdfLobe(table.lobe); !s)
      return core::Status::invalid(lw + ": " + s.message());
    if (table.layout.faceSize != m.layout.faceSize ||
        table.layout.normalFaceSize != m.layout.normalFaceSize ||
        table.layout.viewFaceSize != m.layout.viewFaceSize)
      return core::Status::invalid(lw + " is on another layout than its material");
    const std::uint64_t entries =
        core::brdfNormalSlots(m.layout) * core::brdfViewSlots(m.layout, table.lobe);
    if (core::Status s = checkRows(table.rows, m.layout.faceSize, entries, lw + " table"); !s)
      return s;
  }
  return checkRows(t.visibility, m.layout.faceSize, o.positions.size(), tw + " visibility");
}

nlohmann::json appendTriple(const PackObject& o, std::size_t index, TripleStorage& storage,
                            std::vector<ChunkSpec>& chunks) {
  const PackTriple& t = *o.triple;
  const PackTripleMaterial& m = *t.material;
  nlohmann::json lobes = nlohmann::json::array();
  for (const core::BrdfTable& table : m.lobes) {
    nlohmann::json j = rowsJson(table.rows);
    j["model"] = core::brdfModelName(table.lobe.model);
    lobes.push_back(j);
  }
  auto found = storage.materials.find(&m);
  if (found == storage.materials.end()) {
    storage.headers.emplace_back(pk::kTmatSize, '\0');
    std::string& mh = storage.headers.back();
    const std::uint32_t mi = u32n(chunks.size());
    put32(mh, pk::kTmatLayout, pk::kTmatLayoutVersion);
    put32(mh, pk::kTmatFaceSize, u32n(m.layout.faceSize));
    put32(mh, pk::kTmatNormalFaceSize, u32n(m.layout.normalFaceSize));
    put32(mh, pk::kTmatViewFaceSize, u32n(m.layout.viewFaceSize));
    put32(mh, pk::kTmatLobeCount, u32n(m.lobes.size()));
    for (std::uint32_t l = 0; l < pk::kTripleMaxLobes; ++l)
      put32(mh, pk::kTmatLobes + 4 * l, pk::kNoChunk);
    chunks.push_back({pk::kChunkTripleMaterial, pk::ElementType::kBytes, 1, mh.data(), mh.size()});
    for (std::size_t l = 0; l < m.lobes.size(); ++l) {
      const core::BrdfTable& table = m.lobes[l];
      storage.headers.emplace_back(pk::kTlobSize, '\0');
      std::string& lh = storage.headers.back();
      put32(mh, pk::kTmatLobes + 4 * l, u32n(chunks.size()));
      put32(lh, pk::kTlobModel, static_cast<std::uint32_t>(table.lobe.model));
      std::memcpy(&lh[pk::kTlobExponent], &table.lobe.exponent, 4);
      std::memcpy(&lh[pk::kTlobRoughness], &table.lobe.roughness, 4);
      std::memcpy(&lh[pk::kTlobF0], &table.lobe.f0, 4);
      std::memcpy(&lh[pk::kTlobTint], &table.lobe.tint[0], 12);
      put32(lh, pk::kTlobValueType,
            table.rows.quantized ? pk::kHaarValueInt8 : pk::kHaarValueFloat32);
      put32(lh, pk::kTlobBits, table.rows.quantized ? u32n(std::size_t(table.rows.bits)) : 0u);
      put32(lh, pk::kTlobEntries, table.rows.rows);
      put64(lh, pk::kTlobNonZeros, table.rows.index.size());
      chunks.push_back({pk::kChunkTripleLobe, pk::ElementType::kBytes, 1, lh.data(), lh.size()});
      appendRows(table.rows, lh, pk::kTlobChunks, chunks);
    }
    found = storage.materials.emplace(&m, mi).first;
  }
  const core::HaarRows& v = t.visibility;
  storage.headers.emplace_back(pk::kTvisSize, '\0');
  std::string& h = storage.headers.back();
  put32(h, pk::kTvisLayout, pk::kTvisLayoutVersion);
  put32(h, pk::kTvisObject, u32n(index));
  put32(h, pk::kTvisFaceSize, u32n(std::size_t(v.faceSize)));
  put32(h, pk::kTvisRows, v.rows);
  put32(h, pk::kTvisValueType, v.quantized ? pk::kHaarValueInt8 : pk::kHaarValueFloat32);
  put32(h, pk::kTvisBits, v.quantized ? u32n(std::size_t(v.bits)) : 0u);
  put32(h, pk::kTvisMaterial, found->second);
  put64(h, pk::kTvisNonZeros, v.index.size());
  chunks.push_back({pk::kChunkTripleVisibility, pk::ElementType::kBytes, 1, h.data(), h.size()});
  appendRows(v, h, pk::kTvisChunks, chunks);
  nlohmann::json j = {{"cubeSize", v.faceSize},
                      {"visibility", rowsJson(v)},
                      {"normalFaceSize", m.layout.normalFaceSize},
                      {"viewFaceSize", m.layout.viewFaceSize},
                      {"lobes", lobes}};
  return j;
}

}  // namespace penumbra::bake::pack_chunks
