// Row-major sparse Haar cube signals (Ng, Ramamoorthi & Hanrahan 2004: per-vertex visibility and
// per-entry BRDF slices of the triple product), quantized like the light-major transport
// (wavelet_quantize.h) but stored one row after another: the triple product reads each vertex's
// visibility in full against that vertex's own lighting × BRDF product, so rows, not lights, are
// what must be contiguous.
//
// Layout. Row r, face f (OpenGL order) holds the non-zeros e in [faceBegin[6r+f],
// faceBegin[6r+f+1]), each an in-face coefficient index[e] (u16, haar2d.h layout, increasing within
// the run) and a value, in SEPARATE arrays (no padded structs):
//   quantized  value = qvalue[e] · faceScale[6r+f]   (int8 in ±Q, Q = 2^(bits−1) − 1; the scale
//              is max|x| of that (row, face) / Q, so each face keeps its own relative precision)
//   float      value = fvalue[e]                      (the exact variant for tests and references)
// 3 bytes per quantized non-zero plus 12 bytes per (row, face). u16 indices: N ≤ 256.
#pragma once

#include <penumbra/core/status.h>
#include <penumbra/core/wavelet_quantize.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace penumbra::core {

inline constexpr int kHaarRowsMaxFace = 256;

struct HaarRows {
  int faceSize = 0;  // N
  std::uint32_t rows = 0;
  bool quantized = true;
  int bits = 8;                          // quantized only
  std::vector<std::uint64_t> faceBegin;  // rows · 6 + 1
  std::vector<float> faceScale;          // rows · 6 (quantized; 0 for an empty face)
  std::vector<std::uint16_t> index;      // non-zeros
  std::vector<std::int8_t> qvalue;       // non-zeros (quantized)
  std::vector<float> fvalue;             // non-zeros (float)

  std::size_t nonZeros() const { return index.size(); }
  // index + value arrays + face tables.
  std::size_t bytes() const;
  // Non-zeros / (rows · 6N²).
  double density() const;
};

// The same arrays owned by someone else (a HaarRows, or a pack mapped in memory).
struct HaarRowsView {
  int faceSize = 0;
  std::uint32_t rows = 0;
  bool quantized = true;
  int bits = 8;
  std::size_t nonZeros = 0;
  const std::uint64_t* faceBegin = nullptr;  // rows · 6 + 1
  const float* faceScale = nullptr;          // rows · 6, null unless quantized
  const std::uint16_t* index = nullptr;
  const std::int8_t* qvalue = nullptr;  // null unless quantized
  const float* fvalue = nullptr;        // null if quantized

  // Non-zeros of row r.
  std::uint64_t rowNonZeros(std::uint32_t r) const {
    return faceBegin[6 * std::size_t(r) + 6] - faceBegin[6 * std::size_t(r)];
  }
  // Row r in the Haar domain, dense (6N² floats, written whole).
  void expandRow(std::uint32_t r, float* dense) const;
};
HaarRowsView viewOf(const HaarRows& rows);

struct HaarRowsOptions {
  bool quantize = true;
  QuantizeOptions quantization;  // dither keys are (row, face)
  float dropThreshold = 0.0f;    // |x| <= threshold is dropped (absolute)
  std::size_t maxTerms = 0;      // keep the largest |x| of each row only (ties: lower index); 0 all
};

// Rows in one at a time; each is sparsified and quantized as it arrives.
class HaarRowsBuilder {
 public:
  HaarRowsBuilder(int faceSize, const HaarRowsOptions& options);
  ~HaarRowsBuilder();
  HaarRowsBuilder(HaarRowsBuilder&&) noexcept;
  HaarRowsBuilder& operator=(HaarRowsBuilder&&) noexcept;

  // 6N² texel values, face-major (wavelet_cube.h); Haar-transformed here in double.
  void addTexelRow(const float* texels);
  void addTexelRow(const double* texels);
  // 6N² Haar coefficients, dense.
  void addHaarRow(const float* coefficients);
  // `count` (cube index, value) pairs, indices distinct, any order.
  void addSparseHaarRow(const std::uint32_t* index, const float* values, std::size_t count);

  std::uint32_t rows() const;
  // Fails (invalid input) when a value was NaN or infinite, naming the row. Call once.
  Expected<HaarRows> build();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace penumbra::core
