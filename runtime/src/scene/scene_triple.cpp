// The scene layer's triple product path (scene.h, DrawnPath::kTriple; Ng, Ramamoorthi & Hanrahan
// 2004): upload from whichever of the part's packs holds triple data (read in place), the
// per-frame relighting on the scene's job system when the lighting, K or the eye changed, and the
// draw as streamed vertex colours.
#include "scene_impl.h"

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace penumbra::scene {

namespace {

// The part's pack object holding triple data: its SH, wavelet or mesh pack (an object baked with
// `penumbra-bake wavelet --glossy` alone opens as a mesh-only object), or null.
const runtime::PackView* triplePack(const runtime::BakedObject& o, const runtime::BakedPart& p,
                                    std::size_t* index) {
  const std::pair<const runtime::BakedUnit*, std::size_t> units[] = {
      {&o.sh, p.sh}, {&o.wavelet, p.wavelet}, {&o.mesh, p.mesh}};
  for (const auto& [unit, i] : units) {
    if (!*unit || i == runtime::kNoPackObject) continue;
    const runtime::PackView& v = unit->pack->view();
    if (v.triple(i)) {
      *index = i;
      return &v;
    }
  }
  return nullptr;
}

}  // namespace

core::Status Scene::Impl::uploadTriple(Drawable& d, DrawableInfo& info) {
  std::size_t index = 0;
  const runtime::PackView* v = triplePack(*d.object, *d.part, &index);
  if (!v) return core::Status::ok();
  const runtime::PackView::TripleView& view = *v->triple(index);
  const runtime::Span<float> pos = v->positions(index), nrm = v->normals(index);
  const std::size_t rows = view.visibility.rows;
  if (core::Status st = runtime::checkTripleInputs(view.visibility, view.material, pos.size() / 3,
                                                   nrm.size() / 3);
      !st)
    return st;
  // The relighter wants world space (the view direction and the BRDF slots). The visibility and
  // the lighting share the bake's frame, which the scene takes as world as it does for wavelet
  // transport; an identity transform is copied as it is, so the colours are those of a relighter
  // given the pack's own arrays.
  const glm::dmat4& world = d.part->worldFromObject;
  const bool identity = world == glm::dmat4(1.0);
  const glm::dmat3 normalMatrix = glm::transpose(glm::inverse(glm::dmat3(world)));
  std::vector<glm::vec3> positions(rows), normals(rows);
  for (std::size_t r = 0; r < rows; ++r) {
    const glm::vec3 p(pos[3 * r], pos[3 * r + 1], pos[3 * r + 2]);
    const glm::vec3 n(nrm[3 * r], nrm[3 * r + 1], nrm[3 * r + 2]);
    if (identity) {
      positions[r] = p;
      normals[r] = n;
      continue;
    }
    positions[r] = glm::vec3(world * glm::dvec4(glm::dvec3(p), 1.0));
    const glm::dvec3 wn = normalMatrix * glm::dvec3(n);
    normals[r] = glm::dot(wn, wn) > 0.0 ? glm::vec3(glm::normalize(wn)) : glm::vec3(0.0f);
  }
  auto t = std::make_unique<TripleDrawable>();
  t->view = &view;
  t->info = runtime::describeTripleProduct(view.visibility, view.material);
  t->relighter = std::make_unique<runtime::TripleRelighter>(view.visibility, view.material,
                                                            positions, normals, options.jobs);
  // One stream per mesh: a hero's wavelet stream has the same vertices and triangles.
  if (!d.stream || d.transport.rows != rows) {
    auto stream =
        gl::StreamedColorMesh::create(pos.data(), rows, v->indices(index).data(),
                                      v->indices(index).size(), gl::StreamMode::kAuto, d.texcoords);
    if (!stream) return stream.status();
    t->ownStream.emplace(std::move(*stream));
  }
  t->rgb.assign(rows * 3, 0.0f);
  info.tripleFaceSize = view.visibility.faceSize;
  maxFaceSize = std::max(maxFaceSize, view.visibility.faceSize);
  d.caps.triple = &t->info;
  d.triple = std::move(t);
  return core::Status::ok();
}

core::Status Scene::Impl::prepareTriple(Drawable& d, DrawableInfo& info, bool restream) {
  TripleDrawable& t = *d.triple;
  const glm::vec3 eye(camera.eye);
  // View-dependent: a moved eye moves the highlights, so it relights as a new lighting would.
  const bool relight = t.litGeneration != generation || t.litTerms != info.terms || t.litEye != eye;
  if (relight) {
    runtime::TripleRelightOptions o;
    o.priority = options.waveletPriority;
    o.terms = info.terms;
    info.tripleRelight = t.relighter->relight(o, eye, t.rgb.data());
    t.litGeneration = generation;
    t.litTerms = info.terms;
    t.litEye = eye;
  }
  if (!relight && !restream) return core::Status::ok();
  gl::StreamedColorMesh& stream = t.ownStream ? *t.ownStream : *d.stream;
  if (core::Status st = stream.updateColors(t.rgb.data(), t.rgb.size()); !st) return st;
  // The shared stream no longer holds the wavelet colours: that path streams again when chosen.
  if (!t.ownStream) d.waveletLitGeneration = 0;
  return core::Status::ok();
}

void Scene::Impl::drawTriple(Drawable& d) {
  // The lobes' tints already hold the material's colour (the diffuse tint is the albedo), so the
  // wavelet path's colorScale (the factor of transport baked for ρ = 1) does not apply; a
  // base-colour texture still multiplies per fragment.
  TripleDrawable& t = *d.triple;
  vertexColors.setSurface(d.surface, glm::vec3(1.0f));
  vertexColors.draw(t.ownStream ? *t.ownStream : *d.stream, d.part->worldFromObject);
}

}  // namespace penumbra::scene
