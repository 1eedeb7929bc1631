// The embedding a game does: PackFile → PrtScene → Lighting → gl::PrtShading (Sloan, Kautz &
// Snyder 2002: B = Σ L_i T_i per vertex, lighting rotated per frame, transfer uploaded once).
#include "embed_prt.h"

#include <penumbra/runtime/pack.h>
#include <penumbra/runtime/prt_scene.h>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>

namespace penumbra::sample {

core::Expected<EmbedPrt> EmbedPrt::create(const std::string& pack, const std::string& json) {
  auto file = runtime::PackFile::open(pack);
  if (!file) return file.status();
  auto scene = runtime::PrtScene::fromPack(file->view());
  if (!scene) return core::Status::invalid(pack + ": " + scene.status().message());

  std::vector<glm::dvec3> radiance;
  try {  // nlohmann throws; nothing may cross our API
    std::ifstream in(json);
    if (!in) return core::Status::io(json + ": cannot open");
    const nlohmann::json doc = nlohmann::json::parse(in);
    for (const auto& c : doc.at("radiance_sh"))
      radiance.emplace_back(c.at(0).get<double>(), c.at(1).get<double>(), c.at(2).get<double>());
  } catch (const std::exception& e) {
    return core::Status::invalid(json + ": not a penumbra-bake irradiance JSON (" + e.what() + ")");
  }
  const int order = int(std::lround(std::sqrt(double(radiance.size()))));
  if (auto check = runtime::Lighting::Builder().radiance(order, radiance).build(); !check)
    return core::Status::invalid(json + ": " + check.status().message());

  auto shading = gl::PrtShading::create();
  if (!shading) return shading.status();
  EmbedPrt e(std::move(shading.value()));
  e.order_ = order;
  e.radiance_ = std::move(radiance);
  glm::dvec3 lo(1e300), hi(-1e300);
  for (std::size_t i = 0; i < scene->objectCount(); ++i) {
    const runtime::PrtObject& o = scene->object(i);
    auto buffers = gl::PrtMeshBuffers::create(o);
    if (!buffers) return buffers.status();
    for (const glm::vec3& p : o.positions) {
      const glm::dvec3 w(o.worldFromObject * glm::dvec4(glm::dvec3(p), 1.0));
      lo = glm::min(lo, w);
      hi = glm::max(hi, w);
    }
    e.objects_.push_back({std::move(buffers.value()), o.worldFromObject});
  }
  e.centre_ = 0.5 * (lo + hi);
  e.radius_ = std::max(0.5 * glm::length(hi - lo), 1e-6);
  return e;
}

core::Status EmbedPrt::drawFrame(double seconds, double aspect) {
  const glm::dmat3 turn(glm::rotate(glm::dmat4(1.0), glm::radians(30.0 * seconds), {0, 1, 0}));
  auto lighting = runtime::Lighting::Builder().radiance(order_, radiance_).rotation(turn).build();
  if (!lighting) return lighting.status();
  const glm::dvec3 eye = centre_ + radius_ * glm::dvec3(0.0, 0.4, 3.0);
  shading_.setCamera(glm::lookAt(eye, centre_, {0, 1, 0}),
                     glm::perspective(glm::radians(40.0), aspect, 0.05 * radius_, 10 * radius_));
  for (const Object& o : objects_) {
    // Pack objects are baked in world directions and stay put: worldFromBake is the identity.
    lighting->inObjectFrame(glm::dmat3(1.0), o.buffers.order(), &lighting_);
    if (auto s = shading_.setLighting(lighting_); !s) return s;
    shading_.draw(o.buffers, o.worldFromObject);
  }
  return core::Status::ok();
}

}  // namespace penumbra::sample
