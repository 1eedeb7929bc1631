// Partial re-upload of a PRT object's transfer (prt_mesh_buffers.h layout): the rows an edit
// changed, written with glBufferSubData into the grouped RGBA32F buffer.
#include <penumbra/core/sh.h>
#include <penumbra/gl/prt_mesh_buffers.h>

#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace penumbra::gl {

core::Status PrtMeshBuffers::updateTransfer(std::size_t first, std::size_t count,
                                            const float* transfer) {
  if (first > vertexCount_ || count > vertexCount_ - first)
    return core::Status::invalid("PRT transfer update of vertices " + std::to_string(first) + "+" +
                                 std::to_string(count) + " outside the " +
                                 std::to_string(vertexCount_) + "-vertex mesh");
  const std::size_t coeffs = std::size_t(core::shCount(order_));
  const std::size_t row = coeffs * std::size_t(channels_);
  const std::size_t floatsPerVertex = (coeffs + 3) / 4 * std::size_t(channels_) * 4;
  for (std::size_t i = 0; i < count * row; ++i)
    if (!std::isfinite(transfer[i]))
      return core::Status::invalid("PRT transfer update holds a non-finite value");
  if (count == 0) return core::Status::ok();
  std::vector<float> packed(count * floatsPerVertex, 0.0f);
  for (std::size_t v = 0; v < count; ++v)
    std::copy(transfer + v * row, transfer + (v + 1) * row,
              packed.begin() + std::ptrdiff_t(v * floatsPerVertex));
  glBindBuffer(GL_TEXTURE_BUFFER, transferBuffer_);
  glBufferSubData(GL_TEXTURE_BUFFER, GLintptr(first * floatsPerVertex * sizeof(float)),
                  GLsizeiptr(packed.size() * sizeof(float)), packed.data());
  glBindBuffer(GL_TEXTURE_BUFFER, 0);
  return core::Status::ok();
}

}  // namespace penumbra::gl
