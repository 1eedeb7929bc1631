// A baked SH PRT object on the GPU (Sloan, Kautz & Snyder 2002): positions (attribute 0), the
// triangle indices, and the per-vertex transfer vectors in a buffer texture read by the PRT vertex
// program (prt_shading.h). Uploaded once; nothing here changes per frame.
//
// Transfer texture: GL_TEXTURE_BUFFER, internal format GL_RGBA32F (core since 3.1; RGB32F buffer
// textures need GL 4.0, and RGBA needs four times fewer texels and fetches than R32F). Per vertex
// the order² coefficients are cut into G = ceil(order²/4) groups of four, zero-padded:
//   mono (channels 1): G texels, texel g = (T_4g, T_4g+1, T_4g+2, T_4g+3);
//   RGB  (channels 3): 3G texels holding T_{4g,r} T_{4g,g} T_{4g,b} T_{4g+1,r} ... T_{4g+3,b}.
// Vertex v's first texel is v·G·channels; the vertex program finds it from gl_VertexID. At order 8
// RGB that is 48 texels (768 bytes) per vertex; the driver's GL_MAX_TEXTURE_BUFFER_SIZE bounds
// the vertex count (2^27 texels on current desktop drivers: ~2.8 M vertices at order 8 RGB).
//
// Needs a current OpenGL 3.3+ core context.
#pragma once

#include <penumbra/core/status.h>
#include <penumbra/runtime/prt_scene.h>

#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace penumbra::gl {

// What an upload reads, in place (a mapped pack, a PrtObject's vectors): positions 3·vertices
// floats (object space), indexCount indices, transfer vertices·order²·channels floats in the pack
// layout ((v·order² + k)·channels + c), and the per-channel factor on Σ L_i T_i.
struct PrtMeshSource {
  std::string_view name;
  const float* positions = nullptr;
  std::size_t vertices = 0;
  const std::uint32_t* indices = nullptr;
  std::size_t indexCount = 0;
  int order = 0;
  int channels = 0;
  const float* transfer = nullptr;
  glm::vec3 outputScale{1.0f};
  const float* texcoords = nullptr;  // 2·vertices, the base-colour texture's; null: none
};

class PrtMeshBuffers {
 public:
  // Validates once: vertices and triangles present, index count a multiple of 3 and every index in
  // range, order in 1..8, channels 1 or 3, transfer size = vertices · order² · channels, finite
  // transfer, texel count within GL_MAX_TEXTURE_BUFFER_SIZE. Invalid input naming the object
  // otherwise; internal when the driver runs out of memory. The object's data is copied.
  static core::Expected<PrtMeshBuffers> create(const runtime::PrtObject& object);
  static core::Expected<PrtMeshBuffers> create(const PrtMeshSource& source);

  PrtMeshBuffers(PrtMeshBuffers&& other) noexcept;
  PrtMeshBuffers& operator=(PrtMeshBuffers&& other) noexcept;
  PrtMeshBuffers(const PrtMeshBuffers&) = delete;
  PrtMeshBuffers& operator=(const PrtMeshBuffers&) = delete;
  ~PrtMeshBuffers();

  int order() const { return order_; }
  int channels() const { return channels_; }
  // runtime::PrtObject::outputScale(): the per-channel factor applied to Σ L_i T_i.
  const glm::vec3& outputScale() const { return outputScale_; }
  std::size_t vertexCount() const { return vertexCount_; }
  std::size_t indexCount() const { return indexCount_; }

  // Replaces the transfer of vertices [first, first + count) with `transfer` (count·order²·
  // channels floats in the pack layout, finite): how an albedo edit (runtime/reshade.h) reaches the
  // GPU without a new upload. Invalid input for a range outside the mesh or a non-finite value.
  // Leaves GL_TEXTURE_BUFFER unbound.
  core::Status updateTransfer(std::size_t first, std::size_t count, const float* transfer);

  // GL names for PrtShading (and engines that bind them into their own passes).
  unsigned vertexArray() const { return vao_; }
  unsigned transferTexture() const { return texture_; }

 private:
  PrtMeshBuffers() = default;
  void release();
  unsigned vao_ = 0;
  unsigned positions_ = 0;
  unsigned texcoords_ = 0;
  unsigned indices_ = 0;
  unsigned transferBuffer_ = 0;
  unsigned texture_ = 0;
  int order_ = 0;
  int channels_ = 0;
  glm::vec3 outputScale_{1.0f};
  std::size_t vertexCount_ = 0;
  std::size_t indexCount_ = 0;
};

}  // namespace penumbra::gl
