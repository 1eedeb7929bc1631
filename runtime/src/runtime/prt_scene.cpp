// PRT objects from a pack and the CPU evaluation B = Σ L_i T_i (Sloan, Kautz & Snyder 2002), the
// reference the GL vertex program is tested against.
#include <penumbra/runtime/prt_scene.h>

#include <penumbra/core/sh.h>

#include <algorithm>
#include <cassert>
#include <cstring>

namespace penumbra::runtime {

core::Expected<PrtScene> PrtScene::fromPack(const PackView& pack) {
  PrtScene scene;
  for (std::size_t i = 0; i < pack.objectCount(); ++i) {
    const PackObjectInfo& info = pack.object(i);
    if (!info.hasTransfer()) continue;
    PrtObject o;
    o.name = std::string(info.name);
    o.order = int(info.order);
    o.channels = int(info.channels);
    o.albedoInTransfer = info.albedoInTransfer;
    o.albedo = glm::vec3(info.albedo[0], info.albedo[1], info.albedo[2]);
    std::memcpy(&o.worldFromObject[0][0], info.worldFromObject, sizeof(info.worldFromObject));
    const Span<float> p = pack.positions(i), n = pack.normals(i);
    o.positions.resize(info.vertexCount);
    o.normals.resize(info.vertexCount);
    for (std::size_t v = 0; v < info.vertexCount; ++v) {
      o.positions[v] = {p[3 * v], p[3 * v + 1], p[3 * v + 2]};
      if (!n.empty()) o.normals[v] = {n[3 * v], n[3 * v + 1], n[3 * v + 2]};
    }
    const Span<std::uint32_t> idx = pack.indices(i);
    o.indices.assign(idx.begin(), idx.end());
    o.transfer.resize(info.transferValueCount());
    pack.copyTransferFloat32(i, o.transfer.data(), o.transfer.size());
    scene.objects_.push_back(std::move(o));
  }
  if (scene.objects_.empty())
    return core::Status::invalid("pack holds no object with PRT transfer");
  return scene;
}

int PrtScene::maxOrder() const {
  int m = 0;
  for (const PrtObject& o : objects_) m = std::max(m, o.order);
  return m;
}

void relightPrtObject(const PrtObject& o, const std::vector<glm::vec3>& lighting,
                      std::vector<glm::vec3>* out) {
  const std::size_t row = std::size_t(core::shCount(o.order)) * std::size_t(o.channels);
  const std::size_t n = std::min(std::size_t(core::shCount(o.order)), lighting.size());
  const glm::vec3 scale = o.outputScale();
  out->resize(o.vertexCount());
  for (std::size_t v = 0; v < o.vertexCount(); ++v) {
    const float* t = &o.transfer[v * row];
    glm::dvec3 b(0.0);
    if (o.channels == 3) {
      for (std::size_t k = 0; k < n; ++k)
        b += glm::dvec3(lighting[k]) * glm::dvec3(t[3 * k], t[3 * k + 1], t[3 * k + 2]);
    } else {
      for (std::size_t k = 0; k < n; ++k) b += glm::dvec3(lighting[k]) * double(t[k]);
    }
    (*out)[v] = glm::vec3(b) * scale;
  }
}

void PrtScene::relight(std::size_t objectIndex, const std::vector<glm::vec3>& lighting,
                       std::vector<glm::vec3>* out) const {
  assert(objectIndex < objects_.size() && "PrtScene::relight(): object index out of range");
  const PrtObject& o = objects_[objectIndex];
  assert(lighting.size() >= std::size_t(core::shCount(o.order)) &&
         "PrtScene::relight(): lighting has fewer than order² terms");
  relightPrtObject(o, lighting, out);
}

}  // namespace penumbra::runtime
