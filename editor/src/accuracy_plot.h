// The editor's log-log plot of error against frame time (penumbra-bench accuracy curves): decade
// ticks with labels on both axes, one colour per knob with a legend that wraps to the panel, a
// knob picker, and the selected object's current setting marked on its curve.
#pragma once

#include "accuracy_curve.h"
#include "plot_ticks.h"

#include <string>
#include <vector>

namespace penumbra::editor {

// A point to mark: the curve of `knob` at `value` (e.g. "sh_order", "3"); empty knob: none.
struct PlotMarker {
  std::string knob, value;
};

struct PlotState {
  std::vector<std::string> hidden;  // knobs switched off in the picker
};

void drawAccuracyPlot(const std::vector<AccuracyCurve>& curves, const PlotMarker& marker,
                      PlotState* state);

}  // namespace penumbra::editor
