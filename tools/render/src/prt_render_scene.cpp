// GPU upload and drawing of a pack's SH PRT objects for penumbra-render (Sloan, Kautz & Snyder
// 2002: per-vertex B = Σ L_i T_i in the vertex program).
#include "prt_render_scene.h"

#include <glm/vec4.hpp>

#include <algorithm>
#include <cassert>
#include <utility>

namespace penumbra::render {

core::Expected<PrtRenderScene> PrtRenderScene::upload(const runtime::PrtScene& scene,
                                                      const std::string& label) {
  auto shading = gl::PrtShading::create();
  if (!shading) return shading.status();
  PrtRenderScene out(std::move(shading.value()));
  for (std::size_t i = 0; i < scene.objectCount(); ++i)
    if (core::Status s = out.add(scene.object(i), glm::dmat3(1.0), label); !s) return s;
  return out;
}

core::Expected<PrtRenderScene> PrtRenderScene::upload(
    const std::vector<runtime::PrtObject>& objects, const std::vector<glm::dmat3>& worldFromBake,
    const std::string& label) {
  assert(objects.size() == worldFromBake.size());
  auto shading = gl::PrtShading::create();
  if (!shading) return shading.status();
  PrtRenderScene out(std::move(shading.value()));
  for (std::size_t i = 0; i < objects.size(); ++i)
    if (core::Status s = out.add(objects[i], worldFromBake[i], label); !s) return s;
  return out;
}

core::Status PrtRenderScene::add(const runtime::PrtObject& o, const glm::dmat3& worldFromBake,
                                 const std::string& label) {
  auto buffers = gl::PrtMeshBuffers::create(o);
  if (!buffers)
    return core::Status(buffers.status().errorClass(), label + ": " + buffers.status().message());
  for (const glm::vec3& p : o.positions)
    bounds_.add(glm::dvec3(o.worldFromObject * glm::dvec4(glm::dvec3(p), 1.0)));
  triangles_ += o.indices.size() / 3;
  objects_.push_back(
      {o.name, std::move(buffers.value()), o.worldFromObject, {}, 0, true, worldFromBake});
  return core::Status::ok();
}

void PrtRenderScene::setLighting(const runtime::Lighting& lighting) {
  lighting_ = lighting;
  for (Object& o : objects_) lightObject(o);
}

void PrtRenderScene::lightObject(Object& o) const {
  const int n = o.orderLimit > 0 ? std::min(o.orderLimit, o.buffers.order()) : o.buffers.order();
  // Fewer coefficients than the transfer holds: PrtShading treats the rest as zero.
  if (lighting_) lighting_->inObjectFrame(o.worldFromBake, n, &o.lighting);
}

void PrtRenderScene::setOrderLimit(std::size_t object, int order) {
  assert(object < objects_.size() && order >= 0);
  objects_[object].orderLimit = order;
  lightObject(objects_[object]);
}

int PrtRenderScene::drawnOrder(std::size_t object) const {
  const Object& o = objects_[object];
  return o.orderLimit > 0 ? std::min(o.orderLimit, o.buffers.order()) : o.buffers.order();
}

void PrtRenderScene::setCamera(const glm::dmat4& view, const glm::dmat4& projection) {
  shading_.setCamera(view, projection);
}

void PrtRenderScene::drawScene() {
  for (const Object& o : objects_) {
    if (!o.visible) continue;
    // Validated shapes (order² ≤ 64, finite: Lighting checked them), so this cannot fail.
    [[maybe_unused]] const core::Status s = shading_.setLighting(o.lighting);
    assert(s && "PrtRenderScene::drawScene(): setLighting() was not called");
    shading_.draw(o.buffers, o.worldFromObject);
  }
}

}  // namespace penumbra::render
