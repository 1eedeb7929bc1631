// The scene layer's glossy PRT path (scene.h, DrawnPath::kGlossy; Sloan, Kautz & Snyder 2002 §6,
// Sloan, Hall, Hart & Snyder 2003): upload from the SH unit pack, the per-lighting projection of
// each cluster (or the product with each whole matrix) on the calling thread, and the draw.
#include "scene_impl.h"

#include <penumbra/core/sh.h>

#include <glm/matrix.hpp>

#include <algorithm>

namespace penumbra::scene {

core::Status Scene::Impl::uploadGlossy(Drawable& d, DrawableInfo& info, const runtime::PackView& v,
                                       std::size_t index) {
  const runtime::GlossyTransferView& view = *v.glossy(index);
  if (!glossyShading) {
    auto shading = gl::GlossyShading::create();
    if (!shading) return shading.status();
    glossyShading.emplace(std::move(*shading));
  }
  auto g = std::make_unique<GlossyDrawable>();
  g->view = view;
  g->lobe = runtime::glossyLobe(view);
  const bool cpca = view.storage == runtime::GlossyStorage::kCpca;
  g->info.order = view.order;
  g->info.rows = cpca ? std::size_t(view.clusters) * (view.vectors + 1) : view.vertices;
  g->info.vectors = cpca ? view.vectors : 0;
  g->info.compressionError = view.compressionError;
  gl::GlossyMeshSource src;
  src.name = info.name;
  src.positions = v.positions(index).data();
  src.normals = v.normals(index).data();
  src.vertices = v.object(index).vertexCount;
  src.indices = v.indices(index).data();
  src.indexCount = v.indices(index).size();
  src.texcoords = d.texcoords;
  src.glossy = view;
  auto buffers = gl::GlossyMeshBuffers::create(src);
  if (!buffers) return buffers.status();
  g->buffers.emplace(std::move(*buffers));
  g->lighting.reserve(view.coefficients());
  g->streamed.resize(cpca ? std::size_t(view.clusters) * (view.vectors + 1) * view.coefficients()
                          : std::size_t(view.vertices) * view.coefficients());
  info.glossyOrder = view.order;
  info.glossyClusters = cpca ? view.clusters : 0;
  info.glossyVectors = cpca ? view.vectors : 0;
  d.glossy = std::move(g);
  return core::Status::ok();
}

core::Status Scene::Impl::prepareGlossy(Drawable& d, const DrawableInfo& info) {
  GlossyDrawable& g = *d.glossy;
  g.drawnOrder = std::clamp(info.shOrder, 1, g.view.order);
  if (g.litGeneration == generation) return core::Status::ok();
  const glm::dmat3 worldFromBake = d.object->worldFromBake();
  lighting->inObjectFrame(worldFromBake, g.view.order, &g.lighting);
  if (d.sh) {
    lighting->inObjectFrame(worldFromBake, d.sh->order(), &d.shLighting);
    d.shLitGeneration = generation;
    d.shLitOrder = d.sh->order();
  }
  const std::size_t n2 = g.view.coefficients();
  if (g.view.storage == runtime::GlossyStorage::kCpca) {
    runtime::projectGlossyLighting(g.view, g.lighting.data(), g.streamed.data());
    if (core::Status st = g.buffers->updateProjected(g.streamed.data(), g.streamed.size()); !st)
      return st;
  } else {
    for (std::uint32_t v = 0; v < g.view.vertices; ++v)
      runtime::glossyTransferredRadiance(g.view, v, g.lighting.data(), nullptr,
                                         g.streamed.data() + std::size_t(v) * n2);
    if (core::Status st = g.buffers->updateTransferred(g.streamed.data(), g.streamed.size()); !st)
      return st;
  }
  g.litGeneration = generation;
  return core::Status::ok();
}

void Scene::Impl::drawGlossy(Drawable& d) {
  GlossyDrawable& g = *d.glossy;
  // The chooser's order truncates the lobe: bands past it contribute nothing.
  std::vector<double>& lobe = g.lobe;
  double saved[8] = {};
  for (std::size_t l = 0; l < lobe.size(); ++l) {
    saved[l] = lobe[l];
    if (int(l) >= g.drawnOrder) lobe[l] = 0.0;
  }
  const float* ks = g.view.material.specular;
  (void)glossyShading->setMaterial(lobe, glm::vec3(ks[0], ks[1], ks[2]));
  for (std::size_t l = 0; l < lobe.size(); ++l) lobe[l] = saved[l];
  if (d.sh) (void)glossyShading->setLighting(d.shLighting);
  glossyShading->setSurface(d.surface);
  glossyShading->draw(*g.buffers, d.part->worldFromObject,
                      glm::transpose(d.object->worldFromBake()), d.sh ? &*d.sh : nullptr);
}

}  // namespace penumbra::scene
