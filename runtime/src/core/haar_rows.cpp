// Row-major sparse quantized Haar cube signals for the triple product (Ng, Ramamoorthi & Hanrahan,
// SIGGRAPH 2004): per-row top-k and threshold sparsification, per-(row, face) signed quantization.
#include <penumbra/core/haar2d.h>
#include <penumbra/core/haar_rows.h>
#include <penumbra/core/wavelet_cube.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>

namespace penumbra::core {

std::size_t HaarRows::bytes() const {
  return index.size() * sizeof(std::uint16_t) + qvalue.size() + fvalue.size() * sizeof(float) +
         faceBegin.size() * sizeof(std::uint64_t) + faceScale.size() * sizeof(float);
}

double HaarRows::density() const {
  const double cells = double(rows) * double(cubeWaveletCount(faceSize));
  return cells > 0 ? double(nonZeros()) / cells : 0.0;
}

void HaarRowsView::expandRow(std::uint32_t r, float* dense) const {
  const std::size_t faceN = std::size_t(faceSize) * std::size_t(faceSize);
  std::fill(dense, dense + 6 * faceN, 0.0f);
  for (int f = 0; f < 6; ++f) {
    const std::size_t k = 6 * std::size_t(r) + std::size_t(f);
    for (std::uint64_t e = faceBegin[k]; e < faceBegin[k + 1]; ++e)
      dense[f * faceN + index[e]] = quantized ? float(qvalue[e]) * faceScale[k] : fvalue[e];
  }
}

HaarRowsView viewOf(const HaarRows& rows) {
  HaarRowsView v;
  v.faceSize = rows.faceSize;
  v.rows = rows.rows;
  v.quantized = rows.quantized;
  v.bits = rows.bits;
  v.nonZeros = rows.nonZeros();
  v.faceBegin = rows.faceBegin.data();
  v.faceScale = rows.quantized ? rows.faceScale.data() : nullptr;
  v.index = rows.index.data();
  v.qvalue = rows.quantized ? rows.qvalue.data() : nullptr;
  v.fvalue = rows.quantized ? nullptr : rows.fvalue.data();
  return v;
}

struct HaarRowsBuilder::Impl {
  int n = 0;
  std::size_t faceN = 0;
  HaarRowsOptions options;
  HaarRows out;
  std::string error;
  std::vector<double> row;
  struct Entry {
    std::uint32_t index;
    float value;
  };
  std::vector<Entry> entries;
  std::vector<float> x;
  std::vector<std::int8_t> q;

  void endRow() {
    for (const Entry& e : entries)
      if (!std::isfinite(e.value) && error.empty())
        error = "row " + std::to_string(out.rows) + " has a non-finite value at wavelet " +
                std::to_string(e.index);
    entries.erase(std::remove_if(entries.begin(), entries.end(),
                                 [&](const Entry& e) {
                                   return !std::isfinite(e.value) || e.value == 0.0f ||
                                          std::abs(e.value) <= options.dropThreshold;
                                 }),
                  entries.end());
    auto larger = [](const Entry& a, const Entry& b) {
      const float fa = std::abs(a.value), fb = std::abs(b.value);
      return fa != fb ? fa > fb : a.index < b.index;
    };
    if (options.maxTerms > 0 && entries.size() > options.maxTerms) {
      std::nth_element(entries.begin(), entries.begin() + std::ptrdiff_t(options.maxTerms),
                       entries.end(), larger);
      entries.resize(options.maxTerms);
    }
    std::sort(entries.begin(), entries.end(),
              [](const Entry& a, const Entry& b) { return a.index < b.index; });
    std::size_t e = 0;
    for (int f = 0; f < 6; ++f) {
      const std::size_t e0 = e;
      while (e < entries.size() && entries[e].index < (f + 1) * faceN) ++e;
      const std::size_t count = e - e0;
      if (!options.quantize) {
        for (std::size_t i = e0; i < e; ++i) {
          out.index.push_back(std::uint16_t(entries[i].index - f * faceN));
          out.fvalue.push_back(entries[i].value);
        }
      } else {
        float scale = 0.0f;
        if (count > 0) {
          x.resize(count);
          q.resize(count);
          for (std::size_t i = 0; i < count; ++i) x[i] = entries[e0 + i].value;
          scale = quantizeBlock(x.data(), count, options.quantization,
                                std::uint64_t(out.rows) * 6 + std::uint64_t(f), q.data());
          std::size_t kept = 0;
          for (std::size_t i = 0; i < count; ++i) {
            if (q[i] == 0) continue;
            out.index.push_back(std::uint16_t(entries[e0 + i].index - f * faceN));
            out.qvalue.push_back(q[i]);
            ++kept;
          }
          if (kept == 0) scale = 0.0f;
        }
        out.faceScale.push_back(scale);
      }
      out.faceBegin.push_back(out.index.size());
    }
    entries.clear();
    ++out.rows;
  }
};

HaarRowsBuilder::HaarRowsBuilder(int faceSize, const HaarRowsOptions& options)
    : impl_(std::make_unique<Impl>()) {
  assert(isHaarSize(faceSize) && faceSize <= kHaarRowsMaxFace &&
         "HaarRowsBuilder: N must be a power of two in 1..256");
  impl_->n = faceSize;
  impl_->faceN = std::size_t(faceSize) * std::size_t(faceSize);
  impl_->options = options;
  impl_->out.faceSize = faceSize;
  impl_->out.quantized = options.quantize;
  impl_->out.bits = options.quantize ? options.quantization.bits : 0;
  impl_->out.faceBegin.push_back(0);
}
HaarRowsBuilder::~HaarRowsBuilder() = default;
HaarRowsBuilder::HaarRowsBuilder(HaarRowsBuilder&&) noexcept = default;
HaarRowsBuilder& HaarRowsBuilder::operator=(HaarRowsBuilder&&) noexcept = default;

void HaarRowsBuilder::addTexelRow(const double* texels) {
  Impl& m = *impl_;
  m.row.assign(texels, texels + 6 * m.faceN);
  cubeHaarForward(m.row.data(), m.n);
  for (std::size_t j = 0; j < m.row.size(); ++j)
    if (m.row[j] != 0.0) m.entries.push_back({std::uint32_t(j), float(m.row[j])});
  m.endRow();
}

void HaarRowsBuilder::addTexelRow(const float* texels) {
  Impl& m = *impl_;
  std::vector<double> d(texels, texels + 6 * m.faceN);
  addTexelRow(d.data());
}

void HaarRowsBuilder::addHaarRow(const float* coefficients) {
  Impl& m = *impl_;
  for (std::size_t j = 0; j < 6 * m.faceN; ++j)
    if (coefficients[j] != 0.0f) m.entries.push_back({std::uint32_t(j), coefficients[j]});
  m.endRow();
}

void HaarRowsBuilder::addSparseHaarRow(const std::uint32_t* index, const float* values,
                                       std::size_t count) {
  Impl& m = *impl_;
  for (std::size_t e = 0; e < count; ++e) {
    assert(index[e] < 6 * m.faceN && "addSparseHaarRow(): index out of range");
    m.entries.push_back({index[e], values[e]});
  }
  m.endRow();
}

std::uint32_t HaarRowsBuilder::rows() const { return impl_->out.rows; }

Expected<HaarRows> HaarRowsBuilder::build() {
  if (!impl_->error.empty()) return Status::invalid(impl_->error);
  return std::move(impl_->out);
}

}  // namespace penumbra::core
