// Frequency content of one distant lighting, measured once per lighting change (never per object
// per frame): how much of its energy an SH order or k Haar wavelet terms miss. The input of
// runtime/path_choice.h; docs/PATH_CHOICE.md states the error model and its measured factors.
//
// Energies are of RGB radiance, summed over the three channels (radiance² · sr):
//   total           ∫ |L|² dω = Σ_texels |L|²·ΔΩ (exact texel solid angles, environment.h)
//   band l          Σ_m |L_lm|² of the radiance SH (core::projectEnvironment, l = 0..maxOrder−1)
//   SH residual(n)  total − Σ_{l<n} band l     (Parseval: what an order-n projection misses)
// Everything comes from one core::EnvironmentLighting (core/environment_lighting.h): the SH band
// energies from its order-8 radiance SH (rotation invariant), the total from its ∫|L|², and the
// wavelet lighting from core::lightingCube(lighting.cube, N, rotation) — the very cube a relighter
// given wavelets() lights with (N = options.waveletFaceSize), Haar-transformed per face
// (core/wavelet_cube.h), and its terms ordered by the selection priority the relighter will use
// (kUnweighted or kArea, core/wavelet_select.h; ties toward the lower index, so the first k of the
// order are exactly core::selectWaveletTerms' k-set). The Haar basis is orthonormal in texel space,
// so a coefficient's energy in steradian terms is |L̃_j|²·Ω̄_j with Ω̄_j the mean texel solid angle
// over its support:
//   wavelet total     Σ_j |L̃_j|²·Ω̄_j       (≈ ∫|L|² of the cube)
//   wavelet residual(k) Σ_{j not in the first k} |L̃_j|²·Ω̄_j
//
// These are LIGHTING-side errors. A diffuse object low-passes its lighting, so its exit-radiance
// error is smaller; shDiffuseError models that (below), and the path chooser uses the object's
// transport column norms for wavelets when it has them.
#pragma once

#include <penumbra/core/environment.h>
#include <penumbra/core/environment_lighting.h>
#include <penumbra/core/status.h>
#include <penumbra/core/wavelet_cube.h>
#include <penumbra/core/wavelet_select.h>

#include <glm/mat3x3.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace penumbra::runtime {

struct LightingSpectrumOptions {
  int maxShOrder = 8;        // bands 0..maxShOrder−1 measured; 1..8
  int waveletFaceSize = 32;  // N of the lighting cube: must equal the wavelet transports' N
  core::WaveletPriority priority = core::WaveletPriority::kArea;  // kUnweighted or kArea
  std::size_t maxTerms = 4096;  // residual curve length (clamped to 6·N²)
  int threads = 0;              // SH projection threads (0 = all); results do not depend on it
};

class LightingSpectrum {
 public:
  // Of `lighting` rotated by `rotation` (a light at d moves to R·d). Fails (invalid input) on
  // lighting that fails core::validateEnvironmentLighting, a face size that is not a power of two
  // up to the lighting's cube size, an order outside 1..8 or kTransport.
  static core::Expected<LightingSpectrum> compute(const core::EnvironmentLighting& lighting,
                                                  const glm::dmat3& rotation,
                                                  const LightingSpectrumOptions& options = {});
  // Of a map: core::computeEnvironmentLighting (order maxShOrder, no window, cube size N) then
  // the above without rotation. For tools that hold a map rather than a baked environment.
  static core::Expected<LightingSpectrum> compute(const core::EnvironmentMap& env,
                                                  const LightingSpectrumOptions& options = {});

  // ---- SH --------------------------------------------------------------------------------
  int maxShOrder() const { return int(bandEnergy_.size()); }
  double totalEnergy() const { return total_; }
  double bandEnergy(int l) const { return bandEnergy_[std::size_t(l)]; }
  // total − Σ_{l<order} band energy, clamped at 0; order in 0..maxShOrder.
  double shResidualEnergy(int order) const;
  // √(residual / total): relative L2 error of the order-n radiance projection itself.
  double shLightingError(int order) const;
  // Estimated relative L2 error of diffuse EXIT radiance B = (ρ/π)E over all normals of an
  // unshadowed object (the clamped cosine attenuates band l by a_l = A_l/π, sh_irradiance.h):
  //   √( Σ_{l≥n} a_l² E_l / Σ_l a_l² E_l ).
  // Bands ≥ maxShOrder are unknown individually: their residual is spread "white", E_l = c(2l+1)
  // with c the per-(2l+1) level of the last two measured bands, up to the band where the residual
  // is used up (a one-texel light has exactly this spectrum; a smooth map has a tiny residual).
  double shDiffuseError(int order) const;

  // ---- wavelets --------------------------------------------------------------------------
  int waveletFaceSize() const { return wavelets_.n; }
  core::WaveletPriority priority() const { return priority_; }
  std::size_t lights() const { return wavelets_.count(); }
  // Terms in selection order (all lights, zero ones last), and |L̃_j|² (RGB sum, texel units)
  // in that same order, for transport-weighted residuals.
  const std::vector<std::uint32_t>& termOrder() const { return order_; }
  const std::vector<double>& orderedCoefficientEnergy() const { return orderedEnergy_; }
  std::size_t nonZeroTerms() const { return nonZeroTerms_; }
  std::size_t maxTerms() const { return residual_.size() - 1; }
  double waveletTotalEnergy() const { return waveletTotal_; }
  // Residual after the first k terms of termOrder(), k in 0..maxTerms().
  double waveletResidualEnergy(std::size_t k) const;
  double waveletLightingError(std::size_t k) const;  // √(residual(k) / wavelet total)

  // The lighting cube and its Haar coefficients (feed WaveletRelighter::setLightingWavelets, so
  // the relit lighting is the one these estimates describe).
  const core::EnvironmentMap& cube() const { return cube_; }
  const core::CubeWaveletsRgb& wavelets() const { return wavelets_; }

  // A 64-bit hash of the measured numbers: changes when the lighting does, so per-object caches
  // (runtime/path_choice.h) know when to refresh without any global counter.
  std::uint64_t fingerprint() const { return fingerprint_; }

 private:
  std::vector<double> bandEnergy_;
  double total_ = 0;
  double tailLevel_ = 0;             // c of the white tail model
  std::vector<double> diffuseTail_;  // Σ_{l>=n} a_l² E_l for n = 0..maxShOrder (tail included)

  core::WaveletPriority priority_ = core::WaveletPriority::kArea;
  core::EnvironmentMap cube_;
  core::CubeWaveletsRgb wavelets_;
  std::vector<std::uint32_t> order_;
  std::vector<double> orderedEnergy_;
  std::size_t nonZeroTerms_ = 0;
  double waveletTotal_ = 0;
  std::vector<double> residual_;  // k = 0..maxTerms
  std::uint64_t fingerprint_ = 0;
};

}  // namespace penumbra::runtime
