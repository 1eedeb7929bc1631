// Diffuse SH precomputed radiance transfer per vertex: Sloan, Kautz & Snyder, "Precomputed Radiance
// Transfer for Real-Time Rendering in Dynamic, Low-Frequency Lighting Environments", SIGGRAPH 2002.
#include <penumbra/bake/prt_bake.h>
#include <penumbra/bake/sample_directions.h>
#include <penumbra/core/sh.h>
#include <penumbra/core/sh_irradiance.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>
#include <glm/geometric.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <string>

#include "prt_gather.h"

namespace penumbra::bake {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Fixed work unit: a block of vertices of one object. Every vertex's result depends only on its
// own inputs, so the partition affects speed, never the bytes.
constexpr std::size_t kBlockVertices = 64;

struct Block {
  std::uint32_t object;
  std::uint32_t begin, end;  // vertex range within the object
  std::size_t globalBegin;   // row of `begin` in the flat all-objects arrays
};

// A front-face hit kept from the visibility pass: bounces gather at it without new rays.
struct StoredHit {
  std::uint32_t object, primitive;
  float u, v;
  float weight;  // max(n·ω, 0) of the ray that found it
};

struct BlockHits {
  std::vector<StoredHit> hits;
  std::vector<std::uint32_t> first;  // per vertex of the block, +1 sentinel
  std::size_t raysCast = 0, raysOccluded = 0, backFaceHits = 0;
};

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

core::Status checkSettings(const PrtSettings& s) {
  if (s.order < 2 || s.order > 8)
    return core::Status::usage("PRT order " + std::to_string(s.order) + " is out of range 2..8");
  if (s.rays < 1 || s.rays > (1 << 20))
    return core::Status::usage("PRT rays per vertex " + std::to_string(s.rays) +
                               " is out of range 1..1048576");
  if (s.bounces < 0 || s.bounces > 64)
    return core::Status::usage("PRT bounces " + std::to_string(s.bounces) +
                               " is out of range 0..64");
  if (s.threads < 0)
    return core::Status::usage("PRT threads " + std::to_string(s.threads) + " must be >= 0");
  return core::Status::ok();
}

class Baker {
 public:
  Baker(const std::vector<MeshObject>& objects, const PrtSettings& s, const PrtProgress& progress)
      : objects_(objects), s_(s), progress_(progress), n2_(core::shCount(s.order)) {}

  core::Expected<PrtResult> run(PrtStats* stats);
  // Stop after the visibility pass and hand its rows and hits to `out` (tracePrtGather).
  void gatherInto(PrtGather* out) { gatherOut_ = out; }

 private:
  void report(const char* phase, std::atomic<std::size_t>& done, std::size_t total) {
    const std::size_t d = ++done;
    if (!progress_) return;
    std::lock_guard<std::mutex> lock(progressMutex_);
    progress_(phase, static_cast<double>(d) / static_cast<double>(total));
  }
  template <typename F>
  void forBlocks(const char* phase, F&& body) {
    std::atomic<std::size_t> done{0};
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, blocks_.size(), 1),
        [&](const tbb::blocked_range<std::size_t>& r) {
          for (std::size_t b = r.begin(); b != r.end(); ++b) {
            body(b);
            report(phase, done, blocks_.size());
          }
        },
        tbb::simple_partitioner());
  }
  void unshadowedBlock(std::size_t b, std::vector<double>& out) const;
  void visibilityBlock(std::size_t b, const RayScene& scene, const std::vector<glm::vec3>& dirSet,
                       const std::vector<float>& sharedY, std::vector<double>& out,
                       BlockHits& hits) const;
  void bounceBlock(std::size_t b, const BlockHits& hits, const std::vector<double>& prev,
                   std::vector<double>& next) const;
  // ρ_c of an object's vertex for channel c (mono uses the red channel; mono means all channels
  // equal). The passes compute U = T/ρ(receiver); ρ enters the bounces at the hit vertices and is
  // applied to the receiver at the end (or left to the runtime, MeshObject::albedoPerFragment).
  double albedo(std::uint32_t object, std::uint32_t v, int c) const {
    const MeshObject& o = objects_[object];
    return o.vertexAlbedo.empty() ? o.albedo[c] : o.vertexAlbedo[v][c];
  }

  const std::vector<MeshObject>& objects_;
  const PrtSettings& s_;
  const PrtProgress& progress_;
  std::mutex progressMutex_;
  const int n2_;
  int channels_ = 1;
  std::size_t rowSize_ = 0;  // n2_ · channels_
  std::vector<WorldMesh> world_;
  std::vector<std::vector<glm::vec3>> offsetNormals_;
  std::vector<std::size_t> objectBase_;  // first global row of each object
  std::vector<Block> blocks_;
  PrtGather* gatherOut_ = nullptr;
};

void Baker::unshadowedBlock(std::size_t b, std::vector<double>& out) const {
  const Block& blk = blocks_[b];
  const WorldMesh& mesh = world_[blk.object];
  std::vector<double> y(static_cast<std::size_t>(n2_));
  for (std::uint32_t v = blk.begin; v < blk.end; ++v) {
    double* row = out.data() + (blk.globalBegin + (v - blk.begin)) * rowSize_;
    const glm::vec3 nf = mesh.normals[v];
    if (nf == glm::vec3(0.0f)) continue;
    const glm::dvec3 n = glm::normalize(glm::dvec3(nf));
    core::shEvaluate(s_.order, n, y.data());
    for (int i = 0; i < n2_; ++i) {
      const double zonal =
          core::lambertZonal(core::shBand(i)) / kPi * y[static_cast<std::size_t>(i)];
      for (int c = 0; c < channels_; ++c) row[i * channels_ + c] = zonal;
    }
  }
}

void Baker::visibilityBlock(std::size_t b, const RayScene& scene,
                            const std::vector<glm::vec3>& dirSet, const std::vector<float>& sharedY,
                            std::vector<double>& out, BlockHits& hits) const {
  const Block& blk = blocks_[b];
  const WorldMesh& mesh = world_[blk.object];
  const bool gather = s_.mode == PrtMode::kInterreflected;
  const bool rotate = s_.directions == PrtDirections::kRotatedFibonacci;
  const std::size_t rays = dirSet.size();
  const double weight = 4.0 * kPi / static_cast<double>(rays);

  std::vector<glm::vec3> dirs;
  std::vector<double> cosines;
  std::vector<std::uint32_t> setIndex;
  std::vector<std::uint8_t> occ;
  std::vector<RayHit> rayHits;
  std::vector<double> sum(static_cast<std::size_t>(n2_));
  std::vector<float> y(static_cast<std::size_t>(n2_));
  dirs.reserve(rays);
  cosines.reserve(rays);
  setIndex.reserve(rays);
  hits.first.assign(blk.end - blk.begin + 1, 0);

  for (std::uint32_t v = blk.begin; v < blk.end; ++v) {
    hits.first[v - blk.begin] = static_cast<std::uint32_t>(hits.hits.size());
    double* row = out.data() + (blk.globalBegin + (v - blk.begin)) * rowSize_;
    const glm::vec3 n = mesh.normals[v];
    if (n == glm::vec3(0.0f)) continue;
    const glm::dvec3 nd(n);
    const glm::vec3 origin = offsetRayOrigin(mesh.positions[v], offsetNormals_[blk.object][v]);
    const glm::dmat3 rot = rotate ? vertexRotation(s_.seed, blk.object, v) : glm::dmat3(1.0);

    dirs.clear();
    cosines.clear();
    setIndex.clear();
    for (std::size_t k = 0; k < rays; ++k) {
      glm::vec3 d = dirSet[k];
      if (rotate) d = glm::vec3(glm::normalize(rot * glm::dvec3(d)));
      const double c = glm::dot(nd, glm::dvec3(d));
      // Directions below the vertex normal's horizon weigh max(n·ω, 0) = 0: never traced.
      if (c <= 0.0) continue;
      dirs.push_back(d);
      cosines.push_back(c);
      setIndex.push_back(static_cast<std::uint32_t>(k));
    }
    const std::size_t m = dirs.size();
    occ.resize(m);
    if (gather) {
      rayHits.resize(m);
      scene.intersectBatch(origin, dirs.data(), m, rayHits.data(), s_.query);
      for (std::size_t k = 0; k < m; ++k) occ[k] = rayHits[k].hit() ? 1 : 0;
    } else {
      scene.occludedBatch(origin, dirs.data(), m, occ.data(), s_.query);
    }
    hits.raysCast += m;

    std::fill(sum.begin(), sum.end(), 0.0);
    for (std::size_t k = 0; k < m; ++k) {
      if (occ[k]) {
        ++hits.raysOccluded;
        if (!gather) continue;
        const RayHit& h = rayHits[k];
        const WorldMesh& hm = world_[h.object];
        const std::uint32_t* tri = hm.indices.data() + 3 * std::size_t(h.primitive);
        // Which side the ray arrives on is decided by the hit triangle's geometric normal, oriented
        // to agree with its vertex normals (interpolated normals tilt near a vertex and would call
        // grazing front hits "back"). A ray travelling along that normal arrives from behind: a
        // one-sided diffuse surface sends nothing backwards, so the hit blocks the sky and adds no
        // bounce light.
        const glm::vec3 p0 = hm.positions[tri[0]], p1 = hm.positions[tri[1]],
                        p2 = hm.positions[tri[2]];
        const glm::vec3 ng = glm::cross(p1 - p0, p2 - p0);
        const glm::vec3 nv = hm.normals[tri[0]] + hm.normals[tri[1]] + hm.normals[tri[2]];
        const float facing = glm::dot(ng, dirs[k]) * (glm::dot(ng, nv) < 0.0f ? -1.0f : 1.0f);
        if (!(facing < 0.0f)) {
          ++hits.backFaceHits;
          continue;
        }
        hits.hits.push_back({h.object, h.primitive, h.u, h.v, static_cast<float>(cosines[k])});
        continue;
      }
      const float* yk;
      if (rotate) {
        core::shEvaluate(s_.order, dirs[k], y.data());
        yk = y.data();
      } else {
        yk = sharedY.data() + std::size_t(setIndex[k]) * std::size_t(n2_);
      }
      for (int i = 0; i < n2_; ++i) sum[static_cast<std::size_t>(i)] += cosines[k] * yk[i];
    }
    for (int c = 0; c < channels_; ++c) {
      const double scale = weight / kPi;
      for (int i = 0; i < n2_; ++i)
        row[i * channels_ + c] = scale * sum[static_cast<std::size_t>(i)];
    }
  }
  hits.first[blk.end - blk.begin] = static_cast<std::uint32_t>(hits.hits.size());
}

void Baker::bounceBlock(std::size_t b, const BlockHits& hits, const std::vector<double>& prev,
                        std::vector<double>& next) const {
  const Block& blk = blocks_[b];
  const double weight = 4.0 * kPi / static_cast<double>(s_.rays);
  std::vector<double> acc(rowSize_);
  for (std::uint32_t v = blk.begin; v < blk.end; ++v) {
    std::fill(acc.begin(), acc.end(), 0.0);
    const std::uint32_t h0 = hits.first[v - blk.begin], h1 = hits.first[v - blk.begin + 1];
    for (std::uint32_t h = h0; h < h1; ++h) {
      const StoredHit& hit = hits.hits[h];
      const std::uint32_t* tri = world_[hit.object].indices.data() + 3 * std::size_t(hit.primitive);
      const std::size_t base = objectBase_[hit.object];
      const double* r0 = prev.data() + (base + tri[0]) * rowSize_;
      const double* r1 = prev.data() + (base + tri[1]) * rowSize_;
      const double* r2 = prev.data() + (base + tri[2]) * rowSize_;
      const double w1 = hit.u, w2 = hit.v, w0 = 1.0 - w1 - w2;
      const double wt = hit.weight;
      // The light leaving the hit point: ρ·U at each of its triangle's vertices, interpolated.
      for (int c = 0; c < channels_; ++c) {
        const double a0 = wt * w0 * albedo(hit.object, tri[0], c),
                     a1 = wt * w1 * albedo(hit.object, tri[1], c),
                     a2 = wt * w2 * albedo(hit.object, tri[2], c);
        for (int i = 0; i < n2_; ++i) {
          const std::size_t j = std::size_t(i) * channels_ + c;
          acc[j] += a0 * r0[j] + a1 * r1[j] + a2 * r2[j];
        }
      }
    }
    double* row = next.data() + (blk.globalBegin + (v - blk.begin)) * rowSize_;
    for (std::size_t j = 0; j < rowSize_; ++j) row[j] = weight / kPi * acc[j];
  }
}

core::Expected<PrtResult> Baker::run(PrtStats* stats) {
  const auto tSetup = std::chrono::steady_clock::now();
  PrtStats st;
  bool grey = true;
  for (const MeshObject& o : objects_) {
    for (int c = 0; c < 3; ++c)
      if (!(o.albedo[c] >= 0.0f && o.albedo[c] <= 1.0f))
        return core::Status::invalid("object '" + o.name + "': albedo channel " +
                                     std::to_string(c) + " = " + std::to_string(o.albedo[c]) +
                                     " is outside [0, 1]");
    grey = grey && o.albedo.r == o.albedo.g && o.albedo.g == o.albedo.b;
    if (!o.vertexAlbedo.empty() && o.vertexAlbedo.size() != o.positions.size())
      return core::Status::invalid(
          "object '" + o.name + "': " + std::to_string(o.vertexAlbedo.size()) +
          " vertex albedos for " + std::to_string(o.positions.size()) + " vertices");
    for (const glm::vec3& a : o.vertexAlbedo) {
      if (!(a.r >= 0.0f && a.r <= 1.0f && a.g >= 0.0f && a.g <= 1.0f && a.b >= 0.0f && a.b <= 1.0f))
        return core::Status::invalid("object '" + o.name + "': a vertex albedo is outside [0, 1]");
      grey = grey && a.r == a.g && a.g == a.b;
    }
  }
  channels_ = s_.rgb || !grey ? 3 : 1;
  rowSize_ = std::size_t(n2_) * std::size_t(channels_);

  world_.reserve(objects_.size());
  for (const MeshObject& o : objects_) {
    auto w = toWorld(o);
    if (!w) return w.status();
    world_.push_back(std::move(*w));
  }
  std::size_t total = 0;
  for (std::size_t o = 0; o < world_.size(); ++o) {
    objectBase_.push_back(total);
    const std::size_t nv = world_[o].positions.size();
    const bool baked = s_.mode == PrtMode::kInterreflected || s_.bakeObjects.empty() ||
                       (o < s_.bakeObjects.size() && s_.bakeObjects[o] != 0);
    std::size_t first = 0, last = nv;
    if (s_.mode != PrtMode::kInterreflected && o < s_.bakeVertexRanges.size()) {
      last = std::min<std::size_t>(nv, s_.bakeVertexRanges[o].second);
      first = std::min<std::size_t>(last, s_.bakeVertexRanges[o].first);
    }
    for (std::size_t v0 = first; baked && v0 < last; v0 += kBlockVertices)
      blocks_.push_back({static_cast<std::uint32_t>(o), static_cast<std::uint32_t>(v0),
                         static_cast<std::uint32_t>(std::min(last, v0 + kBlockVertices)),
                         total + v0});
    total += nv;
    for (const glm::vec3& n : world_[o].normals) st.skippedVertices += n == glm::vec3(0.0f);
  }
  st.vertices = total;
  st.channels = channels_;

  std::vector<double> transfer(total * rowSize_, 0.0);
  if (s_.mode == PrtMode::kUnshadowed) {
    st.secondsSetup = seconds(tSetup);
    const auto t = std::chrono::steady_clock::now();
    forBlocks("unshadowed", [&](std::size_t b) { unshadowedBlock(b, transfer); });
    st.secondsVisibility = seconds(t);
  } else {
    for (const WorldMesh& w : world_) offsetNormals_.push_back(rayOffsetNormals(w));
    auto scene = RayScene::build(world_);
    if (!scene) return scene.status();
    st.secondsSetup = seconds(tSetup);

    const auto tVis = std::chrono::steady_clock::now();
    std::vector<glm::vec3> dirSet;
    std::vector<float> sharedY;
    for (const glm::dvec3& d : sphericalFibonacci(s_.rays)) dirSet.emplace_back(d);
    if (s_.directions == PrtDirections::kSharedFibonacci) {
      // One table of Y_i(ω_k) serves every vertex when the set is not rotated.
      sharedY.resize(dirSet.size() * std::size_t(n2_));
      std::vector<double> y(static_cast<std::size_t>(n2_));
      for (std::size_t k = 0; k < dirSet.size(); ++k) {
        core::shEvaluate(s_.order, glm::normalize(glm::dvec3(dirSet[k])), y.data());
        for (int i = 0; i < n2_; ++i) sharedY[k * n2_ + i] = static_cast<float>(y[i]);
      }
    }
    std::vector<BlockHits> hits(blocks_.size());
    forBlocks("visibility", [&](std::size_t b) {
      visibilityBlock(b, *scene, dirSet, sharedY, transfer, hits[b]);
    });
    for (const BlockHits& h : hits) {
      st.raysCast += h.raysCast;
      st.raysOccluded += h.raysOccluded;
      st.backFaceHits += h.backFaceHits;
      st.hitsStored += h.hits.size();
    }
    st.secondsVisibility = seconds(tVis);

    if (s_.mode == PrtMode::kInterreflected && s_.unshadowedDirect) {
      forBlocks("unshadowed", [&](std::size_t b) { unshadowedBlock(b, transfer); });
    }
    if (gatherOut_) {
      PrtGather& g = *gatherOut_;
      g.order = s_.order;
      g.rays = s_.rays;
      g.objectBase = objectBase_;
      g.vertices = total;
      g.direct.assign(total * std::size_t(n2_), 0.0);
      for (std::size_t r = 0; r < total; ++r)
        for (int i = 0; i < n2_; ++i)
          g.direct[r * n2_ + i] = transfer[r * rowSize_ + std::size_t(i) * channels_];
      g.hitBegin.assign(total + 1, 0);
      for (std::size_t b = 0; b < blocks_.size(); ++b)
        for (std::uint32_t v = blocks_[b].begin; v < blocks_[b].end; ++v)
          g.hitBegin[blocks_[b].globalBegin + (v - blocks_[b].begin) + 1] =
              hits[b].first[v - blocks_[b].begin + 1] - hits[b].first[v - blocks_[b].begin];
      for (std::size_t r = 0; r < total; ++r) g.hitBegin[r + 1] += g.hitBegin[r];
      g.hits.reserve(g.hitBegin.back());
      for (const BlockHits& h : hits)  // blocks are in global row order
        for (const StoredHit& sh : h.hits)
          g.hits.push_back({sh.object, sh.primitive, sh.u, sh.v, sh.weight});
      g.world = std::move(world_);
      if (stats) *stats = std::move(st);
      return PrtResult{};
    }
    if (s_.mode == PrtMode::kInterreflected && s_.bounces > 0) {
      std::vector<double> prev = transfer;
      std::vector<double> next(transfer.size());
      for (int bounce = 1; bounce <= s_.bounces; ++bounce) {
        const auto tb = std::chrono::steady_clock::now();
        const std::string phase = "bounce " + std::to_string(bounce);
        forBlocks(phase.c_str(), [&](std::size_t b) { bounceBlock(b, hits[b], prev, next); });
        for (std::size_t j = 0; j < transfer.size(); ++j) transfer[j] += next[j];
        prev.swap(next);
        st.secondsPerBounce.push_back(seconds(tb));
      }
    }
  }

  PrtResult result;
  result.order = s_.order;
  result.channels = channels_;
  result.mode = s_.mode;
  result.objects.resize(objects_.size());
  for (std::size_t o = 0; o < objects_.size(); ++o) {
    PrtObjectTransfer& ot = result.objects[o];
    ot.name = objects_[o].name;
    ot.albedoInTransfer = !objects_[o].albedoPerFragment();
    const std::size_t nv = world_[o].positions.size();
    ot.transfer.resize(nv * rowSize_);
    const double* src = transfer.data() + objectBase_[o] * rowSize_;
    for (std::size_t v = 0; v < nv; ++v)
      for (std::size_t j = 0; j < rowSize_; ++j) {
        const double rho = ot.albedoInTransfer
                               ? albedo(std::uint32_t(o), std::uint32_t(v), int(j % channels_))
                               : 1.0;
        ot.transfer[v * rowSize_ + j] = static_cast<float>(rho * src[v * rowSize_ + j]);
      }
    for (std::size_t v = 0; v < nv; ++v)
      if (world_[o].normals[v] == glm::vec3(0.0f))
        ot.skippedVertices.push_back(static_cast<std::uint32_t>(v));
  }
  if (stats) *stats = std::move(st);
  return result;
}

}  // namespace

bool parsePrtMode(const std::string& name, PrtMode* out) {
  if (name == "unshadowed")
    *out = PrtMode::kUnshadowed;
  else if (name == "shadowed")
    *out = PrtMode::kShadowed;
  else if (name == "interreflected")
    *out = PrtMode::kInterreflected;
  else
    return false;
  return true;
}

const char* prtModeName(PrtMode mode) {
  switch (mode) {
    case PrtMode::kUnshadowed:
      return "unshadowed";
    case PrtMode::kShadowed:
      return "shadowed";
    case PrtMode::kInterreflected:
      return "interreflected";
  }
  return "?";
}

core::Expected<PrtGather> tracePrtGather(const std::vector<MeshObject>& objects,
                                         const PrtSettings& settings, PrtStats* stats,
                                         const PrtProgress& progress) {
  PrtSettings s = settings;
  s.mode = PrtMode::kInterreflected;
  s.bakeObjects.clear();
  if (core::Status st = checkSettings(s); !st) return st;
  try {
    PrtGather gather;
    Baker baker(objects, s, progress);
    baker.gatherInto(&gather);
    core::Expected<PrtResult> out = core::Status::internal("PRT gather did not run");
    if (s.threads > 0) {
      tbb::task_arena arena(s.threads);
      arena.execute([&] { out = baker.run(stats); });
    } else {
      out = baker.run(stats);
    }
    if (!out) return out.status();
    return gather;
  } catch (const std::bad_alloc&) {
    return core::Status::internal("PRT bake ran out of memory");
  } catch (const std::exception& e) {
    return core::Status::internal(std::string("PRT bake failed: ") + e.what());
  }
}

core::Expected<PrtResult> bakePrt(const std::vector<MeshObject>& objects,
                                  const PrtSettings& settings, PrtStats* stats,
                                  const PrtProgress& progress) {
  if (core::Status st = checkSettings(settings); !st) return st;
  try {
    Baker baker(objects, settings, progress);
    if (settings.threads > 0) {
      tbb::task_arena arena(settings.threads);
      core::Expected<PrtResult> out = core::Status::internal("PRT bake did not run");
      arena.execute([&] { out = baker.run(stats); });
      return out;
    }
    return baker.run(stats);
  } catch (const std::bad_alloc&) {
    return core::Status::internal("PRT bake ran out of memory");
  } catch (const std::exception& e) {
    return core::Status::internal(std::string("PRT bake failed: ") + e.what());
  }
}

}  // namespace penumbra::bake
