// The wavelet product as an OpenGL 4.3 compute shader (wavelet_product.comp) over the transport
// uploaded as-is into shader storage buffers; see gl/wavelet_compute.h for the scheme.
#include <penumbra/gl/wavelet_compute.h>

#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <utility>

#include "shader_sources.h"

namespace penumbra::gl {
namespace {

constexpr std::uint32_t kRows = core::kWaveletBlockRows;
constexpr std::size_t kTermBytes = 16;  // struct Term { uint light; float r, g, b; } in std430

std::string str(std::uint64_t v) { return std::to_string(v); }

// The layout of core/wavelet_sparse.h, checked in full before anything is uploaded: the shader
// trusts every offset (a bad one reads outside a buffer, which GL leaves undefined).
core::Status validate(const core::WaveletTransportView& t) {
  const std::string what = "wavelet transport for the GPU: ";
  if (t.rows == 0 || t.lights == 0)
    return core::Status::invalid(what + "empty (" + str(t.rows) + " rows, " + str(t.lights) +
                                 " lights)");
  if (t.faceSize < 1 || t.lights != core::cubeWaveletCount(t.faceSize))
    return core::Status::invalid(what + str(t.lights) + " lights do not make a 6·N² cube (N = " +
                                 std::to_string(t.faceSize) + ")");
  if (!t.lightRunBegin || !t.runNnzBegin || (t.runs > 0 && !t.runBlock) ||
      (t.nonZeros > 0 && !t.rowInBlock) || !t.albedo)
    return core::Status::invalid(what + "an index array or the albedo is missing");
  if (t.quantized) {
    if ((t.runs > 0 && !t.runScale) || (t.nonZeros > 0 && !t.qvalue))
      return core::Status::invalid(what + "quantized but without scales or int8 values");
    if (t.bits < 2 || t.bits > 8)
      return core::Status::invalid(what + std::to_string(t.bits) +
                                   "-bit values (the shader reads int8)");
  } else if (t.nonZeros > 0 && !t.fvalue) {
    return core::Status::invalid(what + "float transport without float values");
  }
  // 32-bit offsets in the shader.
  if (t.nonZeros > 0xFFFFFFFFull || t.runs > 0xFFFFFFFEull)
    return core::Status::invalid(what + str(t.nonZeros) + " non-zeros in " + str(t.runs) +
                                 " runs exceed the shader's 32-bit offsets");
  if (t.lightRunBegin[0] != 0 || t.lightRunBegin[t.lights] != t.runs)
    return core::Status::invalid(what + "the light table does not span the " + str(t.runs) +
                                 " runs");
  if (t.runNnzBegin[0] != 0 || t.runNnzBegin[t.runs] != t.nonZeros)
    return core::Status::invalid(what + "the run table does not span the " + str(t.nonZeros) +
                                 " non-zeros");
  const std::uint32_t blocks = t.blocks();
  for (std::size_t j = 0; j < t.lights; ++j) {
    const std::uint64_t h0 = t.lightRunBegin[j], h1 = t.lightRunBegin[j + 1];
    if (h1 < h0 || h1 > t.runs)
      return core::Status::invalid(what + "light " + str(j) + " has runs [" + str(h0) + ", " +
                                   str(h1) + ") outside the " + str(t.runs) + " runs");
    for (std::uint64_t h = h0; h < h1; ++h) {
      const std::uint32_t b = t.runBlock[h];
      if (b >= blocks || (h > h0 && b <= t.runBlock[h - 1]))
        return core::Status::invalid(what + "run " + str(h) + " of light " + str(j) +
                                     " covers block " + str(b) + ": blocks must increase within " +
                                     "a light and stay below " + str(blocks));
    }
  }
  for (std::size_t h = 0; h < t.runs; ++h) {
    const std::uint64_t e0 = t.runNnzBegin[h], e1 = t.runNnzBegin[h + 1];
    if (e1 < e0 || e1 - e0 > kRows || e1 > t.nonZeros)
      return core::Status::invalid(what + "run " + str(h) + " has non-zeros [" + str(e0) + ", " +
                                   str(e1) + "): more than 256 or outside the " + str(t.nonZeros));
    const std::uint64_t row0 = std::uint64_t(t.runBlock[h]) * kRows;
    for (std::uint64_t e = e0; e < e1; ++e) {
      if ((e > e0 && t.rowInBlock[e] <= t.rowInBlock[e - 1]) || row0 + t.rowInBlock[e] >= t.rows)
        return core::Status::invalid(what + "non-zero " + str(e) + " of run " + str(h) +
                                     ": rows must increase within a run and stay below " +
                                     str(t.rows));
    }
  }
  return core::Status::ok();
}

// Bytes packed four to a little-endian word (the shader's byteAt), zero padded.
std::vector<std::uint32_t> packBytes(const void* bytes, std::size_t count) {
  std::vector<std::uint32_t> words((count + 3) / 4, 0u);
  const auto* b = static_cast<const std::uint8_t*>(bytes);
  for (std::size_t e = 0; e < count; ++e) words[e / 4] |= std::uint32_t(b[e]) << (8 * (e % 4));
  return words;
}

std::vector<std::uint32_t> narrow(const std::uint64_t* v, std::size_t count) {
  return std::vector<std::uint32_t>(v, v + count);
}

}  // namespace

bool waveletComputeAvailable() {
  const int v = epoxy_gl_version();
  return v >= 43 || (v >= 42 && epoxy_has_gl_extension("GL_ARB_compute_shader") &&
                     epoxy_has_gl_extension("GL_ARB_shader_storage_buffer_object"));
}

core::Expected<WaveletComputeRelighter> WaveletComputeRelighter::create(
    const core::WaveletTransport& t) {
  const std::size_t runs = t.runs(), nnz = t.nonZeros();
  if (t.rows == 0 || t.lights() == 0)
    return core::Status::invalid("wavelet transport for the GPU: empty (" + str(t.rows) +
                                 " rows, " + str(t.lights()) + " lights)");
  if (t.runNnzBegin.size() != runs + 1 ||
      (t.quantized && (t.runScale.size() != runs || t.qvalue.size() != nnz)) ||
      (!t.quantized && t.fvalue.size() != nnz) || t.albedo.size() != std::size_t(t.rows) * 3)
    return core::Status::invalid("wavelet transport for the GPU: array sizes disagree with its " +
                                 str(runs) + " runs, " + str(nnz) + " non-zeros and " +
                                 str(t.rows) + " rows");
  return create(core::viewOf(t));
}

core::Expected<WaveletComputeRelighter> WaveletComputeRelighter::create(
    const core::WaveletTransportView& t) {
  if (core::Status s = validate(t); !s) return s;
  if (!waveletComputeAvailable())
    return core::Status::internal(
        "the GPU wavelet relighter needs OpenGL 4.3 (compute shaders and storage buffers); this "
        "context has " +
        std::to_string(epoxy_gl_version() / 10) + "." + std::to_string(epoxy_gl_version() % 10));
  GLint64 maxBlock = 0;
  glGetInteger64v(GL_MAX_SHADER_STORAGE_BLOCK_SIZE, &maxBlock);
  GLint maxGroups = 0;
  glGetIntegeri_v(GL_MAX_COMPUTE_WORK_GROUP_COUNT, 0, &maxGroups);
  const std::uint32_t blocks = t.blocks();
  if (std::uint64_t(blocks) > std::uint64_t(maxGroups))
    return core::Status::internal("wavelet transport of " + str(t.rows) + " rows needs " +
                                  str(blocks) + " workgroups; the driver dispatches at most " +
                                  str(std::uint64_t(maxGroups)));

  const std::vector<std::uint32_t> lightRunBegin = narrow(t.lightRunBegin, t.lights + 1);
  const std::vector<std::uint32_t> runNnzBegin = narrow(t.runNnzBegin, t.runs + 1);
  const std::vector<std::uint32_t> rowWords = packBytes(t.rowInBlock, t.nonZeros);
  const std::vector<std::uint32_t> valueWords =
      t.quantized ? packBytes(t.qvalue, t.nonZeros) : std::vector<std::uint32_t>();
  // Every buffer holds at least one word: a zero-sized store cannot be bound.
  struct Upload {
    const void* data;
    std::size_t bytes;
  };
  const Upload uploads[kTerms] = {
      {lightRunBegin.data(), lightRunBegin.size() * 4},
      {t.runBlock, t.runs * 4},
      {t.quantized ? static_cast<const void*>(t.runScale) : nullptr, t.quantized ? t.runs * 4 : 0},
      {runNnzBegin.data(), runNnzBegin.size() * 4},
      {rowWords.data(), rowWords.size() * 4},
      {t.quantized ? static_cast<const void*>(valueWords.data()) : t.fvalue,
       t.quantized ? valueWords.size() * 4 : t.nonZeros * 4},
      {t.albedo, std::size_t(t.rows) * 3 * 4},
  };
  const std::size_t colorBytes = std::size_t(t.rows) * 3 * 4;
  std::size_t largest = colorBytes;
  for (const Upload& u : uploads) largest = std::max(largest, u.bytes);
  if (std::uint64_t(largest) > std::uint64_t(maxBlock))
    return core::Status::internal("wavelet transport of " + str(t.nonZeros) + " non-zeros and " +
                                  str(t.rows) + " rows needs a storage buffer of " + str(largest) +
                                  " bytes; the driver's GL_MAX_SHADER_STORAGE_BLOCK_SIZE is " +
                                  str(std::uint64_t(maxBlock)));

  core::Expected<Program> program = Program::link(
      "wavelet_product",
      {{ShaderStage::kCompute, "wavelet_product.comp", shaders::k_wavelet_product_comp}});
  if (!program) return program.status();

  WaveletComputeRelighter r;
  r.rows_ = t.rows;
  r.lights_ = t.lights;
  r.faceSize_ = t.faceSize;
  r.quantized_ = t.quantized;
  r.program_.emplace(std::move(program.value()));
  r.termCountLocation_ = r.program_->uniformLocation("uTermCount");
  const int rowsLocation = r.program_->uniformLocation("uRows");
  const int quantizedLocation = r.program_->uniformLocation("uQuantized");
  r.program_->use();
  glUniform1ui(rowsLocation, t.rows);
  glUniform1i(quantizedLocation, t.quantized ? 1 : 0);
  glUniform1ui(r.termCountLocation_, 0u);
  glUseProgram(0);

  glGenBuffers(kBufferCount, r.buffers_);
  for (int b = 0; b < kTerms; ++b) {
    const Upload& u = uploads[b];
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, r.buffers_[b]);
    const std::size_t bytes = std::max<std::size_t>(u.bytes, 4);
    glBufferData(GL_SHADER_STORAGE_BUFFER, GLsizeiptr(bytes), nullptr, GL_STATIC_DRAW);
    if (u.bytes > 0) glBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, GLsizeiptr(u.bytes), u.data);
    r.deviceBytes_ += bytes;
  }
  r.termCapacity_ = 256;
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, r.buffers_[kTerms]);
  glBufferData(GL_SHADER_STORAGE_BUFFER, GLsizeiptr(r.termCapacity_ * kTermBytes), nullptr,
               GL_DYNAMIC_DRAW);
  // The colours start black, like a StreamedColorMesh's.
  const std::vector<float> zeros(std::size_t(t.rows) * 3, 0.0f);
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, r.buffers_[kColors]);
  glBufferData(GL_SHADER_STORAGE_BUFFER, GLsizeiptr(colorBytes), zeros.data(), GL_DYNAMIC_COPY);
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
  r.deviceBytes_ += r.termCapacity_ * kTermBytes + colorBytes;
  if (glGetError() == GL_OUT_OF_MEMORY)
    return core::Status::internal("out of GPU memory uploading a wavelet transport of " +
                                  str(r.deviceBytes_) + " bytes");
  return r;
}

WaveletComputeRelighter::WaveletComputeRelighter(WaveletComputeRelighter&& other) noexcept {
  *this = std::move(other);
}

WaveletComputeRelighter& WaveletComputeRelighter::operator=(
    WaveletComputeRelighter&& other) noexcept {
  if (this != &other) {
    release();
    program_ = std::move(other.program_);
    other.program_.reset();
    for (int b = 0; b < kBufferCount; ++b) buffers_[b] = std::exchange(other.buffers_[b], 0u);
    termCountLocation_ = other.termCountLocation_;
    termCapacity_ = std::exchange(other.termCapacity_, 0);
    termScratch_ = std::move(other.termScratch_);
    rows_ = other.rows_;
    lights_ = other.lights_;
    faceSize_ = other.faceSize_;
    quantized_ = other.quantized_;
    deviceBytes_ = std::exchange(other.deviceBytes_, 0);
  }
  return *this;
}

WaveletComputeRelighter::~WaveletComputeRelighter() { release(); }

void WaveletComputeRelighter::release() {
  if (buffers_[0]) glDeleteBuffers(kBufferCount, buffers_);
  for (unsigned& b : buffers_) b = 0;
  program_.reset();
}

core::Status WaveletComputeRelighter::relightTerms(const std::uint32_t* lights, const float* rgb,
                                                   std::size_t count) {
  if (!program_) return core::Status::invalid("GPU wavelet relighter used after a move");
  if (count > 0 && (!lights || !rgb))
    return core::Status::invalid("GPU wavelet relight: " + str(count) + " terms without arrays");
  // Increasing and unique: the CPU relighter's order, which the colours reproduce.
  for (std::size_t i = 0; i < count; ++i) {
    if (lights[i] >= lights_ || (i > 0 && lights[i] <= lights[i - 1]))
      return core::Status::invalid("GPU wavelet relight: term " + str(i) + " is light " +
                                   str(lights[i]) + "; lights must increase and stay below " +
                                   str(lights_));
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(rgb[3 * i + c]))
        return core::Status::invalid("GPU wavelet relight: term " + str(i) + " (light " +
                                     str(lights[i]) + ") has a non-finite coefficient");
  }
  termScratch_.resize(std::max<std::size_t>(count, 1) * 4);
  for (std::size_t i = 0; i < count; ++i) {
    std::memcpy(&termScratch_[4 * i], &lights[i], sizeof(std::uint32_t));
    termScratch_[4 * i + 1] = rgb[3 * i];
    termScratch_[4 * i + 2] = rgb[3 * i + 1];
    termScratch_[4 * i + 3] = rgb[3 * i + 2];
  }
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, buffers_[kTerms]);
  if (count > termCapacity_) {
    termCapacity_ = std::max(count, 2 * termCapacity_);
    glBufferData(GL_SHADER_STORAGE_BUFFER, GLsizeiptr(termCapacity_ * kTermBytes), nullptr,
                 GL_DYNAMIC_DRAW);
  }
  // The previous frame's dispatch may still read the terms; glBufferSubData is ordered after it.
  if (count > 0)
    glBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, GLsizeiptr(count * kTermBytes),
                    termScratch_.data());
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);

  program_->use();
  glUniform1ui(termCountLocation_, GLuint(count));
  for (GLuint b = 0; b < GLuint(kBufferCount); ++b)
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, b, buffers_[b]);
  glDispatchCompute(GLuint((rows_ + kRows - 1) / kRows), 1, 1);
  // The colours are read next as a vertex attribute or copied back (readColors).
  glMemoryBarrier(GL_VERTEX_ATTRIB_ARRAY_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT |
                  GL_SHADER_STORAGE_BARRIER_BIT);
  for (GLuint b = 0; b < GLuint(kBufferCount); ++b)
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, b, 0);
  glUseProgram(0);
  if (glGetError() == GL_OUT_OF_MEMORY)
    return core::Status::internal("out of GPU memory in the wavelet relight dispatch");
  return core::Status::ok();
}

core::Status WaveletComputeRelighter::relight(const std::vector<std::uint32_t>& terms,
                                              const core::CubeWaveletsRgb& lighting) {
  if (lighting.n != faceSize_ || lighting.r.size() != lights_ || lighting.g.size() != lights_ ||
      lighting.b.size() != lights_)
    return core::Status::invalid("GPU wavelet relight: lighting of " + std::to_string(lighting.n) +
                                 "-texel faces for a transport " + "baked at " +
                                 std::to_string(faceSize_));
  std::vector<float> rgb(terms.size() * 3);
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const std::uint32_t j = terms[i];
    if (j >= lights_) return relightTerms(terms.data(), rgb.data(), terms.size());  // names it
    rgb[3 * i] = lighting.r[j];
    rgb[3 * i + 1] = lighting.g[j];
    rgb[3 * i + 2] = lighting.b[j];
  }
  return relightTerms(terms.data(), rgb.data(), terms.size());
}

core::Status WaveletComputeRelighter::readColors(float* rgbOut, std::size_t floatCount) const {
  if (!program_) return core::Status::invalid("GPU wavelet relighter used after a move");
  if (floatCount != std::size_t(rows_) * 3 || !rgbOut)
    return core::Status::invalid("GPU wavelet colours: " + str(floatCount) + " floats for " +
                                 str(rows_) + " rows (expected " + str(std::size_t(rows_) * 3) +
                                 ")");
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, buffers_[kColors]);
  glGetBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, GLsizeiptr(floatCount * sizeof(float)), rgbOut);
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
  if (glGetError() != GL_NO_ERROR)
    return core::Status::internal("GPU wavelet colours: reading the colour buffer failed");
  return core::Status::ok();
}

}  // namespace penumbra::gl
