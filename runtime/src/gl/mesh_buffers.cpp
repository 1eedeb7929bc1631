// Vertex array + buffer objects for indexed triangle meshes (OpenGL 3.3 core).
#include <penumbra/gl/mesh_buffers.h>

#include <epoxy/gl.h>

#include <string>
#include <utility>

namespace penumbra::gl {

core::Expected<MeshBuffers> MeshBuffers::create(const std::vector<glm::vec3>& positions,
                                                const std::vector<glm::vec3>& normals,
                                                const std::vector<std::uint32_t>& indices) {
  if (normals.size() != positions.size()) {
    return core::Status::invalid("mesh has " + std::to_string(positions.size()) +
                                 " positions but " + std::to_string(normals.size()) + " normals");
  }
  return create(positions.empty() ? nullptr : &positions[0].x,
                normals.empty() ? nullptr : &normals[0].x, positions.size(), indices.data(),
                indices.size());
}

core::Expected<MeshBuffers> MeshBuffers::create(const float* positions, const float* normals,
                                                std::size_t vertices, const std::uint32_t* indices,
                                                std::size_t indexCount, const float* texcoords) {
  if (vertices == 0 || indexCount == 0) {
    return core::Status::invalid("mesh has no vertices or no triangles");
  }
  if (indexCount % 3 != 0) {
    return core::Status::invalid("mesh index count " + std::to_string(indexCount) +
                                 " is not a multiple of 3");
  }
  for (std::size_t i = 0; i < indexCount; ++i) {
    if (indices[i] >= vertices) {
      return core::Status::invalid("mesh index " + std::to_string(indices[i]) + " at " +
                                   std::to_string(i) + " is out of range (" +
                                   std::to_string(vertices) + " vertices)");
    }
  }
  MeshBuffers m;
  glGenVertexArrays(1, &m.vao_);
  glGenBuffers(texcoords ? 3 : 2, m.vbo_);
  glGenBuffers(1, &m.ibo_);
  glBindVertexArray(m.vao_);
  const float* streams[2] = {positions, normals};
  const unsigned locations[2] = {kPositionAttribute, kNormalAttribute};
  for (int s = 0; s < 2; ++s) {
    glBindBuffer(GL_ARRAY_BUFFER, m.vbo_[s]);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices * sizeof(glm::vec3)), streams[s],
                 GL_STATIC_DRAW);
    glEnableVertexAttribArray(locations[s]);
    glVertexAttribPointer(locations[s], 3, GL_FLOAT, GL_FALSE, sizeof(glm::vec3), nullptr);
  }
  if (texcoords) {
    glBindBuffer(GL_ARRAY_BUFFER, m.vbo_[2]);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices * 2 * sizeof(float)), texcoords,
                 GL_STATIC_DRAW);
    glEnableVertexAttribArray(kTexcoordAttribute);
    glVertexAttribPointer(kTexcoordAttribute, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
  }
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ibo_);  // recorded in the VAO
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indexCount * sizeof(std::uint32_t)), indices,
               GL_STATIC_DRAW);
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  m.vertexCount_ = vertices;
  m.indexCount_ = indexCount;
  if (glGetError() == GL_OUT_OF_MEMORY) {
    return core::Status::internal("out of GPU memory uploading a mesh of " +
                                  std::to_string(vertices) + " vertices");
  }
  return m;
}

MeshBuffers::MeshBuffers(MeshBuffers&& other) noexcept { *this = std::move(other); }

MeshBuffers& MeshBuffers::operator=(MeshBuffers&& other) noexcept {
  if (this != &other) {
    release();
    vao_ = std::exchange(other.vao_, 0u);
    vbo_[0] = std::exchange(other.vbo_[0], 0u);
    vbo_[1] = std::exchange(other.vbo_[1], 0u);
    vbo_[2] = std::exchange(other.vbo_[2], 0u);
    ibo_ = std::exchange(other.ibo_, 0u);
    vertexCount_ = other.vertexCount_;
    indexCount_ = other.indexCount_;
  }
  return *this;
}

MeshBuffers::~MeshBuffers() { release(); }

void MeshBuffers::release() {
  if (vao_) glDeleteVertexArrays(1, &vao_);
  for (unsigned& b : vbo_)
    if (b) glDeleteBuffers(1, &b);
  if (ibo_) glDeleteBuffers(1, &ibo_);
  vao_ = ibo_ = vbo_[0] = vbo_[1] = vbo_[2] = 0;
}

void MeshBuffers::draw() const {
  glBindVertexArray(vao_);
  glDrawElements(GL_TRIANGLES, GLsizei(indexCount_), GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);
}

}  // namespace penumbra::gl
