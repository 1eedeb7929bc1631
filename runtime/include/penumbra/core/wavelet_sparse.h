// Sparse, light-major wavelet transport (Ng, Ramamoorthi & Hanrahan 2003): the matrix T̃ with one
// row per vertex and one column ("light") per cube wavelet j (wavelet_cube.h), stored so that a
// light's non-zeros are contiguous and the per-frame product streams them.
//
// Layout. Rows are grouped in blocks of kWaveletBlockRows = 256 (block b = rows [256b, 256b+256)).
// For light j, its runs are h in [lightRunBegin[j], lightRunBegin[j+1]), in increasing block order;
// run h covers block runBlock[h] and the non-zeros e in [runNnzBegin[h], runNnzBegin[h+1]), each
// an 8-bit in-block row rowInBlock[e] (increasing within the run) and a value. Indices and values
// are SEPARATE byte arrays (no padded structs): 2 bytes per quantized non-zero.
//   quantized: value = qvalue[e] · runScale[h]   (int8, per-(light, block) scale;
//   wavelet_quantize.h) float:     value = fvalue[e]                 (4 bytes; the exact variant
//   for tests and references)
// Colour: the stored transport is MONO, T̃ of V·max(n·ω,0)·ΔΩ/π (ρ = 1), and each row carries an RGB
// albedo: B_c(v) = albedo_c(v) · Σ_j L̃_{j,c} T̃_j(v). For diffuse direct transport (unshadowed or
// shadowed) colour enters only through ρ, so three value arrays would triple memory and bandwidth
// for no information; one value byte then serves three channels (0.67 bytes per non-zero per
// channel). Interreflected transport (colour bleeding) would need per-channel values.
#pragma once

#include <penumbra/core/status.h>
#include <penumbra/core/wavelet_quantize.h>

#include <glm/vec3.hpp>

#include <cstdint>
#include <memory>
#include <vector>

namespace penumbra::core {

constexpr int kWaveletBlockRows = 256;

struct WaveletTransport {
  int faceSize = 0;        // N: lights = 6·N²
  std::uint32_t rows = 0;  // vertices
  bool quantized = true;
  int bits = 8;  // quantized only

  std::vector<std::uint64_t> lightRunBegin;  // lights + 1
  std::vector<std::uint32_t> runBlock;       // runs
  std::vector<float> runScale;               // runs (quantized only)
  std::vector<std::uint64_t> runNnzBegin;    // runs + 1
  std::vector<std::uint8_t> rowInBlock;      // non-zeros
  std::vector<std::int8_t> qvalue;           // non-zeros (quantized)
  std::vector<float> fvalue;                 // non-zeros (float)

  std::vector<float> columnNorm;  // lights: ‖T̃_·j‖₂ over rows, of the exact values before drop
                                  // and quantization (mono); the "transport" priority weight
  std::vector<float> albedo;  // rows · 3, linear RGB ρ

  std::size_t lights() const { return lightRunBegin.empty() ? 0 : lightRunBegin.size() - 1; }
  std::size_t runs() const { return runBlock.size(); }
  std::size_t nonZeros() const { return rowInBlock.size(); }
  std::uint32_t blocks() const { return (rows + kWaveletBlockRows - 1) / kWaveletBlockRows; }
  // Non-zeros / (rows · lights).
  double density() const;
  // Bytes of the matrix proper: index + value arrays + run headers + light table.
  std::size_t matrixBytes() const;
  // Bytes of one value (1 quantized, 4 float) + one index: what the product reads per non-zero.
  std::size_t bytesPerNonZero() const { return quantized ? 2 : 5; }
};

// The same matrix as read-only arrays owned by someone else (a WaveletTransport, or a pack mapped
// in memory: runtime::waveletTransportView): what the relighter reads, so a mapped pack is relit
// in place without a copy. Counts as in WaveletTransport; runScale null unless quantized, qvalue
// null unless quantized, fvalue null if quantized.
struct WaveletTransportView {
  int faceSize = 0;
  std::uint32_t rows = 0;
  bool quantized = true;
  int bits = 8;
  std::size_t lights = 0, runs = 0, nonZeros = 0;
  const std::uint64_t* lightRunBegin = nullptr;  // lights + 1
  const std::uint32_t* runBlock = nullptr;       // runs
  const float* runScale = nullptr;               // runs
  const std::uint64_t* runNnzBegin = nullptr;    // runs + 1
  const std::uint8_t* rowInBlock = nullptr;      // non-zeros
  const std::int8_t* qvalue = nullptr;           // non-zeros
  const float* fvalue = nullptr;                 // non-zeros
  const float* columnNorm = nullptr;             // lights
  const float* albedo = nullptr;                 // rows · 3

  std::uint32_t blocks() const { return (rows + kWaveletBlockRows - 1) / kWaveletBlockRows; }
  std::size_t bytesPerNonZero() const { return quantized ? 2 : 5; }
};
// A view of `t` (which must outlive it).
WaveletTransportView viewOf(const WaveletTransport& t);

struct WaveletBuildOptions {
  bool quantize = true;          // false: keep float values (exact variant)
  QuantizeOptions quantization;  // bits, dither, seed
  float dropThreshold = 0.0f;    // |T̃| <= threshold is dropped before quantization (absolute,
                                 // in the transport's units); 0 keeps every non-zero
};

// Streams rows in, one vertex at a time, and builds the light-major matrix. Rows are transformed
// (if given in texels), thresholded and held sparsely; each full block of 256 rows is quantized
// as it completes, so memory stays near the final size.
class WaveletTransportBuilder {
 public:
  WaveletTransportBuilder(int faceSize, const WaveletBuildOptions& options);
  ~WaveletTransportBuilder();
  WaveletTransportBuilder(WaveletTransportBuilder&&) noexcept;
  WaveletTransportBuilder& operator=(WaveletTransportBuilder&&) noexcept;

  // One row in the texel domain: 6·N² values T(texel), face-major (wavelet_cube.h);
  // Haar-transformed here (in double).
  void addTexelRow(const float* texels, const glm::vec3& albedo = glm::vec3(1.0f));
  // One row already in the Haar domain, dense (6·N² values).
  void addHaarRow(const float* coefficients, const glm::vec3& albedo = glm::vec3(1.0f));
  // One row in the Haar domain, sparse: `count` (light, value) pairs, lights distinct, any order.
  void addSparseHaarRow(const std::uint32_t* lights, const float* values, std::size_t count,
                        const glm::vec3& albedo = glm::vec3(1.0f));

  std::uint32_t rows() const;
  // The matrix; fails (invalid input) when a value was NaN or infinite, naming the row. Call once:
  // the builder is spent afterwards.
  Expected<WaveletTransport> build();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A dense row-major matrix (rows × 6·N², texel domain) through the builder; albedoRgb (rows · 3)
// may be null for white.
Expected<WaveletTransport> buildWaveletTransport(const float* texelMatrix, std::size_t rows,
                                                 int faceSize, const WaveletBuildOptions& options,
                                                 const float* albedoRgb = nullptr);

}  // namespace penumbra::core
