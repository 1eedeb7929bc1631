// Convexity (face-plane test) and separation (axis-aligned gap, or a separating face plane of a
// convex object: the separating-axis theorem restricted to the candidate axes we have).
#include <penumbra/bake/scene_geometry.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <tuple>

namespace penumbra::bake {
namespace {

struct Plane {
  glm::dvec3 n;  // unit
  double d;      // n·x = d on the plane
};

std::vector<Plane> facePlanes(const WorldGeometry& g, double diag) {
  std::vector<Plane> planes;
  const double minArea2 = 1e-12 * diag * diag;
  for (std::size_t f = 0; f + 2 < g.indices.size(); f += 3) {
    const glm::dvec3& a = g.positions[g.indices[f]];
    const glm::dvec3& b = g.positions[g.indices[f + 1]];
    const glm::dvec3& c = g.positions[g.indices[f + 2]];
    const glm::dvec3 cr = glm::cross(b - a, c - a);
    const double len = glm::length(cr);
    if (!(0.5 * len > minArea2)) {
      planes.push_back({glm::dvec3(0), 0});  // degenerate: kept as a placeholder
      continue;
    }
    const glm::dvec3 n = cr / len;
    planes.push_back({n, glm::dot(n, (a + b + c) / 3.0)});
  }
  return planes;
}

std::vector<glm::dvec3> uniquePositions(const WorldGeometry& g) {
  std::vector<glm::dvec3> p = g.positions;
  std::sort(p.begin(), p.end(), [](const glm::dvec3& x, const glm::dvec3& y) {
    return std::tie(x.x, x.y, x.z) < std::tie(y.x, y.y, y.z);
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  return p;
}

}  // namespace

void WorldGeometry::updateBounds() {
  lo = glm::dvec3(0);
  hi = glm::dvec3(0);
  if (positions.empty()) return;
  lo = hi = positions[0];
  for (const glm::dvec3& p : positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
}

double WorldGeometry::diagonal() const { return glm::length(hi - lo); }

ConvexityResult testConvexity(const WorldGeometry& g, double tolerance) {
  ConvexityResult r;
  if (g.indices.size() < 3) {
    r.reason = "no faces";
    return r;
  }
  const double diag = g.diagonal();
  if (!(diag > 0)) {
    r.reason = "zero extent";
    return r;
  }
  const double tol = tolerance * diag;
  const std::vector<Plane> planes = facePlanes(g, diag);

  // Vertex normals must point out of the body (into the normal cone), else their hemisphere of
  // rays would enter it.
  for (std::size_t f = 0; f < planes.size(); ++f) {
    if (planes[f].n == glm::dvec3(0)) continue;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = g.indices[3 * f + std::size_t(k)];
      if (v < g.normals.size() && !(glm::dot(g.normals[v], planes[f].n) > 0)) {
        std::ostringstream s;
        s << "vertex " << v << "'s normal points away from face " << f;
        r.reason = s.str();
        return r;
      }
    }
  }
  // Local pass: the third vertex of each face against the planes of faces sharing a position
  // with it. Finds concave creases in O(faces) before the global pass.
  std::map<std::tuple<double, double, double>, std::vector<std::uint32_t>> facesAt;
  for (std::size_t i = 0; i < g.indices.size(); ++i) {
    const glm::dvec3& p = g.positions[g.indices[i]];
    facesAt[{p.x, p.y, p.z}].push_back(std::uint32_t(i / 3));
  }
  auto excess = [&](const Plane& pl, const glm::dvec3& p) { return glm::dot(pl.n, p) - pl.d; };
  for (const auto& entry : facesAt) {
    const std::vector<std::uint32_t>& faces = entry.second;
    for (std::uint32_t f : faces) {
      if (planes[f].n == glm::dvec3(0)) continue;
      for (std::uint32_t h : faces)
        for (int k = 0; k < 3; ++k) {
          const glm::dvec3& p = g.positions[g.indices[3 * std::size_t(h) + std::size_t(k)]];
          const double e = excess(planes[f], p);
          if (e > tol) {
            std::ostringstream s;
            s << "a vertex lies " << e / diag << " diagonals above face " << f
              << "'s plane (concave crease)";
            r.reason = s.str();
            r.worstExcess = e / diag;
            return r;
          }
        }
    }
  }
  // Global pass over unique positions.
  const std::vector<glm::dvec3> pts = uniquePositions(g);
  double worst = -1e300;
  for (std::size_t f = 0; f < planes.size(); ++f) {
    if (planes[f].n == glm::dvec3(0)) continue;
    for (const glm::dvec3& p : pts) {
      const double e = excess(planes[f], p);
      worst = std::max(worst, e);
      if (e > tol) {
        std::ostringstream s;
        s << "a vertex lies " << e / diag << " diagonals above face " << f << "'s plane";
        r.reason = s.str();
        r.worstExcess = e / diag;
        return r;
      }
    }
  }
  r.convex = true;
  r.worstExcess = std::max(0.0, worst / diag);
  r.reason = "every vertex lies on the inner side of every face plane";
  return r;
}

bool separated(const WorldGeometry& a, bool aConvex, const WorldGeometry& b, bool bConvex,
               double tolerance) {
  const double tol = tolerance * std::max(a.diagonal(), b.diagonal());
  for (int k = 0; k < 3; ++k)
    if (a.lo[k] - b.hi[k] > tol || b.lo[k] - a.hi[k] > tol) return true;
  auto planeSeparates = [tol](const WorldGeometry& convex, const WorldGeometry& other) {
    const std::vector<Plane> planes = facePlanes(convex, convex.diagonal());
    for (const Plane& pl : planes) {
      if (pl.n == glm::dvec3(0)) continue;
      bool all = true;
      for (const glm::dvec3& p : other.positions)
        if (!(glm::dot(pl.n, p) - pl.d > tol)) {
          all = false;
          break;
        }
      if (all) return true;
    }
    return false;
  };
  if (aConvex && planeSeparates(a, b)) return true;
  if (bConvex && planeSeparates(b, a)) return true;
  return false;
}

}  // namespace penumbra::bake
