// Light-major sparse wavelet transport with 256-row blocks, 8-bit in-block indices and 8-bit values
// in separate arrays (Ng, Ramamoorthi & Hanrahan 2003, "All-Frequency Shadows", section 5).
#include <penumbra/core/haar2d.h>
#include <penumbra/core/wavelet_cube.h>
#include <penumbra/core/wavelet_sparse.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>

namespace penumbra::core {

double WaveletTransport::density() const {
  const double cells = double(rows) * double(lights());
  return cells > 0 ? double(nonZeros()) / cells : 0.0;
}

std::size_t WaveletTransport::matrixBytes() const {
  return rowInBlock.size() + qvalue.size() + fvalue.size() * sizeof(float) +
         runBlock.size() * sizeof(std::uint32_t) + runScale.size() * sizeof(float) +
         runNnzBegin.size() * sizeof(std::uint64_t) + lightRunBegin.size() * sizeof(std::uint64_t);
}

WaveletTransportView viewOf(const WaveletTransport& t) {
  WaveletTransportView v;
  v.faceSize = t.faceSize;
  v.rows = t.rows;
  v.quantized = t.quantized;
  v.bits = t.bits;
  v.lights = t.lights();
  v.runs = t.runs();
  v.nonZeros = t.nonZeros();
  v.lightRunBegin = t.lightRunBegin.data();
  v.runBlock = t.runBlock.data();
  v.runScale = t.quantized ? t.runScale.data() : nullptr;
  v.runNnzBegin = t.runNnzBegin.data();
  v.rowInBlock = t.rowInBlock.data();
  v.qvalue = t.quantized ? t.qvalue.data() : nullptr;
  v.fvalue = t.quantized ? nullptr : t.fvalue.data();
  v.columnNorm = t.columnNorm.data();
  v.albedo = t.albedo.data();
  return v;
}

namespace {
// One finished block: its non-empty lights in increasing order with their runs.
struct BlockRuns {
  std::vector<std::uint32_t> light;
  std::vector<std::uint16_t> count;  // <= 256
  std::vector<float> scale;
  std::vector<std::uint8_t> row;
  std::vector<std::int8_t> q;
  std::vector<float> f;
};
struct Entry {
  std::uint32_t light;
  std::uint8_t row;
  float value;
};
}  // namespace

struct WaveletTransportBuilder::Impl {
  int n = 0;
  std::size_t lights = 0;
  WaveletBuildOptions options;
  std::uint32_t rows = 0;
  std::vector<float> albedo;
  std::vector<double> columnNorm2;
  std::vector<Entry> pending;  // rows of the current block
  std::vector<BlockRuns> blocks;
  std::string error;
  std::vector<double> scratch;
  std::vector<std::uint32_t> bucketStart;
  std::vector<Entry> sorted;
  std::vector<float> runValues;
  std::vector<std::uint8_t> runRows;
  std::vector<std::int8_t> runQ;

  void addValue(std::uint32_t light, float v) {
    if (!std::isfinite(v)) {
      if (error.empty())
        error = "transport row " + std::to_string(rows) + " has a non-finite value at wavelet " +
                std::to_string(light);
      return;
    }
    columnNorm2[light] += double(v) * double(v);
    if (v == 0.0f || std::abs(v) <= options.dropThreshold) return;
    pending.push_back({light, std::uint8_t(rows % kWaveletBlockRows), v});
  }

  void endRow(const glm::vec3& a) {
    albedo.push_back(a.x);
    albedo.push_back(a.y);
    albedo.push_back(a.z);
    ++rows;
    if (rows % kWaveletBlockRows == 0) flushBlock();
  }

  // Counting sort of the block's entries by light (rows stay in increasing order within a light),
  // then quantize each (light, block) run with its own scale and drop what rounds to zero.
  void flushBlock() {
    BlockRuns out;
    bucketStart.assign(lights + 1, 0);
    for (const Entry& e : pending) ++bucketStart[e.light + 1];
    for (std::size_t j = 0; j < lights; ++j) bucketStart[j + 1] += bucketStart[j];
    sorted.resize(pending.size());
    {
      std::vector<std::uint32_t> fill(bucketStart.begin(), bucketStart.end() - 1);
      for (const Entry& e : pending) sorted[fill[e.light]++] = e;
    }
    const std::uint64_t block = blocks.size();
    for (std::size_t j = 0; j < lights; ++j) {
      const std::uint32_t b = bucketStart[j], e = bucketStart[j + 1];
      if (b == e) continue;
      const std::size_t c = e - b;
      runValues.resize(c);
      runRows.resize(c);
      for (std::size_t i = 0; i < c; ++i) {
        runValues[i] = sorted[b + i].value;
        runRows[i] = sorted[b + i].row;
      }
      std::uint16_t kept = 0;
      if (options.quantize) {
        runQ.resize(c);
        const float scale =
            quantizeBlock(runValues.data(), c, options.quantization, std::uint64_t(j) << 24 | block,
                          runQ.data(), runRows.data());
        for (std::size_t i = 0; i < c; ++i) {
          if (runQ[i] == 0) continue;
          out.row.push_back(runRows[i]);
          out.q.push_back(runQ[i]);
          ++kept;
        }
        if (kept) out.scale.push_back(scale);
      } else {
        for (std::size_t i = 0; i < c; ++i) {
          out.row.push_back(runRows[i]);
          out.f.push_back(runValues[i]);
        }
        kept = std::uint16_t(c);
      }
      if (kept) {
        out.light.push_back(std::uint32_t(j));
        out.count.push_back(kept);
      }
    }
    out.row.shrink_to_fit();
    out.q.shrink_to_fit();
    out.f.shrink_to_fit();
    blocks.push_back(std::move(out));
    pending.clear();
  }
};

WaveletTransportBuilder::WaveletTransportBuilder(int faceSize, const WaveletBuildOptions& options)
    : impl_(std::make_unique<Impl>()) {
  assert(isHaarSize(faceSize) && "WaveletTransportBuilder(): face size must be a power of two");
  assert(
      (!options.quantize || (options.quantization.bits >= 6 && options.quantization.bits <= 8)) &&
      "WaveletTransportBuilder(): bits must be 6, 7 or 8");
  impl_->n = faceSize;
  impl_->lights = cubeWaveletCount(faceSize);
  impl_->options = options;
  impl_->columnNorm2.assign(impl_->lights, 0.0);
}
WaveletTransportBuilder::~WaveletTransportBuilder() = default;
WaveletTransportBuilder::WaveletTransportBuilder(WaveletTransportBuilder&&) noexcept = default;
WaveletTransportBuilder& WaveletTransportBuilder::operator=(WaveletTransportBuilder&&) noexcept =
    default;

std::uint32_t WaveletTransportBuilder::rows() const { return impl_->rows; }

void WaveletTransportBuilder::addTexelRow(const float* texels, const glm::vec3& albedo) {
  Impl& m = *impl_;
  m.scratch.assign(texels, texels + m.lights);
  cubeHaarForward(m.scratch.data(), m.n);
  for (std::size_t j = 0; j < m.lights; ++j) m.addValue(std::uint32_t(j), float(m.scratch[j]));
  m.endRow(albedo);
}

void WaveletTransportBuilder::addHaarRow(const float* coefficients, const glm::vec3& albedo) {
  Impl& m = *impl_;
  for (std::size_t j = 0; j < m.lights; ++j) m.addValue(std::uint32_t(j), coefficients[j]);
  m.endRow(albedo);
}

void WaveletTransportBuilder::addSparseHaarRow(const std::uint32_t* lights, const float* values,
                                               std::size_t count, const glm::vec3& albedo) {
  Impl& m = *impl_;
  for (std::size_t i = 0; i < count; ++i) {
    assert(lights[i] < m.lights && "addSparseHaarRow(): light index out of range");
    m.addValue(lights[i], values[i]);
  }
  m.endRow(albedo);
}

Expected<WaveletTransport> WaveletTransportBuilder::build() {
  Impl& m = *impl_;
  if (!m.error.empty()) {
    Status s = Status::invalid(m.error);
    impl_ = std::make_unique<Impl>();
    return s;
  }
  if (m.rows % kWaveletBlockRows != 0) m.flushBlock();

  WaveletTransport t;
  t.faceSize = m.n;
  t.rows = m.rows;
  t.quantized = m.options.quantize;
  t.bits = m.options.quantization.bits;
  t.albedo = std::move(m.albedo);
  t.columnNorm.resize(m.lights);
  for (std::size_t j = 0; j < m.lights; ++j) t.columnNorm[j] = float(std::sqrt(m.columnNorm2[j]));

  // Pass 1: runs per light, then each run's slot and non-zero count in light-major order.
  t.lightRunBegin.assign(m.lights + 1, 0);
  for (const BlockRuns& b : m.blocks)
    for (std::uint32_t j : b.light) ++t.lightRunBegin[j + 1];
  for (std::size_t j = 0; j < m.lights; ++j) t.lightRunBegin[j + 1] += t.lightRunBegin[j];
  const std::size_t runs = t.lightRunBegin[m.lights];
  t.runBlock.resize(runs);
  if (t.quantized) t.runScale.resize(runs);
  t.runNnzBegin.assign(runs + 1, 0);
  std::vector<std::uint64_t> slot(t.lightRunBegin.begin(), t.lightRunBegin.end() - 1);
  for (std::size_t bi = 0; bi < m.blocks.size(); ++bi) {
    const BlockRuns& b = m.blocks[bi];
    for (std::size_t r = 0; r < b.light.size(); ++r) {
      const std::uint64_t h = slot[b.light[r]]++;
      t.runBlock[h] = std::uint32_t(bi);
      if (t.quantized) t.runScale[h] = b.scale[r];
      t.runNnzBegin[h + 1] = b.count[r];
    }
  }
  for (std::size_t h = 0; h < runs; ++h) t.runNnzBegin[h + 1] += t.runNnzBegin[h];

  // Pass 2: copy each block's runs into place, freeing blocks as they are consumed.
  const std::size_t nnz = t.runNnzBegin[runs];
  t.rowInBlock.resize(nnz);
  if (t.quantized)
    t.qvalue.resize(nnz);
  else
    t.fvalue.resize(nnz);
  std::copy(t.lightRunBegin.begin(), t.lightRunBegin.end() - 1, slot.begin());
  for (BlockRuns& b : m.blocks) {
    std::size_t src = 0;
    for (std::size_t r = 0; r < b.light.size(); ++r) {
      const std::uint64_t h = slot[b.light[r]]++;
      const std::uint64_t dst = t.runNnzBegin[h];
      const std::size_t c = b.count[r];
      std::copy_n(b.row.begin() + src, c, t.rowInBlock.begin() + dst);
      if (t.quantized)
        std::copy_n(b.q.begin() + src, c, t.qvalue.begin() + dst);
      else
        std::copy_n(b.f.begin() + src, c, t.fvalue.begin() + dst);
      src += c;
    }
    b = BlockRuns();
  }
  impl_ = std::make_unique<Impl>();
  return t;
}

Expected<WaveletTransport> buildWaveletTransport(const float* texelMatrix, std::size_t rows,
                                                 int faceSize, const WaveletBuildOptions& options,
                                                 const float* albedoRgb) {
  if (!isHaarSize(faceSize))
    return Status::invalid("wavelet transport face size " + std::to_string(faceSize) +
                           " is not a power of two in 1..1024");
  WaveletTransportBuilder builder(faceSize, options);
  const std::size_t lights = cubeWaveletCount(faceSize);
  for (std::size_t r = 0; r < rows; ++r) {
    const glm::vec3 a =
        albedoRgb ? glm::vec3(albedoRgb[3 * r], albedoRgb[3 * r + 1], albedoRgb[3 * r + 2])
                  : glm::vec3(1.0f);
    builder.addTexelRow(texelMatrix + r * lights, a);
  }
  return builder.build();
}

}  // namespace penumbra::core
