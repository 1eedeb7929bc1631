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

core::EnvironmentMap cubeOf(const core::EnvironmentMap& map, int n) {
  if (map.kind == core::EnvironmentMap::Kind::kCube) {
    if (map.cubeSize() == n) return map;
    return binToCube(core::cubeToEquirect(map, 16 * n, 8 * n, 4), n);
  }
  return binToCube(map, n);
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

std::vector<double> applyTransfer(const std::vector<glm::dvec3>& light, int order,
                                  const std::vector<double>& transfer, std::size_t vertices) {
  std::vector<float> f(transfer.begin(), transfer.end());
  return applyTransfer(light, order, f.data(), 1, vertices);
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
  auto refT = referenceShadowedTransfer(mesh.mesh, kOrder, referenceRays, 7);
  if (!refT) return refT.status();
  const std::size_t nv = mesh.mesh.positions.size();
  const auto ref = applyTransfer(light, kOrder, *refT, nv);
  const auto refImage = image.shade(ref);
  std::vector<AccuracyRow> rows;
  for (int r : rays) {
    bake::PrtSettings s;
    s.order = kOrder;
    s.mode = bake::PrtMode::kShadowed;
    s.rays = r;
    s.threads = threads;
    core::Expected<bake::PrtResult> result = core::Status::internal("not run");
    const double bake = medianSeconds(runs, [&] { result = bake::bakePrt({mesh.mesh}, s); });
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
    return bake::bakePrt({mesh.mesh}, s);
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
  const std::vector<float> albedo = [&] {
    std::vector<float> a;
    for (std::size_t v = 0; v < nv; ++v)
      a.insert(a.end(), {mesh.mesh.albedo.x, mesh.mesh.albedo.y, mesh.mesh.albedo.z});
    return a;
  }();
  const int n = sweep.n;
  const std::size_t lights = core::cubeWaveletCount(n);
  const core::EnvironmentMap cube = cubeOf(map.map, n);
  core::Expected<std::vector<float>> texel = core::Status::internal("not run");
  const double rowSeconds = medianSeconds(runs, [&] { texel = waveletTexelRows(mesh.mesh, n); });
  if (!texel) return texel.status();
  const auto ref = denseWaveletProduct(*texel, nv, n, cube, mesh.mesh.albedo);
  const auto refImage = image.shade(ref);
  const std::string denseRef =
      "dense unquantized texel product T.L at 6x" + std::to_string(n) + "^2";

  auto buildWith = [&](int bits, double* seconds) {
    core::WaveletBuildOptions o;
    o.quantize = bits > 0;
    if (bits > 0) o.quantization.bits = bits;
    core::Expected<core::WaveletTransport> t = core::Status::internal("not run");
    *seconds = medianSeconds(
        runs, [&] { t = core::buildWaveletTransport(texel->data(), nv, n, o, albedo.data()); });
    return t;
  };
  std::vector<float> out(nv * 3);
  auto relightMs = [&](runtime::WaveletRelighter& r, const runtime::WaveletRelightOptions& o) {
    return 1e3 * medianSeconds(runs, [&] { r.relight(o, out.data()); });
  };

  std::vector<KnobTable> tables;
  double floatBuild = 0;
  auto floatT = buildWith(0, &floatBuild);
  if (!floatT) return floatT.status();
  runtime::WaveletRelighter relighter(*floatT, threads);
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
      row.bakeSeconds = rowSeconds + floatBuild;
      row.frameMs = ms;
      terms.rows.push_back(row);
    }
  tables.push_back(terms);

  KnobTable bitsTable{"wavelet_bits", {}};
  for (int bits : sweep.bits) {
    double build = 0;
    auto t = bits > 0 ? buildWith(bits, &build) : core::Expected<core::WaveletTransport>(*floatT);
    if (bits == 0) build = floatBuild;
    if (!t) return t.status();
    runtime::WaveletRelighter r(*t, threads);
    if (auto st = r.setLighting(cube); !st) return st;
    runtime::WaveletRelightOptions o;
    o.terms = lights;
    const double ms = relightMs(r, o);
    AccuracyRow row = rowOf("wavelet_bits", bits > 0 ? std::to_string(bits) : "32", toDouble(out),
                            ref, refImage, image, map, mesh, denseRef + " (all terms)");
    row.bakeSeconds = rowSeconds + build;
    row.frameMs = ms;
    bitsTable.rows.push_back(row);
  }
  tables.push_back(bitsTable);

  if (!sweep.cubeSizes.empty()) {
    const int rn = sweep.referenceCube;
    auto refRows = waveletTexelRows(mesh.mesh, rn);
    if (!refRows) return refRows.status();
    const auto refHi = denseWaveletProduct(*refRows, nv, rn, cubeOf(map.map, rn), mesh.mesh.albedo);
    const auto refHiImage = image.shade(refHi);
    refRows->clear();
    refRows->shrink_to_fit();
    KnobTable cubeTable{"wavelet_cube", {}};
    for (int cn : sweep.cubeSizes) {
      core::Expected<std::vector<float>> rows = core::Status::internal("not run");
      const double rs = medianSeconds(runs, [&] { rows = waveletTexelRows(mesh.mesh, cn); });
      if (!rows) return rows.status();
      core::WaveletBuildOptions o;
      o.quantize = false;
      core::Expected<core::WaveletTransport> t = core::Status::internal("not run");
      const double bs = medianSeconds(
          runs, [&] { t = core::buildWaveletTransport(rows->data(), nv, cn, o, albedo.data()); });
      if (!t) return t.status();
      runtime::WaveletRelighter r(*t, threads);
      if (auto st = r.setLighting(cubeOf(map.map, cn)); !st) return st;
      runtime::WaveletRelightOptions ro;
      ro.terms = core::cubeWaveletCount(cn);
      const double ms = relightMs(r, ro);
      AccuracyRow row =
          rowOf("wavelet_cube", std::to_string(cn), toDouble(out), refHi, refHiImage, image, map,
                mesh, "dense product at 6x" + std::to_string(rn) + "^2 (all terms, float)");
      row.bakeSeconds = rs + bs;
      row.frameMs = ms;
      cubeTable.rows.push_back(row);
    }
    tables.push_back(cubeTable);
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
      std::vector<float> tsh(nv * count, 0.0f);
      const double bake = medianSeconds(runs, [&] {
        for (std::size_t v = 0; v < nv; ++v) {
          const float* row = &(*texel)[v * lights];
          for (int i = 0; i < count; ++i) {
            double s = 0;
            for (std::size_t t = 0; t < lights; ++t) s += row[t] * y[t * maxCount + i];
            tsh[v * count + i] = float(s * mesh.mesh.albedo.x);
          }
        }
      });
      std::vector<double> b;
      const double frame =
          medianSeconds(runs, [&] { b = applyTransfer(l, order, tsh.data(), 1, nv); });
      AccuracyRow row =
          rowOf("ng2003:sh", std::to_string(count), b, ref, refImage, image, map, mesh, denseRef);
      row.bakeSeconds = rowSeconds + bake;
      row.frameMs = frame * 1e3;
      ng.rows.push_back(row);

      runtime::WaveletRelightOptions o;
      o.priority = core::WaveletPriority::kArea;
      o.terms = std::size_t(count);
      const double ms = relightMs(relighter, o);
      AccuracyRow w = rowOf("ng2003:wavelet_area", std::to_string(count), toDouble(out), ref,
                            refImage, image, map, mesh, denseRef);
      w.bakeSeconds = rowSeconds + floatBuild;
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
      w.bakeSeconds = rowSeconds + floatBuild;
      w.frameMs = ms;
      ng.rows.push_back(w);
    }
    tables.push_back(ng);
  }
  return tables;
}

}  // namespace penumbra::bench
