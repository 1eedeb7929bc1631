// Mesh preparation on indexed triangle lists: degenerate-face and unreferenced-vertex removal,
// normal-aware welding, angle-weighted vertex normals (Thürmer & Wüthrich, "Computing vertex
// normals from polygonal facets", JGT 1998) and flat midpoint 1-to-4 subdivision.
#include <penumbra/bake/mesh_prep.h>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace penumbra::bake {
namespace {

using core::Status;

bool finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool usableNormal(const glm::vec3& n) {
  if (!finite(n)) return false;
  return glm::dot(glm::dvec3(n), glm::dvec3(n)) > 1e-20;
}

// The scale tolerances are relative to: the bounding-box diagonal of the vertices faces use (stray
// unreferenced points must not loosen them).
double diagonal(const MeshObject& m) {
  if (m.indices.empty()) return 0.0;
  glm::dvec3 lo(std::numeric_limits<double>::max());
  glm::dvec3 hi(-std::numeric_limits<double>::max());
  for (std::uint32_t i : m.indices) {
    lo = glm::min(lo, glm::dvec3(m.positions[i]));
    hi = glm::max(hi, glm::dvec3(m.positions[i]));
  }
  return glm::length(hi - lo);
}

glm::dvec3 faceCross(const MeshObject& m, std::size_t f) {
  const glm::dvec3 a(m.positions[m.indices[3 * f]]);
  const glm::dvec3 b(m.positions[m.indices[3 * f + 1]]);
  const glm::dvec3 c(m.positions[m.indices[3 * f + 2]]);
  return glm::cross(b - a, c - a);
}

// Removes faces with a repeated index or an area at most `areaLimit`; returns how many.
std::size_t dropDegenerate(MeshObject& m, double areaLimit) {
  std::size_t kept = 0;
  const std::size_t faces = m.triangleCount();
  for (std::size_t f = 0; f < faces; ++f) {
    const std::uint32_t a = m.indices[3 * f], b = m.indices[3 * f + 1], c = m.indices[3 * f + 2];
    if (a == b || b == c || a == c) continue;
    if (0.5 * glm::length(faceCross(m, f)) <= areaLimit) continue;
    m.indices[3 * kept] = a;
    m.indices[3 * kept + 1] = b;
    m.indices[3 * kept + 2] = c;
    ++kept;
  }
  m.indices.resize(3 * kept);
  return faces - kept;
}

// Keeps vertices some face uses, in their original order; returns how many were dropped.
std::size_t dropUnreferenced(MeshObject& m) {
  constexpr std::uint32_t kUnused = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> remap(m.positions.size(), kUnused);
  for (std::uint32_t i : m.indices) remap[i] = 0;
  std::uint32_t next = 0;
  for (std::size_t v = 0; v < remap.size(); ++v) {
    if (remap[v] == kUnused) continue;
    remap[v] = next;
    m.positions[next] = m.positions[v];
    if (!m.normals.empty()) m.normals[next] = m.normals[v];
    if (!m.texcoords.empty()) m.texcoords[next] = m.texcoords[v];
    ++next;
  }
  const std::size_t dropped = m.positions.size() - next;
  m.positions.resize(next);
  if (!m.normals.empty()) m.normals.resize(next);
  if (!m.texcoords.empty()) m.texcoords.resize(next);
  for (auto& i : m.indices) i = remap[i];
  return dropped;
}

struct CellKey {
  std::int64_t x, y, z;
  bool operator==(const CellKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct CellHash {
  std::size_t operator()(const CellKey& k) const {
    std::uint64_t h = static_cast<std::uint64_t>(k.x) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<std::uint64_t>(k.y) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(k.z) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};

// Merges each vertex into the lowest-numbered earlier representative within `tolerance` whose
// normal agrees (or when either normal is unusable / there are none) and whose texture coordinate
// is the same (a UV seam stays split). Representatives take the
// renormalised sum of their members' normals. Returns how many vertices were removed.
std::size_t weld(MeshObject& m, double tolerance, double cosLimit) {
  const std::size_t n = m.positions.size();
  const bool hasNormals = !m.normals.empty();
  const double cell = tolerance > 0 ? tolerance : 1.0;
  auto keyOf = [&](const glm::vec3& p, int dx, int dy, int dz) {
    return CellKey{static_cast<std::int64_t>(std::floor(p.x / cell)) + dx,
                   static_cast<std::int64_t>(std::floor(p.y / cell)) + dy,
                   static_cast<std::int64_t>(std::floor(p.z / cell)) + dz};
  };
  std::unordered_map<CellKey, std::vector<std::uint32_t>, CellHash> grid;
  grid.reserve(n);
  std::vector<std::uint32_t> repOf(n);
  std::vector<std::uint32_t> reps;
  const double tol2 = tolerance * tolerance;
  for (std::uint32_t v = 0; v < n; ++v) {
    const glm::vec3& p = m.positions[v];
    const bool vUsable = hasNormals && usableNormal(m.normals[v]);
    std::uint32_t best = std::numeric_limits<std::uint32_t>::max();
    const int reach = tolerance > 0 ? 1 : 0;
    for (int dx = -reach; dx <= reach; ++dx)
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dz = -reach; dz <= reach; ++dz) {
          auto it = grid.find(keyOf(p, dx, dy, dz));
          if (it == grid.end()) continue;
          for (std::uint32_t r : it->second) {
            if (r >= best) continue;
            const glm::dvec3 d = glm::dvec3(m.positions[r]) - glm::dvec3(p);
            if (tolerance > 0 ? glm::dot(d, d) > tol2 : m.positions[r] != p) continue;
            if (!m.texcoords.empty() && m.texcoords[r] != m.texcoords[v]) continue;
            if (vUsable && usableNormal(m.normals[r])) {
              const glm::dvec3 a = glm::normalize(glm::dvec3(m.normals[r]));
              const glm::dvec3 b = glm::normalize(glm::dvec3(m.normals[v]));
              if (glm::dot(a, b) < cosLimit) continue;
            }
            best = r;
          }
        }
    if (best == std::numeric_limits<std::uint32_t>::max()) {
      repOf[v] = v;
      reps.push_back(v);
      grid[keyOf(p, 0, 0, 0)].push_back(v);
    } else {
      repOf[v] = best;
    }
  }
  if (reps.size() == n) return 0;
  std::vector<std::uint32_t> newIndex(n);
  std::vector<glm::vec3> positions(reps.size());
  std::vector<glm::vec2> texcoords(m.texcoords.empty() ? 0 : reps.size());
  std::vector<glm::dvec3> normalSum(hasNormals ? reps.size() : 0, glm::dvec3(0.0));
  for (std::size_t r = 0; r < reps.size(); ++r) {
    newIndex[reps[r]] = static_cast<std::uint32_t>(r);
    positions[r] = m.positions[reps[r]];
    if (!texcoords.empty()) texcoords[r] = m.texcoords[reps[r]];
  }
  for (std::uint32_t v = 0; v < n; ++v) {
    newIndex[v] = newIndex[repOf[v]];
    if (hasNormals && usableNormal(m.normals[v]))
      normalSum[newIndex[v]] += glm::normalize(glm::dvec3(m.normals[v]));
  }
  if (hasNormals) {
    m.normals.assign(reps.size(), glm::vec3(0.0f));
    for (std::size_t r = 0; r < reps.size(); ++r)
      if (glm::dot(normalSum[r], normalSum[r]) > 1e-20)
        m.normals[r] = glm::vec3(glm::normalize(normalSum[r]));
  }
  m.positions = std::move(positions);
  if (!texcoords.empty()) m.texcoords = std::move(texcoords);
  for (auto& i : m.indices) i = newIndex[i];
  return n - reps.size();
}

// Angle-weighted normals for every vertex where `needs` is set; returns how many were written.
std::size_t generateNormals(MeshObject& m, const std::vector<bool>& needs) {
  std::vector<glm::dvec3> sum(m.positions.size(), glm::dvec3(0.0));
  std::vector<glm::dvec3> firstFace(m.positions.size(), glm::dvec3(0.0));
  for (std::size_t f = 0; f < m.triangleCount(); ++f) {
    const glm::dvec3 cross = faceCross(m, f);
    const double len = glm::length(cross);
    if (!(len > 0)) continue;
    const glm::dvec3 unit = cross / len;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = m.indices[3 * f + k];
      if (!needs[v]) continue;
      const glm::dvec3 p(m.positions[v]);
      const glm::dvec3 e1 = glm::dvec3(m.positions[m.indices[3 * f + (k + 1) % 3]]) - p;
      const glm::dvec3 e2 = glm::dvec3(m.positions[m.indices[3 * f + (k + 2) % 3]]) - p;
      const double angle = std::atan2(glm::length(glm::cross(e1, e2)), glm::dot(e1, e2));
      sum[v] += angle * unit;
      if (firstFace[v] == glm::dvec3(0.0)) firstFace[v] = unit;
    }
  }
  std::size_t written = 0;
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    if (!needs[v]) continue;
    const double len = glm::length(sum[v]);
    // A vertex shared by opposite faces (a two-sided sheet) sums to ~0: use its first face.
    const glm::dvec3 n = len > 1e-12 ? sum[v] / len : firstFace[v];
    m.normals[v] = glm::vec3(n == glm::dvec3(0.0) ? glm::dvec3(0, 1, 0) : n);
    ++written;
  }
  return written;
}

// One flat 1-to-4 step: every edge split at its midpoint, each triangle into four.
void subdivideMidpoint(MeshObject& m) {
  std::unordered_map<std::uint64_t, std::uint32_t> midpoint;
  midpoint.reserve(m.indices.size());
  std::vector<std::uint32_t> out;
  out.reserve(m.indices.size() * 4);
  auto split = [&](std::uint32_t a, std::uint32_t b, const glm::dvec3& faceNormal) {
    const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
    auto it = midpoint.find(key);
    if (it != midpoint.end()) return it->second;
    const auto idx = static_cast<std::uint32_t>(m.positions.size());
    const glm::dvec3 p = 0.5 * (glm::dvec3(m.positions[a]) + glm::dvec3(m.positions[b]));
    const glm::dvec3 ns = glm::dvec3(m.normals[a]) + glm::dvec3(m.normals[b]);
    const double len = glm::length(ns);
    m.positions.emplace_back(p);
    m.normals.emplace_back(len > 1e-12 ? ns / len : faceNormal);
    if (!m.texcoords.empty()) m.texcoords.push_back(0.5f * (m.texcoords[a] + m.texcoords[b]));
    midpoint.emplace(key, idx);
    return idx;
  };
  const std::size_t faces = m.triangleCount();
  for (std::size_t f = 0; f < faces; ++f) {
    const std::uint32_t a = m.indices[3 * f], b = m.indices[3 * f + 1], c = m.indices[3 * f + 2];
    const glm::dvec3 fn = glm::normalize(faceCross(m, f));
    const std::uint32_t ab = split(a, b, fn), bc = split(b, c, fn), ca = split(c, a, fn);
    out.insert(out.end(), {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca});
  }
  m.indices = std::move(out);
}

}  // namespace

Status prepareMesh(MeshObject& mesh, const PrepOptions& options, MeshPrepStats* stats) {
  MeshPrepStats local;
  MeshPrepStats& st = stats ? *stats : local;
  st = MeshPrepStats{};
  st.inputVertices = mesh.positions.size();
  st.inputTriangles = mesh.triangleCount();
  const std::string name = "mesh '" + mesh.name + "'";

  if (mesh.indices.size() % 3 != 0)
    return Status::invalid(name + ": index count " + std::to_string(mesh.indices.size()) +
                           " is not a multiple of 3");
  if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size())
    return Status::invalid(name + ": " + std::to_string(mesh.normals.size()) + " normals for " +
                           std::to_string(mesh.positions.size()) + " positions");
  if (!mesh.texcoords.empty() && mesh.texcoords.size() != mesh.positions.size())
    return Status::invalid(name + ": " + std::to_string(mesh.texcoords.size()) +
                           " texture coordinates for " + std::to_string(mesh.positions.size()) +
                           " positions");
  for (std::size_t i = 0; i < mesh.indices.size(); ++i)
    if (mesh.indices[i] >= mesh.positions.size())
      return Status::invalid(name + ": index " + std::to_string(i) + " = " +
                             std::to_string(mesh.indices[i]) + " is out of range (" +
                             std::to_string(mesh.positions.size()) + " vertices)");
  for (std::size_t v = 0; v < mesh.positions.size(); ++v)
    if (!finite(mesh.positions[v]))
      return Status::invalid(name + ": vertex " + std::to_string(v) +
                             " has a non-finite position (NaN or Inf)");

  const double diag = diagonal(mesh);
  const double areaLimit = options.degenerateAreaTolerance * diag * diag;
  st.degenerateTriangles += dropDegenerate(mesh, areaLimit);
  st.unreferencedVertices += dropUnreferenced(mesh);
  if (options.weld) {
    const double cosLimit = std::cos(options.weldNormalAngleDeg * M_PI / 180.0);
    st.weldedVertices = weld(mesh, options.weldTolerance * diag, cosLimit);
    if (st.weldedVertices > 0) {
      st.degenerateTriangles += dropDegenerate(mesh, areaLimit);
      st.unreferencedVertices += dropUnreferenced(mesh);
    }
  }

  std::vector<bool> needs(mesh.positions.size(), mesh.normals.empty());
  if (mesh.normals.empty()) {
    mesh.normals.assign(mesh.positions.size(), glm::vec3(0.0f));
  } else {
    for (std::size_t v = 0; v < mesh.normals.size(); ++v) {
      if (usableNormal(mesh.normals[v]))
        mesh.normals[v] = glm::vec3(glm::normalize(glm::dvec3(mesh.normals[v])));
      else
        needs[v] = true;
    }
  }
  if (std::find(needs.begin(), needs.end(), true) != needs.end())
    st.generatedNormals = generateNormals(mesh, needs);

  while (options.subdivideToVertices > 0 && mesh.triangleCount() > 0 &&
         mesh.positions.size() < options.subdivideToVertices &&
         st.subdivisionSteps < options.maxSubdivisionSteps) {
    subdivideMidpoint(mesh);
    ++st.subdivisionSteps;
  }
  return Status::ok();
}

void computeVertexAlbedo(MeshObject& mesh) {
  mesh.vertexAlbedo.clear();
  const Texture* tex = mesh.material.baseColorTexture.get();
  if (!tex || mesh.texcoords.size() != mesh.positions.size()) return;
  // A third of each adjacent face's area in texture space, in level-0 texels².
  std::vector<double> area(mesh.positions.size(), 0.0);
  const double texels = double(tex->width) * double(tex->height);
  for (std::size_t f = 0; f < mesh.triangleCount(); ++f) {
    const std::uint32_t* t = &mesh.indices[3 * f];
    const glm::dvec2 a(mesh.texcoords[t[0]]), b(mesh.texcoords[t[1]]), c(mesh.texcoords[t[2]]);
    const glm::dvec2 e1 = b - a, e2 = c - a;
    const double uvArea = 0.5 * std::abs(e1.x * e2.y - e1.y * e2.x) * texels;
    for (int k = 0; k < 3; ++k) area[t[k]] += uvArea / 3.0;
  }
  mesh.vertexAlbedo.resize(mesh.positions.size());
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const glm::vec4 c = tex->sample(mesh.texcoords[v], std::sqrt(area[v]));
    mesh.vertexAlbedo[v] = glm::clamp(mesh.albedo * glm::vec3(c), 0.0f, 1.0f);
  }
}

std::size_t splitEdges(MeshObject& m,
                       const std::vector<std::pair<std::uint32_t, std::uint32_t>>& edges) {
  auto keyOf = [](std::uint32_t a, std::uint32_t b) {
    return (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
  };
  std::unordered_map<std::uint64_t, std::uint32_t> midpoint;
  midpoint.reserve(edges.size());
  for (const auto& [a, b] : edges) {
    const std::uint64_t key = keyOf(a, b);
    if (midpoint.count(key)) continue;
    const auto idx = static_cast<std::uint32_t>(m.positions.size());
    m.positions.push_back(0.5f * (m.positions[a] + m.positions[b]));
    glm::dvec3 ns = glm::dvec3(m.normals[a]) + glm::dvec3(m.normals[b]);
    const double len = glm::length(ns);
    m.normals.push_back(len > 1e-12 ? glm::vec3(ns / len) : m.normals[a]);
    if (!m.texcoords.empty()) m.texcoords.push_back(0.5f * (m.texcoords[a] + m.texcoords[b]));
    midpoint.emplace(key, idx);
  }
  const std::size_t added = midpoint.size();
  if (added == 0) return 0;
  // Each triangle by how many of its edges were split: 1 → 2, 2 → 3, 3 → 4 triangles, counter-
  // clockwise kept. Edges are shared through the map, so the result has no T-junctions.
  std::vector<std::uint32_t> out;
  out.reserve(m.indices.size() * 2);
  auto mid = [&](std::uint32_t a, std::uint32_t b) {
    const auto it = midpoint.find(keyOf(a, b));
    return it == midpoint.end() ? std::numeric_limits<std::uint32_t>::max() : it->second;
  };
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  for (std::size_t f = 0; f < m.triangleCount(); ++f) {
    std::uint32_t v[3] = {m.indices[3 * f], m.indices[3 * f + 1], m.indices[3 * f + 2]};
    std::uint32_t e[3] = {mid(v[0], v[1]), mid(v[1], v[2]), mid(v[2], v[0])};
    const int n = (e[0] != kNone) + (e[1] != kNone) + (e[2] != kNone);
    if (n == 0) {
      out.insert(out.end(), {v[0], v[1], v[2]});
      continue;
    }
    if (n == 3) {
      out.insert(out.end(),
                 {v[0], e[0], e[2], e[0], v[1], e[1], e[2], e[1], v[2], e[0], e[1], e[2]});
      continue;
    }
    // Rotate so that edge 0 (v0→v1) is split (and, with two, edge 1 too or edge 2 too).
    int r = 0;
    if (n == 1) {
      while (e[r] == kNone) ++r;
    } else {
      while (!(e[r] != kNone && e[(r + 1) % 3] != kNone)) ++r;
    }
    const std::uint32_t a = v[r], b = v[(r + 1) % 3], c = v[(r + 2) % 3];
    const std::uint32_t ab = e[r], bc = e[(r + 1) % 3];
    if (n == 1) {
      out.insert(out.end(), {a, ab, c, ab, b, c});
    } else {
      out.insert(out.end(), {ab, b, bc, a, ab, bc, a, bc, c});
    }
  }
  m.indices = std::move(out);
  return added;
}

}  // namespace penumbra::bake
