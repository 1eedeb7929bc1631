// Inverse lighting (Marschner & Greenberg, "Inverse Lighting for Photography", 1997): the distant
// lighting x that best explains a linear photo through the photo operator A (photo_operator.h),
// per colour channel, by regularised least squares (regularized_solve.h) with the basis's
// first-order smoothness (lighting_basis.h) and, optionally, non-negative reconstructed radiance.
//
// Quantities: the photo holds linear exit radiance per pixel (what penumbra-render --exr writes);
// x holds the lighting basis's coefficients of radiance L (SH: L_lm, no π; Haar: raw texel
// radiance coefficients), so A·x is the radiance Penumbra renders the model with under x.
#pragma once

#include <penumbra/bake/lighting_basis.h>
#include <penumbra/bake/photo_operator.h>
#include <penumbra/bake/regularized_solve.h>
#include <penumbra/core/image.h>
#include <penumbra/core/status.h>

#include <glm/vec3.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace penumbra::bake {

struct InverseLightingOptions {
  RegularizationRule rule = RegularizationRule::kGcv;
  double lambda = 0;         // kFixed
  bool nonNegative = false;  // L(ω) >= 0 at the basis's constraint directions
};

struct InverseLightingResult {
  std::vector<glm::dvec3> coefficients;  // K RGB
  std::vector<glm::dvec3> stddev;        // K RGB (regularized_solve.h's uncertainty)
  std::array<RegularizedSolution, 3> channels;
  std::size_t equations = 0;    // used pixels (rows per channel)
  glm::dvec3 photoRms{0.0};     // RMS of the used pixels
  glm::dvec3 residualRms{0.0};  // RMS of photo − A·x over them
};

// Invalid input when the photo is not the operator's size, or a used pixel is NaN or infinite
// (the message counts them and names the first); what solveRegularized returns otherwise.
core::Expected<InverseLightingResult> solveInverseLighting(const PhotoOperator& op,
                                                           const core::ImageRgb& photo,
                                                           const LightingBasis& basis,
                                                           const InverseLightingOptions& options);

// Photo − A·x on the used pixels, 0 elsewhere (the residual image).
core::ImageRgb residualImage(const PhotoOperator& op, const core::ImageRgb& photo,
                             const std::vector<glm::dvec3>& x);

// Validation: adds Gaussian noise of standard deviation fraction × (the channel's mean over the
// used pixels) to every used pixel, from a fixed seed (Box–Muller on a 64-bit mixing generator:
// the same image on every machine).
void addRelativeNoise(const PhotoOperator& op, double fraction, std::uint64_t seed,
                      core::ImageRgb* photo);

// Non-finite pixels of `photo` (all of them), and the first one's index, or photo.texels().
std::size_t countNonFinite(const core::ImageRgb& photo, std::size_t* first = nullptr);

}  // namespace penumbra::bake
