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

#include <optional>
#include <string>
#include <vector>

namespace penumbra::render {

class PrtRenderScene : public SceneShader {
 public:
  // Uploads every object of `scene` (a GL context must be current); `label` (the pack path)
  // prefixes error messages.
  static core::Expected<PrtRenderScene> upload(const runtime::PrtScene& scene,
                                               const std::string& label);

  // Objects given directly (e.g. runtime::BakedScene::partData of a scene's SH parts), each with
  // its worldFromBake (Lighting::inObjectFrame: identity unless an instance lit in its
  // prototype's bake frame); worldFromBake.size() == objects.size().
  static core::Expected<PrtRenderScene> upload(const std::vector<runtime::PrtObject>& objects,
                                               const std::vector<glm::dmat3>& worldFromBake,
                                               const std::string& label);

  // Per object: the lighting in its bake frame. Pack objects are baked in world directions at
  // their pack pose and do not move here, so worldFromBake is the identity.
  void setLighting(const runtime::Lighting& lighting);
  // Truncates object i's sum to its first n² coefficients (n in 1..its baked order; 0 = all of
  // them), e.g. to preview a cheaper SH path. Takes effect at once when lighting is set.
  void setOrderLimit(std::size_t object, int order);
  // The order object i is drawn with now (its baked order unless limited).
  int drawnOrder(std::size_t object) const;
  // Hidden objects are not drawn (e.g. drawn by another path: the wavelet one).
  void setVisible(std::size_t object, bool visible) { objects_[object].visible = visible; }
  bool visible(std::size_t object) const { return objects_[object].visible; }

  void setCamera(const glm::dmat4& view, const glm::dmat4& projection) override;
  void drawScene() override;

  const Bounds& worldBounds() const { return bounds_; }
  std::size_t objectCount() const { return objects_.size(); }
  std::size_t triangles() const { return triangles_; }
  const std::string& objectName(std::size_t i) const { return objects_[i].name; }
  int bakedOrder(std::size_t i) const { return objects_[i].buffers.order(); }
  std::size_t vertexCount(std::size_t i) const { return objects_[i].buffers.vertexCount(); }

 private:
  struct Object {
    std::string name;
    gl::PrtMeshBuffers buffers;
    glm::dmat4 worldFromObject{1.0};
    std::vector<glm::vec3> lighting;  // order² RGB radiance in the object's bake frame
    int orderLimit = 0;               // 0: the baked order
    bool visible = true;
    glm::dmat3 worldFromBake{1.0};
  };
  core::Status add(const runtime::PrtObject& o, const glm::dmat3& worldFromBake,
                   const std::string& label);
  void lightObject(Object& o) const;
  explicit PrtRenderScene(gl::PrtShading shading) : shading_(std::move(shading)) {}
  gl::PrtShading shading_;
  std::optional<runtime::Lighting> lighting_;
  std::vector<Object> objects_;
  Bounds bounds_;
  std::size_t triangles_ = 0;
};

}  // namespace penumbra::render
