// Per-frame vertex colour streaming without pipeline stalls: persistent-mapped triple buffering
// with fences (GL 4.4 / ARB_buffer_storage), else buffer orphaning (GL 3.3).
#include <penumbra/gl/streamed_color_mesh.h>

#include <epoxy/gl.h>

#include <cstring>
#include <string>
#include <utility>

namespace penumbra::gl {
namespace {

bool hasBufferStorage() {
  return epoxy_gl_version() >= 44 || epoxy_has_gl_extension("GL_ARB_buffer_storage");
}

constexpr GLbitfield kPersistentFlags =
    GL_MAP_WRITE_BIT | GL_MAP_PERSISTENT_BIT | GL_MAP_COHERENT_BIT;
constexpr GLuint64 kFenceTimeoutNs = 5'000'000'000ull;  // a GPU this late is lost, not busy

}  // namespace

const char* streamModeName(StreamMode m) {
  switch (m) {
    case StreamMode::kAuto:
      return "auto";
    case StreamMode::kOrphan:
      return "orphan";
    default:
      return "persistent";
  }
}

core::Expected<StreamedColorMesh> StreamedColorMesh::create(
    const std::vector<glm::vec3>& positions, const std::vector<std::uint32_t>& indices,
    StreamMode mode) {
  return create(positions.empty() ? nullptr : &positions[0].x, positions.size(), indices.data(),
                indices.size(), mode);
}

core::Expected<StreamedColorMesh> StreamedColorMesh::create(const float* positions,
                                                            std::size_t vertices,
                                                            const std::uint32_t* indices,
                                                            std::size_t indexCount, StreamMode mode,
                                                            const float* texcoords) {
  if (vertices == 0 || indexCount == 0)
    return core::Status::invalid("streamed mesh has no vertices or no triangles");
  if (indexCount % 3 != 0)
    return core::Status::invalid("streamed mesh index count " + std::to_string(indexCount) +
                                 " is not a multiple of 3");
  for (std::size_t i = 0; i < indexCount; ++i) {
    if (indices[i] >= vertices)
      return core::Status::invalid("streamed mesh index " + std::to_string(indices[i]) + " at " +
                                   std::to_string(i) + " is out of range (" +
                                   std::to_string(vertices) + " vertices)");
  }
  const bool storage = hasBufferStorage();
  if (mode == StreamMode::kPersistent && !storage)
    return core::Status::invalid(
        "persistent colour streaming needs OpenGL 4.4 or GL_ARB_buffer_storage");
  if (mode == StreamMode::kAuto) mode = storage ? StreamMode::kPersistent : StreamMode::kOrphan;

  StreamedColorMesh m;
  m.mode_ = mode;
  m.vertexCount_ = vertices;
  m.indexCount_ = indexCount;
  const GLsizeiptr regionBytes = GLsizeiptr(vertices * sizeof(glm::vec3));
  glGenVertexArrays(1, &m.vao_);
  glGenBuffers(1, &m.positions_);
  glGenBuffers(1, &m.colors_);
  glGenBuffers(1, &m.indices_);
  glBindVertexArray(m.vao_);
  glBindBuffer(GL_ARRAY_BUFFER, m.positions_);
  glBufferData(GL_ARRAY_BUFFER, regionBytes, positions, GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);  // kPositionAttribute (mesh_buffers.h)
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(glm::vec3), nullptr);
  if (texcoords) {
    glGenBuffers(1, &m.texcoords_);
    glBindBuffer(GL_ARRAY_BUFFER, m.texcoords_);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices * 2 * sizeof(float)), texcoords,
                 GL_STATIC_DRAW);
    glEnableVertexAttribArray(3);  // kTexcoordAttribute (mesh_buffers.h)
    glVertexAttribPointer(3, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
  }

  glBindBuffer(GL_ARRAY_BUFFER, m.colors_);
  if (mode == StreamMode::kPersistent) {
    glBufferStorage(GL_ARRAY_BUFFER, regionBytes * kRegions, nullptr, kPersistentFlags);
    m.mapped_ = glMapBufferRange(GL_ARRAY_BUFFER, 0, regionBytes * kRegions, kPersistentFlags);
    if (m.mapped_) std::memset(m.mapped_, 0, std::size_t(regionBytes) * kRegions);
  } else {
    const std::vector<glm::vec3> zeros(vertices, glm::vec3(0.0f));
    glBufferData(GL_ARRAY_BUFFER, regionBytes, zeros.data(), GL_STREAM_DRAW);
  }
  glEnableVertexAttribArray(kColorAttribute);
  glVertexAttribPointer(kColorAttribute, 3, GL_FLOAT, GL_FALSE, sizeof(glm::vec3), nullptr);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.indices_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indexCount * sizeof(std::uint32_t)), indices,
               GL_STATIC_DRAW);
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  if (glGetError() == GL_OUT_OF_MEMORY || (mode == StreamMode::kPersistent && !m.mapped_))
    return core::Status::internal("could not allocate/map the colour stream of a mesh of " +
                                  std::to_string(vertices) + " vertices");
  return m;
}

core::Status StreamedColorMesh::updateColors(const float* rgb, std::size_t floatCount) {
  if (floatCount != vertexCount_ * 3)
    return core::Status::invalid("streamed colours: " + std::to_string(floatCount) +
                                 " floats for " + std::to_string(vertexCount_) +
                                 " vertices (expected " + std::to_string(vertexCount_ * 3) + ")");
  const std::size_t regionBytes = vertexCount_ * sizeof(glm::vec3);
  if (mode_ == StreamMode::kOrphan) {
    glBindBuffer(GL_ARRAY_BUFFER, colors_);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(regionBytes), nullptr, GL_STREAM_DRAW);
    glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(regionBytes), rgb);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    return core::Status::ok();
  }
  const int next = (region_ + 1) % kRegions;
  if (fences_[next]) {
    // Read two frames ago: normally signalled already, so this does not wait.
    const GLsync fence = static_cast<GLsync>(fences_[next]);
    const GLenum r = glClientWaitSync(fence, GL_SYNC_FLUSH_COMMANDS_BIT, kFenceTimeoutNs);
    glDeleteSync(fence);
    fences_[next] = nullptr;
    if (r != GL_ALREADY_SIGNALED && r != GL_CONDITION_SATISFIED)
      return core::Status::internal(
          "streamed colours: the GPU did not release a colour region "
          "within 5 s (lost context?)");
  }
  std::memcpy(static_cast<char*>(mapped_) + std::size_t(next) * regionBytes, rgb, regionBytes);
  region_ = next;
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, colors_);
  glVertexAttribPointer(kColorAttribute, 3, GL_FLOAT, GL_FALSE, sizeof(glm::vec3),
                        reinterpret_cast<const void*>(std::size_t(next) * regionBytes));
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  return core::Status::ok();
}

core::Status StreamedColorMesh::copyColors(unsigned sourceBuffer) {
  if (sourceBuffer == 0) return core::Status::invalid("streamed colours: no source buffer");
  const std::size_t regionBytes = vertexCount_ * sizeof(glm::vec3);
  std::size_t offset = 0;
  if (mode_ == StreamMode::kOrphan) {
    glBindBuffer(GL_COPY_WRITE_BUFFER, colors_);
    glBufferData(GL_COPY_WRITE_BUFFER, GLsizeiptr(regionBytes), nullptr, GL_STREAM_DRAW);
  } else {
    const int next = (region_ + 1) % kRegions;
    if (fences_[next]) {
      // As updateColors: the draw two frames ago must be done with the region before the copy
      // (the copy is ordered after it on the GPU anyway; the fence is only the CPU's bookkeeping).
      glDeleteSync(static_cast<GLsync>(fences_[next]));
      fences_[next] = nullptr;
    }
    region_ = next;
    offset = std::size_t(next) * regionBytes;
    glBindBuffer(GL_COPY_WRITE_BUFFER, colors_);
  }
  glBindBuffer(GL_COPY_READ_BUFFER, sourceBuffer);
  glCopyBufferSubData(GL_COPY_READ_BUFFER, GL_COPY_WRITE_BUFFER, 0, GLintptr(offset),
                      GLsizeiptr(regionBytes));
  glBindBuffer(GL_COPY_READ_BUFFER, 0);
  glBindBuffer(GL_COPY_WRITE_BUFFER, 0);
  if (mode_ == StreamMode::kPersistent) {
    glBindVertexArray(vao_);
    glBindBuffer(GL_ARRAY_BUFFER, colors_);
    glVertexAttribPointer(kColorAttribute, 3, GL_FLOAT, GL_FALSE, sizeof(glm::vec3),
                          reinterpret_cast<const void*>(offset));
    glBindVertexArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
  }
  if (glGetError() == GL_OUT_OF_MEMORY)
    return core::Status::internal("streamed colours: out of GPU memory for the copy");
  return core::Status::ok();
}

void StreamedColorMesh::draw() {
  glBindVertexArray(vao_);
  glDrawElements(GL_TRIANGLES, GLsizei(indexCount_), GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);
  if (mode_ == StreamMode::kPersistent) {
    // A later fence covers every earlier draw of the region, so keep only the newest.
    if (fences_[region_]) glDeleteSync(static_cast<GLsync>(fences_[region_]));
    fences_[region_] = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
  }
}

StreamedColorMesh::StreamedColorMesh(StreamedColorMesh&& other) noexcept {
  *this = std::move(other);
}

StreamedColorMesh& StreamedColorMesh::operator=(StreamedColorMesh&& other) noexcept {
  if (this != &other) {
    release();
    vao_ = std::exchange(other.vao_, 0u);
    positions_ = std::exchange(other.positions_, 0u);
    texcoords_ = std::exchange(other.texcoords_, 0u);
    colors_ = std::exchange(other.colors_, 0u);
    indices_ = std::exchange(other.indices_, 0u);
    mode_ = other.mode_;
    mapped_ = std::exchange(other.mapped_, nullptr);
    for (int i = 0; i < kRegions; ++i) fences_[i] = std::exchange(other.fences_[i], nullptr);
    region_ = other.region_;
    vertexCount_ = other.vertexCount_;
    indexCount_ = other.indexCount_;
  }
  return *this;
}

StreamedColorMesh::~StreamedColorMesh() { release(); }

void StreamedColorMesh::release() {
  for (void*& f : fences_) {
    if (f) glDeleteSync(static_cast<GLsync>(f));
    f = nullptr;
  }
  if (mapped_) {
    glBindBuffer(GL_ARRAY_BUFFER, colors_);
    glUnmapBuffer(GL_ARRAY_BUFFER);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    mapped_ = nullptr;
  }
  if (vao_) glDeleteVertexArrays(1, &vao_);
  const GLuint buffers[4] = {positions_, texcoords_, colors_, indices_};
  for (GLuint b : buffers)
    if (b) glDeleteBuffers(1, &b);
  vao_ = positions_ = texcoords_ = colors_ = indices_ = 0;
}

}  // namespace penumbra::gl
