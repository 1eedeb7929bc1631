// Material edits without a re-bake in the scene layer (Séquin & Smyrl, "Parameterized Ray
// Tracing", SIGGRAPH 1989; runtime/reshade.h): one evaluator per SH pack that holds a re-shading
// expression, and the GPU rows an edit changed re-uploaded into each drawable's transfer buffer.
#include <penumbra/runtime/reshade.h>

#include <algorithm>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "scene_impl.h"

namespace penumbra::scene {

struct ReshadeState {
  struct PackEval {
    const runtime::PackView* view = nullptr;
    std::unique_ptr<runtime::ReshadeEvaluator> eval;
    // Per pack object: the drawables drawn from it.
    std::map<std::uint32_t, std::vector<Drawable*>> drawables;
  };
  std::vector<std::unique_ptr<PackEval>> packs;
  // Per drawable index: its pack and variable, when editable.
  struct Editable {
    PackEval* pack = nullptr;
    std::size_t variable = 0;
  };
  std::map<std::size_t, Editable> editable;
};

namespace {

std::shared_ptr<ReshadeState> buildState(const std::vector<std::unique_ptr<Drawable>>& drawables) {
  auto st = std::make_shared<ReshadeState>();
  std::map<const runtime::PackView*, ReshadeState::PackEval*> byPack;
  for (std::size_t i = 0; i < drawables.size(); ++i) {
    Drawable& d = *drawables[i];
    if (!d.object->sh || d.part->sh == runtime::kNoPackObject) continue;
    const runtime::PackView& v = d.object->sh.pack->view();
    if (!v.reshade()) continue;
    ReshadeState::PackEval*& pe = byPack[&v];
    if (!pe) {
      st->packs.push_back(std::make_unique<ReshadeState::PackEval>());
      pe = st->packs.back().get();
      pe->view = &v;
      pe->eval = std::make_unique<runtime::ReshadeEvaluator>(*v.reshade());
    }
    const auto object = static_cast<std::uint32_t>(d.part->sh);
    pe->drawables[object].push_back(&d);
    const int var = pe->eval->variableOf(object);
    if (var >= 0) st->editable[i] = {pe, std::size_t(var)};
  }
  return st;
}

}  // namespace

std::vector<EditableAlbedo> Scene::editableAlbedos() {
  if (!impl_->reshade) impl_->reshade = buildState(impl_->drawables);
  std::vector<EditableAlbedo> out;
  for (const auto& [drawable, e] : impl_->reshade->editable)
    out.push_back({drawable, impl_->infos[drawable].name, e.pack->eval->albedo(e.variable)});
  return out;
}

core::Status Scene::setEditableAlbedo(std::size_t drawable, const glm::vec3& rho,
                                      runtime::ReshadeUpdateStats* stats) {
  if (!impl_->reshade) impl_->reshade = buildState(impl_->drawables);
  const auto it = impl_->reshade->editable.find(drawable);
  if (it == impl_->reshade->editable.end())
    return core::Status::invalid("drawable " + std::to_string(drawable) +
                                 " has no editable albedo (no re-shading expression names it)");
  ReshadeState::PackEval& pe = *it->second.pack;
  if (core::Status s = pe.eval->setAlbedo(it->second.variable, rho); !s) return s;
  const runtime::ReshadeUpdateStats st = pe.eval->update();
  if (stats) *stats = st;
  const runtime::ReshadeView& rv = *pe.view->reshade();
  const std::size_t row = std::size_t{rv.order} * rv.order * 3;
  const std::vector<std::uint32_t>& changed = pe.eval->changedRows();
  const std::vector<float>& transfer = pe.eval->transfer();
  // Runs of consecutive changed rows within one object, uploaded to each of its drawables.
  for (std::size_t k = 0; k < changed.size();) {
    const std::uint32_t r0 = changed[k];
    const std::uint32_t* begin = rv.objectRowBegin;
    const auto object =
        static_cast<std::uint32_t>(std::upper_bound(begin, begin + rv.objects + 1, r0) - begin - 1);
    std::size_t e = k + 1;
    while (e < changed.size() && changed[e] == changed[e - 1] + 1 && changed[e] < begin[object + 1])
      ++e;
    const auto found = pe.drawables.find(object);
    if (found != pe.drawables.end()) {
      for (Drawable* d : found->second) {
        if (!d->sh || d->sh->channels() != 3 || d->sh->order() != int(rv.order))
          return core::Status::invalid(
              "drawable of pack object " + std::to_string(object) +
              ": its transfer is not the re-shading expression's (RGB at order " +
              std::to_string(rv.order) + ")");
        if (core::Status s = d->sh->updateTransfer(r0 - begin[object], e - k,
                                                   transfer.data() + std::size_t(r0) * row);
            !s)
          return s;
      }
    }
    k = e;
  }
  return core::Status::ok();
}

}  // namespace penumbra::scene
