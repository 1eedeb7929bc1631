// Environment-map lookups: bilinear filtering in equirect maps (wrapping in azimuth) and within the
// nearest cube face (clamped at face edges; no filtering across seams).
#include <penumbra/core/environment.h>

#include <algorithm>
#include <cmath>

namespace penumbra::core {

std::size_t EnvironmentMap::texels() const {
  if (kind == Kind::kEquirect) return equirect.texels();
  std::size_t n = 0;
  for (const auto& f : faces) n += f.texels();
  return n;
}

namespace {

glm::dvec3 texel(const ImageRgb& img, int x, int y) {
  const float* p = &img.rgb[(std::size_t(y) * std::size_t(img.width) + std::size_t(x)) * 3];
  return {p[0], p[1], p[2]};
}

// Bilinear between columns x0, x1 and rows y0, y1 with weights tx, ty.
glm::dvec3 blend(const ImageRgb& img, int x0, int x1, int y0, int y1, double tx, double ty) {
  const glm::dvec3 top = texel(img, x0, y0) * (1.0 - tx) + texel(img, x1, y0) * tx;
  const glm::dvec3 bottom = texel(img, x0, y1) * (1.0 - tx) + texel(img, x1, y1) * tx;
  return top * (1.0 - ty) + bottom * ty;
}

void clampedPair(double f, int n, int* i0, int* i1, double* t) {
  f = std::clamp(f, 0.0, double(n - 1));
  *i0 = std::min(static_cast<int>(std::floor(f)), n - 1);
  *i1 = std::min(*i0 + 1, n - 1);
  *t = f - *i0;
}

glm::dvec3 sampleEquirect(const EnvironmentMap& env, const glm::dvec3& d) {
  const ImageRgb& img = env.equirect;
  const int w = img.width, h = img.height;
  const glm::dvec2 p = equirectPixelOf(env.mapping, w, h, d);
  int y0, y1, x0, x1;
  double ty, tx;
  if (env.mapping == EquirectMapping::kThreeJs) {
    clampedPair(p.y - 0.5, h, &y0, &y1, &ty);
    const double fx = p.x - 0.5;
    const double fl = std::floor(fx);
    tx = fx - fl;
    x0 = static_cast<int>(((static_cast<long long>(fl) % w) + w) % w);
    x1 = (x0 + 1) % w;
  } else {
    clampedPair(p.y, h, &y0, &y1, &ty);
    if (w == 1) {
      x0 = x1 = 0;
      tx = 0;
    } else {
      // Columns 0 and w−1 are the same meridian: the period is w−1 samples.
      const int period = w - 1;
      const double fl = std::floor(p.x);
      tx = p.x - fl;
      x0 = static_cast<int>(((static_cast<long long>(fl) % period) + period) % period);
      x1 = x0 + 1;
    }
  }
  return blend(img, x0, x1, y0, y1, tx, ty);
}

glm::dvec3 sampleCube(const EnvironmentMap& env, const glm::dvec3& d) {
  double u, v;
  const CubeFace f = cubeFaceOf(d, &u, &v);
  const ImageRgb& img = env.faces[static_cast<int>(f)];
  const int n = img.width;
  int x0, x1, y0, y1;
  double tx, ty;
  clampedPair((u + 1.0) * 0.5 * n - 0.5, n, &x0, &x1, &tx);
  clampedPair((v + 1.0) * 0.5 * n - 0.5, n, &y0, &y1, &ty);
  return blend(img, x0, x1, y0, y1, tx, ty);
}

}  // namespace

glm::dvec3 sampleEnvironment(const EnvironmentMap& env, const glm::dvec3& d) {
  return env.kind == EnvironmentMap::Kind::kEquirect ? sampleEquirect(env, d) : sampleCube(env, d);
}

}  // namespace penumbra::core
