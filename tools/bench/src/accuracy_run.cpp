// The whole accuracy run of penumbra-bench: which knob runs on which map and mesh, at which sizes
// (--quick: few vertices and small cubes, under two minutes on two cores).
#include "accuracy.h"

namespace penumbra::bench {

core::Expected<std::vector<KnobTable>> runAccuracy(const AccuracyConfig& c) {
  auto say = [&](const std::string& s) {
    if (c.log) c.log(s);
  };
  std::vector<KnobTable> tables;
  const BenchMeshEntry& hero = c.meshes.at(0);
  const VertexImage heroImage(hero.mesh, c.imageSize, c.imageSize);

  // SH irradiance: order without a window, then each window, on every map.
  const std::vector<int> orders = {1, 2, 3, 4, 5, 6, 7, 8};
  const int shCube = c.quick ? 32 : 64;
  KnobTable order{"sh_order", {}}, window{"sh_window", {}};
  for (const auto& map : c.maps) {
    say("sh_order / sh_window on " + map.name);
    for (auto& r :
         sweepShOrder(map, hero, heroImage, core::ShWindow::kNone, orders, shCube, c.runs))
      order.rows.push_back(r);
    for (auto w : {core::ShWindow::kHann, core::ShWindow::kLanczos, core::ShWindow::kAuto})
      for (auto& r : sweepShOrder(map, hero, heroImage, w, orders, shCube, c.runs))
        window.rows.push_back(r);
  }
  tables.push_back(order);
  tables.push_back(window);

  // PRT rays and bounces on every mesh under the first map.
  const std::vector<int> rays = c.quick
                                    ? std::vector<int>{16, 64, 256, 1024, 4096}
                                    : std::vector<int>{16, 32, 64, 128, 256, 512, 1024, 2048, 4096};
  KnobTable rayTable{"prt_rays", {}}, bounceTable{"prt_bounces", {}};
  for (const auto& mesh : c.meshes) {
    const VertexImage image(mesh.mesh, c.imageSize, c.imageSize);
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

  // Wavelets on the strongest-sun map: terms per priority, bits, cube resolution, SH vs wavelets.
  WaveletSweep ws;
  ws.n = c.quick ? 16 : 32;
  ws.terms = {10, 20, 50, 100, 200, 500, 1000, 2000, 4096};
  ws.bits = {6, 7, 8, 0};
  ws.cubeSizes = {8, 16, 32};
  ws.referenceCube = 64;
  ws.ng2003 = true;
  ws.shOrders = {1, 2, 3, 4, 5, 6, 7, 8};
  const BenchMap& sun = c.maps.at(std::size_t(c.sunMap));
  say("wavelet terms / bits / cube / Ng 2003 on " + sun.name + " (" +
      std::to_string(hero.mesh.positions.size()) + " vertices)");
  auto w = sweepWavelet(sun, hero, heroImage, ws, c.runs, c.threads);
  if (!w) return w.status();
  tables.insert(tables.end(), w->begin(), w->end());
  return tables;
}

}  // namespace penumbra::bench
