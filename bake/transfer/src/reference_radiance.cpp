// Progressive texel-sum reference of shadowed diffuse exit radiance (reference_radiance.h).
#include <penumbra/bake/reference_radiance.h>

#include <glm/ext/scalar_constants.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace penumbra::bake {

struct ReferenceRadiance::Impl {
  RayScene rays;
  std::vector<WorldMesh> meshes;
  std::vector<std::vector<glm::vec3>> offsets;  // rayOffsetNormals per mesh
  std::vector<std::size_t> firstVertex;         // per mesh, into sums
  std::size_t vertices = 0;
  // Texels in visiting order: direction, L·Δω/π (RGB).
  std::vector<glm::vec3> dirs;
  std::vector<glm::vec3> weights;
  std::size_t done = 0;
  std::vector<glm::dvec3> sums;  // per vertex, over the texels done
  std::atomic<std::uint64_t> rays_traced{0};

  explicit Impl(RayScene r) : rays(std::move(r)) {}
};

namespace {

// A fixed permutation of 0..n−1 (splitmix64-keyed Fisher–Yates): the texel visiting order.
std::vector<std::size_t> visitOrder(std::size_t n) {
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  auto next = [&state] {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  };
  for (std::size_t i = n; i > 1; --i) std::swap(order[i - 1], order[next() % i]);
  return order;
}

}  // namespace

ReferenceRadiance::ReferenceRadiance(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ReferenceRadiance::ReferenceRadiance(ReferenceRadiance&&) noexcept = default;
ReferenceRadiance& ReferenceRadiance::operator=(ReferenceRadiance&&) noexcept = default;
ReferenceRadiance::~ReferenceRadiance() = default;

core::Expected<ReferenceRadiance> ReferenceRadiance::create(std::vector<WorldMesh> meshes,
                                                            const core::EnvironmentMap& lighting) {
  if (lighting.kind != core::EnvironmentMap::Kind::kCube || lighting.cubeSize() < 1)
    return core::Status::invalid("reference: the lighting must be a cube map");
  auto scene = RayScene::build(meshes);
  if (!scene) return scene.status();
  auto impl = std::make_unique<Impl>(std::move(*scene));
  for (const WorldMesh& m : meshes) {
    impl->firstVertex.push_back(impl->vertices);
    impl->vertices += m.positions.size();
    impl->offsets.push_back(rayOffsetNormals(m));
  }
  impl->meshes = std::move(meshes);

  ReferenceRadiance r(std::move(impl));
  if (core::Status st = r.restart(lighting); !st) return st;
  return r;
}

core::Status ReferenceRadiance::restart(const core::EnvironmentMap& lighting) {
  if (lighting.kind != core::EnvironmentMap::Kind::kCube || lighting.cubeSize() < 1)
    return core::Status::invalid("reference: the lighting must be a cube map");
  Impl* impl = impl_.get();
  const int n = lighting.cubeSize();
  const std::size_t count = 6 * std::size_t(n) * std::size_t(n);
  const std::vector<std::size_t> order = visitOrder(count);
  impl->dirs.clear();
  impl->weights.clear();
  impl->dirs.reserve(count);
  impl->weights.reserve(count);
  const double invPi = 1.0 / glm::pi<double>();
  for (std::size_t k : order) {
    const int face = int(k / (std::size_t(n) * std::size_t(n)));
    const int j = int(k / std::size_t(n) % std::size_t(n)), i = int(k % std::size_t(n));
    const glm::vec3 l = lighting.faces[std::size_t(face)].at(i, j);
    if (!std::isfinite(l.x) || !std::isfinite(l.y) || !std::isfinite(l.z))
      return core::Status::invalid("reference: the lighting cube holds a non-finite texel");
    impl->dirs.push_back(glm::vec3(core::cubeTexelDirection(core::CubeFace(face), n, i, j)));
    impl->weights.push_back(glm::vec3(glm::dvec3(l) * core::cubeTexelSolidAngle(n, i, j) * invPi));
  }
  impl->sums.assign(impl->vertices, glm::dvec3(0.0));
  impl->done = 0;
  return core::Status::ok();
}

bool ReferenceRadiance::runPass(std::size_t texels, core::JobSystem* jobs,
                                const std::atomic<bool>* cancel) {
  Impl& m = *impl_;
  if (m.done == m.dirs.size()) return false;
  const std::size_t begin = m.done,
                    end = std::min(m.dirs.size(), begin + std::max<std::size_t>(texels, 1));
  // Blocks of vertices: fixed boundaries, each vertex's sum in texel order, so any thread count
  // gives the same sums.
  constexpr std::size_t kBlock = 256;
  const std::size_t blocks = (m.vertices + kBlock - 1) / kBlock;
  std::vector<glm::dvec3> next = m.sums;
  std::atomic<bool> stopped{false};
  core::parallelFor(jobs, int(blocks), [&](int b) {
    if (cancel && cancel->load(std::memory_order_relaxed)) {
      stopped = true;
      return;
    }
    std::uint64_t traced = 0;
    std::size_t mesh = std::size_t(std::upper_bound(m.firstVertex.begin(), m.firstVertex.end(),
                                                    std::size_t(b) * kBlock) -
                                   m.firstVertex.begin()) -
                       1;
    for (std::size_t g = std::size_t(b) * kBlock;
         g < std::min(m.vertices, (std::size_t(b) + 1) * kBlock); ++g) {
      while (mesh + 1 < m.firstVertex.size() && g >= m.firstVertex[mesh + 1]) ++mesh;
      const std::size_t v = g - m.firstVertex[mesh];
      const WorldMesh& w = m.meshes[mesh];
      const glm::vec3 nrm = w.normals[v];
      if (glm::dot(nrm, nrm) == 0.0f) continue;
      const glm::vec3 origin = offsetRayOrigin(w.positions[v], m.offsets[mesh][v]);
      glm::dvec3 sum = next[g];
      for (std::size_t t = begin; t < end; ++t) {
        const float c = glm::dot(nrm, m.dirs[t]);
        if (c <= 0.0f) continue;
        ++traced;
        if (!m.rays.occluded(origin, m.dirs[t])) sum += glm::dvec3(m.weights[t]) * double(c);
      }
      next[g] = sum;
    }
    m.rays_traced += traced;
  });
  if (stopped) return true;
  m.sums = std::move(next);
  m.done = end;
  return true;
}

std::size_t ReferenceRadiance::texelsDone() const { return impl_->done; }
std::size_t ReferenceRadiance::texelCount() const { return impl_->dirs.size(); }
std::size_t ReferenceRadiance::vertexCount() const { return impl_->vertices; }
std::uint64_t ReferenceRadiance::raysTraced() const { return impl_->rays_traced.load(); }

std::vector<glm::vec3> ReferenceRadiance::estimate(std::size_t mesh) const {
  const Impl& m = *impl_;
  const std::size_t first = m.firstVertex[mesh], count = m.meshes[mesh].positions.size();
  std::vector<glm::vec3> out(count, glm::vec3(0.0f));
  if (m.done == 0) return out;
  const double scale = double(m.dirs.size()) / double(m.done);
  for (std::size_t v = 0; v < count; ++v) out[v] = glm::vec3(m.sums[first + v] * scale);
  return out;
}

}  // namespace penumbra::bake
