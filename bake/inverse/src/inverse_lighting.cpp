// Inverse lighting per channel (Marschner & Greenberg 1997): the photo's used pixels streamed
// through the least-squares accumulator, then the regularised solve.
#include <penumbra/bake/inverse_lighting.h>

#include <cmath>

namespace penumbra::bake {
namespace {

std::string pixelName(const core::ImageRgb& img, std::size_t i) {
  return "(" + std::to_string(i % std::size_t(img.width)) + ", " +
         std::to_string(i / std::size_t(img.width)) + ")";
}

// SplitMix64 (Steele, Lea & Flood 2014): a fixed, portable stream.
std::uint64_t splitMix(std::uint64_t* state) {
  std::uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double uniform01(std::uint64_t* state) {  // (0, 1]
  return (double(splitMix(state) >> 11) + 1.0) * (1.0 / 9007199254740992.0);
}

}  // namespace

std::size_t countNonFinite(const core::ImageRgb& photo, std::size_t* first) {
  std::size_t count = 0;
  if (first) *first = photo.texels();
  for (std::size_t i = 0; i < photo.texels(); ++i) {
    const float* p = &photo.rgb[i * 3];
    if (std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])) continue;
    if (count++ == 0 && first) *first = i;
  }
  return count;
}

core::Expected<InverseLightingResult> solveInverseLighting(const PhotoOperator& op,
                                                           const core::ImageRgb& photo,
                                                           const LightingBasis& basis,
                                                           const InverseLightingOptions& options) {
  if (photo.width != op.width() || photo.height != op.height())
    return core::Status::invalid("the photo is " + std::to_string(photo.width) + "x" +
                                 std::to_string(photo.height) + " but the camera's image is " +
                                 std::to_string(op.width()) + "x" + std::to_string(op.height()));
  std::size_t bad = 0, first = 0;
  for (const PhotoSample& s : op.samples()) {
    const float* p = &photo.rgb[std::size_t(s.pixel) * 3];
    if (std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])) continue;
    if (bad++ == 0) first = s.pixel;
  }
  if (bad > 0)
    return core::Status::invalid(std::to_string(bad) +
                                 " pixels on the model are NaN or infinite (first at " +
                                 pixelName(photo, first) + "); mask them out or repair the photo");

  const std::size_t k = basis.count();
  InverseLightingResult out;
  out.coefficients.assign(k, glm::dvec3(0.0));
  out.stddev.assign(k, glm::dvec3(0.0));
  out.equations = op.samples().size();
  RegularizationOptions ro;
  ro.rule = options.rule;
  ro.lambda = options.lambda;
  if (options.nonNegative) ro.constraints = basis.constraintMatrix();
  const std::vector<double> gram = basis.smoothnessGram();
  std::vector<double> row(k);
  for (int c = 0; c < 3; ++c) {
    LeastSquaresAccumulator acc(k);
    double sum2 = 0;
    for (std::size_t s = 0; s < op.samples().size(); ++s) {
      op.row(s, c, row.data());
      const double b = photo.rgb[std::size_t(op.samples()[s].pixel) * 3 + std::size_t(c)];
      acc.addRow(row.data(), b);
      sum2 += b * b;
    }
    core::Expected<RegularizedSolution> sol = solveRegularized(acc.finish(), gram, ro);
    if (!sol) return sol.status();
    for (std::size_t t = 0; t < k; ++t) {
      out.coefficients[t][c] = sol->x[t];
      out.stddev[t][c] = sol->stddev[t];
    }
    const double m = double(op.samples().size());
    out.photoRms[c] = std::sqrt(sum2 / m);
    out.residualRms[c] = sol->residualNorm / std::sqrt(m);
    out.channels[std::size_t(c)] = std::move(*sol);
  }
  return out;
}

core::ImageRgb residualImage(const PhotoOperator& op, const core::ImageRgb& photo,
                             const std::vector<glm::dvec3>& x) {
  core::ImageRgb r(op.width(), op.height());
  for (std::size_t s = 0; s < op.samples().size(); ++s) {
    const std::uint32_t p = op.samples()[s].pixel;
    const int px = int(p % std::uint32_t(op.width())), py = int(p / std::uint32_t(op.width()));
    r.set(px, py, glm::vec3(glm::dvec3(photo.at(px, py)) - op.apply(s, x)));
  }
  return r;
}

void addRelativeNoise(const PhotoOperator& op, double fraction, std::uint64_t seed,
                      core::ImageRgb* photo) {
  if (!(fraction > 0) || op.samples().empty()) return;
  glm::dvec3 mean(0.0);
  for (const PhotoSample& s : op.samples())
    mean += glm::dvec3(photo->at(int(s.pixel % std::uint32_t(photo->width)),
                                 int(s.pixel / std::uint32_t(photo->width))));
  mean /= double(op.samples().size());
  std::uint64_t state = seed;
  for (const PhotoSample& s : op.samples()) {
    for (int c = 0; c < 3; ++c) {
      const double u1 = uniform01(&state), u2 = uniform01(&state);
      const double g = std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
      photo->rgb[std::size_t(s.pixel) * 3 + std::size_t(c)] += float(fraction * mean[c] * g);
    }
  }
}

}  // namespace penumbra::bake
