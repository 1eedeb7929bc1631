// penumbra-render --pack, all-frequency objects: each vertex-row wavelet object of a pack relit on
// the CPU by runtime::WaveletRelighter (Ng, Ramamoorthi & Hanrahan 2003: top-K Haar terms of the
// lighting cube × sparse transport) and drawn with the per-vertex colours streamed to the GPU
// (gl::StreamedColorMesh + gl::VertexColorShading) at the pack's world transforms.
#pragma once

#include "camera.h"
#include "render_scene.h"

#include <penumbra/core/environment.h>
#include <penumbra/core/status.h>
#include <penumbra/core/wavelet_sparse.h>
#include <penumbra/gl/streamed_color_mesh.h>
#include <penumbra/gl/vertex_color_shading.h>
#include <penumbra/runtime/pack.h>
#include <penumbra/runtime/wavelet_relight.h>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace penumbra::render {

class WaveletRenderScene : public SceneShader {
 public:
  // Copies and uploads every pack object with vertex-row wavelet transport (per-pixel objects
  // are skipped: see hasPixelObjects). A GL context must be current; `label` (the pack path)
  // prefixes errors. threads: the relighters' (0 = all cores; results do not depend on it).
  static core::Expected<WaveletRenderScene> upload(const runtime::PackView& pack,
                                                   const std::string& label, int threads = 0);
  // Adds `pack`'s vertex-row wavelet objects after those already here (a scene's several hero
  // packs in one relit set); the new objects' indices start at the previous objectCount().
  core::Status append(const runtime::PackView& pack, const std::string& label, int threads = 0);
  // Does `pack` hold per-pixel (penumbra-bake wavelet --view) objects?
  static bool hasPixelObjects(const runtime::PackView& pack);

  // New lighting: `env` rotated by `rotation` (waveletLightingCube), resampled once per distinct
  // cube size, Haar-transformed per object; then every object is relit.
  core::Status setEnvironment(const core::EnvironmentMap& env, const glm::dmat3& rotation);
  // Selection for all objects (terms 0 = every light of the object).
  void setOptions(const runtime::WaveletRelightOptions& options);
  // Object i's term count (0 = the scene-wide options' count). Relights it when lit.
  void setTerms(std::size_t object, std::size_t terms);
  std::size_t termsUsed(std::size_t object) const;  // K of the last relight
  void setVisible(std::size_t object, bool visible) { objects_[object]->visible = visible; }

  void setCamera(const glm::dmat4& view, const glm::dmat4& projection) override;
  void drawScene() override;

  std::size_t objectCount() const { return objects_.size(); }
  const std::string& objectName(std::size_t i) const { return objects_[i]->name; }
  std::size_t packIndex(std::size_t i) const { return objects_[i]->packIndex; }
  std::size_t lights(std::size_t i) const { return objects_[i]->transport.lights(); }
  std::size_t vertexCount(std::size_t i) const { return objects_[i]->transport.rows; }
  const core::WaveletTransport& transport(std::size_t i) const { return objects_[i]->transport; }
  const runtime::WaveletFrameStats& lastStats(std::size_t i) const { return objects_[i]->stats; }
  // Object i's latest exit radiance, rows × 3 floats (linear RGB per vertex).
  const std::vector<float>& colors(std::size_t i) const { return objects_[i]->rgb; }
  const Bounds& worldBounds() const { return bounds_; }
  std::size_t triangles() const { return triangles_; }

 private:
  struct Object {
    std::string name;
    std::size_t packIndex = 0;
    core::WaveletTransport transport;  // the relighter keeps a reference: Objects never move
    std::unique_ptr<runtime::WaveletRelighter> relighter;
    std::optional<gl::StreamedColorMesh> mesh;
    glm::dmat4 worldFromObject{1.0};
    std::vector<float> rgb;
    std::size_t terms = 0;  // 0: options_.terms
    runtime::WaveletFrameStats stats;
    bool lit = false, visible = true;
  };
  explicit WaveletRenderScene(gl::VertexColorShading shading) : shading_(std::move(shading)) {}
  void relight(Object& o);
  gl::VertexColorShading shading_;
  runtime::WaveletRelightOptions options_;
  std::vector<std::unique_ptr<Object>> objects_;
  Bounds bounds_;
  std::size_t triangles_ = 0;
};

}  // namespace penumbra::render
