// Ticks of the accuracy plot's log axes (accuracy_plot.h); no ImGui, so tests link it alone.
#pragma once

#include <string>
#include <vector>

namespace penumbra::editor {

// Tick positions (log10 values) for an axis spanning [lo, hi] in log10: every decade inside, and
// 2× and 5× marks when fewer than three decades fall inside; never empty (the ends when nothing
// else fits).
std::vector<double> logTicks(double lo, double hi);
// "1e-3", "0.01", "0.5", "2", "100", "1e5": short labels for 10^x.
std::string tickLabel(double log10Value);

}  // namespace penumbra::editor
