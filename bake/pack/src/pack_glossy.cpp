// The 1.5 glossy-transfer chunks of the .pnb writer (docs/PACK_FORMAT.md "Glossy transfer"): GLSH
// naming its object, then GMTX or GCLU GBAS GWGT (GWSC); checked as the reader checks them.
#include <penumbra/bake/pack_glossy.h>

#include <cmath>
#include <cstring>
#include <string>

#include "pack_chunks.h"
#include "runtime/pack_layout.h"
#include "runtime/pack_validate.h"

namespace penumbra::bake {

namespace pk = runtime::pack;

runtime::GlossyTransferMode glossyModeOf(PrtMode mode) {
  return mode == PrtMode::kUnshadowed ? runtime::GlossyTransferMode::kUnshadowed
         : mode == PrtMode::kShadowed ? runtime::GlossyTransferMode::kShadowed
                                      : runtime::GlossyTransferMode::kInterreflected;
}

PackGlossy packGlossyMatrices(const GlossyResult& bake, std::size_t object,
                              const runtime::GlossyMaterial& material) {
  PackGlossy g;
  g.order = bake.order;
  g.channels = bake.channels;
  g.mode = glossyModeOf(bake.mode);
  g.material = material;
  g.storage = runtime::GlossyStorage::kMatrices;
  g.matrices = bake.objects[object].matrices;
  return g;
}

PackGlossy packGlossyCpca(const GlossyResult& bake, CpcaResult cpca,
                          const runtime::GlossyMaterial& material) {
  PackGlossy g;
  g.order = bake.order;
  g.channels = bake.channels;
  g.mode = glossyModeOf(bake.mode);
  g.material = material;
  g.storage = runtime::GlossyStorage::kCpca;
  g.clusters = std::uint32_t(cpca.clusters);
  g.vectors = std::uint32_t(cpca.vectors);
  g.weightType = cpca.weightStorage == CpcaWeights::kInt16 ? runtime::GlossyWeightType::kInt16
                                                           : runtime::GlossyWeightType::kFloat32;
  g.clusterOf = std::move(cpca.clusterOf);
  g.basis = std::move(cpca.basis);
  if (g.weightType == runtime::GlossyWeightType::kInt16) {
    g.qweights = std::move(cpca.qweights);
    g.weightScale = std::move(cpca.weightScale);
  } else {
    g.weights = std::move(cpca.weights);
  }
  g.compressionError = float(cpca.relativeError);
  return g;
}

runtime::GlossyTransferView viewOf(const PackGlossy& g, std::uint32_t vertices) {
  runtime::GlossyTransferView v;
  v.order = g.order;
  v.channels = g.channels;
  v.vertices = vertices;
  v.storage = g.storage;
  v.mode = g.mode;
  v.material = g.material;
  v.matrices = g.matrices.empty() ? nullptr : g.matrices.data();
  v.clusters = g.clusters;
  v.vectors = g.vectors;
  v.weightType = g.weightType;
  v.clusterOf = g.clusterOf.empty() ? nullptr : g.clusterOf.data();
  v.basis = g.basis.empty() ? nullptr : g.basis.data();
  v.weightsFloat32 = g.weights.empty() ? nullptr : g.weights.data();
  v.weightsInt16 = g.qweights.empty() ? nullptr : g.qweights.data();
  v.weightScale = g.weightScale.empty() ? nullptr : g.weightScale.data();
  v.compressionError = g.compressionError;
  return v;
}

namespace pack_chunks {

core::Status checkGlossy(const PackObject& o, const std::string& who) {
  if (!o.glossy) return core::Status::ok();
  const PackGlossy& g = *o.glossy;
  const auto bad = [&](const std::string& what) {
    return core::Status::invalid(who + ": glossy transfer " + what);
  };
  if (g.order < 2 || g.order > int(pk::kMaxGlossyOrder) || (g.channels != 1 && g.channels != 3))
    return bad("has order " + std::to_string(g.order) + " and " + std::to_string(g.channels) +
               " channels (expected 2..6 and 1 or 3)");
  const std::uint64_t v = o.positions.size(),
                      d = std::uint64_t(g.order) * g.order * g.order * g.order * g.channels;
  const auto finite = [](const std::vector<float>& a) {
    for (float x : a)
      if (!std::isfinite(x)) return false;
    return true;
  };
  if (g.storage == runtime::GlossyStorage::kMatrices) {
    if (g.matrices.size() != v * d)
      return bad("holds " + std::to_string(g.matrices.size()) + " matrix values for " +
                 std::to_string(v) + " vertices × " + std::to_string(d));
    if (!finite(g.matrices)) return bad("holds a non-finite matrix value");
    if (g.clusters != 0 || g.vectors != 0)
      return bad("has clusters or vectors with whole matrices");
  } else {
    const bool int16 = g.weightType == runtime::GlossyWeightType::kInt16;
    if (g.clusters < 1 || g.clusters > std::max<std::uint64_t>(1, v) ||
        g.vectors > pk::kMaxGlossyVectors)
      return bad("has " + std::to_string(g.clusters) + " clusters and " +
                 std::to_string(g.vectors) + " vectors (expected 1..vertices and 0..64)");
    if (g.clusterOf.size() != v ||
        g.basis.size() != std::uint64_t(g.clusters) * (g.vectors + 1) * d ||
        (int16
             ? (g.qweights.size() != v * g.vectors ||
                g.weightScale.size() != std::uint64_t(g.clusters) * g.vectors || !g.weights.empty())
             : (g.weights.size() != v * g.vectors || !g.qweights.empty() ||
                !g.weightScale.empty())))
      return bad("arrays have inconsistent sizes");
    for (std::uint32_t c : g.clusterOf)
      if (c >= g.clusters)
        return bad("puts a vertex in cluster " + std::to_string(c) + " of " +
                   std::to_string(g.clusters));
    if (!finite(g.basis) || !finite(g.weights) || !finite(g.weightScale))
      return bad("holds a non-finite value");
    for (std::int16_t q : g.qweights)
      if (q == -32768) return bad("holds an int16 weight of -32768 (outside ±32767)");
  }
  if (o.positions.size() > 0xFFFFFFFFull) return bad("has too many vertices");
  const runtime::GlossyTransferView view = viewOf(g, std::uint32_t(v));
  if (core::Status s = runtime::pack::validateGlossy(view); !s) return bad(s.message());
  return core::Status::ok();
}

nlohmann::json appendGlossy(const PackObject& o, std::size_t index,
                            std::deque<std::string>& headers, std::vector<ChunkSpec>& chunks) {
  const PackGlossy& g = *o.glossy;
  const bool cpca = g.storage == runtime::GlossyStorage::kCpca;
  const bool int16 = cpca && g.weightType == runtime::GlossyWeightType::kInt16;
  const auto v = static_cast<std::uint32_t>(o.positions.size());
  headers.emplace_back(pk::kGlshSize, '\0');
  std::string& h = headers.back();
  put32(h, pk::kGlshLayout, pk::kGlshLayoutVersion);
  put32(h, pk::kGlshObject, static_cast<std::uint32_t>(index));
  put32(h, pk::kGlshOrder, std::uint32_t(g.order));
  put32(h, pk::kGlshChannels, std::uint32_t(g.channels));
  put32(h, pk::kGlshStorage, static_cast<std::uint32_t>(g.storage));
  put32(h, pk::kGlshVertices, v);
  put32(h, pk::kGlshClusters, cpca ? g.clusters : 0u);
  put32(h, pk::kGlshVectors, cpca ? g.vectors : 0u);
  put32(h, pk::kGlshWeightType, cpca ? static_cast<std::uint32_t>(g.weightType) : 0u);
  put32(h, pk::kGlshMode, static_cast<std::uint32_t>(g.mode));
  put32(h, pk::kGlshLobe, static_cast<std::uint32_t>(g.material.lobe));
  std::memcpy(&h[pk::kGlshLobeParameter], &g.material.parameter, 4);
  std::memcpy(&h[pk::kGlshSpecular], g.material.specular, 12);
  const float error = cpca ? g.compressionError : 0.0f;
  std::memcpy(&h[pk::kGlshError], &error, 4);
  chunks.push_back({pk::kChunkGlossy, pk::ElementType::kBytes, 1, h.data(), h.size()});
  auto next = static_cast<std::uint32_t>(chunks.size());
  const auto add = [&](std::size_t slot, pk::ElementType et, std::uint32_t count, const void* data,
                       std::size_t bytes) {
    put32(h, pk::kGlshChunks + 4 * slot, next++);
    chunks.push_back({pk::kGlshArrayTypes[slot], et, count, data, bytes});
  };
  for (std::size_t slot = 0; slot < pk::kGlshArrayCount; ++slot)
    put32(h, pk::kGlshChunks + 4 * slot, pk::kNoChunk);
  if (!cpca) {
    add(0, pk::ElementType::kFloat32, v, g.matrices.data(), g.matrices.size() * 4);
  } else {
    add(1, pk::ElementType::kUint32, v, g.clusterOf.data(), g.clusterOf.size() * 4);
    add(2, pk::ElementType::kFloat32, g.clusters * (g.vectors + 1), g.basis.data(),
        g.basis.size() * 4);
    if (int16) {
      add(3, pk::ElementType::kBytes, v, g.qweights.data(), g.qweights.size() * 2);
      add(4, pk::ElementType::kFloat32, g.clusters, g.weightScale.data(), g.weightScale.size() * 4);
    } else {
      add(3, pk::ElementType::kFloat32, v, g.weights.data(), g.weights.size() * 4);
    }
  }
  const runtime::GlossyTransferView view = viewOf(g, v);
  nlohmann::json j = {
      {"order", g.order},
      {"channels", g.channels},
      {"mode", g.mode == runtime::GlossyTransferMode::kUnshadowed ? "unshadowed"
               : g.mode == runtime::GlossyTransferMode::kShadowed ? "shadowed"
                                                                  : "interreflected"},
      {"lobe", g.material.lobe == core::LobeKind::kPhong ? "phong" : "ggx"},
      {"lobeParameter", g.material.parameter},
      {"specular", {g.material.specular[0], g.material.specular[1], g.material.specular[2]}},
      {"storage", cpca ? "cpca" : "matrices"},
      {"bytes", view.storedBytes()},
      {"uncompressedBytes", std::uint64_t(v) * view.dimension() * 4}};
  if (cpca) {
    j["clusters"] = g.clusters;
    j["vectors"] = g.vectors;
    j["weights"] = int16 ? "int16" : "float32";
    j["relativeError"] = g.compressionError;
  }
  return j;
}

}  // namespace pack_chunks
}  // namespace penumbra::bake
