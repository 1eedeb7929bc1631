// Scene planner: interaction components, convex-and-isolated analytic transfer, instance sharing,
// one bake unit per (component, effect, settings). Rules in scene_plan.h.
#include <penumbra/bake/scene_plan.h>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <tuple>

namespace penumbra::bake {
namespace {

// Union-find over object indices; the smallest index is the representative, so component ids are
// independent of the order edges are found in.
struct Components {
  std::vector<std::size_t> parent;
  explicit Components(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  std::size_t find(std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void join(std::size_t a, std::size_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

// A_j·A_p⁻¹ = c·R with R a proper rotation: returns R, or false.
bool similarityRotation(const glm::dmat4& proto, const glm::dmat4& inst, glm::dmat3* rotation) {
  const glm::dmat3 m = glm::dmat3(inst) * glm::inverse(glm::dmat3(proto));
  const double det = glm::determinant(m);
  if (!(det > 0)) return false;
  const double c = std::cbrt(det);
  const glm::dmat3 r = m / c;
  const glm::dmat3 rtr = glm::transpose(r) * r;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k)
      if (std::abs(rtr[i][k] - (i == k ? 1.0 : 0.0)) > 1e-6) return false;
  *rotation = r;
  return true;
}

std::string effectsKey(const SceneEffects& e) {
  std::string k;
  auto refineKey = [](const ReceiverRefinement& r) {
    char buf[96];
    std::snprintf(buf, sizeof buf, ",r%d,%.17g,%d,%.17g", int(r.enabled), r.tolerance,
                  r.maxVertices, r.minEdge);
    return std::string(buf);
  };
  if (e.shadowed)
    k += "s" + std::to_string(e.shadowed->order) + "," + std::to_string(e.shadowed->rays) +
         refineKey(e.shadowed->refine);
  if (e.interreflected) {
    const auto& i = *e.interreflected;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", i.stopFraction);
    k += "i" + std::to_string(i.order) + "," + std::to_string(i.rays) + "," +
         std::to_string(i.bounces) + "," + buf + refineKey(i.refine);
  }
  if (e.allFrequency) k += "w";
  return k;
}

}  // namespace

const char* unitKindName(UnitKind kind) {
  switch (kind) {
    case UnitKind::kMesh:
      return "mesh";
    case UnitKind::kShadowed:
      return "shadowed";
    case UnitKind::kInterreflected:
      return "interreflected";
    case UnitKind::kWavelet:
      return "wavelet";
  }
  return "?";
}

WorldGeometry worldGeometryOf(const std::vector<MeshObject>& parts) {
  WorldGeometry g;
  for (const MeshObject& m : parts) {
    const auto base = std::uint32_t(g.positions.size());
    const glm::dmat3 nm = glm::inverseTranspose(glm::dmat3(m.worldFromObject));
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
      g.positions.push_back(
          glm::dvec3(m.worldFromObject * glm::dvec4(glm::dvec3(m.positions[v]), 1.0)));
      glm::dvec3 n = v < m.normals.size() ? nm * glm::dvec3(m.normals[v]) : glm::dvec3(0);
      const double len = glm::length(n);
      g.normals.push_back(len > 0 ? n / len : glm::dvec3(0));
    }
    for (std::uint32_t i : m.indices) g.indices.push_back(base + i);
  }
  g.updateBounds();
  return g;
}

ScenePlan planScene(const SceneDesc& scene, const std::vector<LoadedObject>& loaded) {
  const std::size_t n = scene.objects.size();
  ScenePlan plan;
  plan.objects.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const ConvexityResult c = testConvexity(loaded[i].world);
    plan.objects[i].convex = c.convex;
    plan.objects[i].convexReason = c.reason;
  }
  Components comp(n);
  std::vector<std::string> firstContact(n);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b) {
      if (separated(loaded[a].world, plan.objects[a].convex, loaded[b].world,
                    plan.objects[b].convex))
        continue;
      comp.join(a, b);
      if (firstContact[a].empty()) firstContact[a] = scene.objects[b].name;
      if (firstContact[b].empty()) firstContact[b] = scene.objects[a].name;
    }
  std::map<std::size_t, std::vector<std::size_t>> members;
  for (std::size_t i = 0; i < n; ++i) members[comp.find(i)].push_back(i);
  for (std::size_t i = 0; i < n; ++i) {
    ObjectPlan& o = plan.objects[i];
    o.component = comp.find(i);
    o.isolated = members[o.component].size() == 1;
    o.isolationReason =
        o.isolated ? "separated from every other object" : "not separated from " + firstContact[i];
  }

  // Instances among isolated objects.
  for (std::size_t j = 0; j < n; ++j) {
    const SceneObject& oj = scene.objects[j];
    if (!plan.objects[j].isolated || oj.effects.allFrequency) continue;
    for (std::size_t p = 0; p < j; ++p) {
      const SceneObject& op = scene.objects[p];
      if (!plan.objects[p].isolated || plan.objects[p].instanceOf != PlannedUnit::kNone) continue;
      if (op.mesh != oj.mesh || op.node != oj.node || op.albedo != oj.albedo ||
          op.subdivideTo != oj.subdivideTo || effectsKey(op.effects) != effectsKey(oj.effects) ||
          loaded[p].parts.size() != loaded[j].parts.size())
        continue;
      glm::dmat3 r;
      if (!similarityRotation(op.transform, oj.transform, &r)) continue;
      plan.objects[j].instanceOf = p;
      plan.objects[j].bakedFromWorld = glm::transpose(r);
      break;
    }
  }

  // Units, per component, grouped by effect settings. Keys sort by first target so the order is
  // the scene's.
  std::map<std::tuple<std::size_t, int, std::string>, PlannedUnit> units;
  auto add = [&](std::size_t i, UnitKind kind, const std::string& settingsKey) -> PlannedUnit& {
    const std::size_t c = plan.objects[i].component;
    // The group key holds the component and settings; the map key orders by first member.
    auto it = std::find_if(units.begin(), units.end(), [&](const auto& e) {
      return plan.objects[e.second.targets[0]].component == c && e.second.kind == kind &&
             std::get<2>(e.first) == settingsKey;
    });
    if (it != units.end()) {
      it->second.targets.push_back(i);
      return it->second;
    }
    PlannedUnit u;
    u.kind = kind;
    u.targets = {i};
    u.scene = members[c];
    u.id = scene.objects[i].name + "." + unitKindName(kind);
    return units.emplace(std::make_tuple(i, int(kind), settingsKey), u).first->second;
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (plan.objects[i].instanceOf != PlannedUnit::kNone) continue;
    const SceneEffects& e = scene.objects[i].effects;
    const bool analytic = plan.objects[i].isolated && plan.objects[i].convex;
    if (e.irradianceOnly()) add(i, UnitKind::kMesh, "");
    if (e.shadowed) {
      PlannedUnit& u = add(i, UnitKind::kShadowed, effectsKey({e.shadowed, {}, {}, {}}));
      u.order = e.shadowed->order;
      u.rays = e.shadowed->rays;
      u.analytic = analytic;
      u.refine = e.shadowed->refine;
      u.refine.enabled = u.refine.enabled && !analytic && !scene.objects[i].hero;
      u.glossy = u.glossy || (e.glossy && !e.interreflected);
    }
    if (e.interreflected) {
      PlannedUnit& u =
          add(i, UnitKind::kInterreflected, effectsKey({{}, e.interreflected, {}, {}}));
      u.order = e.interreflected->order;
      u.rays = e.interreflected->rays;
      u.maxBounces = e.interreflected->bounces;
      u.stopFraction = e.interreflected->stopFraction;
      u.analytic = analytic;
      u.refine = e.interreflected->refine;
      u.refine.enabled = u.refine.enabled && !analytic && !scene.objects[i].hero;
      u.glossy = u.glossy || e.glossy.has_value();
    }
    if (e.allFrequency) {
      // Per hero: wavelet lighting cannot be rotated cheaply, so heroes never share a bake.
      PlannedUnit& u = add(i, UnitKind::kWavelet, "hero:" + scene.objects[i].name);
      u.wavelet = *e.allFrequency;
    }
  }
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t p = plan.objects[j].instanceOf;
    if (p == PlannedUnit::kNone) continue;
    for (auto& e : units)
      if (e.second.targets[0] == p) e.second.instances.push_back(j);
  }
  for (auto& e : units) plan.units.push_back(std::move(e.second));
  return plan;
}

}  // namespace penumbra::bake
