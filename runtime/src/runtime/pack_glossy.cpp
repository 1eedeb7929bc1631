// The glossy-transfer stage of the .pnb reader (docs/PACK_FORMAT.md, "Glossy transfer (1.5)"):
// every GLSH header bound to its object and arrays, their element types and sizes checked against
// the header, the contents scanned (finite values, cluster indices in range), then
// pack::validateGlossy, the value rules the writer runs too. Runs after every payload CRC has
// been verified.
#include <penumbra/runtime/glossy_transfer.h>

#include <cmath>
#include <cstring>
#include <string>

#include "runtime/pack_parser.h"
#include "runtime/pack_validate.h"

namespace penumbra::runtime {

static_assert(static_cast<std::uint32_t>(core::LobeKind::kPhong) == 0 &&
              static_cast<std::uint32_t>(core::LobeKind::kGgx) == pack::kMaxGlossyLobeKind);

core::Status PackParser::parseGlossy(PackView& view) {
  view.glossy_.assign(view.objects_.size(), GlossyTransferView{});
  for (std::size_t ci = 0; ci < chunks_.size(); ++ci) {
    if (chunks_[ci].type != pack::kChunkGlossy) continue;
    const Chunk& hc = chunks_[ci];
    std::string who = "glossy transfer (chunk " + std::to_string(ci) + ")";
    if (hc.elementType() != pack::ElementType::kBytes || hc.size != pack::kGlshSize ||
        hc.count != 1) {
      return fail(who + " is not one 128-byte GLSH header; file corrupt");
    }
    const std::uint64_t h = hc.offset;
    if (u32(h + pack::kGlshLayout) != pack::kGlshLayoutVersion) {
      return fail(who + " has layout version " + std::to_string(u32(h + pack::kGlshLayout)) +
                  ", expected " + std::to_string(pack::kGlshLayoutVersion) + "; file corrupt");
    }
    const std::uint32_t object = u32(h + pack::kGlshObject);
    if (object >= view.objects_.size()) {
      return fail(who + " names object " + std::to_string(object) + " but the pack has " +
                  std::to_string(view.objects_.size()) + "; file corrupt");
    }
    const PackObjectInfo& info = view.objects_[object].info;
    who = "object '" + std::string(info.name) + "''s glossy transfer";
    if (view.glossy_[object]) return fail(who + " is given twice; file corrupt");
    for (std::size_t k = pack::kGlshReserved; k < pack::kGlshSize; ++k) {
      if (d_[h + k] != 0) return fail(who + " has non-zero reserved header bytes; file corrupt");
    }
    GlossyTransferView g;
    const std::uint32_t order = u32(h + pack::kGlshOrder), channels = u32(h + pack::kGlshChannels);
    const std::uint32_t storage = u32(h + pack::kGlshStorage), mode = u32(h + pack::kGlshMode);
    const std::uint32_t lobe = u32(h + pack::kGlshLobe),
                        weightType = u32(h + pack::kGlshWeightType);
    g.vertices = u32(h + pack::kGlshVertices);
    g.clusters = u32(h + pack::kGlshClusters);
    g.vectors = u32(h + pack::kGlshVectors);
    // Enumerations and sizes first: the byte counts below depend on them.
    if (order < 2 || order > pack::kMaxGlossyOrder || (channels != 1 && channels != 3) ||
        storage > 1 || mode > 2 || lobe > pack::kMaxGlossyLobeKind || weightType > 1) {
      return fail(who + " has order " + std::to_string(order) + ", " + std::to_string(channels) +
                  " channels, storage " + std::to_string(storage) + ", mode " +
                  std::to_string(mode) + ", lobe " + std::to_string(lobe) + ", weight type " +
                  std::to_string(weightType) + " (expected order 2..6, 1 or 3 channels, " +
                  "storage, weights and lobe 0 or 1, mode 0..2); file corrupt");
    }
    g.order = int(order);
    g.channels = int(channels);
    g.storage = static_cast<GlossyStorage>(storage);
    g.mode = static_cast<GlossyTransferMode>(mode);
    g.material.lobe = static_cast<core::LobeKind>(lobe);
    g.weightType = static_cast<GlossyWeightType>(weightType);
    std::memcpy(&g.material.parameter, d_ + h + pack::kGlshLobeParameter, 4);
    std::memcpy(g.material.specular, d_ + h + pack::kGlshSpecular, 12);
    std::memcpy(&g.compressionError, d_ + h + pack::kGlshError, 4);
    if (g.vertices != info.vertexCount) {
      return fail(who + " is for " + std::to_string(g.vertices) + " vertices, the object has " +
                  std::to_string(info.vertexCount) + "; file corrupt");
    }
    const bool cpca = g.storage == GlossyStorage::kCpca;
    if (cpca ? (g.clusters == 0 || g.clusters > std::max<std::uint32_t>(1, g.vertices) ||
                g.vectors > pack::kMaxGlossyVectors)
             : (g.clusters != 0 || g.vectors != 0 || weightType != 0)) {
      return fail(who + " has " + std::to_string(g.clusters) + " clusters and " +
                  std::to_string(g.vectors) + " vectors (expected 1..vertices clusters and at " +
                  "most 64 vectors with CPCA, none with whole matrices); file corrupt");
    }
    const std::uint64_t d = g.dimension(), v = g.vertices, kc = g.clusters, n = g.vectors;
    const bool int16 = cpca && g.weightType == GlossyWeightType::kInt16;
    // Per slot: present, element type, element count, bytes.
    struct Want {
      bool present;
      pack::ElementType type;
      std::uint64_t count, bytes;
    };
    const Want want[pack::kGlshArrayCount] = {
        {!cpca, pack::ElementType::kFloat32, v, v * d * 4},
        {cpca, pack::ElementType::kUint32, v, v * 4},
        {cpca, pack::ElementType::kFloat32, kc * (n + 1), kc * (n + 1) * d * 4},
        {cpca, int16 ? pack::ElementType::kBytes : pack::ElementType::kFloat32, v,
         v * n * (int16 ? 2 : 4)},
        {int16, pack::ElementType::kFloat32, kc, kc * n * 4}};
    const unsigned char* arrays[pack::kGlshArrayCount] = {};
    for (std::size_t k = 0; k < pack::kGlshArrayCount; ++k) {
      const std::uint32_t index = u32(h + pack::kGlshChunks + 4 * k);
      const std::string slot = typeName(pack::kGlshArrayTypes[k]);
      if (!want[k].present) {
        if (index != pack::kNoChunk) {
          return fail(who + " names a " + slot + " chunk it does not use; file corrupt");
        }
        continue;
      }
      std::size_t ai = 0;
      if (core::Status s = bindChunk(index, pack::kGlshArrayTypes[k], who, ai); !s) return s;
      const Chunk& a = chunks_[ai];
      if (a.elementType() != want[k].type || a.count != want[k].count || a.size != want[k].bytes) {
        return fail(who + ": its " + slot + " chunk holds " + std::to_string(a.size) +
                    " bytes for " + std::to_string(a.count) + " elements of type " +
                    std::to_string(a.flags & pack::kElementTypeMask) + ", expected " +
                    std::to_string(want[k].bytes) + " bytes for " + std::to_string(want[k].count) +
                    " of type " + std::to_string(static_cast<std::uint32_t>(want[k].type)) +
                    "; file corrupt");
      }
      arrays[k] = d_ + a.offset;
    }
    // Contents: every float finite, cluster indices below K, int16 weights within ±32767.
    const auto finite = [&](const unsigned char* p, std::uint64_t count, const char* what) {
      const float* f = reinterpret_cast<const float*>(p);
      for (std::uint64_t k = 0; k < count; ++k) {
        if (!std::isfinite(f[k])) {
          return fail(who + ": " + what + " value " + std::to_string(k) +
                      " is not finite; file corrupt");
        }
      }
      return core::Status::ok();
    };
    if (!cpca) {
      if (core::Status s = finite(arrays[0], v * d, "matrix"); !s) return s;
      g.matrices = reinterpret_cast<const float*>(arrays[0]);
    } else {
      g.clusterOf = reinterpret_cast<const std::uint32_t*>(arrays[1]);
      for (std::uint64_t k = 0; k < v; ++k) {
        if (g.clusterOf[k] >= g.clusters) {
          return fail(who + ": vertex " + std::to_string(k) + " is in cluster " +
                      std::to_string(g.clusterOf[k]) + " of " + std::to_string(g.clusters) +
                      "; file corrupt");
        }
      }
      if (core::Status s = finite(arrays[2], kc * (n + 1) * d, "basis"); !s) return s;
      g.basis = reinterpret_cast<const float*>(arrays[2]);
      if (int16) {
        g.weightsInt16 = reinterpret_cast<const std::int16_t*>(arrays[3]);
        for (std::uint64_t k = 0; k < v * n; ++k) {
          if (g.weightsInt16[k] == -32768) {
            return fail(who + ": weight " + std::to_string(k) + " is -32768, outside ±32767" +
                        "; file corrupt");
          }
        }
        if (core::Status s = finite(arrays[4], kc * n, "weight scale"); !s) return s;
        g.weightScale = reinterpret_cast<const float*>(arrays[4]);
      } else {
        if (core::Status s = finite(arrays[3], v * n, "weight"); !s) return s;
        g.weightsFloat32 = reinterpret_cast<const float*>(arrays[3]);
      }
    }
    if (core::Status s = pack::validateGlossy(g); !s)
      return fail(who + " " + s.message() + "; file corrupt");
    view.glossy_[object] = g;
  }
  return core::Status::ok();
}

namespace pack {

core::Status validateGlossy(const GlossyTransferView& g) {
  const auto unit = [](float x) { return x >= 0.0f && x <= 1.0f; };  // false for NaN
  if (g.material.lobe == core::LobeKind::kPhong
          ? !(g.material.parameter >= 0.0f && g.material.parameter <= 1e5f)
          : !(g.material.parameter >= 0.02f && g.material.parameter <= 1.0f)) {
    return core::Status::invalid("has lobe parameter " + std::to_string(g.material.parameter) +
                                 (g.material.lobe == core::LobeKind::kPhong
                                      ? ", expected a Phong exponent in [0, 1e5]"
                                      : ", expected a GGX roughness in [0.02, 1]"));
  }
  for (int c = 0; c < 3; ++c) {
    if (!unit(g.material.specular[c])) {
      return core::Status::invalid("has specular[" + std::to_string(c) + "] " +
                                   std::to_string(g.material.specular[c]) + ", outside [0, 1]");
    }
  }
  if (!(g.compressionError >= 0.0f) || !std::isfinite(g.compressionError)) {
    return core::Status::invalid("has compression error " + std::to_string(g.compressionError) +
                                 ", expected finite and >= 0");
  }
  if (g.weightScale) {
    for (std::size_t k = 0; k < std::size_t(g.clusters) * g.vectors; ++k) {
      if (!(g.weightScale[k] >= 0.0f)) {
        return core::Status::invalid("has a negative weight scale (" + std::to_string(k) + ")");
      }
    }
  }
  return core::Status::ok();
}

}  // namespace pack

}  // namespace penumbra::runtime
