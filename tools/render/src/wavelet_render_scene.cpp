// All-frequency relighting of a pack's wavelet objects for penumbra-render and the editor (Ng,
// Ramamoorthi & Hanrahan 2003): CPU sparse product per object, colours streamed to the GPU.
#include "wavelet_render_scene.h"

#include "wavelet_lighting.h"

#include <glm/gtc/type_ptr.hpp>
#include <glm/vec4.hpp>

#include <algorithm>
#include <cassert>
#include <map>
#include <utility>

namespace penumbra::render {

bool WaveletRenderScene::hasPixelObjects(const runtime::PackView& pack) {
  for (std::size_t i = 0; i < pack.objectCount(); ++i) {
    const runtime::PackWaveletInfo* w = pack.wavelet(i);
    if (w && w->rowKind == runtime::WaveletRows::kPixels) return true;
  }
  return false;
}

core::Expected<WaveletRenderScene> WaveletRenderScene::upload(const runtime::PackView& pack,
                                                              const std::string& label,
                                                              int threads) {
  auto shading = gl::VertexColorShading::create();
  if (!shading) return shading.status();
  WaveletRenderScene out(std::move(shading.value()));
  if (core::Status s = out.append(pack, label, threads); !s) return s;
  return out;
}

core::Status WaveletRenderScene::append(const runtime::PackView& pack, const std::string& label,
                                        int threads) {
  WaveletRenderScene& out = *this;
  for (std::size_t i = 0; i < pack.objectCount(); ++i) {
    const runtime::PackWaveletInfo* w = pack.wavelet(i);
    if (!w || w->rowKind != runtime::WaveletRows::kVertices) continue;
    const runtime::PackObjectInfo& info = pack.object(i);
    auto o = std::make_unique<Object>();
    o->name = std::string(info.name);
    o->packIndex = i;
    o->transport = pack.copyWaveletTransport(i);
    o->worldFromObject = glm::make_mat4(info.worldFromObject);
    const runtime::Span<float> p = pack.positions(i);
    const runtime::Span<std::uint32_t> idx = pack.indices(i);
    std::vector<glm::vec3> positions(info.vertexCount);
    for (std::size_t v = 0; v < positions.size(); ++v) {
      positions[v] = {p[3 * v], p[3 * v + 1], p[3 * v + 2]};
      out.bounds_.add(glm::dvec3(o->worldFromObject * glm::dvec4(glm::dvec3(positions[v]), 1.0)));
    }
    std::vector<std::uint32_t> indices(idx.begin(), idx.end());
    auto mesh = gl::StreamedColorMesh::create(positions, indices);
    if (!mesh)
      return core::Status(mesh.status().errorClass(),
                          label + ": object '" + o->name + "': " + mesh.status().message());
    o->mesh.emplace(std::move(mesh.value()));
    o->relighter = std::make_unique<runtime::WaveletRelighter>(o->transport, threads);
    o->rgb.assign(std::size_t(o->transport.rows) * 3, 0.0f);
    out.triangles_ += indices.size() / 3;
    out.objects_.push_back(std::move(o));
  }
  return core::Status::ok();
}

core::Status WaveletRenderScene::setEnvironment(const core::EnvironmentMap& env,
                                                const glm::dmat3& rotation) {
  std::map<int, core::EnvironmentMap> cubes;  // one resampling per cube size
  for (auto& o : objects_) {
    const int n = o->transport.faceSize;
    auto it = cubes.find(n);
    if (it == cubes.end()) it = cubes.emplace(n, waveletLightingCube(env, n, rotation)).first;
    if (core::Status s = o->relighter->setLighting(it->second); !s) return s;
    o->lit = true;
    relight(*o);
  }
  return core::Status::ok();
}

void WaveletRenderScene::setOptions(const runtime::WaveletRelightOptions& options) {
  options_ = options;
  for (auto& o : objects_) relight(*o);
}

void WaveletRenderScene::setTerms(std::size_t object, std::size_t terms) {
  assert(object < objects_.size());
  objects_[object]->terms = terms;
  relight(*objects_[object]);
}

std::size_t WaveletRenderScene::termsUsed(std::size_t object) const {
  const Object& o = *objects_[object];
  const std::size_t k = o.terms ? o.terms : options_.terms;
  return k == 0 ? o.transport.lights() : std::min(k, o.transport.lights());
}

void WaveletRenderScene::relight(Object& o) {
  if (!o.lit) return;
  runtime::WaveletRelightOptions opt = options_;
  opt.terms = o.terms ? o.terms : options_.terms;
  if (opt.terms == 0 || opt.terms > o.transport.lights()) opt.terms = o.transport.lights();
  o.stats = o.relighter->relight(opt, o.rgb.data());
  // Sizes match by construction; a failure here is a lost context, shown as stale colours.
  [[maybe_unused]] const core::Status s = o.mesh->updateColors(o.rgb.data(), o.rgb.size());
}

void WaveletRenderScene::setCamera(const glm::dmat4& view, const glm::dmat4& projection) {
  shading_.setCamera(view, projection);
}

void WaveletRenderScene::drawScene() {
  for (auto& o : objects_)
    if (o->visible) shading_.draw(*o->mesh, o->worldFromObject);
}

}  // namespace penumbra::render
