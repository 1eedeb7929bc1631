// Embree 3 scene for the bakes (robust mode, high-quality BVH) and the ray-origin offset of
// Wächter & Binder, "A Fast and Robust Method for Avoiding Self-Intersection" (Ray Tracing Gems
// 2019).
#include <penumbra/bake/ray_scene.h>

#include <embree3/rtcore.h>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <string>

namespace penumbra::bake {
namespace {

bool finite3(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

std::int32_t floatBits(float f) {
  std::int32_t i;
  std::memcpy(&i, &f, sizeof i);
  return i;
}
float bitsFloat(std::int32_t i) {
  float f;
  std::memcpy(&f, &i, sizeof f);
  return f;
}

struct ErrorSink {
  std::mutex mutex;
  std::string first;
};

void onEmbreeError(void* user, RTCError code, const char* message) {
  auto* sink = static_cast<ErrorSink*>(user);
  std::lock_guard<std::mutex> lock(sink->mutex);
  if (sink->first.empty())
    sink->first = "Embree error " + std::to_string(static_cast<int>(code)) + ": " +
                  (message ? message : "(no message)");
}

void fillRay(RTCRay& r, const glm::vec3& o, const glm::vec3& d, float tfar) {
  r.org_x = o.x;
  r.org_y = o.y;
  r.org_z = o.z;
  r.tnear = 0.0f;
  r.dir_x = d.x;
  r.dir_y = d.y;
  r.dir_z = d.z;
  r.time = 0.0f;
  r.tfar = tfar;
  r.mask = 0xFFFFFFFFu;
  r.id = 0;
  r.flags = 0;
}

RayHit toHit(const RTCRayHit& rh) {
  RayHit h;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return h;
  h.object = rh.hit.geomID;
  h.primitive = rh.hit.primID;
  h.u = rh.hit.u;
  h.v = rh.hit.v;
  h.t = rh.ray.tfar;
  return h;
}

// Embree rejects rays whose origin exceeds FLT_LARGE (1.8e18) on an assertion, not an error.
constexpr double kMaxCoordinate = 1e18;

// The tracer works in float: a transform that scales an axis below 1e-30 collapses positions to
// zero (a scene object scaled by 1e-300 baked zero transfer, although transfer does not depend on
// scale), one above 1e30 overflows them, and a singular one collapses the mesh.
core::Status checkScale(const std::string& who, const glm::dmat3& linear) {
  double length[3];
  for (int c = 0; c < 3; ++c) {
    length[c] = std::hypot(std::hypot(linear[c].x, linear[c].y), linear[c].z);  // no underflow
    if (length[c] != 0 && !(length[c] >= 1e-30 && length[c] <= 1e30)) {
      char scale[32];
      std::snprintf(scale, sizeof scale, "%g", length[c]);
      return core::Status::invalid(who + ": world transform scales by " + scale +
                                   ", outside 1e-30..1e30 (float positions would collapse or "
                                   "overflow)");
    }
  }
  if (!(std::abs(glm::determinant(linear)) > 1e-12 * length[0] * length[1] * length[2]))
    return core::Status::invalid(who + ": world transform is singular (it collapses the mesh)");
  return core::Status::ok();
}

}  // namespace

core::Expected<WorldMesh> toWorld(const MeshObject& object) {
  const std::string who = "object '" + object.name + "'";
  if (object.indices.size() % 3 != 0)
    return core::Status::invalid(who + ": index count " + std::to_string(object.indices.size()) +
                                 " is not a multiple of 3");
  if (object.normals.size() != object.positions.size())
    return core::Status::invalid(who + ": " + std::to_string(object.normals.size()) +
                                 " normals for " + std::to_string(object.positions.size()) +
                                 " positions");
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(object.worldFromObject[c][r]))
        return core::Status::invalid(who + ": world transform is not finite");
  if (core::Status s = checkScale(who, glm::dmat3(object.worldFromObject)); !s) return s;
  for (std::size_t i = 0; i < object.indices.size(); ++i)
    if (object.indices[i] >= object.positions.size())
      return core::Status::invalid(who + ": index " + std::to_string(i) + " = " +
                                   std::to_string(object.indices[i]) + " is out of range (" +
                                   std::to_string(object.positions.size()) + " vertices)");
  const glm::dmat4& m = object.worldFromObject;
  const glm::dmat3 normalMatrix = glm::transpose(glm::inverse(glm::dmat3(m)));
  WorldMesh out;
  out.positions.resize(object.positions.size());
  out.normals.resize(object.positions.size(), glm::vec3(0.0f));
  for (std::size_t v = 0; v < object.positions.size(); ++v) {
    const glm::dvec3 p = glm::dvec3(m * glm::dvec4(glm::dvec3(object.positions[v]), 1.0));
    if (!finite3(glm::dvec3(object.positions[v])) || !finite3(p) ||
        !finite3(glm::dvec3(glm::vec3(p))))
      return core::Status::invalid(who + ": vertex " + std::to_string(v) +
                                   " has a non-finite position");
    if (!(std::abs(p.x) <= kMaxCoordinate && std::abs(p.y) <= kMaxCoordinate &&
          std::abs(p.z) <= kMaxCoordinate))
      return core::Status::invalid(who + ": vertex " + std::to_string(v) +
                                   " lies beyond 1e18 in world space (the tracer's float range)");
    out.positions[v] = glm::vec3(p);
    const glm::dvec3 n = normalMatrix * glm::dvec3(object.normals[v]);
    const double len = glm::length(n);
    if (finite3(n) && std::isfinite(len) && len > 1e-20) out.normals[v] = glm::vec3(n / len);
  }
  out.indices = object.indices;
  out.material = object.material;
  out.texcoords = object.texcoords;
  return out;
}

std::vector<glm::vec3> rayOffsetNormals(const WorldMesh& mesh) {
  std::vector<glm::dvec3> sum(mesh.positions.size(), glm::dvec3(0.0));
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const std::uint32_t i[3] = {mesh.indices[t], mesh.indices[t + 1], mesh.indices[t + 2]};
    const glm::dvec3 p0(mesh.positions[i[0]]), p1(mesh.positions[i[1]]), p2(mesh.positions[i[2]]);
    const glm::dvec3 ng = glm::cross(p1 - p0, p2 - p0);
    for (std::uint32_t v : i) {
      const double side = glm::dot(ng, glm::dvec3(mesh.normals[v]));
      sum[v] += side < 0.0 ? -ng : ng;
    }
  }
  std::vector<glm::vec3> out(mesh.positions.size());
  for (std::size_t v = 0; v < sum.size(); ++v) {
    const double len = glm::length(sum[v]);
    out[v] = len > 0.0 && std::isfinite(len) ? glm::vec3(sum[v] / len) : mesh.normals[v];
  }
  return out;
}

glm::vec3 offsetRayOrigin(const glm::vec3& p, const glm::vec3& n) {
  constexpr float kOrigin = 1.0f / 32.0f;
  constexpr float kFloatScale = 1.0f / 65536.0f;
  constexpr float kIntScale = 256.0f;
  glm::vec3 out;
  for (int c = 0; c < 3; ++c) {
    const auto ulps = static_cast<std::int32_t>(kIntScale * n[c]);
    // Stepping the bit pattern moves away from zero for positive ints; negative coordinates step
    // the other way to move along +n.
    const float stepped = bitsFloat(floatBits(p[c]) + (p[c] < 0.0f ? -ulps : ulps));
    out[c] = std::fabs(p[c]) < kOrigin ? p[c] + kFloatScale * n[c] : stepped;
  }
  return out;
}

namespace {

// What a hit filter needs of one mesh: its face normals (single-sided) and what decides its
// transmittance (MASK, BLEND, transmission).
struct FilterData {
  bool singleSided = false;
  bool partial = false;
  std::vector<glm::vec3> faceNormals;  // counter-clockwise, unnormalised
  std::vector<std::uint32_t> indices;
  std::vector<glm::vec2> texcoords;
  SurfaceMaterial material;
};

// A uniform number in [0, 1) fixed by the ray and the triangle: the same decision whichever thread
// traces the ray, in whatever batch.
float passSample(float ox, float oy, float oz, float dx, float dy, float dz, unsigned prim) {
  std::uint64_t h = 14695981039346656037ull;
  for (float f : {ox, oy, oz, dx, dy, dz}) {
    std::uint32_t b;
    std::memcpy(&b, &f, 4);
    h = (h ^ b) * 1099511628211ull;
  }
  h = (h ^ prim) * 1099511628211ull;
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdull;
  h ^= h >> 33;
  return float(h >> 40) * (1.0f / 16777216.0f);
}

void hitFilter(const RTCFilterFunctionNArguments* args) {
  const auto* d = static_cast<const FilterData*>(args->geometryUserPtr);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const unsigned prim = RTCHitN_primID(args->hit, args->N, i);
    const float dx = RTCRayN_dir_x(args->ray, args->N, i),
                dy = RTCRayN_dir_y(args->ray, args->N, i),
                dz = RTCRayN_dir_z(args->ray, args->N, i);
    if (d->singleSided) {
      const glm::vec3& n = d->faceNormals[prim];
      if (n.x * dx + n.y * dy + n.z * dz > 0.0f) {  // arrives from behind: passes
        args->valid[i] = 0;
        continue;
      }
    }
    if (!d->partial) continue;
    glm::vec2 uv(0.0f);
    if (!d->texcoords.empty()) {
      const float u = RTCHitN_u(args->hit, args->N, i), v = RTCHitN_v(args->hit, args->N, i);
      const std::uint32_t* t = &d->indices[3 * std::size_t(prim)];
      uv = (1.0f - u - v) * d->texcoords[t[0]] + u * d->texcoords[t[1]] + v * d->texcoords[t[2]];
    }
    const float through = d->material.transmittance(uv);
    if (through <= 0.0f) continue;
    if (through >= 1.0f ||
        passSample(RTCRayN_org_x(args->ray, args->N, i), RTCRayN_org_y(args->ray, args->N, i),
                   RTCRayN_org_z(args->ray, args->N, i), dx, dy, dz, prim) < through)
      args->valid[i] = 0;
  }
}

}  // namespace

struct RayScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  ErrorSink errors;
  std::vector<std::unique_ptr<FilterData>> filters;  // user data of the filtered geometries
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

RayScene::RayScene(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RayScene::RayScene(RayScene&&) noexcept = default;
RayScene& RayScene::operator=(RayScene&&) noexcept = default;
RayScene::~RayScene() = default;

core::Expected<RayScene> RayScene::build(const std::vector<WorldMesh>& meshes) {
  auto impl = std::make_unique<Impl>();
  impl->device = rtcNewDevice(nullptr);
  if (!impl->device)
    return core::Status::internal("Embree: rtcNewDevice failed (error " +
                                  std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) +
                                  ")");
  rtcSetDeviceErrorFunction(impl->device, onEmbreeError, &impl->errors);
  impl->scene = rtcNewScene(impl->device);
  rtcSetSceneFlags(impl->scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(impl->scene, RTC_BUILD_QUALITY_HIGH);
  for (std::size_t g = 0; g < meshes.size(); ++g) {
    const WorldMesh& mesh = meshes[g];
    RTCGeometry geom = rtcNewGeometry(impl->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
    const std::size_t nv = mesh.positions.size(), nt = mesh.indices.size() / 3;
    // rtcSetNewGeometryBuffer pads the allocation so Embree's 16-byte loads of the last vertex
    // stay inside it.
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), nv));
    auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), nt));
    if ((!vb && nv) || (!ib && nt)) {
      rtcReleaseGeometry(geom);
      return core::Status::internal("Embree: could not allocate buffers for mesh " +
                                    std::to_string(g) + ": " + impl->errors.first);
    }
    for (std::size_t v = 0; v < nv; ++v) std::memcpy(vb + 3 * v, &mesh.positions[v], 12);
    for (std::size_t i = 0; i < 3 * nt; ++i) ib[i] = mesh.indices[i];
    const bool singleSided = !mesh.material.doubleSided;
    const bool partial = !mesh.material.occludesFully();
    if (singleSided || partial) {
      auto fd = std::make_unique<FilterData>();
      fd->singleSided = singleSided;
      fd->partial = partial;
      if (singleSided) {
        fd->faceNormals.resize(nt);
        for (std::size_t t = 0; t < nt; ++t) {
          const glm::vec3 p0 = mesh.positions[mesh.indices[3 * t]],
                          p1 = mesh.positions[mesh.indices[3 * t + 1]],
                          p2 = mesh.positions[mesh.indices[3 * t + 2]];
          fd->faceNormals[t] = glm::cross(p1 - p0, p2 - p0);
        }
      }
      if (partial) {
        fd->indices = mesh.indices;
        fd->texcoords = mesh.texcoords.size() == nv ? mesh.texcoords : std::vector<glm::vec2>();
        fd->material = mesh.material;
      }
      rtcSetGeometryUserData(geom, fd.get());
      rtcSetGeometryIntersectFilterFunction(geom, hitFilter);
      rtcSetGeometryOccludedFilterFunction(geom, hitFilter);
      impl->filters.push_back(std::move(fd));
    }
    rtcCommitGeometry(geom);
    rtcAttachGeometryByID(impl->scene, geom, static_cast<unsigned>(g));
    rtcReleaseGeometry(geom);
  }
  rtcCommitScene(impl->scene);
  if (!impl->errors.first.empty())
    return core::Status::internal("Embree scene build failed: " + impl->errors.first);
  return RayScene(std::move(impl));
}

bool RayScene::occluded(const glm::vec3& origin, const glm::vec3& dir, float tfar) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay r;
  fillRay(r, origin, dir, tfar);
  rtcOccluded1(impl_->scene, &ctx, &r);
  return r.tfar < 0.0f;  // Embree sets tfar = −∞ on a hit
}

RayHit RayScene::intersect(const glm::vec3& origin, const glm::vec3& dir, float tfar) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  fillRay(rh.ray, origin, dir, tfar);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &ctx, &rh);
  return toHit(rh);
}

void RayScene::occludedBatch(const glm::vec3& origin, const glm::vec3* dirs, std::size_t n,
                             std::uint8_t* occludedOut, RayQuery query) const {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  if (query == RayQuery::kSingle) {
    for (std::size_t k = 0; k < n; ++k) occludedOut[k] = occluded(origin, dirs[k], kInf) ? 1 : 0;
    return;
  }
  thread_local std::vector<RTCRay> rays;
  rays.resize(n);
  for (std::size_t k = 0; k < n; ++k) fillRay(rays[k], origin, dirs[k], kInf);
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;  // one origin: the rays share BVH paths
  rtcOccluded1M(impl_->scene, &ctx, rays.data(), static_cast<unsigned>(n), sizeof(RTCRay));
  for (std::size_t k = 0; k < n; ++k) occludedOut[k] = rays[k].tfar < 0.0f ? 1 : 0;
}

void RayScene::intersectBatch(const glm::vec3& origin, const glm::vec3* dirs, std::size_t n,
                              RayHit* out, RayQuery query) const {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  if (query == RayQuery::kSingle) {
    for (std::size_t k = 0; k < n; ++k) out[k] = intersect(origin, dirs[k], kInf);
    return;
  }
  thread_local std::vector<RTCRayHit> rays;
  rays.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    fillRay(rays[k].ray, origin, dirs[k], kInf);
    rays[k].hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rays[k].hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  }
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcIntersect1M(impl_->scene, &ctx, rays.data(), static_cast<unsigned>(n), sizeof(RTCRayHit));
  for (std::size_t k = 0; k < n; ++k) out[k] = toHit(rays[k]);
}

void* RayScene::nativeScene() const { return impl_->scene; }

}  // namespace penumbra::bake
