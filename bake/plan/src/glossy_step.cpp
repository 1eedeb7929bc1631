// Scene bake, glossy step: Sloan, Kautz & Snyder 2002 §6 transfer matrices per glossy target part,
// compressed by clustered PCA (Sloan, Hall, Hart & Snyder 2003).
#include "glossy_step.h"

#include <penumbra/bake/cpca.h>
#include <penumbra/bake/glossy_bake.h>

#include <algorithm>
#include <chrono>

namespace penumbra::bake {
namespace {

// The unit that bakes an object's glossy effect: its interreflected one, else its shadowed one.
bool carries(const SceneEffects& e, UnitKind kind) {
  if (!e.glossy) return false;
  return kind == UnitKind::kInterreflected || (kind == UnitKind::kShadowed && !e.interreflected);
}

}  // namespace

core::Expected<GlossyStepResult> runGlossyStep(const SceneDesc& scene,
                                               const std::vector<LoadedObject>& loaded,
                                               const PlannedUnit& u,
                                               const std::vector<MeshObject>& sceneParts,
                                               const std::vector<std::size_t>& targets,
                                               const PrtResult& diffuse, int threads) {
  GlossyStepResult out;
  out.perTarget.resize(targets.size());
  // The effect of each target part: the k-th target part is the k-th part of the unit's target
  // objects in u.scene order (how the unit lists them).
  std::vector<const GlossyEffect*> effectOf;
  for (std::size_t i : u.scene)
    if (std::find(u.targets.begin(), u.targets.end(), i) != u.targets.end())
      for (std::size_t p = 0; p < loaded[i].parts.size(); ++p)
        effectOf.push_back(carries(scene.objects[i].effects, u.kind)
                               ? &*scene.objects[i].effects.glossy
                               : nullptr);
  if (effectOf.size() != targets.size())
    return core::Status::internal("glossy step: " + std::to_string(effectOf.size()) +
                                  " target parts for " + std::to_string(targets.size()));
  for (std::size_t t = 0; t < targets.size(); ++t) {
    const GlossyEffect* e = effectOf[t];
    if (!e) continue;
    const auto t0 = std::chrono::steady_clock::now();
    GlossySettings s;
    s.order = e->order;
    s.mode = u.analytic                            ? PrtMode::kUnshadowed
             : u.kind == UnitKind::kInterreflected ? PrtMode::kInterreflected
                                                   : PrtMode::kShadowed;
    s.rays = u.rays;
    s.bounces = std::max(1, u.maxBounces);
    s.seed = scene.seed;
    s.threads = threads;
    s.diffuse = &diffuse;
    s.bakeObjects.assign(sceneParts.size(), 0);
    s.bakeObjects[targets[t]] = 1;
    // Analytic units are one convex object alone: no rays, the hemisphere matrix at each normal.
    const std::vector<MeshObject> alone = {sceneParts[targets[t]]};
    if (u.analytic) s.bakeObjects = {1};
    GlossyStats stats;
    auto r = bakeGlossy(u.analytic ? alone : sceneParts, s, &stats);
    if (!r) return r.status();
    out.raysCast += stats.raysCast;
    const std::size_t index = u.analytic ? 0 : targets[t];
    runtime::GlossyMaterial m;
    m.lobe = e->brdf == "ggx" ? core::LobeKind::kGgx : core::LobeKind::kPhong;
    m.parameter = float(e->brdf == "ggx" ? e->roughness : e->exponent);
    for (int c = 0; c < 3; ++c) m.specular[c] = e->specular[c];
    const std::vector<float>& matrices = r->objects[index].matrices;
    const std::size_t vertices = sceneParts[targets[t]].vertexCount();
    const std::size_t d = std::size_t(r->order) * r->order * r->order * r->order * r->channels;
    PackGlossy g;
    if (e->clusters == 0 || vertices == 0) {
      g = packGlossyMatrices(*r, index, m);
    } else {
      CpcaSettings cs;
      cs.clusters = int(std::min<std::size_t>(std::size_t(e->clusters), vertices));
      cs.vectors = e->vectors;
      cs.weights = e->int16Weights ? CpcaWeights::kInt16 : CpcaWeights::kFloat32;
      cs.threads = threads;
      auto c = compressCpca(matrices.data(), vertices, d, cs);
      if (!c) return c.status();
      g = packGlossyCpca(*r, std::move(*c), m);
    }
    const runtime::GlossyTransferView view = viewOf(g, std::uint32_t(vertices));
    const double full = double(vertices) * double(d) * 4;
    out.report.push_back(
        {{"part", sceneParts[targets[t]].name},
         {"order", r->order},
         {"channels", r->channels},
         {"mode", prtModeName(s.mode)},
         {"clusters", g.clusters},
         {"vectors", g.vectors},
         {"bytes", view.storedBytes()},
         {"uncompressed_bytes", full},
         {"compression_ratio", view.storedBytes() > 0 ? full / double(view.storedBytes()) : 0.0},
         {"relative_error", g.compressionError},
         {"rays_cast", stats.raysCast},
         {"seconds",
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()}});
    out.perTarget[t] = std::move(g);
  }
  return out;
}

}  // namespace penumbra::bake
