// Clustered principal component analysis of per-vertex transfer: Sloan, Hall, Hart & Snyder,
// "Clustered Principal Components for Precomputed Radiance Transfer", SIGGRAPH 2003. Every point
// (a vertex's transfer matrix or vector, flattened) is assigned to one of K clusters and
// approximated as that cluster's mean plus N principal vectors with per-point weights:
//   x_p ≈ μ_c + Σ_{k<N} w_pk·b_ck,   c = clusterOf[p],   b_ck orthonormal.
//
// Clustering is bisecting k-means: starting from one cluster, the cluster with the largest sum of
// squared distances to its mean is split in two (seeded on its principal axis, refined by 2-means)
// until there are K. Two properties follow and are tested: the clusters do not depend on N, so
// the error is non-increasing in N; and K+1 clusters refine K clusters, so (each part keeping its
// own optimal rank-N fit) the error is non-increasing in K. Sloan 2003 iterates assignment by
// reconstruction error instead, which is better per cluster but loses both guarantees. Per
// cluster, the principal vectors are exact eigenvectors (Eigen's SelfAdjointEigenSolver on the
// smaller of the Gram and covariance matrices), with a deterministic sign (largest component
// positive). With N >= the cluster's rank the reconstruction is exact up to float rounding.
//
// Weights are stored either as float32 or quantised to int16 with one scale per (cluster, vector):
// w = q·scale, scale = max_p |w_pk| / 32767. Results are byte-identical at any thread count.
#pragma once

#include <penumbra/core/status.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace penumbra::bake {

enum class CpcaWeights : std::uint32_t { kFloat32 = 0, kInt16 = 1 };

struct CpcaSettings {
  int clusters = 32;  // K >= 1 (fewer when there are fewer distinct points)
  int vectors = 8;    // N in 0..kMaxCpcaVectors
  CpcaWeights weights = CpcaWeights::kInt16;
  int threads = 0;  // 0: TBB's default; > 0: an arena of that size
};

inline constexpr int kMaxCpcaClusters = 65536;
inline constexpr int kMaxCpcaVectors = 64;

struct CpcaResult {
  std::size_t points = 0, dimension = 0;
  int clusters = 0;  // K actually made
  int vectors = 0;   // N
  CpcaWeights weightStorage = CpcaWeights::kInt16;
  std::vector<std::uint32_t> clusterOf;  // per point, < clusters
  // Per cluster (N + 1) rows of `dimension` floats: row 0 the mean μ_c, rows 1..N the b_ck
  // (zero rows where the cluster's rank is below N). basis[(c·(N+1) + r)·dimension + d].
  std::vector<float> basis;
  std::vector<float> weights;          // points × N: the weights as reconstructed (dequantised)
  std::vector<std::int16_t> qweights;  // kInt16: points × N
  std::vector<float> weightScale;      // kInt16: clusters × N
  // ‖X − X̂‖_F / ‖X‖_F with the stored basis and weights (0 when X is zero).
  double relativeError = 0;
  double maxPointError = 0;  // max_p ‖x_p − x̂_p‖ / max_p ‖x_p‖
  std::vector<std::uint32_t> clusterSize;
};

// `data`: points × dimension floats, point-major (all finite). Usage error for settings out of
// range or an empty input; invalid input for a non-finite value (naming the point).
core::Expected<CpcaResult> compressCpca(const float* data, std::size_t points,
                                        std::size_t dimension, const CpcaSettings& settings);

// x̂_p into `out` (dimension floats), from the result's basis and weights.
void reconstructCpcaPoint(const CpcaResult& r, std::size_t point, float* out);

}  // namespace penumbra::bake
