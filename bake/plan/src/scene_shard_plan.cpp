// Shard plan of a scene bake (scene_shard.h): items in a fixed order, costs from the planner's
// settings, longest-processing-time assignment of whole items (Graham 1969) and a water-filling
// of the vertex blocks on top.
#include <penumbra/bake/scene_shard.h>

#include <algorithm>
#include <charconv>
#include <numeric>

namespace penumbra::bake {
namespace {

std::size_t targetVertices(const PlannedUnit& u, const std::vector<LoadedObject>& loaded) {
  std::size_t n = 0;
  for (std::size_t i : u.targets)
    for (const MeshObject& m : loaded[i].parts) n += m.vertexCount();
  return n;
}

bool splitsByVertex(const PlannedUnit& u) {
  return u.kind == UnitKind::kShadowed && !u.analytic && !u.refine.enabled && !u.glossy;
}

}  // namespace

double estimatedRays(const PlannedUnit& u, const std::vector<LoadedObject>& loaded) {
  const double v = double(targetVertices(u, loaded));
  switch (u.kind) {
    case UnitKind::kMesh:
      return v;
    case UnitKind::kShadowed:
    case UnitKind::kInterreflected: {
      if (u.analytic) return v;
      double passes = 1, traced = v;
      if (u.refine.enabled) {
        passes = 3;
        traced = std::min(double(u.refine.maxVertices), 4.0 * v);
      }
      if (u.kind == UnitKind::kInterreflected) passes += u.maxBounces;
      return traced * 0.5 * u.rays * passes;
    }
    case UnitKind::kWavelet:
      return v * 6.0 * u.wavelet.cube * u.wavelet.cube * 0.5 * u.wavelet.raysPerTexel;
  }
  return v;
}

core::Expected<ShardPlan> planShards(const SceneDesc& scene, const ScenePlan& plan,
                                     const std::vector<LoadedObject>& loaded, int count) {
  if (count < 1 || count > 100000)
    return core::Status::usage("shard count " + std::to_string(count) +
                               " is out of range 1..100000");
  ShardPlan sp;
  sp.count = count;
  for (std::size_t e = 0; e < scene.environments.size(); ++e) {
    ShardItem it;
    it.kind = ShardItem::Kind::kEnvironment;
    it.id = "env." + scene.environments[e].name;
    it.index = e;
    it.cost = kEnvironmentRayCost;
    sp.items.push_back(it);
  }
  for (std::size_t k = 0; k < plan.units.size(); ++k) {
    const PlannedUnit& u = plan.units[k];
    const std::size_t v = targetVertices(u, loaded);
    const double cost = estimatedRays(u, loaded);
    if (!splitsByVertex(u) || v <= kShardBlockVertices) {
      ShardItem it;
      it.id = u.id;
      it.index = k;
      it.cost = cost;
      sp.items.push_back(it);
      continue;
    }
    for (std::size_t b = 0, begin = 0; begin < v; ++b, begin += kShardBlockVertices) {
      ShardItem it;
      it.kind = ShardItem::Kind::kBlock;
      it.id = u.id + "#" + std::to_string(b);
      it.index = k;
      it.block = b;
      it.begin = begin;
      it.end = std::min(v, begin + kShardBlockVertices);
      it.cost = cost * double(it.end - it.begin) / double(v);
      sp.items.push_back(it);
    }
  }

  // Whole items, longest first, each to the least-loaded shard.
  sp.load.assign(std::size_t(count), 0.0);
  std::vector<std::size_t> whole;
  double blockCost = 0;
  for (std::size_t i = 0; i < sp.items.size(); ++i) {
    if (sp.items[i].kind == ShardItem::Kind::kBlock)
      blockCost += sp.items[i].cost;
    else
      whole.push_back(i);
  }
  std::stable_sort(whole.begin(), whole.end(), [&](std::size_t a, std::size_t b) {
    return sp.items[a].cost > sp.items[b].cost;
  });
  for (std::size_t i : whole) {
    const auto least = std::min_element(sp.load.begin(), sp.load.end());
    sp.items[i].shard = int(least - sp.load.begin());
    *least += sp.items[i].cost;
  }

  // Blocks: the common level L with Σ max(0, L − load_s) = total block cost; shard s takes the
  // blocks whose cost midpoint falls into its share [D_{s−1}, D_s) of the deficits, in order.
  if (blockCost > 0) {
    std::vector<double> sorted = sp.load;
    std::sort(sorted.begin(), sorted.end());
    double level = 0, below = 0;
    for (std::size_t k = 0; k < sorted.size(); ++k) {
      below += sorted[k];
      const double l = (blockCost + below) / double(k + 1);
      if (k + 1 == sorted.size() || l <= sorted[k + 1]) {
        level = l;
        break;
      }
    }
    std::vector<double> deficitEnd(static_cast<std::size_t>(count));
    double d = 0;
    for (int s = 0; s < count; ++s) {
      d += std::max(0.0, level - sp.load[std::size_t(s)]);
      deficitEnd[std::size_t(s)] = d;
    }
    double done = 0;
    for (ShardItem& it : sp.items) {
      if (it.kind != ShardItem::Kind::kBlock) continue;
      const double mid = (done + 0.5 * it.cost) * d / blockCost;
      done += it.cost;
      int s = int(std::upper_bound(deficitEnd.begin(), deficitEnd.end(), mid) - deficitEnd.begin());
      s = std::min(s, count - 1);
      it.shard = s;
      sp.load[std::size_t(s)] += it.cost;
    }
  }
  return sp;
}

core::Status parseShardSpec(const std::string& text, int* index, int* count) {
  const std::size_t slash = text.find('/');
  const auto bad = [&] {
    return core::Status::usage("--shard " + text +
                               ": expected I/N with 0 <= I < N (the shard index, from 0)");
  };
  if (slash == std::string::npos) return bad();
  int i = -1, n = -1;
  const char* b = text.data();
  const auto ri = std::from_chars(b, b + slash, i);
  const auto rn = std::from_chars(b + slash + 1, b + text.size(), n);
  if (ri.ec != std::errc() || ri.ptr != b + slash || rn.ec != std::errc() ||
      rn.ptr != b + text.size() || i < 0 || n < 1 || i >= n || n > 100000)
    return bad();
  *index = i;
  *count = n;
  return core::Status::ok();
}

}  // namespace penumbra::bake
