// Synthetic capture of a 4D incident light field (Masselus et al. 2003): a known scene's response
// to light crossing a plane, ray traced per pixel and binned by (plane cell, cube texel), from
// which the basis images of any coarser box partition are sums; the light fields tests relight
// with, and the direct render they are compared against (bake/reflectance_field.h).
#include "view_surface.h"

#include <penumbra/bake/reflectance_field.h>
#include <penumbra/bake/sample_directions.h>
#include <penumbra/core/environment.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <map>

namespace penumbra::bake {
namespace {

bool isPow2(int v, int hi) { return v >= 1 && v <= hi && (v & (v - 1)) == 0; }

// (u, v) of the point where the ray x + s·d (s > 0) crosses the plane; false when it runs
// parallel to it or away from it.
bool crossPlane(const LightPlane& pl, const glm::dvec3& x, const glm::dvec3& d, glm::dvec2* uv,
                double* distance) {
  const glm::dvec3 nrm = glm::cross(pl.edgeU, pl.edgeV);
  const double denom = glm::dot(d, nrm);
  if (std::abs(denom) < 1e-12) return false;
  const double s = glm::dot(pl.origin - x, nrm) / denom;
  if (!(s > 0)) return false;
  // Solve h − origin = u·edgeU + v·edgeV in the plane (Cramer's rule on the 2×2 Gram system).
  const glm::dvec3 h = x + s * d - pl.origin;
  const double uu = glm::dot(pl.edgeU, pl.edgeU), uv2 = glm::dot(pl.edgeU, pl.edgeV),
               vv = glm::dot(pl.edgeV, pl.edgeV);
  const double hu = glm::dot(h, pl.edgeU), hv = glm::dot(h, pl.edgeV);
  const double det = uu * vv - uv2 * uv2;
  *uv = glm::dvec2((hu * vv - hv * uv2) / det, (hv * uu - hu * uv2) / det);
  *distance = s;
  return uv->x >= 0 && uv->x < 1 && uv->y >= 0 && uv->y < 1;
}

}  // namespace

std::vector<LightBasis> lightFieldBases(int cells, int cellBlock, int n, int grid) {
  std::vector<LightBasis> out;
  for (const LightBasis& d : patchBases(n, grid))
    for (int cy = 0; cy < cells; cy += cellBlock)
      for (int cx = 0; cx < cells; cx += cellBlock) {
        LightBasis b = d;
        b.cx0 = cx;
        b.cy0 = cy;
        b.cx1 = cx + cellBlock;
        b.cy1 = cy + cellBlock;
        out.push_back(b);
      }
  return out;
}

core::Expected<LightFieldCapture> captureLightField(
    const std::vector<MeshObject>& objects, const WaveletCamera& camera,
    const WaveletMaterial& material, const WaveletBakeSettings& settings, const LightPlane& plane,
    int fineCells, int basisCells, int basisCubeSize, const std::vector<LightBasis>& bases) {
  const int nf = settings.cubeSize, n = basisCubeSize;
  if (!isPow2(nf, 64) || !isPow2(n, 64) || nf % n || !isPow2(fineCells, 64) ||
      !isPow2(basisCells, 16) || fineCells % basisCells)
    return core::Status::usage(
        "light field capture: cube sizes and cell counts must be powers of two (cube <= 64, "
        "cells <= 16 for the bases, 64 fine), the fine ones multiples of the bases'");
  if (settings.raysPerTexel < 1 || settings.raysPerTexel > 64)
    return core::Status::usage("light field capture: rays per texel must be 1..64");
  if (camera.width < 1 || camera.height < 1 || camera.width > 1024 || camera.height > 1024)
    return core::Status::usage("light field capture: view size must be 1..1024 pixels per side");
  if (!(glm::length(glm::cross(plane.edgeU, plane.edgeV)) > 0.0))
    return core::Status::usage("light field capture: the plane's edges are parallel");
  std::vector<WorldMesh> world;
  for (const MeshObject& o : objects) {
    auto w = toWorld(o);
    if (!w) return w.status();
    world.push_back(std::move(*w));
  }
  auto scene = RayScene::build(world);
  if (!scene) return scene.status();

  LightFieldCapture cap;
  cap.fineCells = fineCells;
  cap.fineCubeSize = nf;
  cap.width = camera.width;
  cap.height = camera.height;
  cap.field.plane = plane;
  const std::size_t pixels = std::size_t(camera.width) * std::size_t(camera.height);
  const std::size_t faceTexels = std::size_t(nf) * std::size_t(nf), lights = 6 * faceTexels;
  cap.fineRows.resize(pixels);
  const int rays = settings.raysPerTexel;
  auto tracePixel = [&](std::size_t p) {
    ViewSurface v;
    if (!viewSurface(*scene, world, camera, int(p % std::size_t(camera.width)),
                     int(p / std::size_t(camera.width)), &v))
      return;
    std::map<std::uint32_t, double> acc;
    for (int f = 0; f < 6; ++f)
      for (int j = 0; j < nf; ++j)
        for (int i = 0; i < nf; ++i) {
          const std::uint32_t t =
              std::uint32_t(std::size_t(f) * faceTexels + std::size_t(j) * nf + i);
          const double dOmega = core::cubeTexelSolidAngle(nf, i, j) / rays;
          for (int r = 0; r < rays; ++r) {
            const double a = uniformFromKey(settings.seed, p, t, 2 * std::uint64_t(r));
            const double b = uniformFromKey(settings.seed, p, t, 2 * std::uint64_t(r) + 1);
            const glm::dvec3 d = glm::normalize(core::cubeDirection(
                core::CubeFace(f), 2.0 * (i + a) / nf - 1.0, 2.0 * (j + b) / nf - 1.0));
            const double cosine = glm::dot(v.normal, d);
            if (cosine <= 0.0 || glm::dot(v.geometricNormal, d) <= 0.0) continue;
            glm::dvec2 uv;
            double dist = 0;
            if (!crossPlane(plane, v.position, d, &uv, &dist)) continue;
            if (scene->occluded(v.origin, glm::vec3(d), float(dist))) continue;
            const int cx = std::min(fineCells - 1, int(uv.x * fineCells));
            const int cy = std::min(fineCells - 1, int(uv.y * fineCells));
            const std::uint32_t key = std::uint32_t(
                (std::size_t(cy) * std::size_t(fineCells) + std::size_t(cx)) * lights + t);
            acc[key] += blinnPhongBrdf(material, v.normal, d, v.toEye) * cosine * dOmega;
          }
        }
    cap.fineRows[p].reserve(acc.size());
    for (const auto& [key, w] : acc) cap.fineRows[p].emplace_back(key, float(w));
  };
  auto run = [&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, pixels), [&](const auto& range) {
      for (std::size_t p = range.begin(); p != range.end(); ++p) tracePixel(p);
    });
  };
  if (settings.threads > 0) {
    tbb::task_arena arena(settings.threads);
    arena.execute(run);
  } else {
    run();
  }

  auto field = lightFieldFromCapture(cap, basisCells, basisCubeSize, bases);
  if (!field) return field.status();
  cap.field = std::move(*field);
  return cap;
}

core::Expected<ReflectanceField> lightFieldFromCapture(const LightFieldCapture& cap, int basisCells,
                                                       int basisCubeSize,
                                                       const std::vector<LightBasis>& bases) {
  const int nf = cap.fineCubeSize, n = basisCubeSize, fineCells = cap.fineCells;
  if (!isPow2(n, 64) || nf % n || !isPow2(basisCells, 16) || fineCells % basisCells)
    return core::Status::usage(
        "light field bases: cube size and cells must be powers of two dividing the capture's");
  const std::size_t pixels = cap.fineRows.size();
  const std::size_t faceTexels = std::size_t(nf) * std::size_t(nf), lights = 6 * faceTexels;
  const LightPlane& plane = cap.field.plane;
  // Basis images: each fine (cell, texel) belongs to one coarse (cell, texel), which one basis
  // of the partition owns.
  ReflectanceField fld;
  fld.width = cap.width;
  fld.height = cap.height;
  fld.cubeSize = n;
  fld.cells = basisCells;
  fld.plane = plane;
  fld.bases = bases;
  const std::size_t coarseFace = std::size_t(n) * std::size_t(n), coarseLights = 6 * coarseFace;
  std::vector<std::int32_t> owner(std::size_t(basisCells) * basisCells * coarseLights, -1);
  for (std::size_t k = 0; k < bases.size(); ++k) {
    const LightBasis& b = bases[k];
    if (b.kind != LightBasisKind::kBox || b.face < 0 || b.face > 5 || b.x0 < 0 || b.y0 < 0 ||
        b.x1 > n || b.y1 > n || b.cx0 < 0 || b.cy0 < 0 || b.cx1 > basisCells || b.cy1 > basisCells)
      return core::Status::usage("light field bases must be boxes inside the cube and the cells");
    for (int cy = b.cy0; cy < b.cy1; ++cy)
      for (int cx = b.cx0; cx < b.cx1; ++cx)
        for (int y = b.y0; y < b.y1; ++y)
          for (int x = b.x0; x < b.x1; ++x)
            owner[(std::size_t(cy) * basisCells + std::size_t(cx)) * coarseLights +
                  std::size_t(b.face) * coarseFace + std::size_t(y) * n + std::size_t(x)] =
                std::int32_t(k);
  }
  const int rc = fineCells / basisCells, rt = nf / n;
  for (std::size_t k = 0; k < bases.size(); ++k) fld.images.emplace_back(fld.width, fld.height);
  for (std::size_t p = 0; p < pixels; ++p)
    for (const auto& [key, w] : cap.fineRows[p]) {
      const std::size_t cell = key / lights, t = key % lights;
      const std::size_t face = t / faceTexels, x = t % faceTexels % std::size_t(nf),
                        y = t % faceTexels / std::size_t(nf);
      const std::size_t ccx = cell % std::size_t(fineCells) / std::size_t(rc),
                        ccy = cell / std::size_t(fineCells) / std::size_t(rc);
      const std::int32_t k = owner[(ccy * basisCells + ccx) * coarseLights + face * coarseFace +
                                   y / std::size_t(rt) * std::size_t(n) + x / std::size_t(rt)];
      if (k < 0) continue;
      for (int c = 0; c < 3; ++c)
        fld.images[std::size_t(k)].rgb[3 * p + std::size_t(c)] +=
            float(w * bases[std::size_t(k)].exposure);
    }
  fld.measuredImages = bases.size();
  return fld;
}

std::vector<core::EnvironmentMap> sampleLightField(const LightFieldFunction& light, int cells,
                                                   int n, int positionSamples,
                                                   int directionSamples) {
  std::vector<core::EnvironmentMap> out(std::size_t(cells) * std::size_t(cells));
  const int ps = std::max(1, positionSamples), ds = std::max(1, directionSamples);
  for (int cy = 0; cy < cells; ++cy)
    for (int cx = 0; cx < cells; ++cx) {
      core::EnvironmentMap& m = out[std::size_t(cy) * std::size_t(cells) + std::size_t(cx)];
      m.kind = core::EnvironmentMap::Kind::kCube;
      m.source = "light field cell (" + std::to_string(cx) + ", " + std::to_string(cy) + ")";
      for (int f = 0; f < 6; ++f) {
        m.faces[std::size_t(f)] = core::ImageRgb(n, n);
        for (int j = 0; j < n; ++j)
          for (int i = 0; i < n; ++i) {
            glm::dvec3 sum(0.0);
            for (int a = 0; a < ps * ps; ++a)
              for (int b = 0; b < ds * ds; ++b) {
                const glm::dvec2 uv((cx + (a % ps + 0.5) / ps) / cells,
                                    (cy + (a / ps + 0.5) / ps) / cells);
                const glm::dvec3 d = glm::normalize(core::cubeDirection(
                    core::CubeFace(f), 2.0 * (i + (b % ds + 0.5) / ds) / n - 1.0,
                    2.0 * (j + (b / ds + 0.5) / ds) / n - 1.0));
                sum += light(uv, d);
              }
            sum /= double(ps * ps) * double(ds * ds);
            float* px = &m.faces[std::size_t(f)].rgb[3 * (std::size_t(j) * n + std::size_t(i))];
            for (int c = 0; c < 3; ++c) px[c] = float(sum[c]);
          }
      }
    }
  return out;
}

core::ImageRgb directRenderLightField(const LightFieldCapture& cap,
                                      const std::vector<core::EnvironmentMap>& fine) {
  const std::size_t faceTexels = std::size_t(cap.fineCubeSize) * std::size_t(cap.fineCubeSize);
  const std::size_t lights = 6 * faceTexels;
  core::ImageRgb img(cap.field.width, cap.field.height);
  for (std::size_t p = 0; p < img.texels(); ++p) {
    double sum[3] = {0, 0, 0};
    for (const auto& [key, w] : cap.fineRows[p]) {
      const std::size_t cell = key / lights, t = key % lights;
      const float* l = &fine[cell].faces[t / faceTexels].rgb[3 * (t % faceTexels)];
      for (int c = 0; c < 3; ++c) sum[c] += double(w) * l[c];
    }
    for (int c = 0; c < 3; ++c) img.rgb[3 * p + std::size_t(c)] = float(sum[c]);
  }
  return img;
}

}  // namespace penumbra::bake
