// penumbra-bench accuracy, triple product (Ng, Ramamoorthi & Hanrahan 2004): what lighting,
// visibility and BRDF terms cost and buy in glossy exit radiance, and the SH glossy path against
// the triple product at equal per-vertex storage on a sharp map (accuracy.h, TripleSweep).
#include "accuracy.h"

#include <penumbra/bake/glossy_bake.h>
#include <penumbra/bake/triple_material.h>
#include <penumbra/bake/wavelet_bake.h>
#include <penumbra/core/brdf_table.h>
#include <penumbra/core/environment.h>
#include <penumbra/core/haar_rows.h>
#include <penumbra/core/sh_projection.h>
#include <penumbra/core/wavelet_cube.h>
#include <penumbra/runtime/glossy_transfer.h>
#include <penumbra/runtime/triple_relight.h>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace penumbra::bench {

namespace {

constexpr const char* kHeroName = "__accuracy_triple_hero";

std::string kb(double bytes) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f KB/vertex", bytes / 1e3);
  return b;
}

std::string termsText(std::size_t k) { return k == 0 ? std::string("all") : std::to_string(k); }

// Zero every vertex that does not face the viewer: the image shows only those, and the SH glossy
// path defines its exit radiance only there (accuracy_glossy.cpp), so all curves share the mask.
void maskFacing(std::vector<double>& rgb, const std::vector<char>& facing) {
  for (std::size_t v = 0; v < facing.size(); ++v)
    if (!facing[v]) rgb[3 * v] = rgb[3 * v + 1] = rgb[3 * v + 2] = 0.0;
}

std::vector<double> toDouble(const std::vector<float>& f) { return {f.begin(), f.end()}; }

// The SH glossy path's kernel (runtime/glossy_transfer.h, core/sh_lobe.h): the hemisphere of the
// normal times the Phong lobe (r+1)/(2π)·max(R·ω, 0)^r about R = reflect(−v, n).
double phongKernel(const glm::dvec3& n, const glm::dvec3& v, const glm::dvec3& w, double r) {
  if (!(glm::dot(n, w) > 0)) return 0.0;
  const glm::dvec3 refl = 2.0 * glm::dot(n, v) * n - v;
  const double z = glm::dot(refl, w);
  return z > 0 ? (r + 1) / (2 * M_PI) * std::pow(z, r) : 0.0;
}

struct CubeTexels {
  std::vector<glm::dvec3> dir;
  std::vector<double> solidAngle;
};
CubeTexels cubeTexels(int n) {
  CubeTexels c;
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        c.dir.push_back(core::cubeTexelDirection(static_cast<core::CubeFace>(f), n, i, j));
        c.solidAngle.push_back(core::cubeTexelSolidAngle(n, i, j));
      }
  return c;
}

// The SH glossy path's Phong lobe tabulated as a triple-product BRDF table (ρ̃ = kernel·ΔΩ per
// entry, brdf_table.h's layout), so both paths integrate the same BRDF against the same lighting.
core::Expected<core::BrdfTable> phongTable(const core::BrdfTableLayout& layout, double exponent,
                                           const CubeTexels& texels) {
  core::BrdfTable t;
  t.layout = layout;
  t.lobe.model = core::BrdfModel::kBlinnPhong;  // any view-dependent model: only the slots count
  t.lobe.tint = glm::vec3(1.0f);
  core::HaarRowsOptions o;
  o.quantize = false;  // one table per material: its storage is not per vertex
  core::HaarRowsBuilder b(layout.faceSize, o);
  std::vector<double> row(texels.dir.size());
  const std::size_t views = t.viewSlots();
  for (std::size_t ns = 0; ns < core::brdfNormalSlots(layout); ++ns) {
    const glm::dvec3 n = core::cubeSlotDirection(std::uint32_t(ns), layout.normalFaceSize);
    for (std::size_t vs = 0; vs < views; ++vs) {
      const glm::dvec3 v = core::cubeSlotDirection(std::uint32_t(vs), layout.viewFaceSize);
      for (std::size_t k = 0; k < row.size(); ++k)
        row[k] = phongKernel(n, v, texels.dir[k], exponent) * texels.solidAngle[k];
      b.addTexelRow(row.data());
    }
  }
  auto rows = b.build();
  if (!rows) return rows.status();
  t.rows = std::move(*rows);
  return t;
}

}  // namespace

core::Expected<std::vector<KnobTable>> sweepTriple(const BenchMap& map, const BenchMeshEntry& entry,
                                                   const TripleSweep& sweep, int runs,
                                                   int threads) {
  const int n = sweep.n;
  const std::size_t all = core::cubeWaveletCount(n);
  bake::MeshObject hero = entry.mesh.positions.size() > sweep.maxVertices
                              ? decimateMesh(entry.mesh, sweep.maxVertices)
                              : entry.mesh;
  hero.name = kHeroName;
  std::vector<bake::MeshObject> objects{hero};
  objects.insert(objects.end(), entry.occluders.begin(), entry.occluders.end());
  const std::size_t vertices = hero.positions.size();
  const VertexImage image(hero, sweep.imageSize, sweep.imageSize);

  // A fixed eye far along the image's view direction: the triple product takes ω_o per vertex
  // from an eye point, the SH path one direction; at 10⁴ radii they agree to ~10⁻⁴ rad.
  const glm::dvec3 toViewer =
      glm::normalize(glm::transpose(VertexImage::viewRotation()) * glm::dvec3(0, 0, 1));
  glm::dvec3 lo(1e30), hi(-1e30);
  for (const auto& p : hero.positions) {
    lo = glm::min(lo, glm::dvec3(p));
    hi = glm::max(hi, glm::dvec3(p));
  }
  const double radius = std::max(glm::length(hi - lo) * 0.5, 1e-6);
  const glm::vec3 eye = glm::vec3(0.5 * (lo + hi) + toViewer * (1e4 * radius));
  std::vector<char> facing(vertices);
  std::size_t seen = 0;
  for (std::size_t v = 0; v < vertices; ++v) {
    facing[v] = glm::dot(glm::normalize(glm::dvec3(hero.normals[v])), toViewer) > 0;
    seen += facing[v];
  }

  // The map binned onto the triple's cube: the one lighting both paths see.
  const core::EnvironmentMap cube = binToCube(map.map, n);

  auto bakeVisibility = [&](std::size_t maxTerms, int bits, bool keepTexels,
                            double* seconds) -> core::Expected<bake::TripleVisibility> {
    bake::WaveletBakeSettings s;
    s.cubeSize = n;
    s.raysPerTexel = sweep.raysPerTexel;
    s.bits = bits;
    s.keepTexelRows = keepTexels;
    s.maxTermsPerRow = maxTerms;
    s.heroObjects = {kHeroName};
    s.threads = threads;
    core::Expected<std::vector<bake::TripleVisibility>> r = core::Status::internal("not baked");
    *seconds = medianSeconds(1, [&] { r = bake::bakeTripleVisibility(objects, s); });
    if (!r) return r.status();
    if (r->empty()) return core::Status::internal("triple bake: no hero rows");
    return std::move((*r)[0]);
  };
  auto buildTables = [&](std::size_t maxTerms,
                         double* seconds) -> core::Expected<std::vector<core::BrdfTable>> {
    core::HaarRowsOptions o;
    o.quantize = false;
    o.maxTerms = maxTerms;
    std::vector<core::BrdfTable> tables;
    core::BrdfTableLayout layout = sweep.layout;
    layout.faceSize = n;
    core::Status st = core::Status::ok();
    *seconds = medianSeconds(1, [&] {
      for (const core::BrdfLobe& lobe : bake::tripleLobesFor(hero, sweep.material)) {
        auto t = core::buildBrdfTable(lobe, layout, o);
        if (!t) {
          st = t.status();
          return;
        }
        tables.push_back(std::move(*t));
      }
    });
    if (!st.isOk()) return st;
    return tables;
  };
  // Exit radiance and the median frame time of TripleRelighter::relight with K lighting terms.
  auto relight = [&](const core::HaarRows& vis, const std::vector<core::BrdfTable>& tables,
                     std::size_t k, double* frameMs) -> core::Expected<std::vector<double>> {
    runtime::TripleRelighter r(core::viewOf(vis), runtime::tripleMaterialOf(tables), hero.positions,
                               hero.normals);
    if (auto st = r.setLighting(cube); !st.isOk()) return st;
    runtime::TripleRelightOptions o;
    o.terms = k == 0 ? all : k;
    std::vector<float> out(3 * vertices);
    const double s = medianSeconds(runs, [&] { r.relight(o, eye, out.data()); });
    if (frameMs) *frameMs = s * 1e3;
    std::vector<double> d = toDouble(out);
    maskFacing(d, facing);
    return d;
  };

  auto row = [&](const std::string& knob, const std::string& value, const std::vector<double>& got,
                 const std::vector<double>& ref, double bakeSeconds, double frameMs,
                 const std::string& reference) {
    AccuracyRow r;
    r.knob = knob;
    r.value = value;
    r.errorVertex = relativeL2(got, ref);
    r.errorImage = relativeL2(image.shade(got), image.shade(ref));
    r.bakeSeconds = bakeSeconds;
    r.frameMs = frameMs;
    r.vertices = seen;
    r.map = map.name;
    r.mesh = entry.name;
    r.reference = reference;
    return r;
  };

  // The reference: every lighting, visibility and BRDF term in float (no quantization), which is
  // the brute-force texel sum Σ_t L_t·V_t·ρ̃_t exactly (triple_relight_test.cpp).
  double refBake = 0, refTables = 0;
  auto refVis = bakeVisibility(0, 0, sweep.compareSh, &refBake);
  if (!refVis) return refVis.status();
  // Timed again without texel rows, warm: the first bake also pays for keeping 6N² floats per
  // vertex and the pool's start, which the other bakes do not.
  if (auto timed = bakeVisibility(0, 0, false, &refBake); !timed) return timed.status();
  auto refTab = buildTables(0, &refTables);
  if (!refTab) return refTab.status();
  double refFrame = 0;
  auto ref = relight(refVis->visibility, *refTab, 0, &refFrame);
  if (!ref) return ref.status();
  char cubeText[160];
  std::snprintf(cubeText, sizeof cubeText,
                "cube %d, %d ray(s) per texel, %s lobes, normal/view slot faces %d/%d", n,
                sweep.raysPerTexel, core::brdfModelName(sweep.material.model),
                sweep.layout.normalFaceSize, sweep.layout.viewFaceSize);
  const std::string reference = std::string(
                                    "all-terms float triple product (= brute-force texel "
                                    "sum of L·V·rho~), ") +
                                cubeText + "; facing vertices, far eye along the image view";

  KnobTable curves{"triple", {}};
  for (std::size_t k : sweep.lightingTerms) {
    double frame = 0;
    auto got = relight(refVis->visibility, *refTab, k, &frame);
    if (!got) return got.status();
    curves.rows.push_back(row("triple_lighting_terms", termsText(k), *got, *ref,
                              refBake + refTables, frame, reference));
  }
  for (std::size_t k : sweep.visibilityTerms) {
    double seconds = 0, frame = 0;
    auto vis = bakeVisibility(k, 0, false, &seconds);
    if (!vis) return vis.status();
    auto got = relight(vis->visibility, *refTab, 0, &frame);
    if (!got) return got.status();
    curves.rows.push_back(row(
        "triple_visibility_terms",
        termsText(k) + " (" + kb(double(vis->visibility.bytes()) / double(vertices)) + " float)",
        *got, *ref, seconds, frame, reference));
  }
  for (std::size_t k : sweep.brdfTerms) {
    double seconds = 0, frame = 0;
    auto tables = buildTables(k, &seconds);
    if (!tables) return tables.status();
    auto got = relight(refVis->visibility, *tables, 0, &frame);
    if (!got) return got.status();
    curves.rows.push_back(row("triple_brdf_terms", termsText(k) + " per entry", *got, *ref, seconds,
                              frame, reference));
  }
  std::vector<KnobTable> out{std::move(curves)};
  if (!sweep.compareSh) return out;

  // SH glossy against the triple at equal per-vertex storage. Both shade the SH path's Phong lobe
  // (the triple through a table of it) under the binned cube, against one brute-force sum with
  // the exact normal and view: Σ_t L_t·V_t·G(n, v, ω_t)·ΔΩ_t, V the reference bake's texel rows.
  const CubeTexels texels = cubeTexels(n);
  const double r = sweep.shMaterial.parameter;
  std::vector<double> brute(3 * vertices, 0.0);
  for (std::size_t v = 0; v < vertices; ++v) {
    if (!facing[v]) continue;
    const glm::dvec3 nv = glm::normalize(glm::dvec3(hero.normals[v]));
    const float* vis = refVis->texelRows.data() + v * all;
    for (std::size_t t = 0; t < all; ++t) {
      if (vis[t] == 0) continue;
      const double w = vis[t] * phongKernel(nv, toViewer, texels.dir[t], r) * texels.solidAngle[t];
      if (w == 0) continue;
      const int f = int(t / (std::size_t(n) * n)), rem = int(t % (std::size_t(n) * n));
      const glm::vec3 L = cube.faces[f].at(rem % n, rem / n);
      brute[3 * v] += w * L.x;
      brute[3 * v + 1] += w * L.y;
      brute[3 * v + 2] += w * L.z;
    }
  }
  const std::string cmpReference =
      std::string("brute-force texel sum of L·V·G (the SH path's Phong-") + std::to_string(int(r)) +
      " lobe, exact normal and view) over the reference bake's " + "visibility, cube " +
      std::to_string(n) + "; facing vertices";
  core::BrdfTableLayout layout = sweep.layout;
  layout.faceSize = n;
  double phongSeconds = 0;
  core::Expected<core::BrdfTable> phong = core::Status::internal("not built");
  phongSeconds = medianSeconds(1, [&] { phong = phongTable(layout, r, texels); });
  if (!phong) return phong.status();
  std::vector<core::BrdfTable> phongTables;
  phongTables.push_back(std::move(*phong));

  int top = 2;
  for (int o : sweep.shOrders) top = std::max(top, o);
  std::vector<glm::vec3> lighting;
  for (const glm::dvec3& c : core::projectEnvironment(cube, top, nullptr, threads))
    lighting.push_back(glm::vec3(c));

  KnobTable cmp{"triple_vs_glossy_sh", {}};
  for (int order : sweep.shOrders) {
    bake::GlossySettings gs;
    gs.order = order;
    gs.mode = bake::PrtMode::kShadowed;
    gs.rays = sweep.shRays;
    gs.threads = threads;
    gs.bakeObjects.assign(objects.size(), 0);
    gs.bakeObjects[0] = 1;
    core::Expected<bake::GlossyResult> g = core::Status::internal("not baked");
    const double shBake = medianSeconds(1, [&] { g = bake::bakeGlossy(objects, gs); });
    if (!g) return g.status();
    runtime::GlossyTransferView view;
    view.order = g->order;
    view.channels = g->channels;
    view.vertices = std::uint32_t(vertices);
    view.storage = runtime::GlossyStorage::kMatrices;
    view.mode = runtime::GlossyTransferMode(std::uint32_t(g->mode));
    view.material = sweep.shMaterial;
    view.matrices = g->objects[0].matrices.data();
    const std::size_t n2 = view.coefficients();
    std::vector<glm::vec3> t(vertices * n2);
    const double shFrame = medianSeconds(runs, [&] {
      for (std::uint32_t i = 0; i < vertices; ++i)
        runtime::glossyTransferredRadiance(view, i, lighting.data(), nullptr,
                                           t.data() + std::size_t(i) * n2);
    });
    const std::vector<double> lobe = runtime::glossyLobe(view);
    std::vector<double> sh(3 * vertices, 0.0);
    for (std::size_t i = 0; i < vertices; ++i) {
      if (!facing[i]) continue;
      const glm::dvec3 nv = glm::normalize(glm::dvec3(hero.normals[i]));
      const glm::dvec3 refl = 2.0 * glm::dot(nv, toViewer) * nv - toViewer;
      const glm::dvec3 b = runtime::glossyExitRadiance(view.order, lobe, t.data() + i * n2, refl,
                                                       view.material.specular);
      sh[3 * i] = b.x;
      sh[3 * i + 1] = b.y;
      sh[3 * i + 2] = b.z;
    }
    const double shBytes = double(view.storedBytes()) / double(vertices);
    cmp.rows.push_back(row("triple_vs_glossy_sh:sh",
                           "SH order " + std::to_string(order) + " (" + kb(shBytes) + ")", sh,
                           brute, shBake, shFrame * 1e3, cmpReference));

    // The triple at the same bytes: shipped 8-bit rows cost 3 bytes a non-zero plus the per-face
    // tables, so keep (bytes − per-row overhead)/3 terms; all lighting terms (they are per frame,
    // not stored per vertex) and the whole float Phong table (one per material).
    const double overhead = 6 * (4 + 8);
    const std::size_t keep = std::size_t(std::max(1.0, std::floor((shBytes - overhead) / 3.0)));
    double visSeconds = 0, frame = 0;
    auto vis = bakeVisibility(keep >= all ? 0 : keep, 8, false, &visSeconds);
    if (!vis) return vis.status();
    auto got = relight(vis->visibility, phongTables, 0, &frame);
    if (!got) return got.status();
    const double triBytes = double(vis->visibility.bytes()) / double(vertices);
    cmp.rows.push_back(row("triple_vs_glossy_sh:triple",
                           "triple V=" + termsText(keep >= all ? 0 : keep) +
                               " terms, all lighting terms (" + kb(triBytes) + ")",
                           *got, brute, visSeconds + phongSeconds, frame, cmpReference));
  }
  out.push_back(std::move(cmp));
  return out;
}

}  // namespace penumbra::bench
