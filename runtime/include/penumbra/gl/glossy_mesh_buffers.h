// A glossy PRT object on the GPU (runtime/glossy_transfer.h): positions (attribute 0), normals
// (1), texcoords (3), the triangle indices, and the glossy transfer in buffer textures read by
// glossy_transfer.vert (glossy_shading.h).
//
//   whole matrices: the CPU forms t_v = M_v·L each frame (runtime::glossyTransferredRadiance) and
//     updateTransferred() streams n² RGBA32F texels per vertex; the matrices stay on the CPU.
//   clustered PCA:  uploaded once, one R32F run of 1 + N floats per vertex (its cluster index, then
//     its N weights dequantised); updateProjected() streams the clusters' projected lighting,
//     K·(N+1)·n² RGBA32F texels, each frame.
//
// Needs a current OpenGL 3.3+ core context. Not thread-safe (GL state).
#pragma once

#include <penumbra/core/status.h>
#include <penumbra/runtime/glossy_transfer.h>

#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

namespace penumbra::gl {

struct GlossyMeshSource {
  std::string_view name;
  const float* positions = nullptr;  // 3·vertices, object space
  const float* normals = nullptr;    // 3·vertices, object space
  std::size_t vertices = 0;
  const std::uint32_t* indices = nullptr;
  std::size_t indexCount = 0;
  const float* texcoords = nullptr;    // 2·vertices or null
  runtime::GlossyTransferView glossy;  // vertices == `vertices`, order 2..6
};

class GlossyMeshBuffers {
 public:
  // Invalid input naming the object for missing geometry, indices out of range, a glossy view that
  // does not match (order, vertex count) or a texture buffer over GL_MAX_TEXTURE_BUFFER_SIZE.
  static core::Expected<GlossyMeshBuffers> create(const GlossyMeshSource& source);

  GlossyMeshBuffers(GlossyMeshBuffers&& other) noexcept;
  GlossyMeshBuffers& operator=(GlossyMeshBuffers&& other) noexcept;
  GlossyMeshBuffers(const GlossyMeshBuffers&) = delete;
  GlossyMeshBuffers& operator=(const GlossyMeshBuffers&) = delete;
  ~GlossyMeshBuffers();

  // Whole matrices: vertices·n² RGB transferred radiance (vertex-major). Invalid input otherwise.
  core::Status updateTransferred(const glm::vec3* t, std::size_t count);
  // Clustered PCA: K·(N+1)·n² RGB projected lighting (projectGlossyLighting's layout).
  core::Status updateProjected(const glm::vec3* p, std::size_t count);

  runtime::GlossyStorage storage() const { return storage_; }
  int order() const { return order_; }
  int vectors() const { return vectors_; }
  std::size_t vertexCount() const { return vertexCount_; }
  std::size_t indexCount() const { return indexCount_; }
  unsigned vertexArray() const { return vao_; }
  unsigned vertexTexture() const { return vertexTexture_; }
  unsigned frameTexture() const { return frameTexture_; }  // CPCA only, else 0

 private:
  GlossyMeshBuffers() = default;
  void release();
  core::Status stream(unsigned buffer, const glm::vec3* rgb, std::size_t count,
                      std::size_t expected, const char* what);
  unsigned vao_ = 0, positions_ = 0, normals_ = 0, texcoords_ = 0, indices_ = 0;
  unsigned vertexBuffer_ = 0, vertexTexture_ = 0, frameBuffer_ = 0, frameTexture_ = 0;
  runtime::GlossyStorage storage_ = runtime::GlossyStorage::kMatrices;
  int order_ = 0, vectors_ = 0;
  std::size_t clusters_ = 0, vertexCount_ = 0, indexCount_ = 0;
  std::vector<float> staging_;  // RGBA texels of the last stream (reused, no per-frame allocation)
};

}  // namespace penumbra::gl
