// penumbra-render --pack: the PRT objects of a .pnb pack on the GPU, drawn with gl::PrtShading
// (Sloan, Kautz & Snyder 2002) at their pack world transforms.
#pragma once

#include "camera.h"
#include "render_scene.h"

#include <penumbra/core/status.h>
#include <penumbra/gl/prt_mesh_buffers.h>
#include <penumbra/gl/prt_shading.h>
#include <penumbra/runtime/lighting.h>
#include <penumbra/runtime/prt_scene.h>

#include <string>
#include <vector>

namespace penumbra::render {

class PrtRenderScene : public SceneShader {
 public:
  // Uploads every object of `scene` (a GL context must be current); `label` (the pack path)
  // prefixes error messages.
  static core::Expected<PrtRenderScene> upload(const runtime::PrtScene& scene,
                                               const std::string& label);

  // Per object: the lighting in its bake frame. Pack objects are baked in world directions at
  // their pack pose and do not move here, so worldFromBake is the identity.
  void setLighting(const runtime::Lighting& lighting);

  void setCamera(const glm::dmat4& view, const glm::dmat4& projection) override;
  void drawScene() override;

  const Bounds& worldBounds() const { return bounds_; }
  std::size_t objectCount() const { return objects_.size(); }
  std::size_t triangles() const { return triangles_; }

 private:
  struct Object {
    gl::PrtMeshBuffers buffers;
    glm::dmat4 worldFromObject{1.0};
    std::vector<glm::vec3> lighting;  // order² RGB radiance in the object's bake frame
  };
  explicit PrtRenderScene(gl::PrtShading shading) : shading_(std::move(shading)) {}
  gl::PrtShading shading_;
  std::vector<Object> objects_;
  Bounds bounds_;
  std::size_t triangles_ = 0;
};

}  // namespace penumbra::render
