// Measurement plumbing of penumbra-bench accuracy: CSV lines, relative L2, median timing, bench
// meshes (merge + vertex-clustering decimation, Rossignac & Borrel 1993) and a CPU rasterizer.
#include "accuracy.h"

#include <penumbra/bake/import.h>
#include <penumbra/bake/mesh_prep.h>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <unordered_map>

namespace penumbra::bench {

const char* accuracyCsvHeader() {
  return "knob,value,error_vertex_rel_l2,error_image_rel_l2,bake_s,frame_ms,negative_vertex_frac,"
         "vertices,map,mesh,reference,scene";
}

namespace {
// Text fields carry no commas (no CSV quoting needed by any reader).
std::string field(std::string s) {
  for (char& c : s)
    if (c == ',' || c == '\n') c = ';';
  return s;
}
}  // namespace

std::string accuracyCsvLine(const AccuracyRow& r) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%.6e,%.6e,%.6e,%.6e,%.4f,%zu", r.errorVertex, r.errorImage,
                r.bakeSeconds, r.frameMs, r.negativeFraction, r.vertices);
  return field(r.knob) + "," + field(r.value) + "," + buf + "," + field(r.map) + "," +
         field(r.mesh) + "," + field(r.reference) + "," + field(r.scene);
}

double relativeL2(const std::vector<double>& a, const std::vector<double>& r) {
  long double num = 0, den = 0;
  for (std::size_t i = 0; i < r.size() && i < a.size(); ++i) {
    const long double d = (long double)a[i] - r[i];
    num += d * d;
    den += (long double)r[i] * r[i];
  }
  if (den == 0) return num == 0 ? 0.0 : std::numeric_limits<double>::infinity();
  return double(std::sqrt(num / den));
}

double medianSeconds(int runs, const std::function<void()>& f) {
  std::vector<double> t;
  for (int i = 0; i < std::max(1, runs); ++i) {
    const auto a = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

core::Expected<bake::MeshObject> loadBenchMesh(const std::string& path) {
  bake::ImportOptions options;
  options.albedoOverride = glm::vec3(0.8f);
  auto scene = bake::importScene(path, options);
  if (!scene) return scene.status();
  bake::MeshObject out;
  const std::string stem = path.substr(path.find_last_of('/') + 1);
  out.name = stem.substr(0, stem.find_last_of('.'));
  for (const auto& o : scene->objects) {
    const glm::dmat3 nrm = glm::transpose(glm::inverse(glm::dmat3(o.worldFromObject)));
    const auto base = std::uint32_t(out.positions.size());
    for (std::size_t v = 0; v < o.positions.size(); ++v) {
      out.positions.push_back(
          glm::vec3(o.worldFromObject * glm::dvec4(glm::dvec3(o.positions[v]), 1.0)));
      const glm::dvec3 n = nrm * glm::dvec3(o.normals[v]);
      const double len = glm::length(n);
      out.normals.push_back(len > 0 ? glm::vec3(n / len) : glm::vec3(0.0f));
    }
    for (auto i : o.indices) out.indices.push_back(base + i);
  }
  if (out.indices.empty()) return core::Status::invalid(path + ": no triangles to bench");
  return out;
}

namespace {

bake::MeshObject clusterOnce(const bake::MeshObject& mesh, int cells) {
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (const auto& p : mesh.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  const float extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, 1e-20f});
  const float cell = extent / float(cells);
  std::unordered_map<std::uint64_t, std::uint32_t> ids;
  std::vector<std::uint32_t> remap(mesh.positions.size());
  std::vector<glm::dvec3> sum;
  std::vector<int> count;
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const glm::vec3 c = (mesh.positions[v] - lo) / cell;
    const std::uint64_t key = (std::uint64_t(std::min(int(c.x), cells)) * 4099u +
                               std::uint64_t(std::min(int(c.y), cells))) *
                                  4099u +
                              std::uint64_t(std::min(int(c.z), cells));
    auto [it, fresh] = ids.emplace(key, std::uint32_t(sum.size()));
    if (fresh) sum.emplace_back(0.0), count.push_back(0);
    sum[it->second] += glm::dvec3(mesh.positions[v]);
    ++count[it->second];
    remap[v] = it->second;
  }
  bake::MeshObject out;
  out.name = mesh.name;
  out.albedo = mesh.albedo;
  for (std::size_t i = 0; i < sum.size(); ++i)
    out.positions.push_back(glm::vec3(sum[i] / double(count[i])));
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const std::uint32_t a = remap[mesh.indices[t]], b = remap[mesh.indices[t + 1]],
                        c = remap[mesh.indices[t + 2]];
    if (a == b || b == c || a == c) continue;
    out.indices.insert(out.indices.end(), {a, b, c});
  }
  return out;
}

}  // namespace

bake::MeshObject decimateMesh(const bake::MeshObject& mesh, std::size_t targetVertices) {
  bake::MeshObject best = mesh;
  if (mesh.positions.size() > targetVertices) {
    // The vertex count grows with the grid; keep the finest grid that stays under the target.
    int lo = 2, hi = 1024;
    best = clusterOnce(mesh, lo);
    while (lo + 1 < hi) {
      const int mid = (lo + hi) / 2;
      bake::MeshObject m = clusterOnce(mesh, mid);
      if (m.positions.size() <= targetVertices)
        lo = mid, best = std::move(m);
      else
        hi = mid;
    }
  }
  best.normals.clear();
  bake::PrepOptions prep;
  bake::MeshPrepStats stats;
  if (!prepareMesh(best, prep, &stats)) return mesh;
  return best;
}

glm::dmat3 VertexImage::viewRotation() {
  // A three-quarter view: turn 35° about Y and 25° about X so tops and sides both show.
  const double ay = 0.61, ax = 0.44;
  const glm::dmat3 ry(std::cos(ay), 0, -std::sin(ay), 0, 1, 0, std::sin(ay), 0, std::cos(ay));
  const glm::dmat3 rx(1, 0, 0, 0, std::cos(ax), std::sin(ax), 0, -std::sin(ax), std::cos(ax));
  return rx * ry;
}

VertexImage::VertexImage(const bake::MeshObject& mesh, int width, int height)
    : width_(width),
      height_(height),
      triangle_(std::size_t(width) * height, -1),
      bary_(std::size_t(width) * height),
      indices_(mesh.indices) {
  const glm::dmat3 view = viewRotation();
  std::vector<glm::dvec3> p(mesh.positions.size());
  glm::dvec3 lo(1e300), hi(-1e300);
  for (std::size_t v = 0; v < p.size(); ++v) {
    p[v] = view * glm::dvec3(mesh.positions[v]);
    lo = glm::min(lo, p[v]), hi = glm::max(hi, p[v]);
  }
  const double scale =
      0.95 * std::min(width / std::max(hi.x - lo.x, 1e-30), height / std::max(hi.y - lo.y, 1e-30));
  const glm::dvec2 centre((lo.x + hi.x) / 2, (lo.y + hi.y) / 2);
  for (auto& q : p) {
    q.x = (q.x - centre.x) * scale + width / 2.0;
    q.y = height / 2.0 - (q.y - centre.y) * scale;
  }
  std::vector<double> depth(triangle_.size(), -1e300);  // larger z is nearer the viewer (+Z)
  for (std::size_t t = 0; t + 2 < indices_.size(); t += 3) {
    const glm::dvec3 a = p[indices_[t]], b = p[indices_[t + 1]], c = p[indices_[t + 2]];
    const double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    if (area == 0) continue;
    const int x0 = std::max(0, int(std::floor(std::min({a.x, b.x, c.x}))));
    const int x1 = std::min(width - 1, int(std::ceil(std::max({a.x, b.x, c.x}))));
    const int y0 = std::max(0, int(std::floor(std::min({a.y, b.y, c.y}))));
    const int y1 = std::min(height - 1, int(std::ceil(std::max({a.y, b.y, c.y}))));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        const double w0 = ((b.x - px) * (c.y - py) - (b.y - py) * (c.x - px)) / area;
        const double w1 = ((c.x - px) * (a.y - py) - (c.y - py) * (a.x - px)) / area;
        const double w2 = 1 - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const double z = w0 * a.z + w1 * b.z + w2 * c.z;
        const std::size_t i = std::size_t(y) * width + x;
        if (z <= depth[i]) continue;
        depth[i] = z;
        triangle_[i] = int(t / 3);
        bary_[i] = glm::vec3(float(w0), float(w1), float(w2));
      }
  }
  for (int t : triangle_) covered_ += t >= 0;
}

std::vector<double> VertexImage::shade(const std::vector<double>& rgb) const {
  std::vector<double> out(triangle_.size() * 3, 0.0);
  for (std::size_t i = 0; i < triangle_.size(); ++i) {
    if (triangle_[i] < 0) continue;
    const std::size_t t = std::size_t(triangle_[i]) * 3;
    for (int k = 0; k < 3; ++k) {
      const std::size_t v = indices_[t + k];
      for (int c = 0; c < 3; ++c) out[i * 3 + c] += bary_[i][k] * rgb[v * 3 + c];
    }
  }
  return out;
}

std::size_t kneeIndex(const std::vector<AccuracyRow>& curve, bool byFrame, double slope) {
  for (std::size_t i = 0; i + 1 < curve.size(); ++i) {
    const double t0 = byFrame ? curve[i].frameMs : curve[i].bakeSeconds;
    const double t1 = byFrame ? curve[i + 1].frameMs : curve[i + 1].bakeSeconds;
    const double e0 = curve[i].errorVertex, e1 = curve[i + 1].errorVertex;
    if (!(e0 > 0) || !(e1 > 0)) return i;
    // Time that does not grow (timer noise) with error that does not fall: flat already.
    const double dt = std::log(std::max(t1, 1e-12) / std::max(t0, 1e-12));
    const double de = std::log(e1 / e0);
    if (dt <= 1e-3) {
      if (de > -0.05) return i;
      continue;
    }
    if (-de / dt < slope) return i;
  }
  return curve.empty() ? 0 : curve.size() - 1;
}

}  // namespace penumbra::bench
