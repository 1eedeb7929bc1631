// Upload of baked SH PRT objects (Sloan, Kautz & Snyder 2002): positions, indices and the transfer
// buffer texture in the grouped RGBA32F layout documented in prt_mesh_buffers.h.
#include <penumbra/gl/prt_mesh_buffers.h>

#include <penumbra/core/sh.h>

#include <epoxy/gl.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace penumbra::gl {
namespace {

core::Status invalid(const PrtMeshSource& o, const std::string& what) {
  return core::Status::invalid("PRT object '" + std::string(o.name) + "': " + what);
}

}  // namespace

core::Expected<PrtMeshBuffers> PrtMeshBuffers::create(const runtime::PrtObject& o) {
  const std::size_t row = std::size_t(o.order) * std::size_t(std::max(o.order, 0)) *
                          std::size_t(std::max(o.channels, 0));
  PrtMeshSource src;
  src.name = o.name;
  src.positions = o.positions.empty() ? nullptr : &o.positions[0].x;
  src.vertices = o.positions.size();
  src.indices = o.indices.data();
  src.indexCount = o.indices.size();
  src.order = o.order;
  src.channels = o.channels;
  src.transfer = o.transfer.data();
  src.outputScale = o.outputScale();
  const bool shapeOk = src.vertices > 0 && src.indexCount > 0 && o.order >= 1 &&
                       o.order <= core::kMaxShOrder && (o.channels == 1 || o.channels == 3);
  if (shapeOk && o.transfer.size() != src.vertices * row)
    return invalid(src, std::to_string(o.transfer.size()) + " transfer values for " +
                            std::to_string(src.vertices) + " vertices (expected " +
                            std::to_string(src.vertices * row) + ")");
  return create(src);
}

core::Expected<PrtMeshBuffers> PrtMeshBuffers::create(const PrtMeshSource& o) {
  const std::size_t vertices = o.vertices;
  if (vertices == 0 || o.indexCount == 0) return invalid(o, "no vertices or no triangles");
  if (o.indexCount % 3 != 0)
    return invalid(o, "index count " + std::to_string(o.indexCount) + " is not a multiple of 3");
  for (std::size_t i = 0; i < o.indexCount; ++i) {
    if (o.indices[i] >= vertices)
      return invalid(o, "index " + std::to_string(o.indices[i]) + " at " + std::to_string(i) +
                            " is out of range (" + std::to_string(vertices) + " vertices)");
  }
  if (o.order < 1 || o.order > core::kMaxShOrder)
    return invalid(o, "SH order " + std::to_string(o.order) + " is outside 1..8");
  if (o.channels != 1 && o.channels != 3)
    return invalid(o, std::to_string(o.channels) + " transfer channels (expected 1 or 3)");
  const std::size_t coeffs = std::size_t(core::shCount(o.order));
  const std::size_t row = coeffs * std::size_t(o.channels);
  for (std::size_t i = 0; i < vertices * row; ++i)
    if (!std::isfinite(o.transfer[i])) return invalid(o, "non-finite transfer value");

  const std::size_t groups = (coeffs + 3) / 4;
  const std::size_t texelsPerVertex = groups * std::size_t(o.channels);
  GLint maxTexels = 0;
  glGetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &maxTexels);
  if (vertices > std::size_t(INT_MAX) / texelsPerVertex ||
      vertices * texelsPerVertex > std::size_t(maxTexels))
    return invalid(o, std::to_string(vertices) + " vertices need " +
                          std::to_string(vertices * texelsPerVertex) +
                          " transfer texels, over this driver's GL_MAX_TEXTURE_BUFFER_SIZE " +
                          std::to_string(maxTexels));

  // Re-pack into groups of four coefficients; the pack's (k, c) interleaving is kept inside a
  // group, so only the zero padding after the last coefficient is new.
  const std::size_t floatsPerVertex = texelsPerVertex * 4;
  std::vector<float> packed(vertices * floatsPerVertex, 0.0f);
  for (std::size_t v = 0; v < vertices; ++v) {
    std::copy(o.transfer + v * row, o.transfer + (v + 1) * row,
              packed.begin() + std::ptrdiff_t(v * floatsPerVertex));
  }

  PrtMeshBuffers m;
  glGenVertexArrays(1, &m.vao_);
  glGenBuffers(1, &m.positions_);
  glGenBuffers(1, &m.indices_);
  glGenBuffers(1, &m.transferBuffer_);
  glGenTextures(1, &m.texture_);
  glBindVertexArray(m.vao_);
  glBindBuffer(GL_ARRAY_BUFFER, m.positions_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices * sizeof(glm::vec3)), o.positions,
               GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);  // kPositionAttribute (mesh_buffers.h)
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(glm::vec3), nullptr);
  if (o.texcoords) {
    glGenBuffers(1, &m.texcoords_);
    glBindBuffer(GL_ARRAY_BUFFER, m.texcoords_);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices * 2 * sizeof(float)), o.texcoords,
                 GL_STATIC_DRAW);
    glEnableVertexAttribArray(3);  // kTexcoordAttribute (mesh_buffers.h)
    glVertexAttribPointer(3, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
  }
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.indices_);  // recorded in the VAO
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(o.indexCount * sizeof(std::uint32_t)), o.indices,
               GL_STATIC_DRAW);
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);

  glBindBuffer(GL_TEXTURE_BUFFER, m.transferBuffer_);
  glBufferData(GL_TEXTURE_BUFFER, GLsizeiptr(packed.size() * sizeof(float)), packed.data(),
               GL_STATIC_DRAW);
  glBindTexture(GL_TEXTURE_BUFFER, m.texture_);
  glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, m.transferBuffer_);
  glBindTexture(GL_TEXTURE_BUFFER, 0);
  glBindBuffer(GL_TEXTURE_BUFFER, 0);

  m.order_ = o.order;
  m.channels_ = o.channels;
  m.outputScale_ = o.outputScale;
  m.vertexCount_ = vertices;
  m.indexCount_ = o.indexCount;
  if (glGetError() == GL_OUT_OF_MEMORY)
    return core::Status::internal("out of GPU memory uploading PRT object '" + std::string(o.name) +
                                  "' (" + std::to_string(vertices) + " vertices)");
  return m;
}

PrtMeshBuffers::PrtMeshBuffers(PrtMeshBuffers&& other) noexcept { *this = std::move(other); }

PrtMeshBuffers& PrtMeshBuffers::operator=(PrtMeshBuffers&& other) noexcept {
  if (this != &other) {
    release();
    vao_ = std::exchange(other.vao_, 0u);
    positions_ = std::exchange(other.positions_, 0u);
    texcoords_ = std::exchange(other.texcoords_, 0u);
    indices_ = std::exchange(other.indices_, 0u);
    transferBuffer_ = std::exchange(other.transferBuffer_, 0u);
    texture_ = std::exchange(other.texture_, 0u);
    order_ = other.order_;
    channels_ = other.channels_;
    outputScale_ = other.outputScale_;
    vertexCount_ = other.vertexCount_;
    indexCount_ = other.indexCount_;
  }
  return *this;
}

PrtMeshBuffers::~PrtMeshBuffers() { release(); }

void PrtMeshBuffers::release() {
  if (texture_) glDeleteTextures(1, &texture_);
  if (vao_) glDeleteVertexArrays(1, &vao_);
  const GLuint buffers[4] = {positions_, texcoords_, indices_, transferBuffer_};
  for (GLuint b : buffers)
    if (b) glDeleteBuffers(1, &b);
  vao_ = positions_ = texcoords_ = indices_ = transferBuffer_ = texture_ = 0;
}

}  // namespace penumbra::gl
