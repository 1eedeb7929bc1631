// Upload of glossy PRT objects (runtime/glossy_transfer.h): geometry once, the clustered PCA
// weights once, and the per-frame transferred radiance or projected lighting streamed into buffer
// textures (layouts in glossy_mesh_buffers.h).
#include <penumbra/gl/glossy_mesh_buffers.h>

#include <epoxy/gl.h>

#include <climits>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace penumbra::gl {
namespace {

core::Status invalid(const GlossyMeshSource& o, const std::string& what) {
  return core::Status::invalid("glossy object '" + std::string(o.name) + "': " + what);
}

}  // namespace

core::Expected<GlossyMeshBuffers> GlossyMeshBuffers::create(const GlossyMeshSource& o) {
  const runtime::GlossyTransferView& g = o.glossy;
  if (o.vertices == 0 || o.indexCount == 0 || !o.positions || !o.normals)
    return invalid(o, "no vertices or no triangles");
  if (o.indexCount % 3 != 0) return invalid(o, "index count is not a multiple of 3");
  for (std::size_t i = 0; i < o.indexCount; ++i)
    if (o.indices[i] >= o.vertices)
      return invalid(o, "index " + std::to_string(o.indices[i]) + " is out of range");
  if (g.order < 2 || g.order > 6 || g.vertices != o.vertices)
    return invalid(o, "glossy transfer of order " + std::to_string(g.order) + " for " +
                          std::to_string(g.vertices) + " vertices (expected order 2..6 for " +
                          std::to_string(o.vertices) + ")");
  const bool cpca = g.storage == runtime::GlossyStorage::kCpca;
  const std::size_t n2 = g.coefficients();
  const std::size_t vertexTexels = cpca ? o.vertices * (g.vectors + 1) : o.vertices * n2;
  const std::size_t frameTexels = cpca ? std::size_t(g.clusters) * (g.vectors + 1) * n2 : 0;
  GLint maxTexels = 0;
  glGetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &maxTexels);
  if (vertexTexels > std::size_t(maxTexels) || frameTexels > std::size_t(maxTexels))
    return invalid(o, "needs " + std::to_string(std::max(vertexTexels, frameTexels)) +
                          " texels, over this driver's GL_MAX_TEXTURE_BUFFER_SIZE " +
                          std::to_string(maxTexels));
  GlossyMeshBuffers m;
  glGenVertexArrays(1, &m.vao_);
  glBindVertexArray(m.vao_);
  const auto attribute = [](unsigned& buffer, GLuint index, int size, const float* data,
                            std::size_t count) {
    glGenBuffers(1, &buffer);
    glBindBuffer(GL_ARRAY_BUFFER, buffer);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(count * size * sizeof(float)), data, GL_STATIC_DRAW);
    glEnableVertexAttribArray(index);
    glVertexAttribPointer(index, size, GL_FLOAT, GL_FALSE, GLsizei(size * sizeof(float)), nullptr);
  };
  attribute(m.positions_, 0, 3, o.positions, o.vertices);  // mesh_buffers.h attribute numbers
  attribute(m.normals_, 1, 3, o.normals, o.vertices);
  if (o.texcoords) attribute(m.texcoords_, 3, 2, o.texcoords, o.vertices);
  glGenBuffers(1, &m.indices_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.indices_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(o.indexCount * sizeof(std::uint32_t)), o.indices,
               GL_STATIC_DRAW);
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);

  std::vector<float> vertexData;
  if (cpca) {
    vertexData.resize(vertexTexels);
    for (std::uint32_t v = 0; v < g.vertices; ++v) {
      float* run = vertexData.data() + std::size_t(v) * (g.vectors + 1);
      run[0] = float(g.clusterOf[v]);  // exact: clusters < 2^24 (GL_MAX_TEXTURE_BUFFER_SIZE)
      for (std::uint32_t k = 0; k < g.vectors; ++k) run[1 + k] = g.weight(v, k);
    }
  } else {
    vertexData.assign(vertexTexels * 4, 0.0f);
  }
  glGenBuffers(1, &m.vertexBuffer_);
  glBindBuffer(GL_TEXTURE_BUFFER, m.vertexBuffer_);
  glBufferData(GL_TEXTURE_BUFFER, GLsizeiptr(vertexData.size() * sizeof(float)), vertexData.data(),
               cpca ? GL_STATIC_DRAW : GL_STREAM_DRAW);
  glGenTextures(1, &m.vertexTexture_);
  glBindTexture(GL_TEXTURE_BUFFER, m.vertexTexture_);
  glTexBuffer(GL_TEXTURE_BUFFER, cpca ? GL_R32F : GL_RGBA32F, m.vertexBuffer_);
  if (cpca) {
    const std::vector<float> zeros(frameTexels * 4, 0.0f);
    glGenBuffers(1, &m.frameBuffer_);
    glBindBuffer(GL_TEXTURE_BUFFER, m.frameBuffer_);
    glBufferData(GL_TEXTURE_BUFFER, GLsizeiptr(zeros.size() * sizeof(float)), zeros.data(),
                 GL_STREAM_DRAW);
    glGenTextures(1, &m.frameTexture_);
    glBindTexture(GL_TEXTURE_BUFFER, m.frameTexture_);
    glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, m.frameBuffer_);
  }
  glBindTexture(GL_TEXTURE_BUFFER, 0);
  glBindBuffer(GL_TEXTURE_BUFFER, 0);
  m.storage_ = g.storage;
  m.order_ = g.order;
  m.vectors_ = int(g.vectors);
  m.clusters_ = g.clusters;
  m.vertexCount_ = o.vertices;
  m.indexCount_ = o.indexCount;
  if (glGetError() == GL_OUT_OF_MEMORY)
    return core::Status::internal("out of GPU memory uploading glossy object '" +
                                  std::string(o.name) + "'");
  return m;
}

core::Status GlossyMeshBuffers::stream(unsigned buffer, const glm::vec3* rgb, std::size_t count,
                                       std::size_t expected, const char* what) {
  if (count != expected)
    return core::Status::invalid(std::string("GlossyMeshBuffers: ") + std::to_string(count) + " " +
                                 what + " values, expected " + std::to_string(expected));
  staging_.resize(count * 4);
  for (std::size_t i = 0; i < count; ++i) {
    for (int c = 0; c < 3; ++c) {
      if (!std::isfinite(rgb[i][c]))
        return core::Status::invalid(std::string("GlossyMeshBuffers: non-finite ") + what);
      staging_[4 * i + std::size_t(c)] = rgb[i][c];
    }
    staging_[4 * i + 3] = 0.0f;
  }
  glBindBuffer(GL_TEXTURE_BUFFER, buffer);
  glBufferSubData(GL_TEXTURE_BUFFER, 0, GLsizeiptr(staging_.size() * sizeof(float)),
                  staging_.data());
  glBindBuffer(GL_TEXTURE_BUFFER, 0);
  return core::Status::ok();
}

core::Status GlossyMeshBuffers::updateTransferred(const glm::vec3* t, std::size_t count) {
  if (storage_ != runtime::GlossyStorage::kMatrices)
    return core::Status::invalid("GlossyMeshBuffers::updateTransferred(): the object is CPCA");
  return stream(vertexBuffer_, t, count, vertexCount_ * std::size_t(order_ * order_),
                "transferred radiance");
}

core::Status GlossyMeshBuffers::updateProjected(const glm::vec3* p, std::size_t count) {
  if (storage_ != runtime::GlossyStorage::kCpca)
    return core::Status::invalid("GlossyMeshBuffers::updateProjected(): whole matrices");
  return stream(frameBuffer_, p, count, clusters_ * std::size_t(vectors_ + 1) * order_ * order_,
                "projected lighting");
}

GlossyMeshBuffers::GlossyMeshBuffers(GlossyMeshBuffers&& other) noexcept {
  *this = std::move(other);
}

GlossyMeshBuffers& GlossyMeshBuffers::operator=(GlossyMeshBuffers&& other) noexcept {
  if (this != &other) {
    release();
    vao_ = std::exchange(other.vao_, 0u);
    positions_ = std::exchange(other.positions_, 0u);
    normals_ = std::exchange(other.normals_, 0u);
    texcoords_ = std::exchange(other.texcoords_, 0u);
    indices_ = std::exchange(other.indices_, 0u);
    vertexBuffer_ = std::exchange(other.vertexBuffer_, 0u);
    vertexTexture_ = std::exchange(other.vertexTexture_, 0u);
    frameBuffer_ = std::exchange(other.frameBuffer_, 0u);
    frameTexture_ = std::exchange(other.frameTexture_, 0u);
    storage_ = other.storage_;
    order_ = other.order_;
    vectors_ = other.vectors_;
    clusters_ = other.clusters_;
    vertexCount_ = other.vertexCount_;
    indexCount_ = other.indexCount_;
    staging_ = std::move(other.staging_);
  }
  return *this;
}

GlossyMeshBuffers::~GlossyMeshBuffers() { release(); }

void GlossyMeshBuffers::release() {
  for (unsigned* t : {&vertexTexture_, &frameTexture_})
    if (*t) glDeleteTextures(1, t);
  for (unsigned* b :
       {&positions_, &normals_, &texcoords_, &indices_, &vertexBuffer_, &frameBuffer_})
    if (*b) glDeleteBuffers(1, b);
  if (vao_) glDeleteVertexArrays(1, &vao_);
  vao_ = positions_ = normals_ = texcoords_ = indices_ = 0;
  vertexBuffer_ = vertexTexture_ = frameBuffer_ = frameTexture_ = 0;
}

}  // namespace penumbra::gl
