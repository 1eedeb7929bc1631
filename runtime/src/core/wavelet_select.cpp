// Top-k wavelet term selection with unweighted, transport-weighted and area-weighted priorities
// (Ng, Ramamoorthi & Hanrahan 2003, section 6) and optional temporal hysteresis against popping.
#include <penumbra/core/wavelet_select.h>

#include <algorithm>
#include <cassert>
#include <cmath>

namespace penumbra::core {

void waveletPriorities(const CubeWaveletsRgb& lighting, WaveletPriority priority,
                       const float* weights, std::vector<float>& out) {
  const std::size_t count = lighting.count();
  assert((priority == WaveletPriority::kUnweighted || weights) &&
         "waveletPriorities(): weighted priority needs weights");
  out.resize(count);
  for (std::size_t j = 0; j < count; ++j) {
    const float r = lighting.r[j], g = lighting.g[j], b = lighting.b[j];
    const float m = std::sqrt(r * r + g * g + b * b);
    out[j] = priority == WaveletPriority::kUnweighted ? m : m * weights[j];
  }
}

std::vector<std::uint32_t> selectWaveletTerms(const std::vector<float>& priority, std::size_t k,
                                              const std::vector<std::uint32_t>& previous,
                                              float margin) {
  assert(margin >= 0.0f && "selectWaveletTerms(): margin must be >= 0");
  struct Cand {
    float p;
    std::uint32_t j;
  };
  std::vector<Cand> cand;
  cand.reserve(priority.size());
  for (std::size_t j = 0; j < priority.size(); ++j)
    if (priority[j] > 0.0f) cand.push_back({priority[j], std::uint32_t(j)});
  if (margin > 0.0f) {
    // cand is in index order, previous is sorted: one merge pass applies the bonus.
    std::size_t c = 0;
    for (std::uint32_t j : previous) {
      while (c < cand.size() && cand[c].j < j) ++c;
      if (c < cand.size() && cand[c].j == j) cand[c].p *= 1.0f + margin;
    }
  }
  const auto before = [](const Cand& a, const Cand& b) {
    return a.p > b.p || (a.p == b.p && a.j < b.j);
  };
  if (k < cand.size()) {
    std::nth_element(cand.begin(), cand.begin() + std::ptrdiff_t(k), cand.end(), before);
    cand.resize(k);
  }
  std::vector<std::uint32_t> out(cand.size());
  for (std::size_t i = 0; i < cand.size(); ++i) out[i] = cand[i].j;
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace penumbra::core
