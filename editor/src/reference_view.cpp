// Reference and difference views (reference_view.h).
#include "reference_view.h"

#include <penumbra/gl/draw_state.h>

#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>

namespace penumbra::editor {

const char* viewModeName(ViewMode m) {
  switch (m) {
    case ViewMode::kDrawn:
      return "drawn";
    case ViewMode::kReference:
      return "reference";
    case ViewMode::kDifference:
      return "difference";
    case ViewMode::kSplit:
      return "split";
  }
  return "?";
}

glm::vec3 heatColour(double e, double scale) {
  // Piecewise-linear ramp through black, blue, green, yellow and red.
  static const glm::vec3 kStops[] = {{0, 0, 0}, {0, 0, 1}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}};
  const double t = std::clamp(scale > 0 ? e / scale : 0.0, 0.0, 1.0) * 4.0;
  const int i = std::min(int(t), 3);
  return glm::mix(kStops[i], kStops[i + 1], float(t - i));
}

core::Expected<std::unique_ptr<ReferenceView>> ReferenceView::create(const scene::Scene& scene) {
  auto shading = gl::VertexColorShading::create();
  if (!shading) return shading.status();
  std::unique_ptr<ReferenceView> v(new ReferenceView(std::move(*shading)));
  for (std::size_t i = 0; i < scene.drawableCount(); ++i) {
    const scene::DrawableInfo& d = scene.drawable(i);
    const runtime::BakedObject& o = scene.baked().object(d.object);
    const runtime::PrtObject p = scene.baked().partData(o, o.parts[d.part]);
    auto mesh = gl::StreamedColorMesh::create(p.positions, p.indices, gl::StreamMode::kOrphan);
    if (!mesh) return mesh.status();
    v->meshes_.emplace_back(std::move(*mesh));
    v->world_.push_back(p.worldFromObject);
  }
  return v;
}

core::Status ReferenceView::draw(ViewMode mode, const ObjectErrors& errors,
                                 const scene::Camera& camera, const gl::Framebuffer& target,
                                 double heatScale) {
  if (mode == ViewMode::kDrawn) return core::Status::ok();
  if (errors.reference().version == 0)
    return core::Status::invalid("the reference has no pass yet");
  target.bind();
  glViewport(0, 0, target.width(), target.height());
  if (mode == ViewMode::kSplit) {
    glEnable(GL_SCISSOR_TEST);
    glScissor(target.width() / 2, 0, target.width() - target.width() / 2, target.height());
  }
  // The reference replaces the drawn objects (the background stays).
  glClear(GL_DEPTH_BUFFER_BIT);
  shading_.setCamera(camera.view(), camera.projection(double(target.width()) / target.height()));
  {
    const gl::ScopedDrawState state(gl::kOpaqueState);
    for (std::size_t i = 0; i < meshes_.size(); ++i) {
      const std::vector<glm::vec3>& ref = errors.referenceRadiance(i);
      const std::vector<glm::vec3>& drawn = errors.drawnRadiance(i);
      if (!meshes_[i] || ref.size() != meshes_[i]->vertexCount()) continue;
      rgb_.resize(ref.size() * 3);
      double mean = 0;
      for (const glm::vec3& r : ref) mean += (r.x + r.y + r.z) / 3.0;
      mean = std::max(mean / double(std::max<std::size_t>(ref.size(), 1)), 1e-30);
      for (std::size_t v = 0; v < ref.size(); ++v) {
        glm::vec3 c = ref[v];
        if (mode == ViewMode::kDifference) {
          const glm::vec3 dv = drawn.size() == ref.size() ? drawn[v] - ref[v] : ref[v];
          c = heatColour(std::sqrt(double(glm::dot(dv, dv)) / 3.0) / mean, heatScale);
        }
        rgb_[3 * v] = c.x;
        rgb_[3 * v + 1] = c.y;
        rgb_[3 * v + 2] = c.z;
      }
      if (core::Status st = meshes_[i]->updateColors(rgb_.data(), rgb_.size()); !st) return st;
      shading_.draw(*meshes_[i], world_[i]);
    }
  }
  glDisable(GL_SCISSOR_TEST);
  return core::Status::ok();
}

}  // namespace penumbra::editor
