// Per-vertex and per-pixel all-frequency transport over cube texels, traced with Embree and stored
// as quantized light-major Haar coefficients (Ng, Ramamoorthi & Hanrahan, SIGGRAPH 2003).
#include "view_surface.h"

#include <penumbra/bake/sample_directions.h>
#include <penumbra/bake/wavelet_bake.h>
#include <penumbra/core/environment.h>
#include <penumbra/core/haar2d.h>
#include <penumbra/core/haar_rows.h>
#include <penumbra/core/wavelet_cube.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <mutex>

namespace penumbra::bake {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Rows computed in parallel before entering the (serial, row-order) builder: one wavelet block.
constexpr std::size_t kBatchRows = core::kWaveletBlockRows;
constexpr std::uint32_t kPixelObjectKey = 0xFFFFFFFFu;

double secondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// Texel centres and exact solid angles of one cube resolution, shared by every row.
struct CubeTable {
  int n = 0;
  std::vector<glm::dvec3> centre;  // 6N², face-major, texel (i, j) at face·N² + j·N + i
  std::vector<double> solidAngle;  // N² (same on every face)
  glm::dvec3 corner[6][4];         // unnormalised face corners (u, v = ±1)

  explicit CubeTable(int size) : n(size) {
    centre.resize(core::cubeWaveletCount(n));
    solidAngle.resize(std::size_t(n) * n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        solidAngle[std::size_t(j) * n + i] = core::cubeTexelSolidAngle(n, i, j);
    for (int f = 0; f < 6; ++f) {
      const auto face = static_cast<core::CubeFace>(f);
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          centre[std::size_t(f) * n * n + std::size_t(j) * n + i] =
              core::cubeTexelDirection(face, n, i, j);
      const double uv[4][2] = {{-1, -1}, {1, -1}, {-1, 1}, {1, 1}};
      for (int c = 0; c < 4; ++c) corner[f][c] = core::cubeDirection(face, uv[c][0], uv[c][1]);
    }
  }
};

// Weight of texel t for a row, without visibility: cos·ΔΩ/π (vertex) or f·cos·ΔΩ (pixel).
struct RowShading {
  bool specular = false;
  bool visibility = false;  // triple product visibility rows: V̄ alone (the BRDF table holds cos·ΔΩ)
  WaveletMaterial material;
  glm::dvec3 toEye{0.0};
  double weight(const glm::dvec3& n, const glm::dvec3& w, double cosine, double dOmega) const {
    if (visibility) return 1.0;
    if (!specular) return cosine * dOmega / kPi;
    return blinnPhongBrdf(material, n, w, toEye) * cosine * dOmega;
  }
};

struct RowCounts {
  std::size_t raysCast = 0, raysOccluded = 0, texelsTraced = 0, texelsSkipped = 0, facesSkipped = 0;
  void add(const RowCounts& o) {
    raysCast += o.raysCast;
    raysOccluded += o.raysOccluded;
    texelsTraced += o.texelsTraced;
    texelsSkipped += o.texelsSkipped;
    facesSkipped += o.facesSkipped;
  }
};

struct SparseRow {
  std::vector<std::uint32_t> light;
  std::vector<float> value;
};

struct Scratch {
  std::vector<glm::vec3> dirs;
  std::vector<std::uint8_t> occ;
  std::vector<std::uint32_t> texel;
  std::vector<double> weight;
  std::vector<double> row;
};

// One transport row in the texel domain (into `texels`, 6N² floats, zeroed here) for a point with
// unit normal n whose rays start at `origin`; jitter keyed by (seed, a, b).
void traceRow(const RayScene& scene, const CubeTable& cube, const WaveletBakeSettings& s,
              const RowShading& shading, const glm::vec3& origin, const glm::dvec3& n,
              std::uint64_t a, std::uint64_t b, float* texels, Scratch& sc, RowCounts& counts) {
  const int N = cube.n;
  const std::size_t faceTexels = std::size_t(N) * N;
  const int R = s.raysPerTexel;
  std::fill(texels, texels + 6 * faceTexels, 0.0f);
  for (int f = 0; f < 6; ++f) {
    bool any = false;
    for (const glm::dvec3& c : cube.corner[f]) any = any || glm::dot(n, c) > 0.0;
    if (!any) {
      ++counts.facesSkipped;
      counts.texelsSkipped += faceTexels;
      continue;
    }
    sc.dirs.clear();
    sc.texel.clear();
    sc.weight.clear();
    const auto face = static_cast<core::CubeFace>(f);
    for (int j = 0; j < N; ++j) {
      for (int i = 0; i < N; ++i) {
        const std::size_t t = std::size_t(f) * faceTexels + std::size_t(j) * N + i;
        const glm::dvec3& w = cube.centre[t];
        const double cosine = glm::dot(n, w);
        if (cosine <= 0.0) {
          ++counts.texelsSkipped;
          continue;
        }
        sc.texel.push_back(std::uint32_t(t));
        sc.weight.push_back(shading.weight(n, w, cosine, cube.solidAngle[std::size_t(j) * N + i]));
        for (int r = 0; r < R; ++r) {
          const std::uint64_t counter =
              (std::uint64_t(t) * std::uint64_t(R) + std::uint64_t(r)) * 2;
          const double ju = uniformFromKey(s.seed, a, b, counter);
          const double jv = uniformFromKey(s.seed, a, b, counter + 1);
          glm::dvec3 d =
              core::cubeDirection(face, 2.0 * (i + ju) / N - 1.0, 2.0 * (j + jv) / N - 1.0);
          // A jittered direction under the horizon weighs nothing: use the (lit) centre instead.
          if (glm::dot(n, d) <= 0.0) d = w;
          sc.dirs.emplace_back(d);
        }
      }
    }
    const std::size_t m = sc.dirs.size();
    if (m == 0) continue;
    sc.occ.resize(m);
    scene.occludedBatch(origin, sc.dirs.data(), m, sc.occ.data(), s.query);
    counts.raysCast += m;
    counts.texelsTraced += sc.texel.size();
    for (std::size_t k = 0; k < sc.texel.size(); ++k) {
      int open = 0;
      for (int r = 0; r < R; ++r) open += sc.occ[k * R + r] ? 0 : 1;
      counts.raysOccluded += std::size_t(R - open);
      texels[sc.texel[k]] = float(sc.weight[k] * double(open) / double(R));
    }
  }
}

// Haar transform (double) of a texel row and its non-zero coefficients.
void toSparseHaar(const float* texels, int n, Scratch& sc, SparseRow& out) {
  const std::size_t lights = core::cubeWaveletCount(n);
  out.light.clear();
  out.value.clear();
  bool any = false;
  for (std::size_t t = 0; t < lights && !any; ++t) any = texels[t] != 0.0f;
  if (!any) return;
  sc.row.assign(texels, texels + lights);
  core::cubeHaarForward(sc.row.data(), n);
  for (std::size_t j = 0; j < lights; ++j) {
    const float v = float(sc.row[j]);
    if (v != 0.0f) {
      out.light.push_back(std::uint32_t(j));
      out.value.push_back(v);
    }
  }
}

core::Status checkSettings(const WaveletBakeSettings& s) {
  if (!core::isHaarSize(s.cubeSize) || s.cubeSize < kWaveletMinCube || s.cubeSize > kWaveletMaxCube)
    return core::Status::usage("wavelet cube size " + std::to_string(s.cubeSize) +
                               " must be a power of two in 8..64");
  if (s.raysPerTexel < 1 || s.raysPerTexel > 64)
    return core::Status::usage("wavelet rays per texel " + std::to_string(s.raysPerTexel) +
                               " is out of range 1..64");
  if (s.bits != 0 && (s.bits < 6 || s.bits > 8))
    return core::Status::usage("wavelet bits " + std::to_string(s.bits) +
                               " must be 6, 7 or 8 (or 0 for float values)");
  if (!(s.dropThreshold >= 0.0f) || !std::isfinite(s.dropThreshold))
    return core::Status::usage("wavelet drop threshold must be finite and >= 0");
  if (s.threads < 0)
    return core::Status::usage("wavelet threads " + std::to_string(s.threads) + " must be >= 0");
  return core::Status::ok();
}

core::WaveletBuildOptions buildOptions(const WaveletBakeSettings& s) {
  core::WaveletBuildOptions o;
  o.quantize = s.bits != 0;
  o.quantization.bits = s.bits == 0 ? 8 : s.bits;
  o.quantization.dither = s.dither;
  o.quantization.seed = static_cast<std::uint32_t>(s.seed);
  o.dropThreshold = s.dropThreshold;
  return o;
}

class Progress {
 public:
  Progress(const WaveletProgress& p, std::size_t total)
      : p_(p), total_(std::max<std::size_t>(1, total)) {}
  void step(std::size_t n) {
    const std::size_t d = done_ += n;
    if (!p_) return;
    std::lock_guard<std::mutex> lock(m_);
    p_("trace", double(d) / double(total_));
  }

 private:
  const WaveletProgress& p_;
  std::size_t total_;
  std::atomic<std::size_t> done_{0};
  std::mutex m_;
};

// Rows [0, rows) computed by rowFn(row, texels, scratch, counts) -> bool (false: skipped row), in
// parallel batches, handed to feed(row, sparse Haar row) in row order.
template <typename RowFn, typename Feed>
void traceRows(std::size_t rows, const CubeTable& cube, const WaveletBakeSettings& s, RowFn&& rowFn,
               Feed&& feed, Progress& progress, std::vector<std::uint32_t>& skippedRows,
               std::vector<float>& texelRows, RowCounts& counts, double& traceSeconds,
               double& compressSeconds) {
  const std::size_t lights = core::cubeWaveletCount(cube.n);
  std::vector<SparseRow> sparse(kBatchRows);
  std::vector<RowCounts> rowCounts(kBatchRows);
  std::vector<std::uint8_t> skipped(kBatchRows);
  if (s.keepTexelRows) texelRows.assign(rows * lights, 0.0f);
  for (std::size_t b0 = 0; b0 < rows; b0 += kBatchRows) {
    const std::size_t b1 = std::min(rows, b0 + kBatchRows);
    const auto t0 = std::chrono::steady_clock::now();
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(b0, b1, 1),
        [&](const tbb::blocked_range<std::size_t>& r) {
          thread_local Scratch sc;
          thread_local std::vector<float> texels;
          for (std::size_t row = r.begin(); row != r.end(); ++row) {
            const std::size_t k = row - b0;
            texels.resize(lights);
            rowCounts[k] = RowCounts();
            const bool traced = rowFn(row, texels.data(), sc, rowCounts[k]);
            skipped[k] = traced ? 0 : 1;
            if (!traced) std::fill(texels.begin(), texels.end(), 0.0f);
            if (s.keepTexelRows)
              std::copy(texels.begin(), texels.end(), texelRows.begin() + row * lights);
            toSparseHaar(texels.data(), cube.n, sc, sparse[k]);
          }
        },
        tbb::simple_partitioner());
    const auto t1 = std::chrono::steady_clock::now();
    traceSeconds += std::chrono::duration<double>(t1 - t0).count();
    for (std::size_t row = b0; row < b1; ++row) {
      const std::size_t k = row - b0;
      feed(row, sparse[k]);
      counts.add(rowCounts[k]);
      if (skipped[k]) skippedRows.push_back(std::uint32_t(row));
    }
    compressSeconds += secondsSince(t1);
    progress.step(b1 - b0);
  }
}

// The same rows into the light-major transport (with each row's albedo).
template <typename RowFn>
core::Status buildRows(std::size_t rows, const CubeTable& cube, const WaveletBakeSettings& s,
                       const std::function<glm::vec3(std::size_t)>& albedo, RowFn&& rowFn,
                       Progress& progress, WaveletObjectTransport& out, RowCounts& counts,
                       double& traceSeconds, double& compressSeconds) {
  core::WaveletTransportBuilder builder(cube.n, buildOptions(s));
  traceRows(
      rows, cube, s, rowFn,
      [&](std::size_t row, const SparseRow& r) {
        builder.addSparseHaarRow(r.light.data(), r.value.data(), r.light.size(), albedo(row));
      },
      progress, out.skippedRows, out.texelRows, counts, traceSeconds, compressSeconds);
  const auto t2 = std::chrono::steady_clock::now();
  core::Expected<core::WaveletTransport> t = builder.build();
  compressSeconds += secondsSince(t2);
  if (!t) return core::Status::invalid("object '" + out.name + "': " + t.status().message());
  out.transport = std::move(*t);
  return core::Status::ok();
}

void finishStats(WaveletBakeStats& st, const RowCounts& c) {
  st.raysCast = c.raysCast;
  st.raysOccluded = c.raysOccluded;
  st.texelsTraced = c.texelsTraced;
  st.texelsSkipped = c.texelsSkipped;
  st.facesSkipped = c.facesSkipped;
}

core::Status checkObjects(const std::vector<MeshObject>& objects, std::vector<WorldMesh>& world) {
  for (const MeshObject& o : objects) {
    for (int c = 0; c < 3; ++c)
      if (!(o.albedo[c] >= 0.0f && o.albedo[c] <= 1.0f))
        return core::Status::invalid("object '" + o.name + "': albedo channel " +
                                     std::to_string(c) + " = " + std::to_string(o.albedo[c]) +
                                     " is outside [0, 1]");
    core::Expected<WorldMesh> w = toWorld(o);
    if (!w) return w.status();
    world.push_back(std::move(*w));
  }
  return core::Status::ok();
}

template <typename F>
auto inArena(int threads, F&& f) -> decltype(f()) {
  if (threads > 0) {
    tbb::task_arena arena(threads);
    decltype(f()) out = core::Status::internal("wavelet bake did not run");
    arena.execute([&] { out = f(); });
    return out;
  }
  return f();
}

// The objects that get rows: the named heroes (usage error for an unknown name), or all.
core::Status heroIndices(const std::vector<MeshObject>& objects, const WaveletBakeSettings& s,
                         std::vector<std::uint32_t>& heroes) {
  if (s.heroObjects.empty()) {
    for (std::size_t i = 0; i < objects.size(); ++i) heroes.push_back(std::uint32_t(i));
  } else {
    for (const std::string& name : s.heroObjects) {
      std::uint32_t found = 0xFFFFFFFFu;
      for (std::size_t i = 0; i < objects.size(); ++i)
        if (objects[i].name == name) found = std::uint32_t(i);
      if (found == 0xFFFFFFFFu) {
        std::string names;
        for (const MeshObject& o : objects) names += (names.empty() ? "" : ", ") + o.name;
        return core::Status::usage("--object '" + name +
                                   "' is not in the scene (objects: " + names + ")");
      }
      if (std::find(heroes.begin(), heroes.end(), found) == heroes.end()) heroes.push_back(found);
    }
  }
  return core::Status::ok();
}

core::Expected<std::vector<WaveletObjectTransport>> runVertexBake(
    const std::vector<MeshObject>& objects, const WaveletBakeSettings& s, WaveletBakeStats* stats,
    const WaveletProgress& progress) {
  const auto tStart = std::chrono::steady_clock::now();
  WaveletBakeStats st;
  std::vector<std::uint32_t> heroes;
  if (core::Status h = heroIndices(objects, s, heroes); !h) return h;
  std::vector<WorldMesh> world;
  if (core::Status c = checkObjects(objects, world); !c) return c;
  core::Expected<RayScene> scene = RayScene::build(world);
  if (!scene) return scene.status();
  const CubeTable cube(s.cubeSize);
  st.secondsSetup = secondsSince(tStart);

  std::size_t totalRows = 0;
  for (std::uint32_t h : heroes) totalRows += world[h].positions.size();
  Progress prog(progress, totalRows);
  RowCounts counts;
  std::vector<WaveletObjectTransport> result;
  for (std::uint32_t h : heroes) {
    const WorldMesh& mesh = world[h];
    const std::vector<glm::vec3> offN = rayOffsetNormals(mesh);
    WaveletObjectTransport out;
    out.name = objects[h].name;
    out.objectIndex = h;
    RowShading shading;
    auto rowFn = [&](std::size_t v, float* texels, Scratch& sc, RowCounts& c) {
      const glm::vec3 nf = mesh.normals[v];
      if (nf == glm::vec3(0.0f)) return false;
      const glm::vec3 origin = offsetRayOrigin(mesh.positions[v], offN[v]);
      traceRow(*scene, cube, s, shading, origin, glm::normalize(glm::dvec3(nf)), h, v, texels, sc,
               c);
      return true;
    };
    // Row albedo: the vertex's ρ; 1 for a textured hero, whose ρ the runtime applies per
    // fragment (the same rule as SH transfer, prt_bake.h).
    const MeshObject& hero = objects[h];
    auto rowAlbedo = [&hero](std::size_t v) {
      return hero.albedoPerFragment() ? glm::vec3(1.0f) : hero.albedoAt(v);
    };
    if (core::Status b = buildRows(mesh.positions.size(), cube, s, rowAlbedo, rowFn, prog, out,
                                   counts, st.secondsTrace, st.secondsCompress);
        !b)
      return b;
    st.rows += mesh.positions.size();
    st.skippedRows += out.skippedRows.size();
    st.nonZeros += out.transport.nonZeros();
    st.matrixBytes += out.transport.matrixBytes();
    result.push_back(std::move(out));
  }
  finishStats(st, counts);
  st.secondsTotal = secondsSince(tStart);
  if (stats) *stats = st;
  return result;
}

core::Expected<std::vector<TripleVisibility>> runVisibilityBake(
    const std::vector<MeshObject>& objects, const WaveletBakeSettings& s, WaveletBakeStats* stats,
    const WaveletProgress& progress) {
  const auto tStart = std::chrono::steady_clock::now();
  WaveletBakeStats st;
  std::vector<std::uint32_t> heroes;
  if (core::Status h = heroIndices(objects, s, heroes); !h) return h;
  std::vector<WorldMesh> world;
  if (core::Status c = checkObjects(objects, world); !c) return c;
  core::Expected<RayScene> scene = RayScene::build(world);
  if (!scene) return scene.status();
  const CubeTable cube(s.cubeSize);
  st.secondsSetup = secondsSince(tStart);
  std::size_t totalRows = 0;
  for (std::uint32_t h : heroes) totalRows += world[h].positions.size();
  Progress prog(progress, totalRows);
  RowCounts counts;
  core::HaarRowsOptions o;
  o.quantize = s.bits != 0;
  o.quantization.bits = s.bits == 0 ? 8 : s.bits;
  o.quantization.dither = s.dither;
  o.quantization.seed = static_cast<std::uint32_t>(s.seed);
  o.dropThreshold = s.dropThreshold;
  o.maxTerms = s.maxTermsPerRow;
  std::vector<TripleVisibility> result;
  for (std::uint32_t h : heroes) {
    const WorldMesh& mesh = world[h];
    const std::vector<glm::vec3> offN = rayOffsetNormals(mesh);
    TripleVisibility out;
    out.name = objects[h].name;
    out.objectIndex = h;
    RowShading shading;
    shading.visibility = true;
    auto rowFn = [&](std::size_t v, float* texels, Scratch& sc, RowCounts& c) {
      const glm::vec3 nf = mesh.normals[v];
      if (nf == glm::vec3(0.0f)) return false;
      const glm::vec3 origin = offsetRayOrigin(mesh.positions[v], offN[v]);
      traceRow(*scene, cube, s, shading, origin, glm::normalize(glm::dvec3(nf)), h, v, texels, sc,
               c);
      return true;
    };
    core::HaarRowsBuilder builder(cube.n, o);
    traceRows(
        mesh.positions.size(), cube, s, rowFn,
        [&](std::size_t, const SparseRow& r) {
          builder.addSparseHaarRow(r.light.data(), r.value.data(), r.light.size());
        },
        prog, out.skippedRows, out.texelRows, counts, st.secondsTrace, st.secondsCompress);
    core::Expected<core::HaarRows> rows = builder.build();
    if (!rows)
      return core::Status::invalid("object '" + out.name + "': " + rows.status().message());
    out.visibility = std::move(*rows);
    st.rows += mesh.positions.size();
    st.skippedRows += out.skippedRows.size();
    st.nonZeros += out.visibility.nonZeros();
    st.matrixBytes += out.visibility.bytes();
    result.push_back(std::move(out));
  }
  finishStats(st, counts);
  st.secondsTotal = secondsSince(tStart);
  if (stats) *stats = st;
  return result;
}

core::Expected<WaveletObjectTransport> runImageBake(
    const std::vector<MeshObject>& objects, const WaveletCamera& cam, const WaveletMaterial& mat,
    const WaveletBakeSettings& s, WaveletBakeStats* stats, const WaveletProgress& progress) {
  const auto tStart = std::chrono::steady_clock::now();
  WaveletBakeStats st;
  std::vector<WorldMesh> world;
  if (core::Status c = checkObjects(objects, world); !c) return c;
  core::Expected<RayScene> scene = RayScene::build(world);
  if (!scene) return scene.status();
  const CubeTable cube(s.cubeSize);
  st.secondsSetup = secondsSince(tStart);

  const std::size_t pixels = std::size_t(cam.width) * std::size_t(cam.height);
  Progress prog(progress, pixels);
  RowCounts counts;
  WaveletObjectTransport out;
  out.name = "view";
  out.objectIndex = kPixelObjectKey;
  auto rowFn = [&](std::size_t p, float* texels, Scratch& sc, RowCounts& c) {
    const int x = int(p % std::size_t(cam.width)), y = int(p / std::size_t(cam.width));
    ViewSurface v;
    if (!viewSurface(*scene, world, cam, x, y, &v)) return false;
    RowShading shading;
    shading.specular = true;
    shading.material = mat;
    shading.toEye = v.toEye;
    traceRow(*scene, cube, s, shading, v.origin, v.normal, kPixelObjectKey, p, texels, sc, c);
    return true;
  };
  if (core::Status b = buildRows(
          pixels, cube, s, [](std::size_t) { return glm::vec3(1.0f); }, rowFn, prog, out, counts,
          st.secondsTrace, st.secondsCompress);
      !b)
    return b;
  st.rows = pixels;
  st.skippedRows = out.skippedRows.size();
  st.nonZeros = out.transport.nonZeros();
  st.matrixBytes = out.transport.matrixBytes();
  finishStats(st, counts);
  st.secondsTotal = secondsSince(tStart);
  if (stats) *stats = st;
  return out;
}

}  // namespace

double blinnPhongBrdf(const WaveletMaterial& material, const glm::dvec3& n, const glm::dvec3& w,
                      const glm::dvec3& toEye) {
  const glm::dvec3 h = glm::normalize(w + toEye);
  const double nh = std::max(0.0, glm::dot(n, h));
  const double e = material.exponent;
  return material.kd / kPi + material.ks * (e + 8.0) / (8.0 * kPi) * std::pow(nh, e);
}

bool viewSurface(const RayScene& scene, const std::vector<WorldMesh>& world,
                 const WaveletCamera& cam, int x, int y, ViewSurface* out) {
  const glm::dvec3 dir = cameraRayDirection(cam, x, y);
  const RayHit hit = scene.intersect(glm::vec3(cam.eye), glm::vec3(dir));
  if (!hit.hit()) return false;
  const WorldMesh& m = world[hit.object];
  const std::uint32_t* tri = m.indices.data() + 3 * std::size_t(hit.primitive);
  const double w1 = hit.u, w2 = hit.v, w0 = 1.0 - w1 - w2;
  const glm::dvec3 p0(m.positions[tri[0]]), p1(m.positions[tri[1]]), p2(m.positions[tri[2]]);
  const glm::dvec3 pos = w0 * p0 + w1 * p1 + w2 * p2;
  glm::dvec3 ng = glm::cross(p1 - p0, p2 - p0);
  if (!(glm::length(ng) > 0.0)) return false;
  ng = glm::normalize(ng);
  if (glm::dot(ng, dir) > 0.0) ng = -ng;  // the side the eye sees
  glm::dvec3 n = w0 * glm::dvec3(m.normals[tri[0]]) + w1 * glm::dvec3(m.normals[tri[1]]) +
                 w2 * glm::dvec3(m.normals[tri[2]]);
  const double len = glm::length(n);
  n = len > 0.0 && std::isfinite(len) ? n / len : ng;
  if (glm::dot(n, ng) < 0.0) n = -n;  // back of a one-sided shading normal: shade as seen
  out->position = pos;
  out->geometricNormal = ng;
  out->normal = n;
  out->toEye = -dir;
  out->origin = offsetRayOrigin(glm::vec3(pos), glm::vec3(ng));
  return true;
}

core::Expected<std::vector<WaveletObjectTransport>> bakeWaveletTransport(
    const std::vector<MeshObject>& objects, const WaveletBakeSettings& settings,
    WaveletBakeStats* stats, const WaveletProgress& progress) {
  if (core::Status st = checkSettings(settings); !st) return st;
  try {
    return inArena(settings.threads,
                   [&] { return runVertexBake(objects, settings, stats, progress); });
  } catch (const std::bad_alloc&) {
    return core::Status::internal("wavelet bake ran out of memory");
  } catch (const std::exception& e) {
    return core::Status::internal(std::string("wavelet bake failed: ") + e.what());
  }
}

core::Expected<std::vector<TripleVisibility>> bakeTripleVisibility(
    const std::vector<MeshObject>& objects, const WaveletBakeSettings& settings,
    WaveletBakeStats* stats, const WaveletProgress& progress) {
  if (core::Status st = checkSettings(settings); !st) return st;
  try {
    return inArena(settings.threads,
                   [&] { return runVisibilityBake(objects, settings, stats, progress); });
  } catch (const std::bad_alloc&) {
    return core::Status::internal("triple product visibility bake ran out of memory");
  } catch (const std::exception& e) {
    return core::Status::internal(std::string("triple product visibility bake failed: ") +
                                  e.what());
  }
}

core::Expected<WaveletObjectTransport> bakeWaveletImage(const std::vector<MeshObject>& objects,
                                                        const WaveletCamera& camera,
                                                        const WaveletMaterial& material,
                                                        const WaveletBakeSettings& settings,
                                                        WaveletBakeStats* stats,
                                                        const WaveletProgress& progress) {
  if (core::Status st = checkSettings(settings); !st) return st;
  if (camera.width < 1 || camera.height < 1 || camera.width > 4096 || camera.height > 4096)
    return core::Status::usage("wavelet view size must be 1..4096 pixels per side");
  if (!(material.kd >= 0 && material.kd <= 1 && material.ks >= 0 && material.ks <= 1 &&
        material.exponent >= 0 && std::isfinite(material.exponent)))
    return core::Status::usage("Blinn-Phong kd and ks must lie in [0, 1] and the exponent be >= 0");
  try {
    return inArena(settings.threads, [&] {
      return runImageBake(objects, camera, material, settings, stats, progress);
    });
  } catch (const std::bad_alloc&) {
    return core::Status::internal("wavelet image bake ran out of memory");
  } catch (const std::exception& e) {
    return core::Status::internal(std::string("wavelet image bake failed: ") + e.what());
  }
}

}  // namespace penumbra::bake
