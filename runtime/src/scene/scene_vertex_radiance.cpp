// Scene::vertexRadiance (scene.h): what update() prepared for a drawable, evaluated per vertex on
// the CPU with the same lighting the GL programs received.
#include "scene_impl.h"

#include <penumbra/core/sh.h>
#include <penumbra/core/sh_irradiance.h>

#include <glm/ext/scalar_constants.hpp>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace penumbra::scene {

core::Status Scene::vertexRadiance(std::size_t i, std::vector<glm::vec3>* out) const {
  const Impl& m = *impl_;
  if (i >= m.drawables.size()) return core::Status::invalid("vertexRadiance: no such drawable");
  const Drawable& d = *m.drawables[i];
  if (!m.lighting || m.generation == 0)
    return core::Status::invalid("vertexRadiance: call update() first");
  switch (d.path) {
    case DrawnPath::kSh: {
      const runtime::PrtObject o = m.baked.partData(*d.object, *d.part);
      runtime::relightPrtObject(o, d.shLighting, out);
      return core::Status::ok();
    }
    case DrawnPath::kWavelet: {
      if (core::Status st = d.syncColors(); !st) return st;
      out->resize(d.rgb.size() / 3);
      for (std::size_t v = 0; v < out->size(); ++v)
        (*out)[v] = glm::vec3(d.rgb[3 * v], d.rgb[3 * v + 1], d.rgb[3 * v + 2]);
      return core::Status::ok();
    }
    case DrawnPath::kTriple: {
      const std::vector<float>& rgb = d.triple->rgb;
      out->resize(rgb.size() / 3);
      for (std::size_t v = 0; v < out->size(); ++v)
        (*out)[v] = glm::vec3(rgb[3 * v], rgb[3 * v + 1], rgb[3 * v + 2]);
      return core::Status::ok();
    }
    case DrawnPath::kIrradiance: {
      const core::EnvironmentLighting* env = m.current();
      const int order = m.irradianceOrder;
      const std::vector<glm::dvec3> head(env->windowed.begin(),
                                         env->windowed.begin() + core::shCount(order));
      const std::vector<glm::dvec3> e =
          core::irradianceFromRadiance(order, head, std::vector<double>(std::size_t(order), 1.0));
      const runtime::PrtObject o = m.baked.partData(*d.object, *d.part);
      const glm::dmat3 normalMatrix =
          glm::transpose(glm::inverse(glm::dmat3(d.part->worldFromObject)));
      const glm::dmat3 rt = glm::transpose(m.rotation);
      std::vector<double> y(std::size_t(core::shCount(order)));
      out->assign(o.vertexCount(), glm::vec3(0.0f));
      for (std::size_t v = 0; v < o.normals.size(); ++v) {
        const glm::dvec3 n = normalMatrix * glm::dvec3(o.normals[v]);
        if (glm::dot(n, n) == 0.0) continue;
        core::shEvaluate(order, rt * glm::normalize(n), y.data());
        glm::dvec3 E(0.0);
        for (std::size_t k = 0; k < y.size(); ++k) E += e[k] * y[k];
        (*out)[v] = glm::vec3(glm::dvec3(d.albedo) / glm::pi<double>() * E);
      }
      return core::Status::ok();
    }
    default:
      return core::Status::invalid("vertexRadiance: the drawable was not drawn");
  }
}

}  // namespace penumbra::scene
