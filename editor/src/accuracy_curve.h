// The accuracy-against-time curves of `penumbra-bench accuracy --out DIR` (docs/ACCURACY.md): every
// DIR/*.csv row (knob,value,error_vertex_rel_l2,error_image_rel_l2,bake_s,frame_ms,...,mesh,...)
// as a point of its knob's curve, for the editor's log-log plot of error against frame time.
#pragma once

#include <penumbra/core/status.h>

#include <string>
#include <vector>

namespace penumbra::editor {

struct AccuracyPoint {
  std::string value;  // the knob setting, e.g. "200"
  double errorVertex = 0, errorImage = 0, bakeSeconds = 0, frameMs = 0;
  std::string mesh;
};

struct AccuracyCurve {
  std::string knob;  // e.g. "wavelet_terms"
  std::string file;
  std::vector<AccuracyPoint> points;
};

// I/O error when DIR cannot be listed or holds no *.csv; invalid input for a CSV without the
// columns above (named FILE:LINE).
core::Expected<std::vector<AccuracyCurve>> loadAccuracyCurves(const std::string& dir);

// The curves' points whose mesh names `object` (case-insensitive substring of the mesh path);
// every point when none does (*matched false).
std::vector<AccuracyCurve> curvesForObject(const std::vector<AccuracyCurve>& curves,
                                           const std::string& object, bool* matched);

}  // namespace penumbra::editor
