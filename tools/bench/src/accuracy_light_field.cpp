// penumbra-bench accuracy, 4D incident light fields (Masselus et al. 2003; docs/
// REFLECTANCE_FIELDS.md): what light-plane cells and quantization bits cost and buy when a view of
// the mesh on a floor is relit by a local light — a projector above a plane over the mesh, whose
// direction depends on where a ray crosses the plane (accuracy.h, LightFieldSweep).
#include "accuracy.h"

#include <penumbra/bake/reflectance_field.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace penumbra::bench {

namespace {

std::vector<double> pixels(const core::ImageRgb& img) { return {img.rgb.begin(), img.rgb.end()}; }

bake::MeshObject floorUnder(const glm::dvec3& lo, const glm::dvec3& hi) {
  const glm::dvec3 c = 0.5 * (lo + hi);
  const double r = 1.5 * std::max(hi.x - lo.x, hi.z - lo.z);
  bake::MeshObject f;
  f.name = "__accuracy_light_field_floor";
  for (int j = 0; j <= 1; ++j)
    for (int i = 0; i <= 1; ++i) {
      f.positions.emplace_back(float(c.x + (i ? r : -r)), float(lo.y), float(c.z + (j ? r : -r)));
      f.normals.emplace_back(0.0f, 1.0f, 0.0f);
    }
  f.indices = {0, 2, 1, 1, 2, 3};
  return f;
}

}  // namespace

core::Expected<std::vector<AccuracyRow>> sweepLightField(const BenchMeshEntry& mesh,
                                                         const LightFieldSweep& sw, int runs,
                                                         int threads) {
  glm::dvec3 lo(1e300), hi(-1e300);
  for (const glm::vec3& p : mesh.mesh.positions) {
    lo = glm::min(lo, glm::dvec3(p));
    hi = glm::max(hi, glm::dvec3(p));
  }
  const glm::dvec3 c = 0.5 * (lo + hi);
  const double r = 0.5 * glm::length(hi - lo);
  std::vector<bake::MeshObject> objects = {mesh.mesh, floorUnder(lo, hi)};
  bake::WaveletCamera cam;
  cam.eye = c + glm::dvec3(0.0, 1.2 * r, 2.6 * r);
  cam.target = c - glm::dvec3(0.0, 0.3 * r, 0.0);
  cam.fovDeg = 45;
  cam.width = sw.width;
  cam.height = sw.height;
  bake::LightPlane plane;
  plane.origin = glm::dvec3(c.x - 1.5 * r, hi.y + r, c.z - 1.5 * r);
  plane.edgeU = glm::dvec3(3.0 * r, 0.0, 0.0);
  plane.edgeV = glm::dvec3(0.0, 0.0, 3.0 * r);
  // The projector: a lobe of σ = 0.35 rad from a point above the plane, off its centre.
  const glm::dvec3 source = glm::dvec3(c.x + 0.4 * r, hi.y + 2.5 * r, c.z + 0.2 * r);
  const bake::LightFieldFunction light = [&](const glm::dvec2& uv, const glm::dvec3& d) {
    const glm::dvec3 x = plane.origin + uv.x * plane.edgeU + uv.y * plane.edgeV;
    const double t = std::acos(std::clamp(glm::dot(glm::normalize(source - x), d), -1.0, 1.0));
    return glm::dvec3(0.05) + glm::dvec3(8.0, 6.0, 4.0) * std::exp(-t * t / (2 * 0.35 * 0.35));
  };

  bake::WaveletBakeSettings s;
  s.cubeSize = sw.fineCube;
  s.raysPerTexel = sw.raysPerTexel;
  s.threads = threads;
  bake::WaveletMaterial m;
  m.ks = 0.0f;
  // One capture (the acquisition: not a knob's cost); every setting's basis images are sums of
  // its bins.
  auto cap = bake::captureLightField(objects, cam, m, s, plane, sw.fineCells, 1, sw.cube,
                                     bake::lightFieldBases(1, 1, sw.cube, sw.grid));
  if (!cap) return cap.status();
  const int ss = 2;
  const std::vector<double> ref = pixels(bake::directRenderLightField(
      *cap, bake::sampleLightField(light, sw.fineCells, sw.fineCube, ss, ss)));

  std::vector<AccuracyRow> rows;
  auto measure = [&](const std::string& knob, const std::string& value, int cells,
                     int bits) -> core::Status {
    auto field = bake::lightFieldFromCapture(*cap, cells, sw.cube,
                                             bake::lightFieldBases(cells, 1, sw.cube, sw.grid));
    if (!field) return field.status();
    core::WaveletBuildOptions o;
    o.quantize = bits != 0;
    if (bits) o.quantization.bits = bits;
    core::Expected<bake::ReflectanceTransport> t = core::Status::internal("not built");
    const double build =
        medianSeconds(runs, [&] { t = bake::buildReflectanceTransport(*field, o); });
    if (!t) return t.status();
    const auto cellMaps = bake::sampleLightField(light, cells, sw.cube, ss * sw.fineCells / cells,
                                                 ss * sw.fineCube / sw.cube);
    core::Expected<core::ImageRgb> img = core::Status::internal("not relit");
    const double relight =
        medianSeconds(runs, [&] { img = bake::relightLightField(*t, cellMaps); });
    if (!img) return img.status();
    AccuracyRow row;
    row.knob = knob;
    row.value = value;
    row.errorVertex = row.errorImage = relativeL2(pixels(*img), ref);
    row.bakeSeconds = build;
    row.frameMs = relight * 1e3;
    row.vertices = std::size_t(cam.width) * std::size_t(cam.height);
    row.map = "projector through a plane";
    row.mesh = mesh.name;
    row.reference = "direct render of the capture's " + std::to_string(sw.fineCells) +
                    "² cells x 6x" + std::to_string(sw.fineCube) + "² texels";
    rows.push_back(row);
    return core::Status::ok();
  };
  for (int cells : sw.cells)
    if (core::Status st = measure("light_field_cells", std::to_string(cells), cells, 0); !st)
      return st;
  for (int bits : sw.bits)
    if (core::Status st =
            measure("light_field_bits", bits ? std::to_string(bits) : "float", sw.bitsCells, bits);
        !st)
      return st;
  return rows;
}

}  // namespace penumbra::bench
