// LightingSpectrum: SH band energies by Parseval on the stored radiance SH (Ramamoorthi & Hanrahan
// 2001's A_l attenuation for diffuse exit radiance) and Haar coefficient energies in selection
// order (Ng et al. 2003).
#include <penumbra/core/haar2d.h>
#include <penumbra/core/hash.h>
#include <penumbra/core/sh.h>
#include <penumbra/runtime/lighting_spectrum.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <mutex>
#include <numeric>
#include <string>

namespace penumbra::runtime {
namespace {

constexpr int kMaxTailBand = 65535;

// The Haar supports' texel counts and solid angles of a face size: fixed per size, so made once
// per process for powers of two up to 1024 (a per-frame spectrum recomputes neither).
struct SupportTables {
  std::vector<float> texels;
  std::vector<double> solidAngles;
};
const SupportTables& supportTables(int n) {
  static std::array<std::once_flag, 11> once;
  static std::array<SupportTables, 11> tables;
  int level = 0;
  while ((1 << level) != n) ++level;  // n is a power of two up to 1024 (checked by the caller)
  std::call_once(once[std::size_t(level)], [&] {
    tables[std::size_t(level)].texels = core::cubeSupportTexels(n);
    tables[std::size_t(level)].solidAngles = core::cubeSupportSolidAngles(n);
  });
  return tables[std::size_t(level)];
}

}  // namespace

core::Expected<LightingSpectrum> LightingSpectrum::compute(const core::EnvironmentMap& env,
                                                           const LightingSpectrumOptions& o) {
  core::EnvironmentLightingSettings settings;
  settings.order = std::clamp(o.maxShOrder, 1, core::kMaxShOrder);
  settings.window = core::ShWindow::kNone;
  settings.cubeFaceSize = o.waveletFaceSize;
  settings.threads = o.threads;
  auto lighting = core::computeEnvironmentLighting(env, settings);
  if (!lighting) return lighting.status();
  lighting->name = env.source;
  return compute(*lighting, glm::dmat3(1.0), o);
}

core::Expected<LightingSpectrum> LightingSpectrum::compute(const core::EnvironmentLighting& l,
                                                           const glm::dmat3& rotation,
                                                           const LightingSpectrumOptions& o) {
  const std::string name = l.name.empty() ? std::string("lighting") : l.name;
  if (o.maxShOrder < 1 || o.maxShOrder > core::kMaxShOrder)
    return core::Status::invalid(name + ": SH order " + std::to_string(o.maxShOrder) +
                                 " outside 1..8");
  if (!core::isHaarSize(o.waveletFaceSize) || o.waveletFaceSize > l.cubeFaceSize())
    return core::Status::invalid(name + ": wavelet face size " + std::to_string(o.waveletFaceSize) +
                                 " is not a power of two up to the lighting cube's " +
                                 std::to_string(l.cubeFaceSize()));
  if (o.priority == core::WaveletPriority::kTransport)
    return core::Status::invalid(
        name + ": the transport priority is per object; use kArea or kUnweighted");
  if (core::Status st = core::validateEnvironmentLighting(l); !st) return st;

  LightingSpectrum s;
  // ---- SH: Parseval on the map itself ----
  // Band energies are rotation invariant: the unrotated radiance SH serve every rotation.
  // Bands the lighting holds (a per-frame capture projects only the ones it lights with); the
  // rest of its energy is the residual the white tail spreads.
  const int n8 = std::min(o.maxShOrder, l.radianceOrder);
  const std::vector<glm::dvec3>& coeffs = l.radiance;
  s.bandEnergy_.assign(std::size_t(n8), 0.0);
  for (int i = 0; i < n8 * n8; ++i) {
    const glm::dvec3& c = coeffs[std::size_t(i)];
    s.bandEnergy_[std::size_t(core::shBand(i))] += c.x * c.x + c.y * c.y + c.z * c.z;
  }
  s.total_ = l.totalEnergy;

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
      // a_l²(2l+1) falls as l⁻⁴ and every later band holds at most the residual: once that bound
      // is below 1e-17 of the tail, the remaining bands cannot change it.
      if (l % 2 == 0 && l > 4 * n8 && a * a * left < 1e-17 * tail) break;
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
  s.cube_ = core::lightingCube(l.cube, n, rotation);
  auto wav = core::cubeHaarForwardRgb(s.cube_);
  if (!wav) return wav.status();
  s.wavelets_ = std::move(*wav);
  const std::size_t lights = s.wavelets_.count();
  const SupportTables& support = supportTables(n);
  const std::vector<float>& area = support.texels;
  const std::vector<double>& omega = support.solidAngles;
  std::vector<float> priority;
  core::waveletPriorities(s.wavelets_, o.priority, area.data(), priority);
  core::orderWaveletTerms(priority, s.order_);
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

  std::uint64_t h = core::kFnv1aOffset;
  h = core::fnv1a64(&s.total_, sizeof s.total_, h);
  h = core::fnv1a64(s.bandEnergy_.data(), s.bandEnergy_.size() * sizeof(double), h);
  h = core::fnv1a64(&s.waveletTotal_, sizeof s.waveletTotal_, h);
  h = core::fnv1a64Words(s.wavelets_.r.data(), lights * sizeof(float), h);
  h = core::fnv1a64Words(s.wavelets_.g.data(), lights * sizeof(float), h);
  h = core::fnv1a64Words(s.wavelets_.b.data(), lights * sizeof(float), h);
  const int pr = int(o.priority);
  h = core::fnv1a64(&pr, sizeof pr, h);
  h = core::fnv1a64(&maxTerms, sizeof maxTerms, h);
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
