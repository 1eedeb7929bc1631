// The re-shading stage of the .pnb reader (docs/PACK_FORMAT.md, "Parameterized re-shading (1.4)"):
// the RSHH header bound to its nine arrays, their element types and counts checked, then the
// expression checked by the routine the bake runs too (runtime::validateReshade) and against the
// pack's objects (one row per vertex, editable objects in range, each at most once).
#include <penumbra/runtime/reshade.h>

#include <string>
#include <vector>

#include "runtime/pack_parser.h"

namespace penumbra::runtime {

core::Status PackParser::parseReshade(PackView& view) {
  if (reshadeChunk_ == SIZE_MAX) return core::Status::ok();
  const Chunk& hc = chunks_[reshadeChunk_];
  const std::string who = "the re-shading expression";
  if (hc.elementType() != pack::ElementType::kBytes || hc.size != pack::kRshhSize ||
      hc.count != 1) {
    return fail(who + ": its RSHH chunk is not one 96-byte header; file corrupt");
  }
  const std::uint64_t h = hc.offset;
  if (u32(h + pack::kRshhLayout) != pack::kRshhLayoutVersion) {
    return fail(who + " has layout version " + std::to_string(u32(h + pack::kRshhLayout)) +
                ", expected " + std::to_string(pack::kRshhLayoutVersion) + "; file corrupt");
  }
  ReshadeView v;
  v.order = u32(h + pack::kRshhOrder);
  v.channels = u32(h + pack::kRshhChannels);
  v.bounces = u32(h + pack::kRshhBounces);
  v.variables = u32(h + pack::kRshhVariables);
  v.monomials = u32(h + pack::kRshhMonomials);
  v.signatures = u32(h + pack::kRshhSignatures);
  v.objects = u32(h + pack::kRshhObjects);
  v.rows = u32(h + pack::kRshhRows);
  const std::uint64_t coefficients = u64(h + pack::kRshhCoefficients);
  std::uint64_t vertices = 0;
  for (const PackView::Object& o : view.objects_) vertices += o.info.vertexCount;
  if (v.objects != view.objects_.size() || v.rows != vertices) {
    return fail(who + " covers " + std::to_string(v.objects) + " objects and " +
                std::to_string(v.rows) + " rows, the pack has " +
                std::to_string(view.objects_.size()) + " objects and " + std::to_string(vertices) +
                " vertices; file corrupt");
  }
  if (v.variables == 0 || v.monomials == 0 || v.signatures == 0 || v.rows == 0 ||
      coefficients > 0xFFFFFFFFull || u32(h + pack::kRshhPad) != 0) {
    return fail(who + " has no variables, monomials, signatures or rows, or too many " +
                "coefficients; file corrupt");
  }
  for (std::size_t k = pack::kRshhReserved; k < pack::kRshhSize; ++k) {
    if (d_[h + k] != 0) return fail(who + " has non-zero reserved header bytes; file corrupt");
  }
  // Expected counts; SIZE_MAX: any (the signature monomials, checked by validateReshade).
  const std::uint64_t counts[pack::kRshhArrayCount] = {
      v.variables, 3ull * v.variables, v.monomials, v.monomials, v.signatures + 1ull,
      UINT64_MAX,  v.objects + 1ull,   v.rows,      coefficients};
  const void* arrays[pack::kRshhArrayCount] = {};
  std::uint64_t signatureMonomials = 0;
  for (std::size_t k = 0; k < pack::kRshhArrayCount; ++k) {
    const std::uint32_t type = pack::kRshhArrayTypes[k];
    std::size_t ci = 0;
    if (core::Status s = bindChunk(u32(h + pack::kRshhChunks + 4 * k), type, who, ci); !s) {
      return s;
    }
    const Chunk& c = chunks_[ci];
    const bool isFloat =
        type == pack::kChunkReshadeVariableAlbedo || type == pack::kChunkReshadeCoefficients;
    const pack::ElementType et = isFloat ? pack::ElementType::kFloat32 : pack::ElementType::kUint32;
    if (c.elementType() != et || c.size != std::uint64_t{c.count} * 4 ||
        (counts[k] != UINT64_MAX && c.count != counts[k])) {
      return fail(who + ": its " + typeName(type) + " chunk holds " + std::to_string(c.count) +
                  " elements in " + std::to_string(c.size) + " bytes, expected " +
                  (counts[k] == UINT64_MAX ? std::string("any") : std::to_string(counts[k])) +
                  (isFloat ? " float32" : " uint32") + "; file corrupt");
    }
    if (counts[k] == UINT64_MAX) signatureMonomials = c.count;
    arrays[k] = d_ + c.offset;
  }
  v.variableObject = static_cast<const std::uint32_t*>(arrays[0]);
  v.variableAlbedo = static_cast<const float*>(arrays[1]);
  v.monomialParent = static_cast<const std::uint32_t*>(arrays[2]);
  v.monomialVariable = static_cast<const std::uint32_t*>(arrays[3]);
  v.signatureBegin = static_cast<const std::uint32_t*>(arrays[4]);
  v.signatureMonomials = static_cast<const std::uint32_t*>(arrays[5]);
  v.objectRowBegin = static_cast<const std::uint32_t*>(arrays[6]);
  v.rowSignature = static_cast<const std::uint32_t*>(arrays[7]);
  v.coefficients = static_cast<const float*>(arrays[8]);
  v.coefficientCount = static_cast<std::size_t>(coefficients);
  // validateReshade reads signatureMonomials[0, signatureBegin[signatures]): bound it first.
  if (v.signatureBegin[v.signatures] != signatureMonomials) {
    return fail(who + "'s signatures end at " + std::to_string(v.signatureBegin[v.signatures]) +
                ", its RSSM chunk holds " + std::to_string(signatureMonomials) + "; file corrupt");
  }
  for (std::size_t s = 0; s < v.signatures; ++s) {
    if (v.signatureBegin[s + 1] > signatureMonomials) {
      return fail(who + "'s signature " + std::to_string(s) + " ends past its RSSM chunk; " +
                  "file corrupt");
    }
  }
  if (core::Status s = validateReshade(v); !s) return fail(s.message() + "; file corrupt");
  for (std::size_t o = 0; o < v.objects; ++o) {
    if (v.objectRowBegin[o + 1] - v.objectRowBegin[o] != view.objects_[o].info.vertexCount) {
      return fail(who + " gives object " + std::to_string(o) + " " +
                  std::to_string(v.objectRowBegin[o + 1] - v.objectRowBegin[o]) + " rows for its " +
                  std::to_string(view.objects_[o].info.vertexCount) + " vertices; file corrupt");
    }
  }
  std::vector<std::uint8_t> seen(v.objects, 0);
  for (std::size_t e = 0; e < v.variables; ++e) {
    if (v.variableObject[e] >= v.objects || seen[v.variableObject[e]]++) {
      return fail(who + "'s variable " + std::to_string(e) + " names object " +
                  std::to_string(v.variableObject[e]) +
                  " (out of range or editable twice); file corrupt");
    }
  }
  view.reshade_ = v;
  return core::Status::ok();
}

}  // namespace penumbra::runtime
