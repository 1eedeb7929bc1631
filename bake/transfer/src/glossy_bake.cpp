// Glossy SH transfer matrices per vertex: Sloan, Kautz & Snyder, SIGGRAPH 2002, §6 — the
// transferred incident radiance of shadowed and interreflected glossy surfaces.
#include <penumbra/bake/glossy_bake.h>
#include <penumbra/bake/ray_scene.h>
#include <penumbra/bake/sample_directions.h>
#include <penumbra/core/sh.h>
#include <penumbra/core/sh_rotation.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <string>

namespace penumbra::bake {
namespace {

constexpr double kPi = 3.14159265358979323846;
// A block's matrices are computed by one task; every vertex depends only on its own inputs, so the
// partition changes the speed, never the bytes.
constexpr std::uint32_t kBlockVertices = 16;

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

core::Status checkSettings(const GlossySettings& s) {
  if (s.order < kMinGlossyOrder || s.order > kMaxGlossyOrder)
    return core::Status::usage("glossy transfer order " + std::to_string(s.order) +
                               " is out of range " + std::to_string(kMinGlossyOrder) + ".." +
                               std::to_string(kMaxGlossyOrder));
  if (s.rays < 1 || s.rays > (1 << 20))
    return core::Status::usage("glossy transfer rays per vertex " + std::to_string(s.rays) +
                               " is out of range 1..1048576");
  if (s.mode == PrtMode::kInterreflected && (s.bounces < 1 || s.bounces > 64))
    return core::Status::usage("glossy transfer bounces " + std::to_string(s.bounces) +
                               " is out of range 1..64");
  if (s.threads < 0)
    return core::Status::usage("glossy transfer threads " + std::to_string(s.threads) +
                               " must be >= 0");
  return core::Status::ok();
}

// A proper rotation whose third column is n: it carries +z to n.
glm::dmat3 frameOf(const glm::dvec3& n) {
  const glm::dvec3 a = std::fabs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dvec3 t = glm::normalize(glm::cross(a, n));
  const glm::dvec3 b = glm::cross(n, t);
  return glm::dmat3(t, b, n);
}

// Z_ij = ∫_{z>0} Y_i Y_j ds by a product rule exact for these polynomials: Gauss–Legendre in
// z ∈ [0, 1] (24 points: degree 47 ≥ 2(order − 1)) times 4·order equal steps in φ.
std::vector<double> upperHemisphereMatrix(int order) {
  const int n2 = core::shCount(order);
  constexpr int kPoints = 24;
  std::array<double, kPoints> x{}, w{};
  for (int i = 0; i < kPoints; ++i) {
    double z = std::cos(kPi * (i + 0.75) / (kPoints + 0.5)), dp = 1;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = z;
      for (int k = 2; k <= kPoints; ++k) {
        const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = kPoints * (z * p1 - p0) / (z * z - 1);
      const double dz = p1 / dp;
      z -= dz;
      if (std::fabs(dz) < 1e-16) break;
    }
    x[std::size_t(i)] = z;
    w[std::size_t(i)] = 2 / ((1 - z * z) * dp * dp);
  }
  const int steps = 4 * order;
  std::vector<double> m(std::size_t(n2) * n2, 0.0), y(static_cast<std::size_t>(n2));
  for (int i = 0; i < kPoints; ++i) {
    const double z = 0.5 * (1 + x[std::size_t(i)]), wz = 0.5 * w[std::size_t(i)];
    const double r = std::sqrt(std::max(0.0, 1 - z * z));
    for (int k = 0; k < steps; ++k) {
      const double phi = 2 * kPi * (k + 0.5) / steps;
      core::shEvaluate(order, glm::dvec3(r * std::cos(phi), r * std::sin(phi), z), y.data());
      const double wt = wz * 2 * kPi / steps;
      for (int a = 0; a < n2; ++a)
        for (int b = 0; b < n2; ++b) m[std::size_t(a * n2 + b)] += wt * y[a] * y[b];
    }
  }
  return m;
}

// Rot_n·Z·Rotᵀ_n: the hemisphere matrix about +z carried to the normal n (core::ShRotation applied
// to Z's columns, then to its rows).
std::vector<double> rotatedHemisphere(const std::vector<double>& z, int order,
                                      const glm::dvec3& n) {
  const int n2 = core::shCount(order);
  const core::ShRotation rot(order, frameOf(n));
  std::vector<double> m(z.size()), col(static_cast<std::size_t>(n2)),
      tmp(static_cast<std::size_t>(n2));
  for (int j = 0; j < n2; ++j) {
    for (int i = 0; i < n2; ++i) col[std::size_t(i)] = z[std::size_t(i * n2 + j)];
    rot.apply(col.data(), tmp.data());
    for (int i = 0; i < n2; ++i) m[std::size_t(i * n2 + j)] = tmp[std::size_t(i)];
  }
  for (int i = 0; i < n2; ++i) {
    rot.apply(&m[std::size_t(i * n2)], tmp.data());
    for (int j = 0; j < n2; ++j) m[std::size_t(i * n2 + j)] = tmp[std::size_t(j)];
  }
  return m;
}

class GlossyBaker {
 public:
  GlossyBaker(const std::vector<MeshObject>& objects, const GlossySettings& s)
      : objects_(objects), s_(s), n2_(core::shCount(s.order)) {}

  core::Expected<GlossyResult> run(GlossyStats* stats);

 private:
  struct Block {
    std::uint32_t object, begin, end;
  };
  struct BlockCounts {
    std::size_t rays = 0, occluded = 0, gathered = 0;
  };
  void unshadowedVertex(const glm::dvec3& n, float* out) const;
  void tracedBlock(const Block& blk, const RayScene& scene, const std::vector<glm::vec3>& dirSet,
                   BlockCounts& counts);
  // ρ-weighted diffuse transfer of vertex v of object o, coefficient j, channel c (the light a
  // unit of lighting coefficient j makes that vertex send out diffusely).
  double diffuseAt(std::uint32_t o, std::uint32_t v, int j, int c) const {
    const PrtObjectTransfer& t = diffuse_->objects[o];
    const int dc = diffuse_->channels;
    const std::size_t row = std::size_t(diffuse_->order) * diffuse_->order * dc;
    const double value = t.transfer[v * row + std::size_t(j) * dc + std::size_t(dc == 1 ? 0 : c)];
    if (t.albedoInTransfer) return value;
    const glm::vec3 rho = objects_[o].albedoAt(v);
    return value * rho[dc == 1 && channels_ == 1 ? 0 : c];
  }

  const std::vector<MeshObject>& objects_;
  const GlossySettings& s_;
  const int n2_;
  int channels_ = 1;
  const PrtResult* diffuse_ = nullptr;
  std::vector<WorldMesh> world_;
  std::vector<std::vector<glm::vec3>> offsetNormals_;
  std::vector<double> hemisphere_;  // Z about +z
  GlossyResult result_;
};

void GlossyBaker::unshadowedVertex(const glm::dvec3& n, float* out) const {
  const std::vector<double> m = rotatedHemisphere(hemisphere_, s_.order, n);
  for (std::size_t k = 0; k < m.size(); ++k)
    for (int c = 0; c < channels_; ++c)
      out[k * std::size_t(channels_) + std::size_t(c)] = static_cast<float>(m[k]);
}

void GlossyBaker::tracedBlock(const Block& blk, const RayScene& scene,
                              const std::vector<glm::vec3>& dirSet, BlockCounts& counts) {
  const WorldMesh& mesh = world_[blk.object];
  const bool gather = s_.mode == PrtMode::kInterreflected;
  const double weight = 4.0 * kPi / static_cast<double>(dirSet.size());
  const std::size_t n2 = std::size_t(n2_), matrix = n2 * n2, ch = std::size_t(channels_);
  std::vector<glm::vec3> dirs;
  std::vector<std::uint8_t> occ;
  std::vector<RayHit> hits;
  // sky: Σ Y_i Y_j over visible directions (the same for every channel, symmetric: upper triangle
  // only); bounce: Σ Y_i T_j,c over front-face hits.
  std::vector<double> sky(matrix), bounce(gather ? matrix * ch : 0), y(n2), t(n2 * ch);
  for (std::uint32_t v = blk.begin; v < blk.end; ++v) {
    float* out = result_.objects[blk.object].matrices.data() + v * matrix * ch;
    const glm::vec3 nf = mesh.normals[v];
    if (nf == glm::vec3(0.0f)) continue;
    const glm::dvec3 n(nf);
    const glm::vec3 origin = offsetRayOrigin(mesh.positions[v], offsetNormals_[blk.object][v]);
    const glm::dmat3 rot = vertexRotation(s_.seed, blk.object, v);
    dirs.clear();
    for (const glm::vec3& d0 : dirSet) {
      const glm::vec3 d(glm::normalize(rot * glm::dvec3(d0)));
      // H_n: directions below the normal's horizon carry nothing and are never traced.
      if (glm::dot(n, glm::dvec3(d)) > 0.0) dirs.push_back(d);
    }
    const std::size_t m = dirs.size();
    occ.resize(m);
    if (gather) {
      hits.resize(m);
      scene.intersectBatch(origin, dirs.data(), m, hits.data(), RayQuery::kStream);
      for (std::size_t k = 0; k < m; ++k) occ[k] = hits[k].hit() ? 1 : 0;
    } else {
      scene.occludedBatch(origin, dirs.data(), m, occ.data(), RayQuery::kStream);
    }
    counts.rays += m;
    std::fill(sky.begin(), sky.end(), 0.0);
    std::fill(bounce.begin(), bounce.end(), 0.0);
    for (std::size_t k = 0; k < m; ++k) {
      core::shEvaluate(s_.order, glm::dvec3(dirs[k]), y.data());
      if (!occ[k]) {
        for (std::size_t i = 0; i < n2; ++i) {
          const double yi = y[i];
          double* row = sky.data() + i * n2;
          for (std::size_t j = i; j < n2; ++j) row[j] += yi * y[j];
        }
        continue;
      }
      ++counts.occluded;
      if (!gather) continue;
      const RayHit& h = hits[k];
      const WorldMesh& hm = world_[h.object];
      const std::uint32_t* tri = hm.indices.data() + 3 * std::size_t(h.primitive);
      // Front or back as prt_bake.cpp decides it: the back of a one-sided diffuse surface sends
      // nothing.
      const glm::vec3 p0 = hm.positions[tri[0]], p1 = hm.positions[tri[1]],
                      p2 = hm.positions[tri[2]];
      const glm::vec3 ng = glm::cross(p1 - p0, p2 - p0);
      const glm::vec3 nv = hm.normals[tri[0]] + hm.normals[tri[1]] + hm.normals[tri[2]];
      const float facing = glm::dot(ng, dirs[k]) * (glm::dot(ng, nv) < 0.0f ? -1.0f : 1.0f);
      if (!(facing < 0.0f)) continue;
      ++counts.gathered;
      const double w1 = h.u, w2 = h.v, w0 = 1.0 - w1 - w2;
      for (std::size_t j = 0; j < n2; ++j)
        for (std::size_t c = 0; c < ch; ++c)
          t[j * ch + c] = w0 * diffuseAt(h.object, tri[0], int(j), int(c)) +
                          w1 * diffuseAt(h.object, tri[1], int(j), int(c)) +
                          w2 * diffuseAt(h.object, tri[2], int(j), int(c));
      for (std::size_t i = 0; i < n2; ++i) {
        const double yi = y[i];
        double* row = bounce.data() + i * n2 * ch;
        for (std::size_t j = 0; j < n2 * ch; ++j) row[j] += yi * t[j];
      }
    }
    for (std::size_t i = 0; i < n2; ++i)
      for (std::size_t j = 0; j < n2; ++j) {
        const double s = i <= j ? sky[i * n2 + j] : sky[j * n2 + i];
        for (std::size_t c = 0; c < ch; ++c) {
          const double b = gather ? bounce[(i * n2 + j) * ch + c] : 0.0;
          out[(i * n2 + j) * ch + c] = static_cast<float>(weight * (s + b));
        }
      }
  }
}

core::Expected<GlossyResult> GlossyBaker::run(GlossyStats* stats) {
  GlossyStats st;
  const bool gather = s_.mode == PrtMode::kInterreflected;
  PrtResult ownDiffuse;
  if (gather) {
    if (s_.diffuse) {
      diffuse_ = s_.diffuse;
      if (diffuse_->objects.size() != objects_.size() || diffuse_->order < s_.order)
        return core::Status::invalid(
            "glossy transfer: the diffuse transfer given for the gather has " +
            std::to_string(diffuse_->objects.size()) + " objects at order " +
            std::to_string(diffuse_->order) + " for " + std::to_string(objects_.size()) +
            " objects at order " + std::to_string(s_.order));
      for (std::size_t o = 0; o < objects_.size(); ++o) {
        const std::size_t row = std::size_t(diffuse_->order) * diffuse_->order * diffuse_->channels;
        if (diffuse_->objects[o].transfer.size() != objects_[o].positions.size() * row)
          return core::Status::invalid("glossy transfer: the diffuse transfer of object '" +
                                       objects_[o].name + "' has the wrong size");
      }
    } else {
      const auto t = std::chrono::steady_clock::now();
      PrtSettings ps;
      ps.order = s_.order;
      ps.mode = PrtMode::kInterreflected;
      ps.bounces = s_.bounces - 1;
      ps.rays = s_.rays;
      ps.seed = s_.seed;
      ps.rgb = s_.rgb;
      ps.threads = 0;  // already inside the caller's arena
      auto r = bakePrt(objects_, ps);
      if (!r) return r.status();
      ownDiffuse = std::move(*r);
      diffuse_ = &ownDiffuse;
      st.secondsDiffuse = seconds(t);
    }
    channels_ = s_.rgb || diffuse_->channels == 3 ? 3 : 1;
  } else {
    channels_ = s_.rgb ? 3 : 1;
  }

  const auto tMat = std::chrono::steady_clock::now();
  world_.reserve(objects_.size());
  for (const MeshObject& o : objects_) {
    auto w = toWorld(o);
    if (!w) return w.status();
    world_.push_back(std::move(*w));
  }
  const std::size_t matrix = std::size_t(n2_) * n2_ * channels_;
  result_.order = s_.order;
  result_.channels = channels_;
  result_.mode = s_.mode;
  result_.objects.resize(objects_.size());
  std::vector<Block> blocks;
  for (std::size_t o = 0; o < objects_.size(); ++o) {
    GlossyObjectTransfer& out = result_.objects[o];
    out.name = objects_[o].name;
    out.baked = s_.bakeObjects.empty() || (o < s_.bakeObjects.size() && s_.bakeObjects[o] != 0);
    if (!out.baked) continue;
    const std::size_t nv = world_[o].positions.size();
    out.matrices.assign(nv * matrix, 0.0f);
    for (std::size_t v = 0; v < nv; ++v)
      if (world_[o].normals[v] == glm::vec3(0.0f))
        out.skippedVertices.push_back(static_cast<std::uint32_t>(v));
    st.vertices += nv - out.skippedVertices.size();
    for (std::size_t v0 = 0; v0 < nv; v0 += kBlockVertices)
      blocks.push_back(
          {static_cast<std::uint32_t>(o), static_cast<std::uint32_t>(v0),
           static_cast<std::uint32_t>(std::min<std::size_t>(nv, v0 + kBlockVertices))});
  }

  if (s_.mode == PrtMode::kUnshadowed) {
    hemisphere_ = upperHemisphereMatrix(s_.order);
    tbb::parallel_for(std::size_t(0), blocks.size(), [&](std::size_t b) {
      const Block& blk = blocks[b];
      for (std::uint32_t v = blk.begin; v < blk.end; ++v) {
        const glm::vec3 n = world_[blk.object].normals[v];
        if (n == glm::vec3(0.0f)) continue;
        unshadowedVertex(glm::normalize(glm::dvec3(n)),
                         result_.objects[blk.object].matrices.data() + v * matrix);
      }
    });
  } else {
    for (const WorldMesh& w : world_) offsetNormals_.push_back(rayOffsetNormals(w));
    auto scene = RayScene::build(world_);
    if (!scene) return scene.status();
    std::vector<glm::vec3> dirSet;
    for (const glm::dvec3& d : sphericalFibonacci(s_.rays)) dirSet.emplace_back(d);
    std::vector<BlockCounts> counts(blocks.size());
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, blocks.size(), 1),
        [&](const tbb::blocked_range<std::size_t>& r) {
          for (std::size_t b = r.begin(); b != r.end(); ++b)
            tracedBlock(blocks[b], *scene, dirSet, counts[b]);
        },
        tbb::simple_partitioner());
    for (const BlockCounts& c : counts) {
      st.raysCast += c.rays;
      st.raysOccluded += c.occluded;
      st.hitsGathered += c.gathered;
    }
  }
  st.secondsMatrices = seconds(tMat);
  if (stats) *stats = st;
  return std::move(result_);
}

}  // namespace

std::vector<double> hemisphereTransferMatrix(int order, const glm::dvec3& n) {
  return rotatedHemisphere(upperHemisphereMatrix(order), order, glm::normalize(n));
}

core::Expected<GlossyResult> bakeGlossy(const std::vector<MeshObject>& objects,
                                        const GlossySettings& settings, GlossyStats* stats) {
  if (core::Status st = checkSettings(settings); !st) return st;
  try {
    GlossyBaker baker(objects, settings);
    if (settings.threads > 0) {
      tbb::task_arena arena(settings.threads);
      core::Expected<GlossyResult> out = core::Status::internal("glossy bake did not run");
      arena.execute([&] { out = baker.run(stats); });
      return out;
    }
    return baker.run(stats);
  } catch (const std::bad_alloc&) {
    return core::Status::internal("glossy bake ran out of memory");
  } catch (const std::exception& e) {
    return core::Status::internal(std::string("glossy bake failed: ") + e.what());
  }
}

}  // namespace penumbra::bake
