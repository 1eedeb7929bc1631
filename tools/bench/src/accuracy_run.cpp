// The whole accuracy run of penumbra-bench: which knob runs on which map and mesh, at which sizes
// (--quick: few vertices and small cubes, well under a minute on two cores). SH and PRT knobs run
// on every mesh, the wavelet knobs on the heroes.
#include "accuracy.h"

#include <algorithm>

namespace penumbra::bench {

core::Expected<std::vector<KnobTable>> runAccuracy(const AccuracyConfig& c) {
  auto say = [&](const std::string& s) {
    if (c.log) c.log(s);
  };
  std::vector<KnobTable> tables;
  std::vector<VertexImage> images;
  for (const auto& mesh : c.meshes) images.emplace_back(mesh.mesh, c.imageSize, c.imageSize);

  // SH irradiance: order without a window, then each window, on every map (and mesh, or the
  // first).
  const std::vector<int> orders = {1, 2, 3, 4, 5, 6, 7, 8};
  const int shCube = c.quick ? 32 : 64;
  KnobTable order{"sh_order", {}}, window{"sh_window", {}};
  for (const auto& map : c.maps)
    for (std::size_t m = 0; m < (c.shOnEveryMesh ? c.meshes.size() : 1); ++m) {
      const BenchMeshEntry& mesh = c.meshes[m];
      say("sh_order / sh_window on " + map.name + " / " + mesh.name);
      for (auto& r :
           sweepShOrder(map, mesh, images[m], core::ShWindow::kNone, orders, shCube, c.runs))
        order.rows.push_back(r);
      for (auto w : {core::ShWindow::kHann, core::ShWindow::kLanczos, core::ShWindow::kAuto})
        for (auto& r : sweepShOrder(map, mesh, images[m], w, orders, shCube, c.runs))
          window.rows.push_back(r);
    }
  tables.push_back(order);
  tables.push_back(window);

  // PRT rays and bounces on every mesh under the first map.
  const std::vector<int> rays = c.quick
                                    ? std::vector<int>{16, 64, 256, 1024, 4096}
                                    : std::vector<int>{16, 32, 64, 128, 256, 512, 1024, 2048, 4096};
  KnobTable rayTable{"prt_rays", {}}, bounceTable{"prt_bounces", {}};
  for (std::size_t m = 0; m < c.meshes.size(); ++m) {
    const BenchMeshEntry& mesh = c.meshes[m];
    const VertexImage& image = images[m];
    say("prt_rays on " + mesh.name + " (" + std::to_string(mesh.mesh.positions.size()) +
        " vertices)");
    auto r =
        sweepPrtRays(c.maps.at(0), mesh, image, rays, c.quick ? 16384 : 32768, c.runs, c.threads);
    if (!r) return r.status();
    rayTable.rows.insert(rayTable.rows.end(), r->begin(), r->end());
    say("prt_bounces on " + mesh.name);
    auto b = sweepPrtBounces(c.maps.at(0), mesh, image, {0, 1, 2, 3, 4}, 8, c.quick ? 128 : 512,
                             c.runs, c.threads);
    if (!b) return b.status();
    bounceTable.rows.insert(bounceTable.rows.end(), b->begin(), b->end());
  }
  tables.push_back(rayTable);
  tables.push_back(bounceTable);

  // Wavelets on the strongest-sun map, on every hero: terms per priority, bits, cube resolution,
  // rays per texel, SH against wavelets.
  WaveletSweep ws;
  ws.n = c.quick ? 16 : 32;
  ws.raysPerTexel = 1;
  ws.terms = {10, 20, 50, 100, 200, 500, 1000, 2000, 4096};
  ws.bits = {6, 7, 8, 0};
  ws.cubeSizes = {8, 16, 32};
  ws.cubeRays = {1, 4};
  ws.raysPerTexelValues = {1, 2, 4, 8};
  ws.referenceCube = 64;
  ws.referenceRays = c.quick ? 4 : 8;
  ws.lightRotations = c.quick ? 4 : 8;
  ws.ng2003 = true;
  ws.shOrders = {1, 2, 3, 4, 5, 6, 7, 8};
  const BenchMap& sun = c.maps.at(std::size_t(c.sunMap));
  std::vector<KnobTable> wavelet;
  for (std::size_t h : c.heroes) {
    const BenchMeshEntry& hero = c.meshes.at(h);
    say("wavelet terms / bits / cube / rays per texel / Ng 2003 on " + sun.name + " / " +
        hero.name + " (" + std::to_string(hero.mesh.positions.size()) + " vertices)");
    WaveletSweep hs = ws;
    if (hero.waveletCube > 0) hs.n = hero.waveletCube;
    auto w = sweepWavelet(sun, hero, images[h], hs, c.runs, c.threads);
    if (!w) return w.status();
    for (auto& t : *w) {
      auto it = std::find_if(wavelet.begin(), wavelet.end(),
                             [&](const KnobTable& k) { return k.file == t.file; });
      if (it == wavelet.end())
        wavelet.push_back(std::move(t));
      else
        it->rows.insert(it->rows.end(), t.rows.begin(), t.rows.end());
    }
  }
  tables.insert(tables.end(), wavelet.begin(), wavelet.end());

  // Inverse lighting on the first mesh under the first map: order × noise × occlusion.
  InverseSweep is;
  is.imageSize = c.quick ? 64 : 128;
  is.rays = c.quick ? 64 : 256;
  if (c.quick) is.orders = {2, 3, 4};
  say("inverse_lighting on " + c.maps.at(0).name + " / " + c.meshes.at(0).name);
  auto inv = sweepInverseLighting(c.maps.at(0), c.meshes.at(0), is, c.runs, c.threads);
  if (!inv) return inv.status();
  tables.push_back({"inverse_lighting", *inv});

  // Glossy PRT on the first mesh under the first map: order, clusters, vectors (its orders 3..6
  // bake in a few seconds at the decimated size; fewer rays in quick).
  GlossySweep gs;
  gs.rays = c.quick ? 128 : 256;
  say("glossy order / clusters / vectors on " + c.maps.at(0).name + " / " + c.meshes.at(0).name);
  auto glossy = sweepGlossy(c.maps.at(0), c.meshes.at(0), images[0], gs, c.runs, c.threads);
  if (!glossy) return glossy.status();
  tables.push_back({"glossy", *glossy});

  // Triple product on the first mesh under the sun map (a sharp light is where its all-frequency
  // terms should matter): lighting, visibility and BRDF terms, then SH glossy at equal storage.
  TripleSweep ts;
  ts.n = c.quick ? 8 : 16;
  ts.maxVertices = c.quick ? 300 : 500;
  ts.shRays = c.quick ? 128 : 256;
  ts.imageSize = c.imageSize;
  say("triple terms / SH glossy at equal storage on " + sun.name + " / " + c.meshes.at(0).name);
  auto triple = sweepTriple(sun, c.meshes.at(0), ts, c.runs, c.threads);
  if (!triple) return triple.status();
  tables.insert(tables.end(), triple->begin(), triple->end());

  // 4D incident light fields on the first mesh: light-plane cells and bits under a projector.
  LightFieldSweep ls;
  if (c.quick) {
    ls.width = 32;
    ls.height = 24;
    ls.fineCells = 8;
    ls.fineCube = 8;
    ls.cube = 4;
    ls.grid = 2;
  }
  say("light field cells / bits on " + c.meshes.at(0).name);
  auto lf = sweepLightField(c.meshes.at(0), ls, c.runs, c.threads);
  if (!lf) return lf.status();
  tables.push_back({"light_field", *lf});
  for (auto& t : tables)
    for (auto& r : t.rows) r.scene = c.scene;
  return tables;
}

}  // namespace penumbra::bench
