// Windowing of SH irradiance against ringing (Sloan, "Deringing Spherical Harmonics", 2017): Hann
// and Lanczos band factors, and the automatic choice of the weakest Hann window that keeps E >= 0.
#include <penumbra/core/sh.h>
#include <penumbra/core/sh_irradiance.h>

#include <glm/common.hpp>

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>

namespace penumbra::core {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A window is accepted when each channel's minimum over the Fibonacci set is at least this
// fraction of the channel's mean irradiance: the set is finite, so the true minimum can lie
// slightly below the sampled one; the margin covers that gap (tests check an independent grid).
constexpr double kAutoMargin = 1e-3;

double hann(double x) { return x < 1.0 ? 0.5 * (1.0 + std::cos(kPi * x)) : 0.0; }
double lanczos(double x) {
  if (x >= 1.0) return 0.0;
  if (x == 0.0) return 1.0;
  return std::sin(kPi * x) / (kPi * x);
}

// Per-normal, per-band irradiance contributions e_l(n) = A_l Σ_m L_lm Y_lm(n) over a spherical
// Fibonacci set, so that E(n) for any band window is Σ_l w_l e_l(n): one evaluation of the basis,
// then each trial window costs N·bands multiply-adds.
// The basis at every point of the Fibonacci set, order² values per point: fixed per order, so
// made once per process for orders up to kMaxShOrder (a per-frame window needs no basis
// evaluations), on the fly beyond.
std::shared_ptr<const std::vector<double>> pointBasis(int order, std::size_t points) {
  auto make = [order, points] {
    const std::size_t count = static_cast<std::size_t>(shCount(order));
    auto t = std::make_shared<std::vector<double>>(points * count);
    const double goldenAngle = kPi * (3.0 - std::sqrt(5.0));
    for (std::size_t i = 0; i < points; ++i) {
      const double z = 1.0 - (2.0 * i + 1.0) / static_cast<double>(points);
      const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
      const double phi = goldenAngle * static_cast<double>(i);
      shEvaluate(order, glm::dvec3(r * std::cos(phi), r * std::sin(phi), z), t->data() + i * count);
    }
    return std::shared_ptr<const std::vector<double>>(std::move(t));
  };
  if (order > kMaxShOrder) return make();
  static std::array<std::once_flag, kMaxShOrder + 1> once;
  static std::array<std::shared_ptr<const std::vector<double>>, kMaxShOrder + 1> tables;
  std::call_once(once[std::size_t(order)], [&] { tables[std::size_t(order)] = make(); });
  return tables[std::size_t(order)];
}

class CheckSphere {
 public:
  CheckSphere(int order, const std::vector<glm::dvec3>& radiance) {
    for (int l = 0; l < order; ++l)
      if (lambertZonal(l) != 0.0) bands_.push_back(l);
    // Spacing ~ √(4π/N) ≈ 0.35/order rad: well below the half period π/order of the highest
    // band, so the sampled minimum of each lobe is within a small fraction of its depth.
    points_ = 4000 + 100 * static_cast<std::size_t>(order) * order;
    contrib_.resize(points_ * bands_.size());
    const std::shared_ptr<const std::vector<double>> basis = pointBasis(order, points_);
    const std::size_t count = static_cast<std::size_t>(shCount(order));
    for (std::size_t i = 0; i < points_; ++i) {
      const double* y = basis->data() + i * count;
      for (std::size_t b = 0; b < bands_.size(); ++b) {
        const int l = bands_[b];
        glm::dvec3 sum(0.0);
        for (int m = -l; m <= l; ++m) sum += radiance[shIndex(l, m)] * y[shIndex(l, m)];
        contrib_[i * bands_.size() + b] = lambertZonal(l) * sum;
      }
    }
    // The mean of E over the sphere is its DC term E_00·Y_00 = A_0·L_00·Y_00.
    mean_ = radiance[0] * (lambertZonal(0) * 0.28209479177387814347);
    // Every window has w_0 = 1 and w_l in [0, 1], so a normal whose e_0 − Σ_{l>0} |e_l| clears
    // the acceptance threshold (with a slack far above rounding) passes under any window:
    // acceptable() need only look at the others, and decides exactly as over the whole set.
    for (std::size_t i = 0; i < points_; ++i) {
      const glm::dvec3* e = &contrib_[i * bands_.size()];
      bool safe = !bands_.empty() && bands_[0] == 0;
      for (int c = 0; c < 3 && safe; ++c) {
        double low = e[0][c], size = std::abs(e[0][c]);
        for (std::size_t b = 1; b < bands_.size(); ++b) {
          low -= std::abs(e[b][c]);
          size += std::abs(e[b][c]);
        }
        safe = low >= kAutoMargin * std::max(0.0, mean_[c]) + 1e-12 * size;
      }
      if (!safe) unsafe_.push_back(i);
    }
  }

  // Per-channel minimum of the windowed E over the set.
  glm::dvec3 minimum(const std::vector<double>& factors) const {
    glm::dvec3 lo(std::numeric_limits<double>::infinity());
    const std::size_t nb = bands_.size();
    for (std::size_t i = 0; i < points_; ++i) {
      glm::dvec3 e(0.0);
      for (std::size_t b = 0; b < nb; ++b) e += factors[bands_[b]] * contrib_[i * nb + b];
      lo = glm::min(lo, e);
    }
    return lo;
  }

  bool acceptable(const std::vector<double>& factors) const {
    glm::dvec3 lo(std::numeric_limits<double>::infinity());
    const std::size_t nb = bands_.size();
    for (std::size_t i : unsafe_) {
      glm::dvec3 e(0.0);
      for (std::size_t b = 0; b < nb; ++b) e += factors[bands_[b]] * contrib_[i * nb + b];
      lo = glm::min(lo, e);
    }
    for (int c = 0; c < 3; ++c)
      if (lo[c] < kAutoMargin * std::max(0.0, mean_[c])) return false;
    return true;
  }

 private:
  std::vector<int> bands_;
  std::size_t points_ = 0;
  std::vector<glm::dvec3> contrib_;
  glm::dvec3 mean_{0.0};
  std::vector<std::size_t> unsafe_;  // normals that some window could push below the threshold
};

double minOf(const glm::dvec3& v) { return std::min(v.x, std::min(v.y, v.z)); }

}  // namespace

bool parseShWindow(const std::string& name, ShWindow* out) {
  static const ShWindow kAll[] = {ShWindow::kNone, ShWindow::kHann, ShWindow::kLanczos,
                                  ShWindow::kAuto};
  for (ShWindow w : kAll) {
    if (name == shWindowName(w)) {
      *out = w;
      return true;
    }
  }
  return false;
}

const char* shWindowName(ShWindow w) {
  switch (w) {
    case ShWindow::kNone:
      return "none";
    case ShWindow::kHann:
      return "hann";
    case ShWindow::kLanczos:
      return "lanczos";
    case ShWindow::kAuto:
      return "auto";
  }
  return "none";
}

std::vector<double> shWindowFactors(ShWindow w, int order, double width) {
  assert(order >= 1 && "shWindowFactors(): order must be >= 1");
  assert((w == ShWindow::kNone || width > 0.0) && "shWindowFactors(): width must be > 0");
  assert(w != ShWindow::kAuto &&
         "shWindowFactors(): kAuto has no fixed shape; use chooseShWindow()");
  std::vector<double> f(static_cast<std::size_t>(order), 1.0);
  if (w == ShWindow::kNone) return f;
  for (int l = 0; l < order; ++l) {
    const double x = l / width;
    f[l] = w == ShWindow::kHann ? hann(x) : lanczos(x);
  }
  return f;
}

WindowChoice chooseShWindow(ShWindow mode, int order, const std::vector<glm::dvec3>& radiance) {
  assert(order >= 1 && "chooseShWindow(): order must be >= 1");
  assert(radiance.size() >= static_cast<std::size_t>(shCount(order)) &&
         "chooseShWindow(): need order² coefficients");
  const CheckSphere sphere(order, radiance);
  WindowChoice choice;
  choice.mode = mode;
  if (mode != ShWindow::kAuto) {
    choice.shape = mode;
    choice.width = mode == ShWindow::kNone ? 0.0 : static_cast<double>(order);
    choice.factors = shWindowFactors(mode, order, static_cast<double>(order));
    choice.minIrradiance = minOf(sphere.minimum(choice.factors));
    return choice;
  }

  const std::vector<double> none(static_cast<std::size_t>(order), 1.0);
  if (sphere.acceptable(none)) {
    choice.shape = ShWindow::kNone;
    choice.factors = none;
    choice.minIrradiance = minOf(sphere.minimum(none));
    return choice;
  }
  // Bisection on t = 1/width in (0, 1]: t → 0 is no window (rejected above), t = 1 keeps only the
  // DC band (E constant = mean, acceptable unless a channel's mean is negative, which no window
  // can fix; then the strongest window, width 1, is returned and minIrradiance says so).
  double lo = 0.0, hi = 1.0;
  if (sphere.acceptable(shWindowFactors(ShWindow::kHann, order, 1.0))) {
    for (int it = 0; it < 40; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (sphere.acceptable(shWindowFactors(ShWindow::kHann, order, 1.0 / mid)))
        hi = mid;
      else
        lo = mid;
    }
  }
  choice.shape = ShWindow::kHann;
  choice.width = 1.0 / hi;
  choice.factors = shWindowFactors(ShWindow::kHann, order, choice.width);
  choice.minIrradiance = minOf(sphere.minimum(choice.factors));
  return choice;
}

}  // namespace penumbra::core
