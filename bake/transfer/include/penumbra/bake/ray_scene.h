// One Embree 3 scene holding every object of a bake in world space, and the robust ray-origin
// offset the bakes use. Embree stays out of this header (tools that want raw Embree calls use
// nativeScene()).
#pragma once

#include <penumbra/bake/scene_mesh.h>
#include <penumbra/core/status.h>

#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace penumbra::bake {

// A MeshObject carried to world space: position = worldFromObject·p (in double, then rounded),
// normal = normalize(inverse-transpose·n). Normals that are not finite or have zero length stay
// zero (the bake skips those vertices). Indices are copied unchanged.
//
// Materials (scene_mesh.h) decide what a ray may pass: through a single-sided surface reached from
// behind (the ray's direction along its counter-clockwise face normal), through a MASK hole, and
// — with probability equal to the transmittance 1 − α (BLEND) or the transmission factor — through
// a partly transparent surface. The probabilistic pass is decided by a hash of the ray and the
// triangle, so bakes stay deterministic; averaged over a vertex's many rays it gives the surface's
// transmittance.
struct WorldMesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<std::uint32_t> indices;
  SurfaceMaterial material;
  std::vector<glm::vec2> texcoords;  // the base-colour texture's, when it has one
};

// Invalid input when a position or the transform is not finite, an index is out of range, the
// index count is not a multiple of 3 or the normal count differs from the position count; the
// message names the object and the first bad element.
core::Expected<WorldMesh> toWorld(const MeshObject& object);

// Robust self-intersection offset: Wächter & Binder, "A Fast and Robust Method for Avoiding
// Self-Intersection", Ray Tracing Gems ch. 6 (2019). Moves p along the unit normal n by 256 ULPs of
// each coordinate (integer arithmetic on the float bits), so the offset grows with the position's
// magnitude; coordinates with |p| < 1/32 move by n/65536 instead (ULPs vanish near zero). Rays then
// start at the result with tnear = 0.
glm::vec3 offsetRayOrigin(const glm::vec3& p, const glm::vec3& n);

// Per vertex, the unit direction to pass to offsetRayOrigin: the area-weighted sum of its faces'
// geometric normals, each flipped onto the vertex normal's side. At a concave crease (a floor
// meeting a wall in one mesh) this leaves every adjacent plane, where a single face's normal would
// keep the origin inside the other face's plane and let rays slip out through it at t = 0.
// Vertices no face uses (or only degenerate faces) fall back to their own normal.
std::vector<glm::vec3> rayOffsetNormals(const WorldMesh& mesh);

// How a batch of rays is handed to Embree: one rtcOccluded1/rtcIntersect1 call per ray, or one
// rtcOccluded1M/rtcIntersect1M stream call per batch (flagged coherent).
enum class RayQuery { kSingle, kStream };

struct RayHit {
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  std::uint32_t object = kNone;     // index into the meshes given to build(); kNone: missed
  std::uint32_t primitive = kNone;  // triangle index within that object
  float u = 0, v = 0;               // barycentrics: hit = (1−u−v)·p[i0] + u·p[i1] + v·p[i2]
  float t = 0;                      // distance along the (unit) direction
  bool hit() const { return object != kNone; }
};

class RayScene {
 public:
  // One triangle geometry per mesh (geometry id = mesh index), RTC_SCENE_FLAG_ROBUST, build quality
  // high, with a hit filter on the meshes whose material lets rays through (above). Positions must
  // be finite (toWorld checks). Internal error when Embree fails.
  static core::Expected<RayScene> build(const std::vector<WorldMesh>& meshes);

  RayScene(RayScene&&) noexcept;
  RayScene& operator=(RayScene&&) noexcept;
  ~RayScene();

  // Unit direction, finite origin; tnear is 0 (offset the origin with offsetRayOrigin first).
  bool occluded(const glm::vec3& origin, const glm::vec3& dir,
                float tfar = std::numeric_limits<float>::infinity()) const;
  RayHit intersect(const glm::vec3& origin, const glm::vec3& dir,
                   float tfar = std::numeric_limits<float>::infinity()) const;

  // n rays from one origin. occludedOut[k] = 1 when ray k hits anything, else 0.
  void occludedBatch(const glm::vec3& origin, const glm::vec3* dirs, std::size_t n,
                     std::uint8_t* occludedOut, RayQuery query) const;
  void intersectBatch(const glm::vec3& origin, const glm::vec3* dirs, std::size_t n, RayHit* out,
                      RayQuery query) const;

  // The RTCScene (for benchmarks that time raw Embree calls); valid while this object lives.
  void* nativeScene() const;

 private:
  struct Impl;
  explicit RayScene(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace penumbra::bake
