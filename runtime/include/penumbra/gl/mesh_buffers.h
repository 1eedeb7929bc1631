// Triangle meshes on the GPU: one VAO with positions (attribute 0) and normals (attribute 1) as
// float vec3 and a uint32 index buffer. Needs a current OpenGL 3.3+ core context.
#pragma once

#include <penumbra/core/status.h>

#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace penumbra::gl {

// Attribute locations every Penumbra vertex program uses.
constexpr unsigned kPositionAttribute = 0;
constexpr unsigned kNormalAttribute = 1;
constexpr unsigned kTexcoordAttribute = 3;  // the base-colour texture's (u, v); absent: (0, 0)

class MeshBuffers {
 public:
  // Invalid input when normals.size() != positions.size(), indices.size() is not a multiple of 3,
  // an index is out of range, or the mesh is empty. Data is copied; the vectors may go.
  static core::Expected<MeshBuffers> create(const std::vector<glm::vec3>& positions,
                                            const std::vector<glm::vec3>& normals,
                                            const std::vector<std::uint32_t>& indices);
  // The same from arrays in place (e.g. a mapped pack): 3·vertices floats each, indexCount
  // indices, and optionally 2·vertices texture coordinates (attribute kTexcoordAttribute).
  static core::Expected<MeshBuffers> create(const float* positions, const float* normals,
                                            std::size_t vertices, const std::uint32_t* indices,
                                            std::size_t indexCount,
                                            const float* texcoords = nullptr);

  MeshBuffers(MeshBuffers&& other) noexcept;
  MeshBuffers& operator=(MeshBuffers&& other) noexcept;
  MeshBuffers(const MeshBuffers&) = delete;
  MeshBuffers& operator=(const MeshBuffers&) = delete;
  ~MeshBuffers();

  // glDrawElements(GL_TRIANGLES) with this mesh's VAO; the caller has bound a program.
  void draw() const;
  std::size_t vertexCount() const { return vertexCount_; }
  std::size_t indexCount() const { return indexCount_; }

 private:
  MeshBuffers() = default;
  void release();
  unsigned vao_ = 0;
  unsigned vbo_[3] = {0, 0, 0};
  unsigned ibo_ = 0;
  std::size_t vertexCount_ = 0;
  std::size_t indexCount_ = 0;
};

}  // namespace penumbra::gl
