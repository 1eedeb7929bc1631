// What a pack stores of an object's glossy transfer (format 1.5; docs/PACK_FORMAT.md "Glossy
// transfer"; reader: runtime::PackView::glossy, runtime/glossy_transfer.h for the quantities):
// the per-vertex matrices of bake/glossy_bake.h whole, or their clustered PCA (bake/cpca.h).
#pragma once

#include <penumbra/bake/cpca.h>
#include <penumbra/bake/glossy_bake.h>
#include <penumbra/runtime/glossy_transfer.h>

#include <cstdint>
#include <vector>

namespace penumbra::bake {

struct PackGlossy {
  int order = 0;     // 2..6
  int channels = 1;  // 1 or 3
  runtime::GlossyTransferMode mode = runtime::GlossyTransferMode::kShadowed;
  runtime::GlossyMaterial material;  // lobe parameter and specular in the reader's ranges
  runtime::GlossyStorage storage = runtime::GlossyStorage::kMatrices;
  // kMatrices: vertices × order⁴ × channels floats (runtime/glossy_transfer.h index order).
  std::vector<float> matrices;
  // kCpca: as CpcaResult (clusters 1..vertices, vectors 0..64).
  std::uint32_t clusters = 0, vectors = 0;
  runtime::GlossyWeightType weightType = runtime::GlossyWeightType::kInt16;
  std::vector<std::uint32_t> clusterOf;
  std::vector<float> basis;
  std::vector<float> weights;          // kFloat32: vertices × vectors
  std::vector<std::int16_t> qweights;  // kInt16: vertices × vectors (within ±32767)
  std::vector<float> weightScale;      // kInt16: clusters × vectors
  float compressionError = 0;          // CpcaResult::relativeError
};

runtime::GlossyTransferMode glossyModeOf(PrtMode mode);

// The whole matrices of one object of a glossy bake.
PackGlossy packGlossyMatrices(const GlossyResult& bake, std::size_t object,
                              const runtime::GlossyMaterial& material);
// Its clustered PCA (consumes the result's arrays).
PackGlossy packGlossyCpca(const GlossyResult& bake, CpcaResult cpca,
                          const runtime::GlossyMaterial& material);

// The reader's view of `g` over its own arrays (for CPU references and tools), valid while g
// lives.
runtime::GlossyTransferView viewOf(const PackGlossy& g, std::uint32_t vertices);

}  // namespace penumbra::bake
