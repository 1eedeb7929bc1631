// The per-pixel lighting operator of inverse lighting (Marschner & Greenberg 1997): Embree rays
// through the pixel centres, the baked per-vertex transfer interpolated as the renderer does.
#include <penumbra/bake/photo_operator.h>

#include <penumbra/bake/ray_scene.h>
#include <penumbra/bake/wavelet_bake.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace penumbra::bake {
namespace {

constexpr std::uint32_t kNoSlot = 0xFFFFFFFFu;

// What the ray through one pixel found.
struct PixelHit {
  RayHit hit;
  bool usable = false;
};

template <class F>
void inArena(int threads, F f) {
  if (threads > 0) {
    tbb::task_arena arena(threads);
    arena.execute(f);
  } else {
    f();
  }
}

}  // namespace

scene::Bounds worldBoundsOf(const std::vector<MeshObject>& objects) {
  scene::Bounds b;
  for (const MeshObject& o : objects)
    for (const glm::vec3& p : o.positions)
      b.add(glm::dvec3(o.worldFromObject * glm::dvec4(p, 1.0)));
  return b;
}

glm::dvec3 pixelRayDirection(const scene::Camera& camera, int width, int height, int x, int y) {
  // glm::lookAt's frame and glm::perspective's projection, inverted at the pixel centre.
  const glm::dvec3 f = glm::normalize(camera.target - camera.eye);
  const glm::dvec3 s = glm::normalize(glm::cross(f, camera.up));
  const glm::dvec3 u = glm::cross(s, f);
  const double tanHalf = std::tan(glm::radians(camera.fovYDeg) / 2);
  const double aspect = double(width) / double(height);
  const double ndcX = (2.0 * x + 1) / width - 1, ndcY = 1 - (2.0 * y + 1) / height;
  return glm::normalize(f + ndcX * tanHalf * aspect * s + ndcY * tanHalf * u);
}

void PhotoOperator::row(std::size_t s, int channel, double* out) const {
  const PhotoSample& p = samples_[s];
  const float factor = p.factor[channel];
  for (std::size_t t = 0; t < terms_; ++t) {
    double v = 0;
    for (int k = 0; k < 3; ++k)
      v += double(p.weight[k]) *
           vertexRows_[(std::size_t(p.slot[k]) * terms_ + t) * 3 + std::size_t(channel)];
    out[t] = v * double(factor);
  }
}

glm::dvec3 PhotoOperator::apply(std::size_t s, const std::vector<glm::dvec3>& x) const {
  const PhotoSample& p = samples_[s];
  glm::dvec3 b(0.0);
  for (int k = 0; k < 3; ++k) {
    const float* rows = &vertexRows_[std::size_t(p.slot[k]) * terms_ * 3];
    glm::dvec3 v(0.0);
    for (std::size_t t = 0; t < terms_; ++t)
      v += glm::dvec3(rows[t * 3], rows[t * 3 + 1], rows[t * 3 + 2]) * x[t];
    b += double(p.weight[k]) * v;
  }
  return b * glm::dvec3(p.factor);
}

core::ImageRgb PhotoOperator::render(const std::vector<glm::dvec3>& x,
                                     const glm::vec3& background) const {
  core::ImageRgb img(width_, height_);
  for (std::size_t i = 0; i < img.texels(); ++i)
    img.set(int(i % std::size_t(width_)), int(i / std::size_t(width_)), background);
  for (std::size_t s = 0; s < samples_.size(); ++s) {
    const std::uint32_t p = samples_[s].pixel;
    img.set(int(p % std::uint32_t(width_)), int(p / std::uint32_t(width_)), glm::vec3(apply(s, x)));
  }
  return img;
}

core::Expected<PhotoOperator> buildPhotoOperator(const std::vector<MeshObject>& objects,
                                                 const scene::Camera& camera, int width, int height,
                                                 const std::vector<std::uint8_t>& mask,
                                                 const LightingBasis& basis,
                                                 const PhotoOperatorSettings& settings) {
  if (width < 1 || height < 1 || std::int64_t(width) * height > (std::int64_t(1) << 28))
    return core::Status::usage("buildPhotoOperator(): bad image size " + std::to_string(width) +
                               "x" + std::to_string(height));
  const std::size_t pixels = std::size_t(width) * std::size_t(height);
  if (!mask.empty() && mask.size() != pixels)
    return core::Status::usage("buildPhotoOperator(): the mask is not width x height");
  if (settings.erode < 0 || settings.erode > 64)
    return core::Status::usage("erosion " + std::to_string(settings.erode) +
                               " is outside 0..64 pixels");
  if (!(settings.keepFraction > 0 && settings.keepFraction <= 1))
    return core::Status::usage("the kept fraction of pixels must lie in (0, 1]");
  if (objects.empty()) return core::Status::invalid("the model has no triangle mesh");

  std::vector<WorldMesh> world;
  for (const MeshObject& o : objects) {
    core::Expected<WorldMesh> w = toWorld(o);
    if (!w) return w.status();
    world.push_back(std::move(*w));
  }
  core::Expected<RayScene> rays = RayScene::build(world);
  if (!rays) return rays.status();

  // One ray per pixel centre (independent per pixel: the same at any thread count).
  std::vector<PixelHit> hits(pixels);
  const glm::vec3 eye(camera.eye);
  inArena(settings.threads, [&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& r) {
      for (int y = r.begin(); y != r.end(); ++y)
        for (int x = 0; x < width; ++x)
          hits[std::size_t(y) * std::size_t(width) + std::size_t(x)].hit =
              rays->intersect(eye, glm::vec3(pixelRayDirection(camera, width, height, x, y)));
    });
  });

  PhotoOperator op;
  op.width_ = width;
  op.height_ = height;
  op.terms_ = basis.count();
  PhotoPixelCounts& n = op.counts_;
  n.pixels = pixels;
  std::vector<std::size_t> candidates;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(width) + std::size_t(x);
      const RayHit& h = hits[i].hit;
      if (!h.hit()) continue;
      ++n.hit;
      if (!objects[h.object].material.occludesFully() &&
          objects[h.object].material.alphaMode != AlphaMode::kMask) {
        ++n.blended;
        continue;
      }
      bool edge = false;
      for (int dy = -settings.erode; dy <= settings.erode && !edge; ++dy)
        for (int dx = -settings.erode; dx <= settings.erode && !edge; ++dx) {
          if (dx == 0 && dy == 0) continue;
          const int qx = x + dx, qy = y + dy;
          if (qx < 0 || qy < 0 || qx >= width || qy >= height) continue;  // the frame is no edge
          const RayHit& q = hits[std::size_t(qy) * std::size_t(width) + std::size_t(qx)].hit;
          const double dist = std::max(std::abs(dx), std::abs(dy));
          edge = !q.hit() || q.object != h.object ||
                 std::abs(double(q.t) - double(h.t)) > 0.05 * dist * double(h.t);
        }
      if (edge) {
        ++n.eroded;
        continue;
      }
      if (!mask.empty() && mask[i] == 0) {
        ++n.masked;
        continue;
      }
      candidates.push_back(i);
    }
  if (settings.keepFraction < 1 && !candidates.empty()) {
    std::vector<std::size_t> byColumn = candidates;
    std::stable_sort(byColumn.begin(), byColumn.end(), [&](std::size_t a, std::size_t b) {
      return a % std::size_t(width) < b % std::size_t(width);
    });
    const std::size_t keep = std::max<std::size_t>(
        1, std::size_t(std::ceil(settings.keepFraction * double(byColumn.size()))));
    byColumn.resize(keep);
    std::sort(byColumn.begin(), byColumn.end());
    n.uncovered = candidates.size() - keep;
    candidates = std::move(byColumn);
  }
  if (candidates.empty()) {
    if (n.hit == 0)
      return core::Status::invalid("no pixel of the " + std::to_string(width) + "x" +
                                   std::to_string(height) +
                                   " view shows the model (check --camera)");
    return core::Status::invalid(
        "no usable pixel: of " + std::to_string(n.hit) + " pixels on the model, " +
        std::to_string(n.masked) + " are outside the mask, " + std::to_string(n.eroded) +
        " next to a silhouette and " + std::to_string(n.blended) + " on blended surfaces");
  }
  n.used = candidates.size();

  // Vertex slots of the used pixels, per object, in pixel order.
  std::vector<std::vector<std::uint32_t>> slotOf(objects.size());
  std::vector<std::pair<std::uint32_t, std::uint32_t>> slotVertex;  // (object, vertex)
  std::vector<std::uint8_t> visible(objects.size(), 0);
  op.samples_.reserve(candidates.size());
  for (std::size_t i : candidates) {
    const RayHit& h = hits[i].hit;
    const MeshObject& o = objects[h.object];
    std::vector<std::uint32_t>& slots = slotOf[h.object];
    if (slots.empty()) slots.assign(o.vertexCount(), kNoSlot);
    visible[h.object] = 1;
    PhotoSample s;
    s.pixel = std::uint32_t(i);
    const float w[3] = {1 - h.u - h.v, h.u, h.v};
    glm::vec2 uv(0.0f);
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = o.indices[std::size_t(h.primitive) * 3 + std::size_t(k)];
      if (slots[v] == kNoSlot) {
        slots[v] = std::uint32_t(slotVertex.size());
        slotVertex.push_back({h.object, v});
      }
      s.slot[k] = slots[v];
      s.weight[k] = w[k];
      if (!o.texcoords.empty()) uv += w[k] * o.texcoords[v];
    }
    if (o.albedoPerFragment())
      s.factor = glm::vec3(o.material.baseColorFactor) *
                 glm::vec3(o.material.baseColorTexture->sample(uv));
    op.samples_.push_back(s);
  }
  n.verticesUsed = slotVertex.size();
  const std::size_t k = basis.count();
  op.vertexRows_.assign(slotVertex.size() * k * 3, 0.0f);

  if (basis.kind() == LightingBasis::Kind::kSh) {
    PrtSettings prt;
    prt.order = basis.order();
    prt.mode = settings.mode;
    prt.bounces = settings.bounces;
    prt.rays = settings.rays;
    prt.seed = settings.seed;
    prt.rgb = true;
    prt.threads = settings.threads;
    prt.bakeObjects = visible;
    core::Expected<PrtResult> baked = bakePrt(objects, prt);
    if (!baked) return baked.status();
    for (std::size_t sl = 0; sl < slotVertex.size(); ++sl) {
      const auto [obj, v] = slotVertex[sl];
      const std::vector<float>& t = baked->objects[obj].transfer;
      std::copy_n(t.begin() + std::ptrdiff_t(std::size_t(v) * k * 3), k * 3,
                  op.vertexRows_.begin() + std::ptrdiff_t(sl * k * 3));
    }
  } else {
    WaveletBakeSettings wb;
    wb.cubeSize = basis.faceSize();
    wb.raysPerTexel = settings.raysPerTexel;
    wb.bits = 0;
    wb.seed = settings.seed;
    wb.threads = settings.threads;
    for (std::size_t i = 0; i < objects.size(); ++i)
      if (visible[i]) wb.heroObjects.push_back(objects[i].name);
    core::Expected<std::vector<WaveletObjectTransport>> baked = bakeWaveletTransport(objects, wb);
    if (!baked) return baked.status();
    for (const WaveletObjectTransport& w : *baked) {
      const std::vector<std::uint32_t>& slots = slotOf[w.objectIndex];
      const core::WaveletTransport& tr = w.transport;
      for (std::size_t t = 0; t < k; ++t) {
        const std::uint32_t j = basis.haarTerms()[t];
        for (std::uint64_t h = tr.lightRunBegin[j]; h < tr.lightRunBegin[j + 1]; ++h)
          for (std::uint64_t e = tr.runNnzBegin[h]; e < tr.runNnzBegin[h + 1]; ++e) {
            const std::uint32_t row =
                tr.runBlock[h] * std::uint32_t(core::kWaveletBlockRows) + tr.rowInBlock[e];
            if (slots[row] == kNoSlot) continue;
            for (std::size_t c = 0; c < 3; ++c)
              op.vertexRows_[(std::size_t(slots[row]) * k + t) * 3 + c] =
                  tr.fvalue[e] * tr.albedo[std::size_t(row) * 3 + c];
          }
      }
    }
  }
  return op;
}

}  // namespace penumbra::bake
