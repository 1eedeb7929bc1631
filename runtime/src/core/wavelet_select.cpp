// Top-k wavelet term selection with unweighted, transport-weighted and area-weighted priorities
// (Ng, Ramamoorthi & Hanrahan 2003, section 6) and optional temporal hysteresis against popping.
#include <penumbra/core/wavelet_select.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>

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

void orderWaveletTerms(const std::vector<float>& priority, std::vector<std::uint32_t>& order) {
  const std::size_t n = priority.size();
  // Non-negative floats order as their bit patterns; descending is the complement. LSD passes of
  // 11, 11 and 10 bits are stable, so equal keys keep the increasing index they started in.
  std::vector<std::uint32_t> key(n), keyTmp(n), tmp(n);
  order.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    assert(priority[j] >= 0.0f && "orderWaveletTerms(): priorities must be >= 0 and finite");
    std::uint32_t bits;
    std::memcpy(&bits, &priority[j], sizeof bits);
    key[j] = ~bits;
    order[j] = std::uint32_t(j);
  }
  constexpr int kShift[3] = {0, 11, 22};
  constexpr std::uint32_t kMask[3] = {0x7FF, 0x7FF, 0x3FF};
  std::vector<std::uint32_t> count(2049);
  for (int pass = 0; pass < 3; ++pass) {
    std::fill(count.begin(), count.end(), 0u);
    for (std::size_t i = 0; i < n; ++i) ++count[((key[i] >> kShift[pass]) & kMask[pass]) + 1];
    for (std::size_t b = 1; b < count.size(); ++b) count[b] += count[b - 1];
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t at = count[(key[i] >> kShift[pass]) & kMask[pass]]++;
      tmp[at] = order[i];
      keyTmp[at] = key[i];
    }
    order.swap(tmp);
    key.swap(keyTmp);
  }
}

}  // namespace penumbra::core
