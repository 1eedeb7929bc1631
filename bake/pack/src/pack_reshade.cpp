// The 1.4 re-shading chunks of the pack writer (docs/PACK_FORMAT.md, "Parameterized re-shading"):
// RSHH and its nine arrays, written straight from the expression's vectors.
#include <string>

#include "pack_chunks.h"

namespace penumbra::bake::pack_chunks {

namespace pk = runtime::pack;

core::Status checkReshade(const runtime::ReshadeData& d,
                          const std::vector<std::uint64_t>& vertices) {
  const auto bad = [](const std::string& what) {
    return core::Status::invalid("pack re-shading expression " + what);
  };
  if (core::Status s = runtime::validateReshade(runtime::viewOf(d)); !s) return s;
  if (d.objectRowBegin.size() != vertices.size() + 1)
    return bad("covers " + std::to_string(d.objectRowBegin.size() - 1) + " objects, the pack has " +
               std::to_string(vertices.size()));
  for (std::size_t o = 0; o < vertices.size(); ++o)
    if (d.objectRowBegin[o + 1] - d.objectRowBegin[o] != vertices[o])
      return bad("gives object " + std::to_string(o) + " a row count other than its vertices");
  if (d.variableObject.empty() || d.rowSignature.empty())
    return bad("has no editable object or no rows");
  std::vector<std::uint8_t> seen(vertices.size(), 0);
  for (std::uint32_t o : d.variableObject)
    if (o >= vertices.size() || seen[o]++)
      return bad("names object " + std::to_string(o) + " out of range or twice");
  if (d.coefficients.size() > 0xFFFFFFFFull || d.signatureMonomials.size() > 0xFFFFFFFFull)
    return bad("has more values than the format's 32-bit chunk counts");
  return core::Status::ok();
}

nlohmann::json appendReshade(const runtime::ReshadeData& d, std::string& header,
                             std::vector<ChunkSpec>& chunks) {
  header.assign(pk::kRshhSize, '\0');
  const auto u32n = [](std::size_t v) { return static_cast<std::uint32_t>(v); };
  put32(header, pk::kRshhLayout, pk::kRshhLayoutVersion);
  put32(header, pk::kRshhOrder, d.order);
  put32(header, pk::kRshhChannels, d.channels);
  put32(header, pk::kRshhBounces, d.bounces);
  put32(header, pk::kRshhVariables, u32n(d.variableObject.size()));
  put32(header, pk::kRshhMonomials, u32n(d.monomialParent.size()));
  put32(header, pk::kRshhSignatures, u32n(d.signatureBegin.size() - 1));
  put32(header, pk::kRshhObjects, u32n(d.objectRowBegin.size() - 1));
  put32(header, pk::kRshhRows, u32n(d.rowSignature.size()));
  put64(header, pk::kRshhCoefficients, d.coefficients.size());
  std::uint32_t next = static_cast<std::uint32_t>(chunks.size()) + 1;
  chunks.push_back({pk::kChunkReshade, pk::ElementType::kBytes, 1, header.data(), header.size()});
  const auto addU32 = [&](std::size_t slot, const std::vector<std::uint32_t>& a) {
    put32(header, pk::kRshhChunks + 4 * slot, next++);
    chunks.push_back({pk::kRshhArrayTypes[slot], pk::ElementType::kUint32, u32n(a.size()), a.data(),
                      a.size() * 4});
  };
  const auto addF32 = [&](std::size_t slot, const std::vector<float>& a) {
    put32(header, pk::kRshhChunks + 4 * slot, next++);
    chunks.push_back({pk::kRshhArrayTypes[slot], pk::ElementType::kFloat32, u32n(a.size()),
                      a.data(), a.size() * 4});
  };
  addU32(0, d.variableObject);
  addF32(1, d.variableAlbedo);
  addU32(2, d.monomialParent);
  addU32(3, d.monomialVariable);
  addU32(4, d.signatureBegin);
  addU32(5, d.signatureMonomials);
  addU32(6, d.objectRowBegin);
  addU32(7, d.rowSignature);
  addF32(8, d.coefficients);
  return {
      {"order", d.order},
      {"channels", d.channels},
      {"bounces", d.bounces},
      {"editableObjects", d.variableObject},
      {"monomials", d.monomialParent.size()},
      {"signatures", d.signatureBegin.size() - 1},
      {"terms", d.coefficients.size() / (std::size_t{d.order} * d.order * d.channels)},
      {"quantity", "T_(i,c)(v) = sum_t C_(t,i,c)(v) * M_(t,c), M = product of editable albedos"}};
}

}  // namespace penumbra::bake::pack_chunks
