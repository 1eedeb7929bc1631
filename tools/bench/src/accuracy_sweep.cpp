// The knob sweeps of penumbra-bench accuracy: SH irradiance order and window (Ramamoorthi &
// Hanrahan 2001), PRT rays and bounces (Sloan et al. 2002), wavelet terms / selection / bits / cube
// resolution and SH against wavelets at equal term counts (Ng, Ramamoorthi & Hanrahan 2003).
#include "accuracy.h"

#include <penumbra/bake/prt_bake.h>
#include <penumbra/core/sh.h>
#include <penumbra/core/sh_projection.h>
#include <penumbra/core/wavelet_cube.h>
#include <penumbra/core/wavelet_sparse.h>
#include <penumbra/runtime/wavelet_relight.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>

namespace penumbra::bench {

namespace {

core::EnvironmentMap cubeOf(const core::EnvironmentMap& map, int n,
                            const glm::dmat3& rotation = glm::dmat3(1.0)) {
  if (map.kind == core::EnvironmentMap::Kind::kCube) {
    if (map.cubeSize() == n && rotation == glm::dmat3(1.0)) return map;
    return binToCube(core::cubeToEquirect(map, 16 * n, 8 * n, 4), n, rotation);
  }
  return binToCube(map, n, rotation);
}

double negativeFraction(const std::vector<double>& rgb) {
  std::size_t neg = 0, count = rgb.size() / 3;
  for (std::size_t v = 0; v < count; ++v)
    neg += rgb[v * 3] < 0 || rgb[v * 3 + 1] < 0 || rgb[v * 3 + 2] < 0;
  return count ? double(neg) / double(count) : 0.0;
}

AccuracyRow rowOf(const std::string& knob, const std::string& value, const std::vector<double>& b,
                  const std::vector<double>& ref, const std::vector<double>& refImage,
                  const VertexImage& image, const BenchMap& map, const BenchMeshEntry& mesh,
                  const std::string& reference) {
  AccuracyRow r;
  r.knob = knob;
  r.value = value;
  r.errorVertex = relativeL2(b, ref);
  r.errorImage = relativeL2(image.shade(b), refImage);
  r.negativeFraction = negativeFraction(b);
  r.vertices = ref.size() / 3;
  r.map = map.name;
  r.mesh = mesh.name;
  r.reference = reference;
  return r;
}

// B_v = Σ_i L_i·T_i (RGB lighting, transfer mono or RGB as bakePrt stored it).
std::vector<double> applyTransfer(const std::vector<glm::dvec3>& light, int order,
                                  const float* transfer, int channels, std::size_t vertices) {
  const int count = core::shCount(order);
  std::vector<double> out(vertices * 3, 0.0);
  for (std::size_t v = 0; v < vertices; ++v)
    for (int i = 0; i < count; ++i)
      for (int c = 0; c < 3; ++c)
        out[v * 3 + c] +=
            light[i][c] * transfer[(v * count + i) * channels + (channels == 3 ? c : 0)];
  return out;
}

// Mono transfer without albedo (ρ = 1), scaled by the RGB albedo afterwards.
std::vector<double> applyTransfer(const std::vector<glm::dvec3>& light, int order,
                                  const std::vector<double>& transfer, std::size_t vertices,
                                  const glm::vec3& albedo) {
  std::vector<float> f(transfer.begin(), transfer.end());
  auto out = applyTransfer(light, order, f.data(), 1, vertices);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] *= albedo[int(i % 3)];
  return out;
}

// The mesh first, then its occluders: bakePrt's objects[0] is the measured one.
std::vector<bake::MeshObject> withOccluders(const BenchMeshEntry& mesh) {
  std::vector<bake::MeshObject> all = {mesh.mesh};
  all.insert(all.end(), mesh.occluders.begin(), mesh.occluders.end());
  return all;
}

std::vector<double> toDouble(const std::vector<float>& f) { return {f.begin(), f.end()}; }

}  // namespace

std::vector<AccuracyRow> sweepShOrder(const BenchMap& map, const BenchMeshEntry& mesh,
                                      const VertexImage& image, core::ShWindow window,
                                      const std::vector<int>& orders, int cubeSize, int runs) {
  const core::EnvironmentMap cube = cubeOf(map.map, cubeSize);
  const auto ref = bruteForceIrradiance(cube, mesh.mesh.normals);
  const auto refImage = image.shade(ref);
  const std::string knob = window == core::ShWindow::kNone
                               ? "sh_order"
                               : std::string("sh_window:") + core::shWindowName(window);
  std::vector<AccuracyRow> rows;
  for (int order : orders) {
    std::vector<glm::dvec3> irr;
    const double bake = medianSeconds(runs, [&] {
      const auto radiance = core::projectEnvironment(cube, order);
      const auto choice = core::chooseShWindow(window, order, radiance);
      irr = core::irradianceFromRadiance(order, radiance, choice.factors);
    });
    std::vector<double> e(mesh.mesh.normals.size() * 3);
    const double frame = medianSeconds(runs, [&] {
      for (std::size_t v = 0; v < mesh.mesh.normals.size(); ++v) {
        const glm::dvec3 x = core::evaluateIrradiance(order, irr, glm::dvec3(mesh.mesh.normals[v]));
        for (int c = 0; c < 3; ++c) e[v * 3 + c] = x[c];
      }
    });
    AccuracyRow r =
        rowOf(knob, std::to_string(order), e, ref, refImage, image, map, mesh,
              "brute-force irradiance over 6x" + std::to_string(cubeSize) + "^2 texels");
    r.bakeSeconds = bake;
    r.frameMs = frame * 1e3;
    rows.push_back(r);
  }
  return rows;
}

core::Expected<std::vector<AccuracyRow>> sweepPrtRays(const BenchMap& map,
                                                      const BenchMeshEntry& mesh,
                                                      const VertexImage& image,
                                                      const std::vector<int>& rays,
                                                      int referenceRays, int runs, int threads) {
  constexpr int kOrder = 3;
  const auto light = core::projectEnvironment(cubeOf(map.map, 32), kOrder);
  bake::MeshObject unit = mesh.mesh;
  unit.albedo = glm::vec3(1.0f);
  auto refT = referenceShadowedTransfer(unit, kOrder, referenceRays, 7, mesh.occluders);
  if (!refT) return refT.status();
  const std::size_t nv = mesh.mesh.positions.size();
  const auto ref = applyTransfer(light, kOrder, *refT, nv, mesh.mesh.albedo);
  const auto refImage = image.shade(ref);
  std::vector<AccuracyRow> rows;
  for (int r : rays) {
    bake::PrtSettings s;
    s.order = kOrder;
    s.mode = bake::PrtMode::kShadowed;
    s.rays = r;
    s.threads = threads;
    core::Expected<bake::PrtResult> result = core::Status::internal("not run");
    const auto objects = withOccluders(mesh);
    const double bake = medianSeconds(runs, [&] { result = bake::bakePrt(objects, s); });
    if (!result) return result.status();
    const auto& t = result->objects[0].transfer;
    std::vector<double> b;
    const double frame = medianSeconds(
        runs, [&] { b = applyTransfer(light, kOrder, t.data(), result->channels, nv); });
    AccuracyRow row = rowOf("prt_rays", std::to_string(r), b, ref, refImage, image, map, mesh,
                            "independent MC shadowed transfer, " + std::to_string(referenceRays) +
                                " rotated Fibonacci rays");
    row.bakeSeconds = bake;
    row.frameMs = frame * 1e3;
    rows.push_back(row);
  }
  return rows;
}

core::Expected<std::vector<AccuracyRow>> sweepPrtBounces(
    const BenchMap& map, const BenchMeshEntry& mesh, const VertexImage& image,
    const std::vector<int>& bounces, int referenceBounces, int rays, int runs, int threads) {
  constexpr int kOrder = 3;
  const auto light = core::projectEnvironment(cubeOf(map.map, 32), kOrder);
  const std::size_t nv = mesh.mesh.positions.size();
  auto bakeWith = [&](int k) {
    bake::PrtSettings s;
    s.order = kOrder;
    s.mode = bake::PrtMode::kInterreflected;
    s.bounces = k;
    s.rays = rays;
    s.threads = threads;
    return bake::bakePrt(withOccluders(mesh), s);
  };
  auto refBake = bakeWith(referenceBounces);
  if (!refBake) return refBake.status();
  const auto ref =
      applyTransfer(light, kOrder, refBake->objects[0].transfer.data(), refBake->channels, nv);
  const auto refImage = image.shade(ref);
  std::vector<AccuracyRow> rows;
  for (int k : bounces) {
    core::Expected<bake::PrtResult> result = core::Status::internal("not run");
    const double bake = medianSeconds(runs, [&] { result = bakeWith(k); });
    if (!result) return result.status();
    std::vector<double> b;
    const double frame = medianSeconds(runs, [&] {
      b = applyTransfer(light, kOrder, result->objects[0].transfer.data(), result->channels, nv);
    });
    AccuracyRow row = rowOf("prt_bounces", std::to_string(k), b, ref, refImage, image, map, mesh,
                            std::to_string(referenceBounces) + "-bounce bake, same rays");
    row.bakeSeconds = bake;
    row.frameMs = frame * 1e3;
    rows.push_back(row);
  }
  return rows;
}

core::Expected<std::vector<KnobTable>> sweepWavelet(const BenchMap& map, const BenchMeshEntry& mesh,
                                                    const VertexImage& image,
                                                    const WaveletSweep& sweep, int runs,
                                                    int threads) {
  const std::size_t nv = mesh.mesh.positions.size();
  const int n = sweep.n;
  const std::size_t lights = core::cubeWaveletCount(n);
  const core::EnvironmentMap cube = cubeOf(map.map, n);
  // One float bake with its texel rows: the transport of the terms sweep and Ng 2003, and (dense)
  // their reference.
  core::Expected<bake::WaveletObjectTransport> baked = core::Status::internal("not run");
  const double floatBake = medianSeconds(
      runs, [&] { baked = bakeWaveletRows(mesh, n, sweep.raysPerTexel, 0, true, threads); });
  if (!baked) return baked.status();
  const std::vector<float>& texel = baked->texelRows;
  const auto ref = denseWaveletProduct(texel, nv, n, cube, mesh.mesh.albedo);
  const auto refImage = image.shade(ref);
  const std::string rayText =
      std::to_string(sweep.raysPerTexel) + " ray" + (sweep.raysPerTexel == 1 ? "" : "s") + "/texel";
  const std::string denseRef = "dense unquantized texel product T.L of the same bake (6x" +
                               std::to_string(n) + "^2; " + rayText + ")";

  std::vector<float> out(nv * 3);
  auto relightMs = [&](runtime::WaveletRelighter& r, const runtime::WaveletRelightOptions& o) {
    return 1e3 * medianSeconds(runs, [&] { r.relight(o, out.data()); });
  };

  std::vector<KnobTable> tables;
  runtime::WaveletRelighter relighter(baked->transport, threads);
  if (auto st = relighter.setLighting(cube); !st) return st;

  KnobTable terms{"wavelet_terms", {}};
  const std::pair<core::WaveletPriority, const char*> priorities[] = {
      {core::WaveletPriority::kUnweighted, "unweighted"},
      {core::WaveletPriority::kTransport, "transport"},
      {core::WaveletPriority::kArea, "area"}};
  for (const auto& [priority, name] : priorities)
    for (std::size_t k : sweep.terms) {
      if (k > lights) continue;
      runtime::WaveletRelightOptions o;
      o.priority = priority;
      o.terms = k;
      const double ms = relightMs(relighter, o);
      AccuracyRow row = rowOf(std::string("wavelet_terms:") + name, std::to_string(k),
                              toDouble(out), ref, refImage, image, map, mesh, denseRef);
      row.bakeSeconds = floatBake;
      row.frameMs = ms;
      terms.rows.push_back(row);
    }
  tables.push_back(terms);

  // Each bit depth is a bake of its own (same seed: the same texel rows, quantized differently).
  KnobTable bitsTable{"wavelet_bits", {}};
  for (int bits : sweep.bits) {
    double bakeS = floatBake;
    core::Expected<bake::WaveletObjectTransport> t = core::Status::internal("not run");
    if (bits > 0)
      bakeS = medianSeconds(
          runs, [&] { t = bakeWaveletRows(mesh, n, sweep.raysPerTexel, bits, false, threads); });
    if (bits > 0 && !t) return t.status();
    runtime::WaveletRelighter r(bits > 0 ? t->transport : baked->transport, threads);
    if (auto st = r.setLighting(cube); !st) return st;
    runtime::WaveletRelightOptions o;
    o.terms = lights;
    const double ms = relightMs(r, o);
    AccuracyRow row = rowOf("wavelet_bits", bits > 0 ? std::to_string(bits) : "32", toDouble(out),
                            ref, refImage, image, map, mesh, denseRef + " (all terms)");
    row.bakeSeconds = bakeS;
    row.frameMs = ms;
    bitsTable.rows.push_back(row);
  }
  tables.push_back(bitsTable);

  if (!sweep.cubeSizes.empty()) {
    // The reference: a finer cube with several jittered rays per texel (its visibility is the
    // texel-averaged one, close to the continuous integral), lighting binned at that size. Errors
    // are averaged over turns of the map: a sun binned into one texel takes that texel's
    // visibility, so a single sun position measures how close it happens to sit to each grid's
    // texel centres (the overpass sun: 0.3° from one at N = 16, 1.5° at 32) rather than the
    // resolution.
    const int rn = sweep.referenceCube;
    const auto turns = lightingRotations(std::max(1, sweep.lightRotations));
    std::vector<std::vector<double>> refHi, refHiImage;
    {
      auto hi = bakeWaveletRows(mesh, rn, sweep.referenceRays, 0, true, threads);
      if (!hi) return hi.status();
      for (const auto& rot : turns) {
        refHi.push_back(
            denseWaveletProduct(hi->texelRows, nv, rn, cubeOf(map.map, rn, rot), mesh.mesh.albedo));
        refHiImage.push_back(image.shade(refHi.back()));
      }
    }
    const std::string hiRef = "dense product of a 6x" + std::to_string(rn) + "^2 bake with " +
                              std::to_string(sweep.referenceRays) +
                              " jittered rays/texel (all terms; float); errors are means over " +
                              std::to_string(turns.size()) + " turns of the map";
    auto measure = [&](const std::string& knob, const std::string& value, int cn,
                       int rays) -> core::Expected<AccuracyRow> {
      core::Expected<bake::WaveletObjectTransport> t = core::Status::internal("not run");
      const double bs =
          medianSeconds(runs, [&] { t = bakeWaveletRows(mesh, cn, rays, 0, false, threads); });
      if (!t) return t.status();
      runtime::WaveletRelighter r(t->transport, threads);
      runtime::WaveletRelightOptions ro;
      ro.terms = core::cubeWaveletCount(cn);
      AccuracyRow row;
      double ev = 0, ei = 0, neg = 0, ms = 0;
      for (std::size_t k = 0; k < turns.size(); ++k) {
        if (auto st = r.setLighting(cubeOf(map.map, cn, turns[k])); !st) return st;
        if (k == 0)
          ms = relightMs(r, ro);  // leaves the relit colours in `out`
        else
          r.relight(ro, out.data());
        const AccuracyRow one =
            rowOf(knob, value, toDouble(out), refHi[k], refHiImage[k], image, map, mesh, hiRef);
        if (k == 0) row = one;
        ev += one.errorVertex, ei += one.errorImage, neg += one.negativeFraction;
      }
      row.frameMs = ms;
      row.errorVertex = ev / double(turns.size());
      row.errorImage = ei / double(turns.size());
      row.negativeFraction = neg / double(turns.size());
      row.bakeSeconds = bs;
      return row;
    };
    KnobTable cubeTable{"wavelet_cube", {}};
    for (int rays : sweep.cubeRays)
      for (int cn : sweep.cubeSizes) {
        auto row =
            measure("wavelet_cube:rays" + std::to_string(rays), std::to_string(cn), cn, rays);
        if (!row) return row.status();
        cubeTable.rows.push_back(*row);
      }
    tables.push_back(cubeTable);
    if (!sweep.raysPerTexelValues.empty()) {
      KnobTable raysTable{"wavelet_rays_per_texel", {}};
      for (int rays : sweep.raysPerTexelValues) {
        auto row =
            measure("wavelet_rays_per_texel:n" + std::to_string(n), std::to_string(rays), n, rays);
        if (!row) return row.status();
        raysTable.rows.push_back(*row);
      }
      tables.push_back(raysTable);
    }
  }

  if (sweep.ng2003) {
    KnobTable ng{"ng2003_sh_vs_wavelet", {}};
    const int maxOrder = *std::max_element(sweep.shOrders.begin(), sweep.shOrders.end());
    const int maxCount = core::shCount(maxOrder);
    std::vector<double> y(lights * maxCount);
    std::vector<glm::dvec3> lightRad(lights);
    for (int f = 0; f < 6; ++f)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const std::size_t t = (std::size_t(f) * n + j) * n + i;
          core::shEvaluate(maxOrder, core::cubeTexelDirection(core::CubeFace(f), n, i, j),
                           &y[t * maxCount]);
          lightRad[t] = glm::dvec3(cube.faces[f].at(i, j)) * core::cubeTexelSolidAngle(n, i, j);
        }
    for (int order : sweep.shOrders) {
      const int count = core::shCount(order);
      std::vector<glm::dvec3> l(count, glm::dvec3(0.0));
      for (std::size_t t = 0; t < lights; ++t)
        for (int i = 0; i < count; ++i) l[i] += lightRad[t] * y[t * maxCount + i];
      // The RGB albedo rides on the lighting (B_c = ρ_c·Σ L_i,c·T_i): the transfer stays mono.
      for (auto& li : l) li *= glm::dvec3(mesh.mesh.albedo);
      std::vector<float> tsh(nv * count, 0.0f);
      const double bake = medianSeconds(runs, [&] {
        for (std::size_t v = 0; v < nv; ++v) {
          const float* row = &texel[v * lights];
          for (int i = 0; i < count; ++i) {
            double s = 0;
            for (std::size_t t = 0; t < lights; ++t) s += row[t] * y[t * maxCount + i];
            tsh[v * count + i] = float(s);
          }
        }
      });
      std::vector<double> b;
      const double frame =
          medianSeconds(runs, [&] { b = applyTransfer(l, order, tsh.data(), 1, nv); });
      AccuracyRow row =
          rowOf("ng2003:sh", std::to_string(count), b, ref, refImage, image, map, mesh, denseRef);
      row.bakeSeconds = floatBake + bake;
      row.frameMs = frame * 1e3;
      ng.rows.push_back(row);

      runtime::WaveletRelightOptions o;
      o.priority = core::WaveletPriority::kArea;
      o.terms = std::size_t(count);
      const double ms = relightMs(relighter, o);
      AccuracyRow w = rowOf("ng2003:wavelet_area", std::to_string(count), toDouble(out), ref,
                            refImage, image, map, mesh, denseRef);
      w.bakeSeconds = floatBake;
      w.frameMs = ms;
      ng.rows.push_back(w);
    }
    // Wavelets beyond the SH term counts, as Ng 2003's figure runs on to a few hundred terms.
    for (std::size_t k : {200, 500, 1000}) {
      if (k > lights) continue;
      runtime::WaveletRelightOptions o;
      o.terms = k;
      const double ms = relightMs(relighter, o);
      AccuracyRow w = rowOf("ng2003:wavelet_area", std::to_string(k), toDouble(out), ref, refImage,
                            image, map, mesh, denseRef);
      w.bakeSeconds = floatBake;
      w.frameMs = ms;
      ng.rows.push_back(w);
    }
    tables.push_back(ng);
  }
  return tables;
}

}  // namespace penumbra::bench
