// Per-frame choice of the k lighting wavelets to use (Ng, Ramamoorthi & Hanrahan 2003, section 6):
// a partial selection (std::nth_element, O(lights)), never a full sort.
//
// Priorities of light j, with |L̃_j| = √(r² + g² + b²) of its RGB coefficient (signed values are
// ranked by magnitude: a large negative coefficient matters as much as a positive one):
//   kUnweighted  |L̃_j|
//   kTransport   |L̃_j| · ‖T̃_·j‖   (column norms from WaveletTransport::columnNorm)
//   kArea        |L̃_j| · support area of wavelet j in texels (cubeSupportTexels) — Ng's best
//                choice below ~1000 terms; the support, not the column's non-zero count.
// Hysteresis (Overbeck et al. 2006 address the same popping): a light selected last frame has its
// priority multiplied by (1 + margin), so it is only replaced by one more than `margin` brighter.
// Ties break toward the lower index, so the set is deterministic; it is returned sorted by index.
#pragma once

#include <penumbra/core/wavelet_cube.h>

#include <cstdint>
#include <vector>

namespace penumbra::core {

enum class WaveletPriority { kUnweighted, kTransport, kArea };

// priority[j] for every light. `weights` is ignored for kUnweighted, else the column norms
// (kTransport) or support areas (kArea), one per light.
void waveletPriorities(const CubeWaveletsRgb& lighting, WaveletPriority priority,
                       const float* weights, std::vector<float>& out);

// The indices of the k largest priorities (all non-zero ones if fewer), increasing. `previous`
// (may be empty) is last frame's selection as returned (increasing) and `margin` >= 0 its
// hysteresis. Zero priorities are never selected.
std::vector<std::uint32_t> selectWaveletTerms(const std::vector<float>& priority, std::size_t k,
                                              const std::vector<std::uint32_t>& previous = {},
                                              float margin = 0.0f);

// Every light by decreasing priority, ties toward the lower index, into `order` (all of them;
// zero priorities last): the first k are selectWaveletTerms' k-set without hysteresis. A stable
// three-pass radix sort on the priorities' bits (priorities are >= 0 and finite), linear time:
// the per-frame spectrum needs the whole order of 6·64² terms in a fraction of a millisecond.
void orderWaveletTerms(const std::vector<float>& priority, std::vector<std::uint32_t>& order);

}  // namespace penumbra::core
