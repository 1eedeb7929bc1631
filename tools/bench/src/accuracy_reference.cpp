// References of penumbra-bench accuracy: brute-force irradiance quadrature over cube texels,
// Monte Carlo shadowed SH transfer (Sloan et al. 2002's integral, traced independently of bakePrt)
// and the dense product of texel-domain wavelet transport rows (Ng et al. 2003, eq. 1).
#include "accuracy.h"

#include <penumbra/bake/ray_scene.h>
#include <penumbra/bake/sample_directions.h>
#include <penumbra/core/sh.h>

#include <glm/geometric.hpp>
#include <glm/vec4.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <thread>

namespace penumbra::bench {

namespace {

struct CubeTexel {
  glm::dvec3 d;
  double solidAngle;
};

std::vector<CubeTexel> cubeTexels(int n) {
  std::vector<CubeTexel> out;
  out.reserve(6 * std::size_t(n) * n);
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        out.push_back({core::cubeTexelDirection(core::CubeFace(f), n, i, j),
                       core::cubeTexelSolidAngle(n, i, j)});
  return out;
}

// Runs body(begin, end) over [0, count) in fixed contiguous chunks; each index is written by one
// chunk only, so results do not depend on the thread count.
template <typename F>
void parallelFor(std::size_t count, F body) {
  const unsigned threads = std::max(1u, std::min(8u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  const std::size_t chunk = (count + threads - 1) / threads;
  for (unsigned t = 0; t < threads; ++t) {
    const std::size_t b = t * chunk, e = std::min(count, b + chunk);
    if (b < e) pool.emplace_back(body, b, e);
  }
  for (auto& th : pool) th.join();
}

// Ray origins leave along the area-weighted sum of the adjacent faces' geometric normals (each
// flipped to the vertex normal's side), the convention bakePrt documents for concave creases; the
// integral being estimated is then the same one, only the sample set differs.
std::vector<glm::vec3> offsetDirections(const bake::MeshObject& mesh) {
  std::vector<glm::dvec3> sum(mesh.positions.size(), glm::dvec3(0.0));
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const std::uint32_t i[3] = {mesh.indices[t], mesh.indices[t + 1], mesh.indices[t + 2]};
    const glm::dvec3 p0(mesh.positions[i[0]]), p1(mesh.positions[i[1]]), p2(mesh.positions[i[2]]);
    const glm::dvec3 ng = glm::cross(p1 - p0, p2 - p0);
    for (std::uint32_t v : i) sum[v] += glm::dot(ng, glm::dvec3(mesh.normals[v])) < 0 ? -ng : ng;
  }
  std::vector<glm::vec3> out(sum.size());
  for (std::size_t v = 0; v < sum.size(); ++v) {
    const double len = glm::length(sum[v]);
    out[v] = len > 0 && std::isfinite(len) ? glm::vec3(sum[v] / len) : mesh.normals[v];
  }
  return out;
}

core::Expected<bake::RayScene> sceneOf(const bake::MeshObject& mesh,
                                       const std::vector<bake::MeshObject>& occluders) {
  std::vector<const bake::MeshObject*> all = {&mesh};
  for (const auto& o : occluders) all.push_back(&o);
  std::vector<bake::WorldMesh> worlds;
  for (const bake::MeshObject* m : all) {
    auto world = bake::toWorld(*m);
    if (!world) return world.status();
    worlds.push_back(std::move(*world));
  }
  return bake::RayScene::build(worlds);
}

}  // namespace

std::vector<glm::dmat3> lightingRotations(int count) {
  std::vector<glm::dmat3> out;
  std::mt19937_64 rng(0x5EEDC0DEull);
  std::normal_distribution<double> gauss;
  for (int k = 0; k < count; ++k) {
    if (k == 0) {
      out.emplace_back(1.0);
      continue;
    }
    // A uniformly random unit quaternion: four normal deviates, normalised.
    glm::dvec4 q(gauss(rng), gauss(rng), gauss(rng), gauss(rng));
    q /= glm::length(q);
    const double x = q.x, y = q.y, z = q.z, w = q.w;
    out.push_back(glm::dmat3(1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z - y * w),
                             2 * (x * y - z * w), 1 - 2 * (x * x + z * z), 2 * (y * z + x * w),
                             2 * (x * z + y * w), 2 * (y * z - x * w), 1 - 2 * (x * x + y * y)));
  }
  return out;
}

core::EnvironmentMap binToCube(const core::EnvironmentMap& equirect, int n,
                               const glm::dmat3& rotation) {
  core::EnvironmentMap cube;
  cube.kind = core::EnvironmentMap::Kind::kCube;
  cube.source = equirect.source;
  std::vector<glm::dvec3> energy(6 * std::size_t(n) * n, glm::dvec3(0.0));
  const core::ImageRgb& img = equirect.equirect;
  for (int j = 0; j < img.height; ++j)
    for (int i = 0; i < img.width; ++i) {
      const glm::dvec3 d =
          rotation * core::equirectTexelDirection(equirect.mapping, img.width, img.height, i, j);
      double u = 0, v = 0;
      const int f = int(core::cubeFaceOf(d, &u, &v));
      const int x = std::min(n - 1, std::max(0, int((u + 1) / 2 * n)));
      const int y = std::min(n - 1, std::max(0, int((v + 1) / 2 * n)));
      energy[(std::size_t(f) * n + y) * n + x] +=
          glm::dvec3(img.at(i, j)) *
          core::equirectTexelSolidAngle(equirect.mapping, img.width, img.height, i, j);
    }
  for (int f = 0; f < 6; ++f) {
    cube.faces[f] = core::ImageRgb(n, n);
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x)
        cube.faces[f].set(x, y,
                          glm::vec3(energy[(std::size_t(f) * n + y) * n + x] /
                                    core::cubeTexelSolidAngle(n, x, y)));
  }
  return cube;
}

std::vector<double> bruteForceIrradiance(const core::EnvironmentMap& cube,
                                         const std::vector<glm::vec3>& normals) {
  const int n = cube.cubeSize();
  const auto texels = cubeTexels(n);
  std::vector<glm::dvec3> radiance(texels.size());
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        radiance[(std::size_t(f) * n + j) * n + i] =
            glm::dvec3(cube.faces[f].at(i, j)) *
            texels[(std::size_t(f) * n + j) * n + i].solidAngle;
  std::vector<double> out(normals.size() * 3, 0.0);
  parallelFor(normals.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t v = b; v < e; ++v) {
      const glm::dvec3 nv(normals[v]);
      glm::dvec3 sum(0.0);
      for (std::size_t t = 0; t < texels.size(); ++t) {
        const double c = glm::dot(nv, texels[t].d);
        if (c > 0) sum += c * radiance[t];
      }
      for (int c = 0; c < 3; ++c) out[v * 3 + c] = sum[c];
    }
  });
  return out;
}

core::Expected<std::vector<double>> referenceShadowedTransfer(
    const bake::MeshObject& mesh, int order, int rays, std::uint64_t seed,
    const std::vector<bake::MeshObject>& occluders) {
  auto scene = sceneOf(mesh, occluders);
  if (!scene) return scene.status();
  const auto base = bake::sphericalFibonacci(rays);
  const int count = core::shCount(order);
  std::vector<double> out(mesh.positions.size() * count, 0.0);
  const double rho = (mesh.albedo.x + mesh.albedo.y + mesh.albedo.z) / 3.0;
  const double weight = rho / M_PI * 4.0 * M_PI / rays;
  const auto offsets = offsetDirections(mesh);
  parallelFor(mesh.positions.size(), [&](std::size_t b, std::size_t e) {
    std::vector<glm::vec3> dirs;
    std::vector<glm::dvec3> ddirs;
    std::vector<std::uint8_t> hit;
    std::vector<double> y(count);
    for (std::size_t v = b; v < e; ++v) {
      const glm::dvec3 nv(mesh.normals[v]);
      if (glm::length(nv) < 0.5) continue;
      // A rotation keyed on a different stream than bakePrt's (object ~0): another sample set.
      const glm::dmat3 rot =
          bake::vertexRotation(seed ^ 0x9E3779B97F4A7C15ull, 0xFFFFFFFFu, std::uint32_t(v));
      dirs.clear();
      ddirs.clear();
      for (const auto& d0 : base) {
        const glm::dvec3 d = rot * d0;
        if (glm::dot(d, nv) > 0) dirs.push_back(glm::vec3(d)), ddirs.push_back(d);
      }
      hit.assign(dirs.size(), 0);
      const glm::vec3 origin = bake::offsetRayOrigin(mesh.positions[v], offsets[v]);
      scene->occludedBatch(origin, dirs.data(), dirs.size(), hit.data(), bake::RayQuery::kStream);
      double* row = &out[v * count];
      for (std::size_t k = 0; k < dirs.size(); ++k) {
        if (hit[k]) continue;
        core::shEvaluate(order, ddirs[k], y.data());
        const double c = glm::dot(ddirs[k], nv) * weight;
        for (int i = 0; i < count; ++i) row[i] += c * y[i];
      }
    }
  });
  return out;
}

core::Expected<bake::WaveletObjectTransport> bakeWaveletRows(const BenchMeshEntry& entry, int n,
                                                             int raysPerTexel, int bits,
                                                             bool keepTexelRows, int threads) {
  std::vector<bake::MeshObject> objects = {entry.mesh};
  objects.insert(objects.end(), entry.occluders.begin(), entry.occluders.end());
  bake::WaveletBakeSettings s;
  s.cubeSize = n;
  s.raysPerTexel = raysPerTexel;
  s.bits = bits;
  s.threads = threads;
  s.heroObjects = {entry.mesh.name};
  s.keepTexelRows = keepTexelRows;
  auto baked = bake::bakeWaveletTransport(objects, s);
  if (!baked) return baked.status();
  if (baked->size() != 1) return core::Status::internal("wavelet bake returned no hero rows");
  return std::move(baked->front());
}

std::vector<double> denseWaveletProduct(const std::vector<float>& rows, std::size_t count, int n,
                                        const core::EnvironmentMap& cube, const glm::vec3& albedo) {
  const std::size_t lights = 6 * std::size_t(n) * n;
  std::vector<glm::dvec3> light(lights);
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        light[(std::size_t(f) * n + j) * n + i] = glm::dvec3(cube.faces[f].at(i, j));
  std::vector<double> out(count * 3, 0.0);
  for (std::size_t v = 0; v < count; ++v) {
    glm::dvec3 sum(0.0);
    const float* row = &rows[v * lights];
    for (std::size_t t = 0; t < lights; ++t) sum += double(row[t]) * light[t];
    for (int c = 0; c < 3; ++c) out[v * 3 + c] = albedo[c] * sum[c];
  }
  return out;
}

}  // namespace penumbra::bench
