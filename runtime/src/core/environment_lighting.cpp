// The one map → lighting routine (environment_lighting.h): radiance SH by projection (Ramamoorthi &
// Hanrahan 2001), the auto window against ringing, ∫|L|² for the spectrum, and the radiance cube
// that every all-frequency lighting (Ng, Ramamoorthi & Hanrahan 2003) is resampled from.
#include <penumbra/core/environment_lighting.h>

#include <penumbra/core/haar2d.h>
#include <penumbra/core/sh.h>
#include <penumbra/core/sh_projection.h>

#include "parallel_rows.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace penumbra::core {
namespace {

bool finiteImage(const ImageRgb& img) {
  for (float v : img.rgb)
    if (!std::isfinite(v)) return false;
  return true;
}

bool finite(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Σ_texels |L|²·ΔΩ in double, rows in order.
double squaredIntegral(const EnvironmentMap& env) {
  double sum = 0;
  if (env.kind == EnvironmentMap::Kind::kEquirect) {
    const ImageRgb& im = env.equirect;
    for (int j = 0; j < im.height; ++j) {
      double row = 0;
      for (int i = 0; i < im.width; ++i) {
        const float* p = &im.rgb[(std::size_t(j) * im.width + i) * 3];
        const double e = double(p[0]) * p[0] + double(p[1]) * p[1] + double(p[2]) * p[2];
        if (e != 0) row += e * equirectTexelSolidAngle(env.mapping, im.width, im.height, i, j);
      }
      sum += row;
    }
    return sum;
  }
  const int n = env.cubeSize();
  const auto table = cubeFaceSolidAngles(n);
  const double* dOmega = table->data();
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const float* p = &env.faces[f].rgb[(std::size_t(j) * n + i) * 3];
        const double e = double(p[0]) * p[0] + double(p[1]) * p[1] + double(p[2]) * p[2];
        if (e != 0) sum += e * dOmega[std::size_t(j) * n + i];
      }
  return sum;
}

EnvironmentMap emptyCube(int n, const std::string& source) {
  EnvironmentMap cube;
  cube.kind = EnvironmentMap::Kind::kCube;
  cube.source = source;
  for (ImageRgb& f : cube.faces) f = ImageRgb(n, n);
  return cube;
}

// Splat every source texel whole into the cube texel its centre falls in: ∫L is kept exactly
// and a one-texel light stays one texel (bilinear resampling would miss or smear it). Only used
// when every source texel is smaller than every cube texel, so no cube texel is left empty.
EnvironmentMap splatEquirectToCube(const EnvironmentMap& env, int n) {
  const ImageRgb& im = env.equirect;
  std::vector<double> acc(std::size_t(6) * n * n * 3, 0.0);
  for (int j = 0; j < im.height; ++j)
    for (int i = 0; i < im.width; ++i) {
      const float* p = &im.rgb[(std::size_t(j) * im.width + i) * 3];
      if (p[0] == 0 && p[1] == 0 && p[2] == 0) continue;
      const glm::dvec3 d = equirectTexelDirection(env.mapping, im.width, im.height, i, j);
      const double w = equirectTexelSolidAngle(env.mapping, im.width, im.height, i, j);
      double u = 0, v = 0;
      const int f = int(cubeFaceOf(d, &u, &v));
      const int x = std::clamp(int(std::floor((u + 1) * 0.5 * n)), 0, n - 1);
      const int y = std::clamp(int(std::floor((v + 1) * 0.5 * n)), 0, n - 1);
      double* a = &acc[(std::size_t(f) * n * n + std::size_t(y) * n + x) * 3];
      for (int c = 0; c < 3; ++c) a[c] += double(p[c]) * w;
    }
  EnvironmentMap cube = emptyCube(n, env.source);
  for (int f = 0; f < 6; ++f)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const double inv = 1.0 / cubeTexelSolidAngle(n, x, y);
        const double* a = &acc[(std::size_t(f) * n * n + std::size_t(y) * n + x) * 3];
        float* o = &cube.faces[f].rgb[(std::size_t(y) * n + x) * 3];
        for (int c = 0; c < 3; ++c) o[c] = float(a[c] * inv);
      }
  return cube;
}

// The radiance cube of a map (environment_lighting.h's rules).
EnvironmentMap radianceCube(const EnvironmentMap& env, int n) {
  if (env.kind == EnvironmentMap::Kind::kCube) return lightingCube(env, n, glm::dmat3(1.0));
  const ImageRgb& im = env.equirect;
  double maxSource = 0;
  for (int j = 0; j < im.height; ++j)
    maxSource = std::max(
        maxSource, equirectTexelSolidAngle(env.mapping, im.width, im.height, im.width / 2, j));
  if (maxSource <= 0.5 * cubeTexelSolidAngle(n, 0, 0)) return splatEquirectToCube(env, n);
  return equirectToCube(env, n, 4);
}

// Nearest texel of a cube map in direction d.
const float* cubeTexelAt(const EnvironmentMap& cube, const glm::dvec3& d) {
  const int n = cube.cubeSize();
  double u = 0, v = 0;
  const int f = int(cubeFaceOf(d, &u, &v));
  const int x = std::clamp(int(std::floor((u + 1) * 0.5 * n)), 0, n - 1);
  const int y = std::clamp(int(std::floor((v + 1) * 0.5 * n)), 0, n - 1);
  return &cube.faces[f].rgb[(std::size_t(y) * n + x) * 3];
}

}  // namespace

EnvironmentMap lightingCube(const EnvironmentMap& src, int n, const glm::dmat3& rotation) {
  const int s = src.cubeSize();
  const bool identity = rotation == glm::dmat3(1.0);
  if (identity && n == s) return src;
  EnvironmentMap cube = emptyCube(n, src.source);
  if (identity && s % n == 0) {
    const int k = s / n;
    const auto fine = cubeFaceSolidAngles(s), coarse = cubeFaceSolidAngles(n);
    detail::forEachBlock(std::size_t(6) * n, 0, [&](std::size_t row) {
      const int f = int(row / std::size_t(n)), y = int(row % std::size_t(n));
      for (int x = 0; x < n; ++x) {
        double acc[3] = {0, 0, 0};
        for (int b = 0; b < k; ++b)
          for (int a = 0; a < k; ++a) {
            const int sx = x * k + a, sy = y * k + b;
            const double w = (*fine)[std::size_t(sy) * s + sx];
            const float* p = &src.faces[f].rgb[(std::size_t(sy) * s + sx) * 3];
            for (int c = 0; c < 3; ++c) acc[c] += double(p[c]) * w;
          }
        const double inv = 1.0 / (*coarse)[std::size_t(y) * n + x];
        cube.faces[f].set(x, y, glm::vec3(acc[0] * inv, acc[1] * inv, acc[2] * inv));
      }
    });
    return cube;
  }
  // Each sample weighted by the solid angle of its cell, (1 + u² + v²)^(−3/2): the texel gets the
  // solid-angle mean of L, as the identity path's box does, not the mean over face coordinates.
  const int ss = std::max(2, 2 * s / n);
  const glm::dmat3 mapFromWorld = glm::transpose(rotation);
  detail::forEachBlock(std::size_t(6) * n, 0, [&](std::size_t row) {
    const int f = int(row / std::size_t(n)), y = int(row % std::size_t(n));
    for (int x = 0; x < n; ++x) {
      double acc[3] = {0, 0, 0}, weight = 0;
      for (int b = 0; b < ss; ++b) {
        const double v = 2.0 * (y + (b + 0.5) / ss) / n - 1.0;
        for (int a = 0; a < ss; ++a) {
          const double u = 2.0 * (x + (a + 0.5) / ss) / n - 1.0;
          const double r2 = 1.0 + u * u + v * v;
          const double w = 1.0 / (r2 * std::sqrt(r2));
          const float* p =
              cubeTexelAt(src, mapFromWorld * cubeDirection(static_cast<CubeFace>(f), u, v));
          for (int c = 0; c < 3; ++c) acc[c] += w * p[c];
          weight += w;
        }
      }
      const double inv = 1.0 / weight;
      cube.faces[f].set(x, y, glm::vec3(acc[0] * inv, acc[1] * inv, acc[2] * inv));
    }
  });
  return cube;
}

Expected<EnvironmentLighting> computeEnvironmentLighting(const EnvironmentMap& map,
                                                         const EnvironmentLightingSettings& s) {
  const std::string name = map.source.empty() ? std::string("environment") : map.source;
  if (s.order < 1 || s.order > kMaxShOrder)
    return Status::invalid(name + ": SH order " + std::to_string(s.order) + " outside 1.." +
                           std::to_string(kMaxShOrder));
  if (!isHaarSize(s.cubeFaceSize))
    return Status::invalid(name + ": cube face size " + std::to_string(s.cubeFaceSize) +
                           " is not a power of two in 1..1024");
  if (map.kind == EnvironmentMap::Kind::kEquirect) {
    if (map.equirect.empty()) return Status::invalid(name + ": empty environment map");
    if (!finiteImage(map.equirect))
      return Status::invalid(name + ": non-finite texels in the environment map");
  } else {
    if (map.faces[0].empty()) return Status::invalid(name + ": empty cube map");
    for (const ImageRgb& f : map.faces)
      if (f.width != map.cubeSize() || f.height != map.cubeSize() || !finiteImage(f))
        return Status::invalid(name + ": cube faces unequal, non-square or non-finite");
  }

  if (s.radianceOrder < s.order || s.radianceOrder > kMaxShOrder)
    return Status::invalid(name + ": radiance order " + std::to_string(s.radianceOrder) +
                           " outside " + std::to_string(s.order) + ".." +
                           std::to_string(kMaxShOrder));

  EnvironmentLighting out;
  out.order = s.order;
  out.radianceOrder = s.radianceOrder;
  out.radiance = projectEnvironment(map, s.radianceOrder, nullptr, s.threads);
  out.radiance.resize(std::size_t(shCount(kMaxShOrder)), glm::dvec3(0.0));
  for (const glm::dvec3& c : out.radiance)
    if (!finite(c))
      return Status::invalid(name + ": SH projection overflowed (radiance too large)");
  out.totalEnergy = squaredIntegral(map);
  if (!std::isfinite(out.totalEnergy))
    return Status::invalid(name + ": ∫|L|² overflowed (radiance too large)");
  const std::vector<glm::dvec3> head(out.radiance.begin(), out.radiance.begin() + shCount(s.order));
  out.window = chooseShWindow(s.window, s.order, head);
  out.windowed = head;
  for (std::size_t i = 0; i < head.size(); ++i)
    out.windowed[i] *= out.window.factors[std::size_t(shBand(int(i)))];
  out.cube = radianceCube(map, s.cubeFaceSize);
  for (const ImageRgb& f : out.cube.faces)
    if (!finiteImage(f)) return Status::invalid(name + ": radiance cube overflowed");
  return out;
}

Expected<EnvironmentLighting> environmentLightingFromSh(int order,
                                                        const std::vector<glm::dvec3>& radiance,
                                                        int cubeFaceSize) {
  if (order < 1 || order > kMaxShOrder || radiance.size() != std::size_t(shCount(order)))
    return Status::invalid("SH lighting: " + std::to_string(radiance.size()) +
                           " coefficients; expected order² for an order in 1..8");
  if (!isHaarSize(cubeFaceSize))
    return Status::invalid("SH lighting: cube face size " + std::to_string(cubeFaceSize) +
                           " is not a power of two in 1..1024");
  EnvironmentLighting out;
  out.order = order;
  out.radiance.assign(std::size_t(shCount(kMaxShOrder)), glm::dvec3(0.0));
  for (std::size_t i = 0; i < radiance.size(); ++i) {
    if (!finite(radiance[i])) return Status::invalid("SH lighting: non-finite coefficient");
    out.radiance[i] = radiance[i];
    out.totalEnergy += glm::dot(radiance[i], radiance[i]);
  }
  out.window.mode = out.window.shape = ShWindow::kNone;
  out.window.factors.assign(std::size_t(order), 1.0);
  out.windowed = radiance;
  const int n = cubeFaceSize;
  out.cube = emptyCube(n, "SH");
  std::vector<double> y(std::size_t(shCount(order)));
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        shEvaluate(order, cubeTexelDirection(static_cast<CubeFace>(f), n, i, j), y.data());
        glm::dvec3 c(0.0);
        for (std::size_t k = 0; k < y.size(); ++k) c += y[k] * radiance[k];
        out.cube.faces[f].set(i, j, glm::vec3(glm::max(c, glm::dvec3(0.0))));
      }
  return out;
}

int defaultCubeFaceSize(int maxWaveletFaceSize) {
  return std::min(1024, std::max(64, 2 * maxWaveletFaceSize));
}

Status validateEnvironmentLighting(const EnvironmentLighting& l) {
  const std::string name = "environment '" + l.name + "'";
  if (l.order < 1 || l.order > kMaxShOrder)
    return Status::invalid(name + ": SH order " + std::to_string(l.order) + " outside 1..8");
  if (l.radiance.size() != std::size_t(shCount(kMaxShOrder)))
    return Status::invalid(name + ": " + std::to_string(l.radiance.size()) +
                           " radiance coefficients, expected 64");
  if (l.windowed.size() != std::size_t(shCount(l.order)) ||
      l.window.factors.size() != std::size_t(l.order))
    return Status::invalid(name + ": windowed SH or window factors do not match order " +
                           std::to_string(l.order));
  for (const glm::dvec3& c : l.radiance)
    if (!finite(c)) return Status::invalid(name + ": non-finite radiance coefficient");
  for (double w : l.window.factors)
    if (!(w >= 0.0 && w <= 1.0)) return Status::invalid(name + ": window factor outside [0, 1]");
  for (std::size_t i = 0; i < l.windowed.size(); ++i) {
    const glm::dvec3 want = l.radiance[i] * l.window.factors[std::size_t(shBand(int(i)))];
    for (int c = 0; c < 3; ++c) {
      const double tol = 1e-12 * std::max(1.0, std::abs(want[c]));
      if (!(std::abs(l.windowed[i][c] - want[c]) <= tol))
        return Status::invalid(name + ": windowed coefficient " + std::to_string(i) +
                               " is not radiance × window factor");
    }
  }
  if (!(l.totalEnergy >= 0.0) || !std::isfinite(l.totalEnergy))
    return Status::invalid(name + ": total energy is negative or not finite");
  if (l.cube.kind != EnvironmentMap::Kind::kCube || !isHaarSize(l.cube.cubeSize()))
    return Status::invalid(name + ": radiance cube face size is not a power of two in 1..1024");
  for (const ImageRgb& f : l.cube.faces)
    if (f.width != l.cube.cubeSize() || f.height != f.width || !finiteImage(f))
      return Status::invalid(name + ": radiance cube faces unequal or non-finite");
  return Status::ok();
}

}  // namespace penumbra::core
