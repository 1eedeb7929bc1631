// Convexity (face-plane test) and separation (axis-aligned gap, or a separating face plane of a
// convex object: the separating-axis theorem restricted to the candidate axes we have). Both ask a
// bounding-box hierarchy over the points for the highest point along a plane's normal (branch and
// bound), never all faces × all points, and spend a bounded number of node visits.
#include <penumbra/bake/scene_geometry.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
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

// A bounding-box hierarchy over points (median split of the longest axis, up to kLeaf points a
// leaf) answering "the largest n·p" by branch and bound: a box whose best corner cannot beat the
// best found so far is skipped. Near-planar queries (a plane through many points) still visit
// much of the tree, so every query draws on a shared budget of node visits; a spent budget is
// reported, never a guess.
class PointTree {
 public:
  explicit PointTree(std::vector<glm::dvec3> points) : points_(std::move(points)) {
    if (!points_.empty()) build(0, std::uint32_t(points_.size()));
  }

  enum class Result { kBelow, kAbove, kBudgetSpent };
  // Whether some point has n·p > limit; *best gets the largest n·p seen (at least `floor`, a value
  // some point is known to reach). Each node visited costs one unit of *budget.
  Result anyAbove(const glm::dvec3& n, double floor, double limit, std::int64_t* budget,
                  double* best) const {
    *best = floor;
    if (nodes_.empty()) return Result::kBelow;
    std::uint32_t stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& node = nodes_[stack[--top]];
      if (--*budget < 0) return Result::kBudgetSpent;
      if (boxMax(node, n) <= *best) continue;
      if (node.left == 0) {
        for (std::uint32_t i = node.begin; i < node.end; ++i) {
          const double v = glm::dot(n, points_[i]);
          if (v > *best) *best = v;
          if (v > limit) return Result::kAbove;
        }
        continue;
      }
      // The more promising child last, so it is popped first.
      const Node& l = nodes_[node.left];
      const Node& r = nodes_[node.left + 1];
      const bool leftFirst = boxMax(l, n) > boxMax(r, n);
      stack[top++] = leftFirst ? node.left + 1 : node.left;
      stack[top++] = leftFirst ? node.left : node.left + 1;
    }
    return Result::kBelow;
  }

 private:
  static constexpr std::uint32_t kLeaf = 8;
  struct Node {
    glm::dvec3 lo, hi;
    std::uint32_t begin = 0, end = 0;
    std::uint32_t left = 0;  // children at left and left + 1; 0: a leaf
  };
  static double boxMax(const Node& b, const glm::dvec3& n) {
    double v = 0;
    for (int k = 0; k < 3; ++k) v += n[k] * (n[k] > 0 ? b.hi[k] : b.lo[k]);
    return v;
  }
  // Iterative, so the depth of the tree never meets the call stack (it is ~log2(n / kLeaf)).
  void build(std::uint32_t begin, std::uint32_t end) {
    nodes_.push_back({});
    std::vector<std::uint32_t> work{0};
    nodes_[0].begin = begin;
    nodes_[0].end = end;
    while (!work.empty()) {
      const std::uint32_t at = work.back();
      work.pop_back();
      Node node = nodes_[at];
      node.lo = node.hi = points_[node.begin];
      for (std::uint32_t i = node.begin; i < node.end; ++i) {
        node.lo = glm::min(node.lo, points_[i]);
        node.hi = glm::max(node.hi, points_[i]);
      }
      if (node.end - node.begin > kLeaf) {
        const glm::dvec3 extent = node.hi - node.lo;
        const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0
                         : extent.y >= extent.z                       ? 1
                                                                      : 2;
        const std::uint32_t mid = node.begin + (node.end - node.begin) / 2;
        std::nth_element(
            points_.begin() + node.begin, points_.begin() + mid, points_.begin() + node.end,
            [axis](const glm::dvec3& a, const glm::dvec3& b) { return a[axis] < b[axis]; });
        node.left = std::uint32_t(nodes_.size());
        Node l, r;
        l.begin = node.begin;
        l.end = mid;
        r.begin = mid;
        r.end = node.end;
        nodes_.push_back(l);
        nodes_.push_back(r);
        work.push_back(node.left);
        work.push_back(node.left + 1);
      }
      nodes_[at] = node;
    }
  }
  std::vector<glm::dvec3> points_;
  std::vector<Node> nodes_;
};

// Node visits one convexity or separation test may spend: linear in the geometry's size (a convex
// mesh needs about log n visits per face), so every documented mesh size
// ends in bounded time; a spent budget answers "not proven", which only costs tracing time.
std::int64_t visitBudget(std::size_t faces, std::size_t points) {
  return 16 * std::int64_t(faces + points) + 100000;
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
  // Corners grouped by position with one sort (a map of millions of vectors took seconds).
  struct Corner {
    glm::dvec3 p;
    std::uint32_t face;
  };
  std::vector<Corner> corners(g.indices.size());
  for (std::size_t i = 0; i < corners.size(); ++i)
    corners[i] = {g.positions[g.indices[i]], std::uint32_t(i / 3)};
  std::sort(corners.begin(), corners.end(), [](const Corner& a, const Corner& b) {
    return std::tie(a.p.x, a.p.y, a.p.z, a.face) < std::tie(b.p.x, b.p.y, b.p.z, b.face);
  });
  auto excess = [&](const Plane& pl, const glm::dvec3& p) { return glm::dot(pl.n, p) - pl.d; };
  std::vector<std::uint32_t> faces;
  for (std::size_t begin = 0, end = 0; begin < corners.size(); begin = end) {
    for (end = begin; end < corners.size() && corners[end].p == corners[begin].p;) ++end;
    // Quadratic in the faces at one position: a fan of a million faces around one vertex is left
    // to the global pass, which is not.
    if (end - begin > 64) continue;
    faces.clear();
    for (std::size_t c = begin; c < end; ++c) faces.push_back(corners[c].face);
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
  // Global pass: each face plane against the highest point in its normal's direction.
  const PointTree tree(uniquePositions(g));
  std::int64_t budget = visitBudget(planes.size(), g.positions.size());
  double worst = 0;
  for (std::size_t f = 0; f < planes.size(); ++f) {
    if (planes[f].n == glm::dvec3(0)) continue;
    double best = 0;
    const PointTree::Result q =
        tree.anyAbove(planes[f].n, planes[f].d, planes[f].d + tol, &budget, &best);
    worst = std::max(worst, best - planes[f].d);
    if (q == PointTree::Result::kAbove) {
      std::ostringstream s;
      s << "a vertex lies " << (best - planes[f].d) / diag << " diagonals above face " << f
        << "'s plane";
      r.reason = s.str();
      r.worstExcess = (best - planes[f].d) / diag;
      return r;
    }
    if (q == PointTree::Result::kBudgetSpent) {
      r.reason =
          "not proven convex within the work budget (many vertices lie near one face plane); "
          "traced like a non-convex object";
      r.worstExcess = worst / diag;
      return r;
    }
  }
  r.convex = true;
  r.worstExcess = worst / diag;
  r.reason = "every vertex lies on the inner side of every face plane";
  return r;
}

bool separated(const WorldGeometry& a, bool aConvex, const WorldGeometry& b, bool bConvex,
               double tolerance) {
  const double tol = tolerance * std::max(a.diagonal(), b.diagonal());
  for (int k = 0; k < 3; ++k)
    if (a.lo[k] - b.hi[k] > tol || b.lo[k] - a.hi[k] > tol) return true;
  // A face plane of the convex one with every point of the other above it: the lowest point of
  // the other along n (the highest along −n) must clear the plane.
  auto planeSeparates = [tol](const WorldGeometry& convex, const WorldGeometry& other) {
    const std::vector<Plane> planes = facePlanes(convex, convex.diagonal());
    if (other.positions.empty()) return false;
    const PointTree tree(other.positions);
    std::int64_t budget = visitBudget(planes.size(), other.positions.size());
    for (const Plane& pl : planes) {
      if (pl.n == glm::dvec3(0)) continue;
      double best = 0;
      const PointTree::Result q = tree.anyAbove(-pl.n, -1e300, -(pl.d + tol), &budget, &best);
      if (q == PointTree::Result::kBelow) return true;
      if (q == PointTree::Result::kBudgetSpent) return false;  // not proven: not separated
    }
    return false;
  };
  if (aConvex && planeSeparates(a, b)) return true;
  if (bConvex && planeSeparates(b, a)) return true;
  return false;
}

}  // namespace penumbra::bake
