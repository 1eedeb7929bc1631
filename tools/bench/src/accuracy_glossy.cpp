// penumbra-bench accuracy, glossy PRT (Sloan, Kautz & Snyder 2002 §6; clustered PCA, Sloan, Hall,
// Hart & Snyder 2003): what SH order, clusters K and vectors N cost in bake and frame time and
// storage, and what they buy in glossy exit radiance (accuracy.h, GlossySweep).
#include "accuracy.h"

#include <penumbra/bake/glossy_bake.h>
#include <penumbra/core/sh.h>
#include <penumbra/core/sh_projection.h>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <cstdio>
#include <map>

namespace penumbra::bench {

namespace {

// One stored transfer (whole matrices or CPCA) as the runtime reads it; owns the CPCA arrays.
struct GlossyStored {
  runtime::GlossyTransferView view;
  bake::CpcaResult cpca;
};

runtime::GlossyTransferView wholeView(const bake::GlossyResult& g, std::uint32_t vertices,
                                      const runtime::GlossyMaterial& material) {
  runtime::GlossyTransferView v;
  v.order = g.order;
  v.channels = g.channels;
  v.vertices = vertices;
  v.storage = runtime::GlossyStorage::kMatrices;
  v.mode = runtime::GlossyTransferMode(std::uint32_t(g.mode));
  v.material = material;
  v.matrices = g.objects[0].matrices.data();
  return v;
}

// The view must be made after `s.cpca` has its final address (it points into it).
void pointCpcaView(GlossyStored& s, const runtime::GlossyTransferView& whole) {
  runtime::GlossyTransferView& v = s.view;
  v = whole;
  v.matrices = nullptr;
  v.storage = runtime::GlossyStorage::kCpca;
  v.clusters = std::uint32_t(s.cpca.clusters);
  v.vectors = std::uint32_t(s.cpca.vectors);
  v.clusterOf = s.cpca.clusterOf.data();
  v.basis = s.cpca.basis.data();
  v.compressionError = float(s.cpca.relativeError);
  if (s.cpca.weightStorage == bake::CpcaWeights::kInt16) {
    v.weightType = runtime::GlossyWeightType::kInt16;
    v.weightsInt16 = s.cpca.qweights.data();
    v.weightScale = s.cpca.weightScale.data();
  } else {
    v.weightType = runtime::GlossyWeightType::kFloat32;
    v.weightsFloat32 = s.cpca.weights.data();
  }
}

// The per-frame runtime work: for CPCA the projection of the lighting onto every cluster's basis,
// then t_v for every vertex (from the projection, or the whole product M_v·L).
void transferredRadiance(const runtime::GlossyTransferView& v, const glm::vec3* lighting,
                         std::vector<glm::vec3>& projected, std::vector<glm::vec3>& t) {
  const std::size_t n2 = v.coefficients();
  t.resize(std::size_t(v.vertices) * n2);
  const glm::vec3* p = nullptr;
  if (v.storage == runtime::GlossyStorage::kCpca) {
    projected.resize(std::size_t(v.clusters) * (v.vectors + 1) * n2);
    runtime::projectGlossyLighting(v, lighting, projected.data());
    p = projected.data();
  }
  for (std::uint32_t i = 0; i < v.vertices; ++i)
    runtime::glossyTransferredRadiance(v, i, lighting, p, t.data() + std::size_t(i) * n2);
}

// Exit radiance (RGB per vertex) towards the viewer along `toViewer` at the vertices facing it,
// 0 elsewhere: what the image shows of the glossy term.
std::vector<double> exitRadiance(const runtime::GlossyTransferView& v, const glm::vec3* lighting,
                                 const bake::MeshObject& mesh, const glm::dvec3& toViewer,
                                 std::size_t* facing) {
  std::vector<glm::vec3> projected, t;
  transferredRadiance(v, lighting, projected, t);
  const std::vector<double> lobe = runtime::glossyLobe(v);
  const std::size_t n2 = v.coefficients();
  std::vector<double> out(std::size_t(v.vertices) * 3, 0.0);
  std::size_t seen = 0;
  for (std::uint32_t i = 0; i < v.vertices; ++i) {
    const glm::dvec3 n = glm::normalize(glm::dvec3(mesh.normals[i]));
    const double nv = glm::dot(n, toViewer);
    if (!(nv > 0)) continue;
    ++seen;
    const glm::dvec3 r = 2.0 * nv * n - toViewer;  // reflect(−v, n), unit
    const glm::dvec3 b = runtime::glossyExitRadiance(v.order, lobe, t.data() + std::size_t(i) * n2,
                                                     r, v.material.specular);
    out[std::size_t(i) * 3 + 0] = b.x;
    out[std::size_t(i) * 3 + 1] = b.y;
    out[std::size_t(i) * 3 + 2] = b.z;
  }
  if (facing) *facing = seen;
  return out;
}

std::string withStorage(const std::string& setting, std::size_t bytes) {
  char b[96];
  std::snprintf(b, sizeof b, "%s (%.3g MB)", setting.c_str(), double(bytes) / 1e6);
  return b;
}

}  // namespace

core::Expected<std::vector<AccuracyRow>> sweepGlossy(const BenchMap& map,
                                                     const BenchMeshEntry& mesh,
                                                     const VertexImage& image,
                                                     const GlossySweep& sweep, int runs,
                                                     int threads) {
  std::vector<bake::MeshObject> objects{mesh.mesh};
  objects.insert(objects.end(), mesh.occluders.begin(), mesh.occluders.end());
  const auto vertices = std::uint32_t(mesh.mesh.positions.size());
  const glm::dvec3 toViewer =
      glm::normalize(glm::transpose(VertexImage::viewRotation()) * glm::dvec3(0, 0, 1));
  // Lighting at the highest order needed; a lower order's coefficients are its first n² (the
  // projection is per coefficient), so every order sees the same map.
  int top = std::max(sweep.referenceOrder, sweep.order);
  for (int o : sweep.orders) top = std::max(top, o);
  std::vector<glm::vec3> lighting;
  for (const glm::dvec3& c : core::projectEnvironment(map.map, top, nullptr, threads))
    lighting.push_back(glm::vec3(c));

  // One bake per order, all with the same rays and seed (the directions do not depend on order).
  struct Baked {
    bake::GlossyResult result;
    double seconds = 0;
  };
  std::map<int, Baked> bakes;  // node-based: the pointers handed out stay valid
  auto baked = [&](int order) -> core::Expected<const Baked*> {
    if (auto it = bakes.find(order); it != bakes.end()) return &it->second;
    bake::GlossySettings gs;
    gs.order = order;
    gs.mode = bake::PrtMode::kShadowed;
    gs.rays = sweep.rays;
    gs.threads = threads;
    gs.bakeObjects.assign(objects.size(), 0);
    gs.bakeObjects[0] = 1;
    core::Expected<bake::GlossyResult> r = core::Status::internal("not baked");
    Baked b;
    b.seconds = medianSeconds(1, [&] { r = bake::bakeGlossy(objects, gs); });
    if (!r) return r.status();
    b.result = std::move(*r);
    return &(bakes[order] = std::move(b));
  };

  auto row = [&](const std::string& knob, const std::string& value, const std::vector<double>& got,
                 const std::vector<double>& ref, std::size_t facing, double bakeSeconds,
                 double frameSeconds, const std::string& reference) {
    AccuracyRow r;
    r.knob = knob;
    r.value = value;
    r.errorVertex = relativeL2(got, ref);
    r.errorImage = relativeL2(image.shade(got), image.shade(ref));
    r.bakeSeconds = bakeSeconds;
    r.frameMs = frameSeconds * 1e3;
    r.vertices = facing;
    r.map = map.name;
    r.mesh = mesh.name;
    r.reference = reference;
    return r;
  };
  std::vector<AccuracyRow> rows;
  char rays[32];
  std::snprintf(rays, sizeof rays, "%d", sweep.rays);

  // Order: whole matrices against the reference order's.
  auto refBake = baked(sweep.referenceOrder);
  if (!refBake) return refBake.status();
  std::size_t facing = 0;
  const std::vector<double> orderRef =
      exitRadiance(wholeView((*refBake)->result, vertices, sweep.material), lighting.data(),
                   mesh.mesh, toViewer, &facing);
  const std::string orderReference = "whole order-" + std::to_string(sweep.referenceOrder) +
                                     " shadowed matrices of the same rays (" + rays +
                                     " per vertex) and seed; exit radiance along the image view";
  for (int order : sweep.orders) {
    auto b = baked(order);
    if (!b) return b.status();
    const runtime::GlossyTransferView v = wholeView((*b)->result, vertices, sweep.material);
    std::vector<glm::vec3> projected, t;
    const double frame =
        medianSeconds(runs, [&] { transferredRadiance(v, lighting.data(), projected, t); });
    rows.push_back(row("glossy_order", withStorage("n=" + std::to_string(order), v.storedBytes()),
                       exitRadiance(v, lighting.data(), mesh.mesh, toViewer, nullptr), orderRef,
                       facing, (*b)->seconds, frame, orderReference));
  }

  // Clusters and vectors at one order against its whole matrices.
  auto ob = baked(sweep.order);
  if (!ob) return ob.status();
  const bake::GlossyResult& g = (*ob)->result;
  const runtime::GlossyTransferView whole = wholeView(g, vertices, sweep.material);
  const std::vector<double> wholeRef =
      exitRadiance(whole, lighting.data(), mesh.mesh, toViewer, &facing);
  auto cpcaRow = [&](const std::string& knob, const std::string& setting, int k, int n,
                     const std::string& fixed) -> core::Status {
    const std::string reference =
        "whole order-" + std::to_string(sweep.order) + " matrices of the same bake (" + rays +
        " rays); CPCA " + fixed + " with " +
        (sweep.weights == bake::CpcaWeights::kInt16 ? "int16" : "float32") +
        " weights; exit radiance along the image view";
    bake::CpcaSettings cs;
    cs.clusters = k;
    cs.vectors = n;
    cs.weights = sweep.weights;
    cs.threads = threads;
    core::Expected<bake::CpcaResult> c = core::Status::internal("not compressed");
    const double seconds = medianSeconds(runs, [&] {
      c = bake::compressCpca(g.objects[0].matrices.data(), vertices, whole.dimension(), cs);
    });
    if (!c) return c.status();
    GlossyStored s;
    s.cpca = std::move(*c);
    pointCpcaView(s, whole);
    std::vector<glm::vec3> projected, t;
    const double frame =
        medianSeconds(runs, [&] { transferredRadiance(s.view, lighting.data(), projected, t); });
    rows.push_back(row(knob, withStorage(setting, s.view.storedBytes()),
                       exitRadiance(s.view, lighting.data(), mesh.mesh, toViewer, nullptr),
                       wholeRef, facing, (*ob)->seconds + seconds, frame, reference));
    return core::Status::ok();
  };
  for (int k : sweep.clusters) {
    const core::Status st =
        cpcaRow("glossy_clusters", "K=" + std::to_string(k), k, sweep.clustersVectors,
                "N=" + std::to_string(sweep.clustersVectors));
    if (!st.isOk()) return st;
  }
  for (int n : sweep.vectors) {
    const core::Status st =
        cpcaRow("glossy_vectors", "N=" + std::to_string(n), sweep.vectorsClusters, n,
                "K=" + std::to_string(sweep.vectorsClusters));
    if (!st.isOk()) return st;
  }
  return rows;
}

}  // namespace penumbra::bench
