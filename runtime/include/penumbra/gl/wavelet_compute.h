// All-frequency wavelet relighting on the GPU: the sparse product of runtime/wavelet_relight.h as
// an OpenGL 4.3 compute shader (wavelet_product.comp) over the same light-major transport
// (core/wavelet_sparse.h) in shader storage buffers, writing per-vertex RGB into a GL buffer that
// a draw reads as its colour attribute, so the colours never come back to the CPU.
//
// Upload: the transport's arrays as they are (the 64-bit run and non-zero offsets narrowed to 32
// bits, the byte arrays packed four to a word), quantized or float, plus the albedo: the same
// bytes the CPU relighter reads, once. Per frame: the K selected terms' light indices and RGB
// coefficients (16 bytes a term) and one dispatch of a workgroup per 256-row block.
//
// Determinism without float atomics (llvmpipe has none): each workgroup owns a block's 256 rows in
// shared memory and takes the selected terms in order, one barrier apart; within a term each
// invocation adds one non-zero of the block's run, whose rows are distinct. So each row sums the
// same products in the same order as the CPU relighter (full and partial runs kept apart, the
// quantized factor rounded to 17 bits so products are exact), and an IEEE-conforming device gives
// the CPU's bytes; any device is within the summation-order bound tests/gl/wavelet_compute_test.cpp
// states. Needs a current OpenGL 4.3+ context (compute shaders, storage buffers); one thread.
#pragma once

#include <penumbra/core/status.h>
#include <penumbra/core/wavelet_cube.h>
#include <penumbra/core/wavelet_sparse.h>
#include <penumbra/gl/program.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace penumbra::gl {

// True when the current context can run the compute path (GL 4.3, or 4.2 with
// GL_ARB_compute_shader and GL_ARB_shader_storage_buffer_object).
bool waveletComputeAvailable();

class WaveletComputeRelighter {
 public:
  // Uploads `transport` (which may be released afterwards). Invalid input for a transport whose
  // arrays disagree with its counts (the layout of core/wavelet_sparse.h, checked in full: offsets
  // monotone and in range, blocks increasing within a light and below blocks(), rows in a run
  // increasing, albedo present) or with more than 2³² − 1 non-zeros; unavailable (internal) when
  // the context has no compute shaders, a buffer exceeds GL_MAX_SHADER_STORAGE_BLOCK_SIZE or the
  // blocks exceed the dispatch limit; internal when GPU memory runs out.
  static core::Expected<WaveletComputeRelighter> create(
      const core::WaveletTransportView& transport);
  static core::Expected<WaveletComputeRelighter> create(const core::WaveletTransport& transport);

  WaveletComputeRelighter(WaveletComputeRelighter&& other) noexcept;
  WaveletComputeRelighter& operator=(WaveletComputeRelighter&& other) noexcept;
  WaveletComputeRelighter(const WaveletComputeRelighter&) = delete;
  WaveletComputeRelighter& operator=(const WaveletComputeRelighter&) = delete;
  ~WaveletComputeRelighter();

  // This frame's colours: `count` terms, lights[i] their light indices (strictly increasing, below
  // lights()) and rgb[3i..3i+2] their lighting coefficients L̃ (finite). Issues the dispatch and a
  // barrier so later vertex fetches and buffer reads see the colours; does not wait for the GPU.
  // Invalid input for terms out of order or range, or a non-finite coefficient.
  core::Status relightTerms(const std::uint32_t* lights, const float* rgb, std::size_t count);
  // The same with the coefficients taken from a whole lighting cube's wavelets (the CPU
  // relighter's lightingWavelets(); its face size must be the transport's) for a selection
  // (runtime::WaveletRelighter::selection(), core::selectWaveletTerms).
  core::Status relight(const std::vector<std::uint32_t>& terms,
                       const core::CubeWaveletsRgb& lighting);

  // The colour buffer: rows()·3 floats, RGB per vertex, tightly packed (a vec3 attribute of
  // stride 12 at offset 0). Owned by the relighter.
  unsigned colorBuffer() const { return buffers_[kColors]; }
  // Reads the colours back (tests, tools: this waits for the GPU). Invalid input unless
  // floatCount == rows()·3.
  core::Status readColors(float* rgbOut, std::size_t floatCount) const;

  std::uint32_t rows() const { return rows_; }
  std::size_t lights() const { return lights_; }
  int faceSize() const { return faceSize_; }
  bool quantized() const { return quantized_; }
  std::size_t deviceBytes() const { return deviceBytes_; }  // all storage buffers together

 private:
  WaveletComputeRelighter() = default;
  void release();
  enum Buffer {
    kLightRunBegin,
    kRunBlock,
    kRunScale,
    kRunNnzBegin,
    kRowInBlock,
    kValues,
    kAlbedo,
    kTerms,
    kColors,
    kBufferCount
  };
  std::optional<Program> program_;
  unsigned buffers_[kBufferCount] = {};
  int termCountLocation_ = -1;
  std::size_t termCapacity_ = 0;  // terms the kTerms buffer holds
  std::vector<float> termScratch_;
  std::uint32_t rows_ = 0;
  std::size_t lights_ = 0;
  int faceSize_ = 0;
  bool quantized_ = true;
  std::size_t deviceBytes_ = 0;
};

}  // namespace penumbra::gl
