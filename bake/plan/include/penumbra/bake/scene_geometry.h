// Geometric tests the planner uses to skip shadow rays that could only miss: convexity by the
// face-plane test and separation between objects. Everything is in world space, in double.
//
// Why these rules are exact for the bake (bake/transfer/prt_bake.h): a vertex casts rays only into
// its own hemisphere n·ω > 0. On a convex surface whose vertex normals lie in the vertex's normal
// cone (checked here as n_v·n_f > 0 for every face f using v, which angle-weighted normals from
// prepareMesh satisfy), such a ray leaves the body and never comes back, so the object cannot
// shadow itself: shadowed transfer equals the analytic unshadowed one.
#pragma once

#include <glm/vec3.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace penumbra::bake {

// One scene object in world space (all its mesh parts concatenated).
struct WorldGeometry {
  std::vector<glm::dvec3> positions;
  std::vector<glm::dvec3> normals;  // one per position (unit, or zero when unknown)
  std::vector<std::uint32_t> indices;
  glm::dvec3 lo{0.0}, hi{0.0};  // axis-aligned bounds of positions
  void updateBounds();
  double diagonal() const;
};

struct ConvexityResult {
  bool convex = false;
  // Why not (or "every vertex lies on the inner side of every face plane").
  std::string reason;
  // The largest signed distance of a vertex above a face plane, in units of the bounding-box
  // diagonal (≤ tolerance when convex).
  double worstExcess = 0;
};

// Convex when, for every non-degenerate face (normal from its winding, counter-clockwise =
// outward), every vertex p satisfies (p − p0)·n̂ ≤ tolerance·diagonal, and every vertex normal
// satisfies n_v·n̂_f > 0 for each face f that uses it. Faces with area ≤ 1e-12·diagonal² are
// ignored. A flat open patch is convex; inward-wound closed meshes are not. Cost: a local edge
// pass rejects most non-convex meshes at once, then O(faces × unique positions) with early exit.
ConvexityResult testConvexity(const WorldGeometry& g, double tolerance = 1e-5);

// True when a and b are apart: their bounds are separated by a gap > tolerance·(larger diagonal)
// on some axis, or all of one object's vertices lie more than that above one face plane of the
// other, convex one (`aConvex`/`bConvex` say which may be used). Touching or overlapping objects
// are never separated.
bool separated(const WorldGeometry& a, bool aConvex, const WorldGeometry& b, bool bConvex,
               double tolerance = 1e-6);

}  // namespace penumbra::bake
