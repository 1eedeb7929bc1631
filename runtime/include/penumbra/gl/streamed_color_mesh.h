// A triangle mesh whose per-vertex linear RGB colours are replaced every frame by the CPU (the
// wavelet relighter's output, runtime/wavelet_relight.h), streamed without stalling the pipeline
// on the previous frame's draw. Positions (attribute 0) and indices are static; colours are
// float vec3 in attribute 2 (kColorAttribute).
//
// Streaming strategies (StreamMode):
//   kPersistent — GL 4.4 or GL_ARB_buffer_storage: one immutable buffer of three colour regions
//     mapped once with MAP_PERSISTENT | MAP_COHERENT | MAP_WRITE. Frame f writes region f mod 3
//     (triple buffering); draw() fences the region it read, and the next write to a region first
//     waits for its fence (normally long signalled, two frames later), so the CPU never
//     overwrites colours the GPU is still reading and never waits on the frame in flight.
//   kOrphan — any GL 3.3 context: glBufferData(NULL) orphans the old storage (the driver keeps it
//     alive for draws in flight and hands out fresh memory), then glBufferSubData fills it.
//   kAuto — kPersistent when available, else kOrphan. mode() says which was chosen.
//
// Needs a current OpenGL 3.3+ core context; one thread at a time.
#pragma once

#include <penumbra/core/status.h>

#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace penumbra::gl {

constexpr unsigned kColorAttribute = 2;

enum class StreamMode { kAuto, kOrphan, kPersistent };
const char* streamModeName(StreamMode m);  // "auto", "orphan", "persistent"

class StreamedColorMesh {
 public:
  // Invalid input for an empty mesh, an index count not a multiple of 3 or an index out of range;
  // kPersistent on a context without buffer storage is invalid input too. Colours start at 0.
  static core::Expected<StreamedColorMesh> create(const std::vector<glm::vec3>& positions,
                                                  const std::vector<std::uint32_t>& indices,
                                                  StreamMode mode = StreamMode::kAuto);
  // The same from arrays in place (e.g. a mapped pack): 3·vertices floats, indexCount indices,
  // optionally 2·vertices texture coordinates (attribute 3, kTexcoordAttribute).
  static core::Expected<StreamedColorMesh> create(const float* positions, std::size_t vertices,
                                                  const std::uint32_t* indices,
                                                  std::size_t indexCount,
                                                  StreamMode mode = StreamMode::kAuto,
                                                  const float* texcoords = nullptr);

  StreamedColorMesh(StreamedColorMesh&& other) noexcept;
  StreamedColorMesh& operator=(StreamedColorMesh&& other) noexcept;
  StreamedColorMesh(const StreamedColorMesh&) = delete;
  StreamedColorMesh& operator=(const StreamedColorMesh&) = delete;
  ~StreamedColorMesh();

  // This frame's colours: `rgb` holds vertexCount()·3 floats (r g b per vertex, linear). Invalid
  // input for another count; internal when a fence wait fails (lost context).
  core::Status updateColors(const float* rgb, std::size_t floatCount);
  // The same from a GL buffer holding vertexCount()·3 floats at offset 0 (the GPU relighter's
  // colour buffer, gl/wavelet_compute.h): a GPU-side copy, so the colours never reach the CPU.
  // Invalid input for a zero buffer name.
  core::Status copyColors(unsigned sourceBuffer);
  // glDrawElements with the latest colours (the caller has bound a program, e.g.
  // VertexColorShading), then fences the region it read.
  void draw();

  StreamMode mode() const { return mode_; }  // never kAuto
  std::size_t vertexCount() const { return vertexCount_; }
  std::size_t indexCount() const { return indexCount_; }

 private:
  StreamedColorMesh() = default;
  void release();
  static constexpr int kRegions = 3;
  unsigned vao_ = 0;
  unsigned positions_ = 0;
  unsigned texcoords_ = 0;
  unsigned colors_ = 0;
  unsigned indices_ = 0;
  StreamMode mode_ = StreamMode::kOrphan;
  void* mapped_ = nullptr;       // kPersistent: the whole colour buffer
  void* fences_[kRegions] = {};  // GLsync per region
  int region_ = 0;               // region the latest colours are in
  std::size_t vertexCount_ = 0;
  std::size_t indexCount_ = 0;
};

}  // namespace penumbra::gl
