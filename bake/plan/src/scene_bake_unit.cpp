// Scene bake, stage 3: one bake unit — SH PRT (Sloan, Kautz & Snyder 2002: shadowed, or
// interreflected with bounces added one bake at a time until a bounce adds less than the stop
// fraction), wavelet transport (Ng, Ramamoorthi & Hanrahan 2003) or mesh alone — into its pack,
// unless the previous bake's output is up to date (scene_bake_stages.h).
#include "scene_bake_stages.h"

#include "glossy_step.h"
#include "wavelet_step.h"

#include <penumbra/bake/content_hash.h>
#include <penumbra/bake/mesh_prep.h>
#include <penumbra/bake/pack_writer.h>
#include <penumbra/bake/prt_bake.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

namespace penumbra::bake::detail {
namespace {

// The object as it enters a hash: everything that changes what a bake sees.
json objectCanonical(const SceneObject& o) {
  json j = {{"name", o.name},
            {"mesh", o.mesh},
            {"transform", matrixJson(o.transform)},
            {"subdivide_to", o.subdivideTo}};
  j["node"] = o.node ? json(*o.node) : json(nullptr);
  j["albedo"] = o.albedo ? json{o.albedo->x, o.albedo->y, o.albedo->z} : json(nullptr);
  if (o.effects.glossy) {
    const GlossyEffect& g = *o.effects.glossy;
    j["glossy"] = {
        {"brdf", g.brdf},           {"exponent", g.exponent},
        {"roughness", g.roughness}, {"specular", {g.specular.x, g.specular.y, g.specular.z}},
        {"order", g.order},         {"clusters", g.clusters},
        {"vectors", g.vectors},     {"int16", g.int16Weights}};
  }
  return j;
}

json unitSettings(const PlannedUnit& u, std::uint64_t seed) {
  json s = {{"kind", unitKindName(u.kind)}, {"seed", seed}};
  if (u.kind == UnitKind::kShadowed || u.kind == UnitKind::kInterreflected) {
    s["order"] = u.order;
    s["rays_per_vertex"] = u.analytic ? 0 : u.rays;
    if (u.refine.enabled)
      s["refine"] = {{"tolerance", u.refine.tolerance},
                     {"max_vertices", u.refine.maxVertices},
                     {"min_edge", u.refine.minEdge}};
    s["analytic"] = u.analytic;
  }
  if (u.kind == UnitKind::kInterreflected) {
    s["max_bounces"] = u.maxBounces;
    s["stop_fraction"] = u.stopFraction;
  }
  if (u.kind == UnitKind::kWavelet) {
    s["cube"] = u.wavelet.cube;
    s["bits"] = u.wavelet.bits;
    s["rays_per_texel"] = u.wavelet.raysPerTexel;
  }
  return s;
}

// Σ_v Σ_c T[v, 0, c] over the given objects: proportional to the exit radiance the transfer gives
// under a uniform white environment (L_0 = 1, all other L_i = 0).
double dcEnergy(const PrtResult& r, const std::vector<std::size_t>& which) {
  const std::size_t stride = std::size_t(r.order * r.order * r.channels);
  double e = 0;
  for (std::size_t i : which) {
    const std::vector<float>& t = r.objects[i].transfer;
    for (std::size_t v = 0; v + stride <= t.size(); v += stride)
      for (int c = 0; c < r.channels; ++c) e += double(t[v + std::size_t(c)]);
  }
  return e;
}

// ‖T_a − T_b‖ / max(‖T_a‖, ‖T_b‖, floor) over every coefficient and channel of two rows.
double rowDifference(const float* a, const float* b, std::size_t n, double floor) {
  double d = 0, na = 0, nb = 0;
  for (std::size_t k = 0; k < n; ++k) {
    d += (double(a[k]) - b[k]) * (double(a[k]) - b[k]);
    na += double(a[k]) * a[k];
    nb += double(b[k]) * b[k];
  }
  return std::sqrt(d) / std::max({std::sqrt(na), std::sqrt(nb), floor});
}

// Receiver refinement (scene_file.h ReceiverRefinement): split every target edge longer than
// 8 × minEdge (so a shadow is seen by some vertex), then bake the unit's shadowed transfer, split
// every target edge longer than minEdge whose ends differ by more than the tolerance (largest
// differences first while the vertex budget lasts), bake again, until no edge differs or the
// budget is spent. Only the
// targets are traced each round (the rest of the ray scene only occludes). Returns the last round's
// transfer of the final meshes (sceneParts' targets are refined in place).
core::Expected<PrtResult> refineReceivers(std::vector<MeshObject>& sceneParts,
                                          const std::vector<std::size_t>& targets, PrtSettings ps,
                                          const ReceiverRefinement& refine, UnitRun* run) {
  constexpr int kMaxRounds = 12;
  ps.bakeObjects.assign(sceneParts.size(), 0);
  for (std::size_t t : targets) ps.bakeObjects[t] = 1;
  std::vector<std::size_t> before(targets.size());
  for (std::size_t k = 0; k < targets.size(); ++k) before[k] = sceneParts[targets[k]].vertexCount();
  std::vector<std::size_t> unresolved(targets.size(), 0);
  // A shadow inside one coarse triangle leaves its vertices alike: first make every edge at most
  // 8 × minEdge long (uniformly, while the budget lasts), so features down to that size are seen.
  for (std::size_t t : targets) {
    MeshObject& m = sceneParts[t];
    for (int level = 0; level < 16; ++level) {
      glm::dvec3 lo(1e300), hi(-1e300);
      std::vector<glm::dvec3> world(m.vertexCount());
      for (std::size_t v = 0; v < world.size(); ++v) {
        world[v] = glm::dvec3(m.worldFromObject * glm::dvec4(glm::dvec3(m.positions[v]), 1.0));
        lo = glm::min(lo, world[v]);
        hi = glm::max(hi, world[v]);
      }
      const double longest = 8.0 * refine.minEdge * glm::length(hi - lo);
      std::set<std::pair<std::uint32_t, std::uint32_t>> longEdges;
      for (std::size_t f = 0; f < m.triangleCount(); ++f)
        for (int e = 0; e < 3; ++e) {
          std::uint32_t a = m.indices[3 * f + e], b = m.indices[3 * f + (e + 1) % 3];
          if (glm::length(world[a] - world[b]) > longest)
            longEdges.insert({std::min(a, b), std::max(a, b)});
        }
      if (longEdges.empty() || m.vertexCount() + longEdges.size() > std::size_t(refine.maxVertices))
        break;
      splitEdges(m, std::vector<std::pair<std::uint32_t, std::uint32_t>>(longEdges.begin(),
                                                                         longEdges.end()));
    }
    computeVertexAlbedo(m);
  }
  PrtResult prt;
  int rounds = 0;
  for (;;) {
    PrtStats st;
    auto r = bakePrt(sceneParts, ps, &st);
    if (!r) return r.status();
    prt = std::move(*r);
    run->raysCast += st.raysCast;
    ++rounds;
    const std::size_t row =
        std::size_t(prt.order) * std::size_t(prt.order) * std::size_t(prt.channels);
    bool split = false;
    for (std::size_t k = 0; k < targets.size(); ++k) {
      MeshObject& m = sceneParts[targets[k]];
      const std::vector<float>& t = prt.objects[targets[k]].transfer;
      double maxNorm = 0;
      for (std::size_t v = 0; v < m.vertexCount(); ++v) {
        double n = 0;
        for (std::size_t j = 0; j < row; ++j) n += double(t[v * row + j]) * t[v * row + j];
        maxNorm = std::max(maxNorm, std::sqrt(n));
      }
      glm::dvec3 lo(1e300), hi(-1e300);
      for (const glm::vec3& p : m.positions) {
        const glm::dvec3 w(m.worldFromObject * glm::dvec4(glm::dvec3(p), 1.0));
        lo = glm::min(lo, w);
        hi = glm::max(hi, w);
      }
      const double minEdge = refine.minEdge * glm::length(hi - lo);
      std::map<std::pair<std::uint32_t, std::uint32_t>, double> marked;
      for (std::size_t f = 0; f < m.triangleCount(); ++f)
        for (int e = 0; e < 3; ++e) {
          std::uint32_t a = m.indices[3 * f + e], b = m.indices[3 * f + (e + 1) % 3];
          if (a > b) std::swap(a, b);
          const glm::dvec3 pa(m.worldFromObject * glm::dvec4(glm::dvec3(m.positions[a]), 1.0));
          const glm::dvec3 pb(m.worldFromObject * glm::dvec4(glm::dvec3(m.positions[b]), 1.0));
          if (glm::length(pa - pb) <= minEdge) continue;  // resolved to the asked resolution
          const double d = rowDifference(&t[a * row], &t[b * row], row, 1e-3 * maxNorm + 1e-30);
          if (d > refine.tolerance) marked[{a, b}] = d;
        }
      unresolved[k] = marked.size();
      if (marked.empty() || rounds >= kMaxRounds) continue;
      const std::size_t room = m.vertexCount() < std::size_t(refine.maxVertices)
                                   ? refine.maxVertices - m.vertexCount()
                                   : 0;
      if (room == 0) continue;
      // Every triangle on a marked edge is split into four (all three edges: its shape is kept,
      // where splitting the marked edge alone would leave ever thinner triangles), most
      // different edges first while the budget lasts; neighbours close the mesh with 1→2 / 1→3.
      std::vector<std::pair<double, std::pair<std::uint32_t, std::uint32_t>>> byDifference;
      for (const auto& [edge, d] : marked) byDifference.push_back({-d, edge});
      std::sort(byDifference.begin(), byDifference.end());
      std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::size_t>> faces;
      for (std::size_t f = 0; f < m.triangleCount(); ++f)
        for (int e = 0; e < 3; ++e) {
          const std::uint32_t a = m.indices[3 * f + e], b = m.indices[3 * f + (e + 1) % 3];
          faces[{std::min(a, b), std::max(a, b)}].push_back(f);
        }
      std::set<std::pair<std::uint32_t, std::uint32_t>> chosen;
      std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
      for (const auto& [negD, edge] : byDifference) {
        for (std::size_t f : faces[edge])
          for (int e = 0; e < 3; ++e) {
            const std::uint32_t a = m.indices[3 * f + e], b = m.indices[3 * f + (e + 1) % 3];
            if (chosen.insert({std::min(a, b), std::max(a, b)}).second)
              edges.push_back({std::min(a, b), std::max(a, b)});
          }
        if (edges.size() >= room) break;
      }
      if (edges.size() > room) edges.resize(room);
      splitEdges(m, edges);
      computeVertexAlbedo(m);
      split = true;
    }
    if (!split) break;
  }
  json per = json::array();
  for (std::size_t k = 0; k < targets.size(); ++k) {
    const MeshObject& m = sceneParts[targets[k]];
    per.push_back({{"part", m.name},
                   {"vertices_before", before[k]},
                   {"vertices_after", m.vertexCount()},
                   {"unresolved_edges", unresolved[k]}});
    if (unresolved[k] > 0) {
      std::ostringstream w;
      w << "object '" << m.name << "': " << unresolved[k] << " shadow edges longer than "
        << refine.minEdge << " of its size still differ by more than " << refine.tolerance
        << " after refining to " << m.vertexCount() << " vertices (max_vertices "
        << refine.maxVertices << "): its shadows are blurred; raise max_vertices";
      run->warnings.push_back(w.str());
    }
  }
  run->refinement = {{"rounds", rounds},
                     {"tolerance", refine.tolerance},
                     {"max_vertices", refine.maxVertices},
                     {"parts", per}};
  return prt;
}

}  // namespace

namespace {

// The unit's ray scene in component order, and which of its parts are targets (stored in the pack).
struct UnitParts {
  std::vector<MeshObject> scene;
  std::vector<std::size_t> targets;  // indices into scene
  std::vector<std::string> targetNames;
};

UnitParts unitParts(const BakeContext& c, const PlannedUnit& u) {
  UnitParts p;
  for (std::size_t i : u.scene) {
    const bool target = std::find(u.targets.begin(), u.targets.end(), i) != u.targets.end();
    for (const MeshObject& m : c.loaded[i].parts) {
      if (target) {
        p.targets.push_back(p.scene.size());
        p.targetNames.push_back(m.name);
      }
      p.scene.push_back(m);
    }
  }
  return p;
}

PrtSettings prtSettingsOf(const BakeContext& c, const PlannedUnit& u) {
  PrtSettings ps;
  ps.order = u.order;
  ps.rays = u.rays;
  ps.seed = c.scene.seed;
  ps.threads = c.options.threads;
  ps.rgb = true;
  return ps;
}

// Every target part's mesh, with the transfer of `prt` (null: mesh only) attached.
std::vector<PackObject> packObjectsOf(const UnitParts& parts, PrtResult* prt) {
  std::vector<PackObject> out;
  for (std::size_t t = 0; t < parts.targets.size(); ++t) {
    const MeshObject& m = parts.scene[parts.targets[t]];
    PackObject o = packObjectOf(m);
    if (prt) {
      o.transferOrder = std::uint32_t(prt->order);
      o.transferChannels = std::uint32_t(prt->channels);
      o.albedoInTransfer = prt->objects[parts.targets[t]].albedoInTransfer;
      o.transfer = std::move(prt->objects[parts.targets[t]].transfer);
    }
    out.push_back(std::move(o));
  }
  return out;
}

core::Status writeUnitPack(const BakeContext& c, const PlannedUnit& u, const UnitKey& key,
                           std::vector<PackObject> packObjects, const std::string& packPath) {
  const bool sh = u.kind == UnitKind::kShadowed || u.kind == UnitKind::kInterreflected;
  PackBuilder pack;
  json objs = json::array();
  for (PackObject& o : packObjects) {
    objs.push_back(o.name);
    if (core::Status s = pack.addObject(std::move(o)); !s) return s;
  }
  json meta = {{"tool", c.options.toolVersion},
               {"kind", u.kind == UnitKind::kMesh ? "mesh" : (sh ? "sh-prt" : "wavelet")},
               {"unit", u.id},
               {"settings", key.settings},
               {"objects", objs}};
  if (sh)
    meta["convention"] = {
        {"basis", "real orthonormal SH, index l(l+1)+m, Condon-Shortley phase"},
        {"frame", "world directions of the unit's prototype, glTF frame"},
        {"quantity",
         "transfer T: exit radiance B = sum_i L_i T_i; T includes albedo/pi, the "
         "clamped cosine and visibility; objects whose albedo_in_transfer is false (textured) "
         "were baked for albedo 1 at the receiver: B = albedo x base-colour texture x "
         "sum_i L_i T_i per fragment"}};
  if (core::Status s = pack.setMetadataJson(meta.dump()); !s) return s;
  return pack.write(packPath);
}

}  // namespace

core::Expected<UnitKey> unitKey(BakeContext* c, const PlannedUnit& u) {
  const SceneDesc& scene = c->scene;
  UnitKey key;
  key.settings = unitSettings(u, scene.seed);
  // Hash: tool, settings, every object of the ray scene and their files.
  ContentHash h;
  h.field(c->options.toolVersion).field(key.settings.dump());
  std::set<std::string> unitInputs;
  for (std::size_t i : u.scene) {
    h.field(objectCanonical(scene.objects[i]).dump());
    h.u64(std::find(u.targets.begin(), u.targets.end(), i) != u.targets.end() ? 1 : 0);
    for (const std::string& f : c->loaded[i].inputFiles) {
      core::Expected<std::uint64_t> fh = c->hashOf(f);
      if (!fh)
        return core::Status::io(scene.file + ": object '" + scene.objects[i].name +
                                "': " + fh.status().message());
      h.field(f).u64(*fh);
      unitInputs.insert(f);
    }
  }
  key.hash = hashHex(h.value());
  key.inputs.assign(unitInputs.begin(), unitInputs.end());
  return key;
}

bool unitSplitsByVertex(const PlannedUnit& u) {
  return u.kind == UnitKind::kShadowed && !u.analytic && !u.refine.enabled && !u.glossy;
}

std::size_t unitTargetVertices(const BakeContext& c, const PlannedUnit& u) {
  std::size_t n = 0;
  for (std::size_t i : u.targets)
    for (const MeshObject& m : c.loaded[i].parts) n += m.vertexCount();
  return n;
}

std::size_t unitRowFloats(const PlannedUnit& u) { return std::size_t(u.order * u.order) * 3; }

core::Expected<std::vector<float>> bakeUnitRows(BakeContext* c, const PlannedUnit& u,
                                                std::size_t begin, std::size_t end,
                                                std::size_t* raysCast) {
  if (!unitSplitsByVertex(u))
    return core::Status::internal("unit '" + u.id + "' cannot be baked in vertex blocks");
  const UnitParts parts = unitParts(*c, u);
  PrtSettings ps = prtSettingsOf(*c, u);
  ps.mode = PrtMode::kShadowed;
  // Only the targets' vertices inside [begin, end) of their concatenation are traced.
  ps.bakeObjects.assign(parts.scene.size(), 0);
  ps.bakeVertexRanges.assign(parts.scene.size(), {0, 0});
  std::size_t offset = 0;
  for (std::size_t t : parts.targets) {
    const std::size_t nv = parts.scene[t].vertexCount();
    const std::size_t b = std::clamp(begin, offset, offset + nv) - offset;
    const std::size_t e = std::clamp(end, offset, offset + nv) - offset;
    if (b < e) {
      ps.bakeObjects[t] = 1;
      ps.bakeVertexRanges[t] = {std::uint32_t(b), std::uint32_t(e)};
    }
    offset += nv;
  }
  PrtStats st;
  auto r = bakePrt(parts.scene, ps, &st);
  if (!r) return r.status();
  if (r->channels != 3)
    return core::Status::internal("unit '" + u.id + "': a scene bake's transfer is RGB");
  *raysCast = st.raysCast;
  const std::size_t row = unitRowFloats(u);
  std::vector<float> rows;
  rows.reserve((end - begin) * row);
  offset = 0;
  for (std::size_t t : parts.targets) {
    const std::size_t nv = parts.scene[t].vertexCount();
    const std::size_t b = std::clamp(begin, offset, offset + nv) - offset;
    const std::size_t e = std::clamp(end, offset, offset + nv) - offset;
    const std::vector<float>& tr = r->objects[t].transfer;
    rows.insert(rows.end(), tr.begin() + std::ptrdiff_t(b * row),
                tr.begin() + std::ptrdiff_t(e * row));
    offset += nv;
  }
  return rows;
}

core::Status writeUnitPackFromRows(BakeContext* c, const PlannedUnit& u, const UnitKey& key,
                                   std::vector<float> rows, const std::string& packPath) {
  UnitParts parts = unitParts(*c, u);
  const std::size_t row = unitRowFloats(u);
  if (rows.size() != unitTargetVertices(*c, u) * row)
    return core::Status::internal("unit '" + u.id + "': " + std::to_string(rows.size() / row) +
                                  " rows for " + std::to_string(unitTargetVertices(*c, u)) +
                                  " vertices");
  PrtResult prt;
  prt.order = u.order;
  prt.channels = 3;
  prt.mode = PrtMode::kShadowed;
  prt.objects.resize(parts.scene.size());
  std::size_t offset = 0;
  for (std::size_t t : parts.targets) {
    const std::size_t n = parts.scene[t].vertexCount() * row;
    prt.objects[t].name = parts.scene[t].name;
    prt.objects[t].albedoInTransfer = !parts.scene[t].albedoPerFragment();
    prt.objects[t].transfer.assign(rows.begin() + std::ptrdiff_t(offset),
                                   rows.begin() + std::ptrdiff_t(offset + n));
    offset += n;
  }
  rows = {};
  return writeUnitPack(*c, u, key, packObjectsOf(parts, &prt), packPath);
}

core::Status bakeUnitPack(BakeContext* c, const PlannedUnit& u, const UnitKey& key,
                          const std::string& packPath, UnitRun* runOut) {
  UnitRun& run = *runOut;
  UnitParts parts = unitParts(*c, u);
  std::vector<MeshObject>& sceneParts = parts.scene;
  const std::vector<std::size_t>& targetPartIdx = parts.targets;
  PrtResult prt;
  const bool sh = u.kind == UnitKind::kShadowed || u.kind == UnitKind::kInterreflected;
  if (sh) {
    PrtSettings ps = prtSettingsOf(*c, u);
    if (u.analytic) {
      // Convex and isolated: only the object itself, and no rays.
      ps.mode = PrtMode::kUnshadowed;
      PrtStats st;
      auto r = bakePrt(sceneParts, ps, &st);
      if (!r) return r.status();
      prt = std::move(*r);
    } else {
      ps.mode = PrtMode::kShadowed;
      if (u.refine.enabled) {
        auto r = refineReceivers(sceneParts, targetPartIdx, ps, u.refine, &run);
        if (!r) return r.status();
        prt = std::move(*r);
      } else {
        // Only the targets' rows are stored, so only their vertices are traced (the rest of the
        // ray scene occludes); the same rows a sharded bake's vertex blocks give.
        ps.bakeObjects.assign(sceneParts.size(), 0);
        for (std::size_t t : targetPartIdx) ps.bakeObjects[t] = 1;
        PrtStats st;
        auto r = bakePrt(sceneParts, ps, &st);
        if (!r) return r.status();
        prt = std::move(*r);
        run.raysCast += st.raysCast;
      }
      if (u.kind == UnitKind::kInterreflected) {
        ps.bakeObjects.clear();
        double energy = dcEnergy(prt, targetPartIdx);
        run.bounceStop = "reached the maximum of " + std::to_string(u.maxBounces) + " bounces";
        for (int k = 1; k <= u.maxBounces; ++k) {
          ps.mode = PrtMode::kInterreflected;
          ps.bounces = k;
          PrtStats sk;
          auto rk = bakePrt(sceneParts, ps, &sk);
          if (!rk) return rk.status();
          run.raysCast += sk.raysCast;
          const double ek = dcEnergy(*rk, targetPartIdx);
          const double fraction = energy > 0 ? (ek - energy) / energy : 0.0;
          prt = std::move(*rk);
          run.bouncesGathered = k;
          run.bounceFractions.push_back(fraction);
          energy = ek;
          if (fraction < u.stopFraction) {
            std::ostringstream s;
            s << "bounce " << k << " added " << fraction << " of the energy so far, below "
              << u.stopFraction;
            run.bounceStop = s.str();
            break;
          }
        }
      }
    }
  }
  GlossyStepResult glossy;
  if (sh) {
    auto g =
        runGlossyStep(c->scene, c->loaded, u, sceneParts, targetPartIdx, prt, c->options.threads);
    if (!g) return g.status();
    glossy = std::move(*g);
    run.raysCast += glossy.raysCast;
    if (!glossy.report.empty()) run.extra["glossy"] = glossy.report;
  }
  std::vector<PackObject> packObjects = packObjectsOf(parts, sh ? &prt : nullptr);
  for (std::size_t t = 0; t < glossy.perTarget.size(); ++t)
    if (glossy.perTarget[t]) packObjects[t].glossy = std::move(glossy.perTarget[t]);
  if (u.kind == UnitKind::kWavelet) {
    auto w = runWaveletStep(sceneParts, parts.targetNames, u.wavelet, c->scene.seed,
                            c->options.threads, &packObjects);
    if (!w) return w.status();
    run.raysCast = w->raysCast;
    run.extra = {{"rows", w->rows},
                 {"non_zeros", w->nonZeros},
                 {"matrix_bytes", w->matrixBytes},
                 {"stored", w->stored}};
    run.note = w->note;
  }
  if (core::Status s = writeUnitPack(*c, u, key, std::move(packObjects), packPath); !s) return s;
  run.status = "baked";
  return core::Status::ok();
}

json unitRunJson(const UnitRun& r) {
  return {{"refinement", r.refinement},
          {"warnings", r.warnings},
          {"status", r.status},
          {"seconds", r.seconds},
          {"rays_cast", r.raysCast},
          {"bounces_gathered", r.bouncesGathered},
          {"bounce_fractions", r.bounceFractions},
          {"bounce_stop", r.bounceStop},
          {"extra", r.extra},
          {"note", r.note}};
}

UnitRun unitRunFromJson(const json& j) {
  UnitRun r;
  if (!j.is_object()) return r;
  if (j.contains("refinement")) r.refinement = j["refinement"];
  r.warnings = j.value("warnings", std::vector<std::string>{});
  r.status = j.value("status", "");
  r.seconds = j.value("seconds", 0.0);
  r.raysCast = j.value("rays_cast", std::size_t(0));
  r.bouncesGathered = j.value("bounces_gathered", 0);
  r.bounceFractions = j.value("bounce_fractions", std::vector<double>{});
  r.bounceStop = j.value("bounce_stop", "");
  r.extra = j.value("extra", json::object());
  r.note = j.value("note", "");
  return r;
}

core::Status recordUnit(BakeContext* c, const PlannedUnit& u, const UnitKey& key,
                        const UnitRun& run, UnitRecord* record, json* report,
                        std::map<std::size_t, json>* computedOut,
                        std::map<std::size_t, json>* skippedOut) {
  const SceneDesc& scene = c->scene;
  std::map<std::size_t, json>& computed = *computedOut;
  std::map<std::size_t, json>& skipped = *skippedOut;
  const std::string file = u.id + ".pnb";
  core::Expected<std::uint64_t> oh = hashFile(c->path(file));
  if (!oh) return oh.status();
  json targets = json::array(), sceneNames = json::array(), instances = json::array();
  for (std::size_t i : u.targets) targets.push_back(scene.objects[i].name);
  for (std::size_t i : u.scene) sceneNames.push_back(scene.objects[i].name);
  for (std::size_t i : u.instances) instances.push_back(scene.objects[i].name);
  core::Expected<std::uint32_t> crc = packHeaderCrc(c->path(file));
  if (!crc) return crc.status();
  record->id = u.id;
  record->kind = unitKindName(u.kind);
  record->file = file;
  record->hash = key.hash;
  record->outputHash = hashHex(*oh);
  record->headerCrc = *crc;
  record->settings = key.settings;
  for (std::size_t i : u.targets) record->targets.push_back(scene.objects[i].name);
  for (std::size_t i : u.scene) record->raySceneNames.push_back(scene.objects[i].name);
  for (std::size_t i : u.instances) record->instances.push_back(scene.objects[i].name);
  record->inputs = key.inputs;
  json ru = {{"id", u.id},
             {"kind", unitKindName(u.kind)},
             {"status", run.status},
             {"seconds", run.seconds},
             {"rays_cast", run.raysCast},
             {"targets", targets},
             {"ray_scene", sceneNames}};
  if (!run.note.empty()) ru["note"] = run.note;
  json extra = run.extra;
  if (extra.contains("glossy")) {
    ru["glossy"] = extra["glossy"];
    extra.erase("glossy");
  }
  if (!extra.empty()) ru["wavelet"] = extra;
  if (!run.refinement.is_null()) ru["refinement"] = run.refinement;
  for (const std::string& w : run.warnings) {
    (*report)["warnings"].push_back(w);
    c->log("warning: " + w);
  }
  if (u.kind == UnitKind::kInterreflected && !u.analytic && run.status == "baked") {
    ru["bounces_gathered"] = run.bouncesGathered;
    ru["bounce_energy_fractions"] = run.bounceFractions;
    ru["residual"] = run.bounceFractions.empty() ? 0.0 : run.bounceFractions.back();
    ru["bounce_stop"] = run.bounceStop;
  }
  (*report)["units"].push_back(ru);
  c->log(u.id + ": " + run.status + (run.note.empty() ? "" : " (" + run.note + ")"));

  // Per-object entries.
  const bool sharedScene = u.scene.size() > 1;
  auto entryFor = [&](std::size_t i, bool instance) {
    json e = {{"effect", unitKindName(u.kind)}, {"unit", u.id}, {"status", run.status}};
    if (u.kind == UnitKind::kShadowed || u.kind == UnitKind::kInterreflected) {
      e["order"] = u.order;
      e["mode"] = u.analytic ? "unshadowed (analytic)" : "ray traced";
      e["rays_cast"] = (instance || u.analytic) ? 0 : run.raysCast;
      if (!instance && !u.analytic && sharedScene) e["rays_cast_scope"] = "unit";
      if (u.analytic) e["reason"] = "convex and isolated";
    }
    if (u.kind == UnitKind::kWavelet) {
      e["cube"] = u.wavelet.cube;
      e["bits"] = u.wavelet.bits;
      e["rays_per_texel"] = u.wavelet.raysPerTexel;
      e["rays_cast"] = run.raysCast;
      if (!run.note.empty()) e["note"] = run.note;
    }
    if (u.kind == UnitKind::kInterreflected && ru.contains("residual")) {
      e["bounces_gathered"] = ru["bounces_gathered"];
      e["residual"] = ru["residual"];
    }
    if (instance) e["instance_of"] = scene.objects[u.targets[0]].name;
    return e;
  };
  for (std::size_t i : u.targets) computed[i].push_back(entryFor(i, false));
  for (std::size_t i : u.instances) computed[i].push_back(entryFor(i, true));
  if (u.analytic) {
    for (std::size_t i : u.targets) {
      skipped[i].push_back({{"what", std::string(unitKindName(u.kind)) + ": shadow rays"},
                            {"why", "convex and isolated"}});
      if (u.kind == UnitKind::kInterreflected)
        skipped[i].push_back({{"what", "interreflection bounces"},
                              {"why", "convex and isolated: no ray can hit any surface"}});
    }
  } else if (u.kind == UnitKind::kInterreflected && run.status == "baked" &&
             run.bouncesGathered < u.maxBounces) {
    for (std::size_t i : u.targets)
      skipped[i].push_back({{"what", "bounces " + std::to_string(run.bouncesGathered + 1) + ".." +
                                         std::to_string(u.maxBounces)},
                            {"why", run.bounceStop}});
  }
  return core::Status::ok();
}

}  // namespace penumbra::bake::detail
