// LightingSpectrum: SH band energies by Parseval (Ramamoorthi & Hanrahan 2001's A_l attenuation
// for diffuse exit radiance) and Haar coefficient energies in selection order (Ng et al. 2003).
#include <penumbra/core/haar2d.h>
#include <penumbra/core/sh.h>
#include <penumbra/core/sh_projection.h>
#include <penumbra/runtime/lighting_spectrum.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <string>

namespace penumbra::runtime {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxTailBand = 65535;

bool finiteImage(const core::ImageRgb& img) {
  for (float v : img.rgb)
    if (!std::isfinite(v)) return false;
  return true;
}

// Σ_texels |L|²·ΔΩ in double, rows in order.
double squaredIntegral(const core::EnvironmentMap& env) {
  double sum = 0;
  if (env.kind == core::EnvironmentMap::Kind::kEquirect) {
    const core::ImageRgb& im = env.equirect;
    for (int j = 0; j < im.height; ++j) {
      double row = 0;
      for (int i = 0; i < im.width; ++i) {
        const float* p = &im.rgb[(std::size_t(j) * im.width + i) * 3];
        const double e = double(p[0]) * p[0] + double(p[1]) * p[1] + double(p[2]) * p[2];
        if (e != 0)
          row += e * core::equirectTexelSolidAngle(env.mapping, im.width, im.height, i, j);
      }
      sum += row;
    }
  } else {
    const int n = env.cubeSize();
    for (int f = 0; f < 6; ++f)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const float* p = &env.faces[f].rgb[(std::size_t(j) * n + i) * 3];
          const double e = double(p[0]) * p[0] + double(p[1]) * p[1] + double(p[2]) * p[2];
          if (e != 0) sum += e * core::cubeTexelSolidAngle(n, i, j);
        }
  }
  return sum;
}

// Splat every source texel whole into the cube texel its centre falls in: ∫L is kept exactly
// and a one-texel light stays one texel (bilinear resampling would miss or smear it). Only used
// when every source texel is smaller than every cube texel, so no cube texel is left empty.
core::EnvironmentMap splatEquirectToCube(const core::EnvironmentMap& env, int n) {
  const core::ImageRgb& im = env.equirect;
  std::vector<double> acc(core::cubeWaveletCount(n) * 3, 0.0);
  for (int j = 0; j < im.height; ++j)
    for (int i = 0; i < im.width; ++i) {
      const float* p = &im.rgb[(std::size_t(j) * im.width + i) * 3];
      if (p[0] == 0 && p[1] == 0 && p[2] == 0) continue;
      const glm::dvec3 d = core::equirectTexelDirection(env.mapping, im.width, im.height, i, j);
      const double w = core::equirectTexelSolidAngle(env.mapping, im.width, im.height, i, j);
      double u = 0, v = 0;
      const int f = int(core::cubeFaceOf(d, &u, &v));
      const int x = std::clamp(int(std::floor((u + 1) * 0.5 * n)), 0, n - 1);
      const int y = std::clamp(int(std::floor((v + 1) * 0.5 * n)), 0, n - 1);
      double* a = &acc[(std::size_t(f) * n * n + std::size_t(y) * n + x) * 3];
      for (int c = 0; c < 3; ++c) a[c] += double(p[c]) * w;
    }
  core::EnvironmentMap cube;
  cube.kind = core::EnvironmentMap::Kind::kCube;
  cube.source = env.source;
  for (int f = 0; f < 6; ++f) {
    cube.faces[f] = core::ImageRgb(n, n);
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const double inv = 1.0 / core::cubeTexelSolidAngle(n, x, y);
        const double* a = &acc[(std::size_t(f) * n * n + std::size_t(y) * n + x) * 3];
        float* o = &cube.faces[f].rgb[(std::size_t(y) * n + x) * 3];
        for (int c = 0; c < 3; ++c) o[c] = float(a[c] * inv);
      }
  }
  return cube;
}

core::EnvironmentMap lightingCube(const core::EnvironmentMap& env, int n) {
  if (env.kind == core::EnvironmentMap::Kind::kCube) {
    if (env.cubeSize() == n) return env;
    const int s = env.cubeSize();
    return lightingCube(core::cubeToEquirect(env, 4 * s, 2 * s, 2), n);
  }
  const core::ImageRgb& im = env.equirect;
  double maxSource = 0;
  for (int j = 0; j < im.height; ++j)
    maxSource = std::max(maxSource, core::equirectTexelSolidAngle(env.mapping, im.width, im.height,
                                                                  im.width / 2, j));
  if (maxSource <= 0.5 * core::cubeTexelSolidAngle(n, 0, 0)) return splatEquirectToCube(env, n);
  return core::equirectToCube(env, n, 4);
}

std::uint64_t fnv(std::uint64_t h, const void* data, std::size_t bytes) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < bytes; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace

core::Expected<LightingSpectrum> LightingSpectrum::compute(const core::EnvironmentMap& env,
                                                           const LightingSpectrumOptions& o) {
  const std::string name = env.source.empty() ? std::string("lighting") : env.source;
  if (o.maxShOrder < 1 || o.maxShOrder > 8)
    return core::Status::invalid(name + ": SH order " + std::to_string(o.maxShOrder) +
                                 " outside 1..8");
  if (!core::isHaarSize(o.waveletFaceSize))
    return core::Status::invalid(name + ": wavelet face size " + std::to_string(o.waveletFaceSize) +
                                 " is not a power of two in 1..1024");
  if (o.priority == core::WaveletPriority::kTransport)
    return core::Status::invalid(
        name + ": the transport priority is per object; use kArea or kUnweighted");
  if (env.kind == core::EnvironmentMap::Kind::kEquirect) {
    if (env.equirect.empty()) return core::Status::invalid(name + ": empty environment map");
    if (!finiteImage(env.equirect))
      return core::Status::invalid(name + ": non-finite texels in the environment map");
  } else {
    if (env.faces[0].empty()) return core::Status::invalid(name + ": empty cube map");
    for (const auto& f : env.faces)
      if (f.width != env.cubeSize() || f.height != env.cubeSize() || !finiteImage(f))
        return core::Status::invalid(name + ": cube faces unequal, non-square or non-finite");
  }

  LightingSpectrum s;
  // ---- SH: Parseval on the map itself ----
  const int n8 = o.maxShOrder;
  const std::vector<glm::dvec3> coeffs = core::projectEnvironment(env, n8, nullptr, o.threads);
  s.bandEnergy_.assign(std::size_t(n8), 0.0);
  for (int i = 0; i < n8 * n8; ++i) {
    const glm::dvec3& c = coeffs[std::size_t(i)];
    s.bandEnergy_[std::size_t(core::shBand(i))] += c.x * c.x + c.y * c.y + c.z * c.z;
  }
  s.total_ = squaredIntegral(env);

  // a_l = A_l/π by the ratio recurrence of sh_irradiance.h's closed form (even l >= 2:
  // a_l = 2(−1)^(l/2−1)/((l+2)(l−1)) · g_l, g_l = C(l, l/2)/2^l, g_{l+2} = g_l (l+1)/(l+2)).
  auto attenuation = [](int l, double g) {
    if (l == 0) return 1.0;
    if (l == 1) return 2.0 / 3.0;
    if (l % 2 == 1) return 0.0;
    const double sign = ((l / 2 - 1) % 2 == 0) ? 1.0 : -1.0;
    return 2.0 * sign / (double(l + 2) * double(l - 1)) * g;
  };
  std::vector<double> a2(static_cast<std::size_t>(n8));
  double g = 1.0;  // g_0
  for (int l = 0; l < n8; ++l) {
    if (l >= 2 && l % 2 == 0) g *= double(l - 1) / double(l);  // g_l from g_{l−2}
    const double a = attenuation(l, g);
    a2[std::size_t(l)] = a * a;
  }
  // White tail beyond the measured bands: E_l = c(2l+1), c from the last two bands.
  double measured = 0;
  for (double e : s.bandEnergy_) measured += e;
  const double residual = std::max(0.0, s.total_ - measured);
  double tail = 0;
  if (residual > 0) {
    double c = 0;
    if (n8 >= 2)
      c = (s.bandEnergy_[std::size_t(n8 - 2)] + s.bandEnergy_[std::size_t(n8 - 1)]) /
          double(4 * n8 - 4);
    else
      c = s.bandEnergy_[0];
    // Last band L with c((L+1)² − n8²) >= residual; capped (then c is raised to fit).
    double lastBand =
        c > 0 ? std::ceil(std::sqrt(residual / c + double(n8) * n8) - 1.0) : double(n8);
    if (lastBand > kMaxTailBand) lastBand = kMaxTailBand;
    const int last = std::max(n8, int(lastBand));
    const double span = (double(last) + 1) * (double(last) + 1) - double(n8) * n8;
    if (c <= 0 || c * span < residual) c = residual / span;
    double gl = g, left = residual;
    for (int l = n8; l <= last && left > 0; ++l) {
      if (l >= 2 && l % 2 == 0) gl *= double(l - 1) / double(l);
      const double e = std::min(left, c * double(2 * l + 1));
      left -= e;
      const double a = attenuation(l, gl);
      tail += a * a * e;
    }
    s.tailLevel_ = c;
  }
  s.diffuseTail_.assign(std::size_t(n8) + 1, 0.0);
  s.diffuseTail_[std::size_t(n8)] = tail;
  for (int l = n8 - 1; l >= 0; --l)
    s.diffuseTail_[std::size_t(l)] =
        s.diffuseTail_[std::size_t(l) + 1] + a2[std::size_t(l)] * s.bandEnergy_[std::size_t(l)];

  // ---- wavelets ----
  const int n = o.waveletFaceSize;
  s.priority_ = o.priority;
  s.cube_ = lightingCube(env, n);
  auto wav = core::cubeHaarForwardRgb(s.cube_);
  if (!wav) return wav.status();
  s.wavelets_ = std::move(*wav);
  const std::size_t lights = s.wavelets_.count();
  const std::vector<float> area = core::cubeSupportTexels(n);
  const std::vector<double> omega = core::cubeSupportSolidAngles(n);
  std::vector<float> priority;
  core::waveletPriorities(s.wavelets_, o.priority, area.data(), priority);
  s.order_.resize(lights);
  std::iota(s.order_.begin(), s.order_.end(), 0u);
  std::sort(s.order_.begin(), s.order_.end(), [&](std::uint32_t x, std::uint32_t y) {
    return priority[x] != priority[y] ? priority[x] > priority[y] : x < y;
  });
  s.orderedEnergy_.resize(lights);
  s.nonZeroTerms_ = 0;
  for (std::size_t i = 0; i < lights; ++i) {
    const std::uint32_t j = s.order_[i];
    const double r = s.wavelets_.r[j], gg = s.wavelets_.g[j], b = s.wavelets_.b[j];
    s.orderedEnergy_[i] = r * r + gg * gg + b * b;
    if (priority[j] > 0) ++s.nonZeroTerms_;
  }
  const std::size_t maxTerms = std::min(o.maxTerms, lights);
  std::vector<double> suffix(lights + 1, 0.0);
  for (std::size_t i = lights; i-- > 0;) {
    const std::uint32_t j = s.order_[i];
    suffix[i] = suffix[i + 1] + s.orderedEnergy_[i] * (omega[j] / double(area[j]));
  }
  s.waveletTotal_ = suffix[0];
  s.residual_.assign(suffix.begin(), suffix.begin() + std::ptrdiff_t(maxTerms) + 1);

  std::uint64_t h = 1469598103934665603ull;
  h = fnv(h, &s.total_, sizeof s.total_);
  h = fnv(h, s.bandEnergy_.data(), s.bandEnergy_.size() * sizeof(double));
  h = fnv(h, &s.waveletTotal_, sizeof s.waveletTotal_);
  h = fnv(h, s.wavelets_.r.data(), lights * sizeof(float));
  h = fnv(h, s.wavelets_.g.data(), lights * sizeof(float));
  h = fnv(h, s.wavelets_.b.data(), lights * sizeof(float));
  const int pr = int(o.priority);
  h = fnv(h, &pr, sizeof pr);
  h = fnv(h, &maxTerms, sizeof maxTerms);
  s.fingerprint_ = h == 0 ? 1 : h;  // 0 means "no cache" in PathState
  return s;
}

double LightingSpectrum::shResidualEnergy(int order) const {
  double e = total_;
  for (int l = 0; l < order && l < maxShOrder(); ++l) e -= bandEnergy_[std::size_t(l)];
  return std::max(0.0, e);
}

double LightingSpectrum::shLightingError(int order) const {
  return total_ > 0 ? std::sqrt(shResidualEnergy(order) / total_) : 0.0;
}

double LightingSpectrum::shDiffuseError(int order) const {
  const int n = std::clamp(order, 0, maxShOrder());
  const double den = diffuseTail_[0];
  return den > 0 ? std::sqrt(diffuseTail_[std::size_t(n)] / den) : 0.0;
}

double LightingSpectrum::waveletResidualEnergy(std::size_t k) const {
  return residual_[std::min(k, residual_.size() - 1)];
}

double LightingSpectrum::waveletLightingError(std::size_t k) const {
  return waveletTotal_ > 0 ? std::sqrt(waveletResidualEnergy(k) / waveletTotal_) : 0.0;
}

}  // namespace penumbra::runtime
