// penumbra-bench accuracy, inverse lighting (Marschner & Greenberg 1997): how well the lighting of
// a photo is recovered against SH order, added noise and occlusion. The photo is the bench mesh
// rendered under the map's own SH by the photo operator (bake/inverse, the renderer's per-pixel
// rule; tests/gl/inverse_lighting_test.cpp checks it against penumbra-render), plus Gaussian noise;
// the error is the relative L2 of the recovered coefficients against the map's.
#include "accuracy.h"

#include <penumbra/bake/inverse_lighting.h>
#include <penumbra/bake/photo_operator.h>
#include <penumbra/core/environment_lighting.h>

#include <chrono>
#include <cmath>
#include <cstdio>

namespace penumbra::bench {

core::Expected<std::vector<AccuracyRow>> sweepInverseLighting(const BenchMap& map,
                                                              const BenchMeshEntry& mesh,
                                                              const InverseSweep& sweep, int runs,
                                                              int threads) {
  core::EnvironmentLightingSettings ls;
  ls.order = core::kMaxShOrder;
  ls.window = core::ShWindow::kNone;
  ls.cubeFaceSize = 32;
  ls.threads = threads;
  auto lighting = core::computeEnvironmentLighting(map.map, ls);
  if (!lighting) return lighting.status();
  std::vector<bake::MeshObject> objects{mesh.mesh};
  objects.insert(objects.end(), mesh.occluders.begin(), mesh.occluders.end());
  const scene::Camera camera = scene::autoCamera(bake::worldBoundsOf({mesh.mesh}), 1.0, 40.0);
  std::vector<AccuracyRow> rows;
  for (bake::PrtMode mode : sweep.modes)
    for (int order : sweep.orders) {
      auto basis = bake::LightingBasis::sh(order);
      if (!basis) return basis.status();
      bake::PhotoOperatorSettings ps;
      ps.mode = mode;
      ps.rays = sweep.rays;
      ps.threads = threads;
      core::Expected<bake::PhotoOperator> op = core::Status::internal("not built");
      const double bakeSeconds = medianSeconds(1, [&] {
        op = bake::buildPhotoOperator(objects, camera, sweep.imageSize, sweep.imageSize, {}, *basis,
                                      ps);
      });
      if (!op) return op.status();
      const std::vector<glm::dvec3> truth = basis->coefficientsOf(*lighting);
      const core::ImageRgb clean = op->render(truth, glm::vec3(0.0f));
      std::vector<double> ref;
      for (const glm::dvec3& v : truth) ref.insert(ref.end(), {v.x, v.y, v.z});
      for (double noise : sweep.noise) {
        core::ImageRgb photo = clean;
        bake::addRelativeNoise(*op, noise, 1, &photo);
        core::Expected<bake::InverseLightingResult> result = core::Status::internal("not run");
        const double solve = medianSeconds(
            runs, [&] { result = bake::solveInverseLighting(*op, photo, *basis, {}); });
        if (!result) return result.status();
        std::vector<double> got, fit, cleanPixels;
        for (const glm::dvec3& v : result->coefficients) got.insert(got.end(), {v.x, v.y, v.z});
        for (std::size_t s = 0; s < op->samples().size(); ++s) {
          const glm::dvec3 a = op->apply(s, result->coefficients), b = op->apply(s, truth);
          fit.insert(fit.end(), {a.x, a.y, a.z});
          cleanPixels.insert(cleanPixels.end(), {b.x, b.y, b.z});
        }
        AccuracyRow r;
        char noiseText[32];
        std::snprintf(noiseText, sizeof noiseText, "%g", noise * 100);
        r.knob =
            std::string("inverse_lighting:") + bake::prtModeName(mode) + ":noise" + noiseText + "%";
        r.value = std::to_string(order);
        r.errorVertex = relativeL2(got, ref);         // the coefficients
        r.errorImage = relativeL2(fit, cleanPixels);  // the fit against the noise-free photo
        r.bakeSeconds = bakeSeconds;
        r.frameMs = solve * 1e3;
        r.vertices = op->counts().used;
        r.map = map.name;
        r.mesh = mesh.name;
        r.reference = "the map's own SH (unwindowed projection); photo = operator render + noise";
        rows.push_back(r);
      }
    }
  return rows;
}

}  // namespace penumbra::bench
