// Cube-map Haar wavelets: one non-standard 2D Haar tree per face (Ng, Ramamoorthi & Hanrahan 2003),
// with support areas for area-weighted term selection.
#include <penumbra/core/haar2d.h>
#include <penumbra/core/wavelet_cube.h>

#include <string>

namespace penumbra::core {

namespace {
template <typename T, typename Fn>
void perFace(T* cube, int n, Fn fn) {
  const std::size_t face = std::size_t(n) * std::size_t(n);
  for (int f = 0; f < 6; ++f) fn(cube + f * face, n);
}
}  // namespace

void cubeHaarForward(float* cube, int n) {
  perFace(cube, n, [](float* p, int m) { haarForward2d(p, m); });
}
void cubeHaarForward(double* cube, int n) {
  perFace(cube, n, [](double* p, int m) { haarForward2d(p, m); });
}
void cubeHaarInverse(float* cube, int n) {
  perFace(cube, n, [](float* p, int m) { haarInverse2d(p, m); });
}
void cubeHaarInverse(double* cube, int n) {
  perFace(cube, n, [](double* p, int m) { haarInverse2d(p, m); });
}

Expected<CubeWaveletsRgb> cubeHaarForwardRgb(const EnvironmentMap& cube) {
  if (cube.kind != EnvironmentMap::Kind::kCube)
    return Status::invalid("wavelet lighting needs a cube map; '" + cube.source +
                           "' is equirect (resample it with equirectToCube)");
  const int n = cube.cubeSize();
  if (!isHaarSize(n))
    return Status::invalid("cube map '" + cube.source + "' has faces of " + std::to_string(n) +
                           " texels; Haar wavelets need a power of two in 1..1024");
  for (const ImageRgb& f : cube.faces)
    if (f.width != n || f.height != n || f.rgb.size() != std::size_t(n) * n * 3)
      return Status::invalid("cube map '" + cube.source + "' has faces of unequal size");
  const std::size_t faceTexels = std::size_t(n) * n;
  CubeWaveletsRgb out;
  out.n = n;
  std::vector<double> plane(faceTexels);
  std::vector<float>* dst[3] = {&out.r, &out.g, &out.b};
  for (auto* d : dst) d->resize(cubeWaveletCount(n));
  for (int f = 0; f < 6; ++f) {
    const std::vector<float>& src = cube.faces[f].rgb;
    for (int c = 0; c < 3; ++c) {
      for (std::size_t t = 0; t < faceTexels; ++t) plane[t] = src[t * 3 + c];
      haarForward2d(plane.data(), n);
      float* o = dst[c]->data() + f * faceTexels;
      for (std::size_t t = 0; t < faceTexels; ++t) o[t] = float(plane[t]);
    }
  }
  return out;
}

std::vector<float> cubeSupportTexels(int n) {
  const std::size_t face = std::size_t(n) * n;
  std::vector<float> out(6 * face);
  for (std::size_t k = 0; k < face; ++k) {
    const float a = float(haarSupportTexels(n, int(k)));
    for (int f = 0; f < 6; ++f) out[f * face + k] = a;
  }
  return out;
}

std::vector<double> cubeSupportSolidAngles(int n) {
  // Summed-area table of texel solid angles: each support is a square, so its solid angle is four
  // lookups, and the whole table costs O(N²).
  const std::size_t w = std::size_t(n) + 1;
  std::vector<double> sat(w * w, 0.0);
  const auto table = cubeFaceSolidAngles(n);
  const double* dOmega = table->data();
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      sat[(j + 1) * w + (i + 1)] = dOmega[std::size_t(j) * n + i] + sat[j * w + (i + 1)] +
                                   sat[(j + 1) * w + i] - sat[j * w + i];
  const std::size_t face = std::size_t(n) * n;
  std::vector<double> out(6 * face);
  for (std::size_t k = 0; k < face; ++k) {
    const HaarSupport s = haarSupport(n, int(k));
    const std::size_t x0 = s.x0, y0 = s.y0, x1 = s.x0 + s.size, y1 = s.y0 + s.size;
    const double a = sat[y1 * w + x1] - sat[y0 * w + x1] - sat[y1 * w + x0] + sat[y0 * w + x0];
    for (int f = 0; f < 6; ++f) out[f * face + k] = a;
  }
  return out;
}

}  // namespace penumbra::core
