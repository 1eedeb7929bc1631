// Log-axis ticks and labels of the accuracy plot (plot_ticks.h).
#include "plot_ticks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace penumbra::editor {

std::vector<double> logTicks(double lo, double hi) {
  if (hi < lo) std::swap(lo, hi);
  std::vector<double> out;
  for (double d = std::ceil(lo - 1e-9); d <= hi + 1e-9; d += 1) out.push_back(d);
  if (out.size() < 3) {
    const double first = std::floor(lo) - 1, last = std::ceil(hi) + 1;
    for (double d = first; d <= last; d += 1)
      for (double m : {2.0, 5.0}) {
        const double t = d + std::log10(m);
        if (t >= lo - 1e-9 && t <= hi + 1e-9) out.push_back(t);
      }
    std::sort(out.begin(), out.end());
  }
  if (out.empty()) out = {lo, hi};
  return out;
}

std::string tickLabel(double x) {
  const double v = std::pow(10.0, x);
  char buf[32];
  if (v >= 1e4 || v < 1e-3) {
    std::snprintf(buf, sizeof buf, "%.0e", v);
  } else {
    std::snprintf(buf, sizeof buf, "%.3g", v);
  }
  return buf;
}

}  // namespace penumbra::editor
