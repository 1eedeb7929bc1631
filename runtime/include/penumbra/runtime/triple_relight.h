// Per-frame all-frequency glossy relighting with a moving view: the triple product of lighting,
// per-vertex visibility and the per-material cosine-weighted BRDF (Ng, Ramamoorthi & Hanrahan,
// "Triple Product Wavelet Integrals for All-Frequency Relighting", SIGGRAPH 2004):
//
//   B_c(v) = Σ_lobes tint_c · Σ_ijk C_ijk · L̃_{i,c} · Ṽ_j(v) · ρ̃_k(n_v, ω_o(v))
//          = Σ_j Ṽ_j(v) · P̃_{j,c}(e),   P̃(e) = Σ_lobes tint ⊙ Haar(L_K ⊙ ρ_e)
//
// L̃: the frame's K-term non-linear approximation of the lighting (Haar of RAW texel radiance,
// terms chosen as WaveletRelighter does), Ṽ: the vertex's visibility (core/haar_rows.h, the
// fraction of each cube texel that is unoccluded, 0 below the vertex's horizon), ρ̃: the BRDF
// table entry (core/brdf_table.h, solid angle inside) of the vertex's normal slot and of the
// slot of its view direction ω_o = normalize(eye − p) — nearest entries. C: the Haar tripling
// coefficients (core/haar_triple.h). Output: linear exit radiance towards the eye, RGB, in the
// lighting's units.
//
// Per frame: select K terms and take the lighting's parent sums (O(6N²)); bucket the vertices by
// BRDF entry (counting sort); per entry used, P̃(e) by the linear-time Haar product
// (O(closure(L_K) + nnz(ρ_e)) per lobe) into a dense RGBx cube, then per vertex of the entry one
// pass over its visibility non-zeros: acc += q · P̃[j] (4-wide SSE2 or two-at-a-time AVX2). So the
// per-vertex cost is its visibility non-zeros, the per-entry cost is amortised over the vertices
// sharing it, and nothing is O(n³).
//
// Threads: the entries, in key order, are cut into `parts` contiguous ranges (by vertex count)
// run as tasks of a core::JobSystem; each part owns its dense cube and scratch. A vertex's value
// depends only on its own row and its entry's P̃, each computed the same way whichever part runs
// it, so the output is byte-identical at any thread count. Used from one thread at a time.
#pragma once

#include <penumbra/core/brdf_table.h>
#include <penumbra/core/environment.h>
#include <penumbra/core/haar_rows.h>
#include <penumbra/core/job_system.h>
#include <penumbra/core/status.h>
#include <penumbra/core/wavelet_cube.h>
#include <penumbra/core/wavelet_select.h>
#include <penumbra/runtime/wavelet_relight.h>

#include <glm/vec3.hpp>

#include <cstdint>
#include <memory>
#include <vector>

namespace penumbra::runtime {

// One material's lobes, each with its table (all on one layout; Lambert lobes have one view
// slot). The tables' arrays must outlive whoever reads them.
struct TripleMaterialView {
  core::BrdfTableLayout layout;
  std::vector<core::BrdfLobe> lobes;
  std::vector<core::HaarRowsView> tables;
};
// A view of tables owned by the caller (which must outlive it), all on tables[0]'s layout.
TripleMaterialView tripleMaterialOf(const std::vector<core::BrdfTable>& tables);

// Invalid input naming what disagrees: tables on another face size than the visibility, a table
// whose entry count is not its layout's, positions or normals not one per visibility row.
core::Status checkTripleInputs(const core::HaarRowsView& visibility,
                               const TripleMaterialView& material, std::size_t positions,
                               std::size_t normals);

struct TripleRelightOptions {
  core::WaveletPriority priority = core::WaveletPriority::kArea;  // kTransport acts as kArea
  std::size_t terms = 200;                                        // K lighting terms
  float hysteresis = 0.0f;  // core::selectWaveletTerms margin; 0 = off
};

struct TripleFrameStats {
  std::size_t terms = 0;                 // lighting terms used
  std::size_t entries = 0;               // distinct BRDF entries used this frame
  std::size_t closure = 0;               // nodes of the lighting's closure (per-entry cost)
  std::uint64_t visibilityNonZeros = 0;  // read by the per-vertex passes
  std::uint64_t brdfNonZeros = 0;        // read by the per-entry products (all lobes)
  double selectMilliseconds = 0.0;       // priorities, selection, the lighting's parent sums
  double productMilliseconds = 0.0;      // buckets, per-entry products and per-vertex passes
  double milliseconds = 0.0;
};

class TripleRelighter {
 public:
  // visibility: rows = vertices (core/haar_rows.h); positions and normals in world space, one per
  // row (normals unit; a zero normal takes normal slot 0, its visibility is empty anyway).
  // Reads visibility and the material's tables in place. jobs: null = core::defaultJobSystem();
  // parts 0 = its concurrency (results are byte-identical for any value). Asserts
  // checkTripleInputs.
  TripleRelighter(const core::HaarRowsView& visibility, TripleMaterialView material,
                  const std::vector<glm::vec3>& worldPositions,
                  const std::vector<glm::vec3>& worldNormals, core::JobSystem* jobs = nullptr,
                  int parts = 0);
  ~TripleRelighter();
  TripleRelighter(const TripleRelighter&) = delete;
  TripleRelighter& operator=(const TripleRelighter&) = delete;

  // A kCube map with the visibility's face size, or its coefficients (invalid input otherwise).
  core::Status setLighting(const core::EnvironmentMap& cube);
  core::Status setLightingWavelets(core::CubeWaveletsRgb wavelets);
  const core::CubeWaveletsRgb& lightingWavelets() const;

  // Select terms and write B (rows · 3 floats, RGB per vertex) for the eye at `eye` (world).
  TripleFrameStats relight(const TripleRelightOptions& options, const glm::vec3& eye,
                           float* rgbOut);
  // The product for a given term set (cube indices, increasing, unique); no selection.
  TripleFrameStats relightTerms(const std::vector<std::uint32_t>& terms, const glm::vec3& eye,
                                float* rgbOut);

  // The per-vertex pass's instruction set, chosen as the wavelet product's is (wavelet_relight.h:
  // AVX2 where the CPU has it, else SSE2; kAvx2Fma names the AVX2 set, which needs no FMA). Every
  // choice gives byte-identical colours (runtime/src/runtime/triple_kernels.h).
  core::Status setProductIsa(WaveletProductIsa isa);
  WaveletProductIsa productIsa() const;

  const std::vector<std::uint32_t>& selection() const;
  int threads() const;
  std::uint32_t rows() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace penumbra::runtime
