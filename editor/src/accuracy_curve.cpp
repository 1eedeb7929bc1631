// Reader of penumbra-bench accuracy CSVs (tools/bench/src/accuracy_measure.cpp: no quoting, text
// fields carry no commas) for the editor's accuracy-against-time plot.
#include "accuracy_curve.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace penumbra::editor {
namespace {

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    if (!cell.empty() && cell.back() == '\r') cell.pop_back();
    out.push_back(cell);
  }
  return out;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

bool toDouble(const std::string& s, double* out) {
  char* end = nullptr;
  *out = std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size();
}

}  // namespace

core::Expected<std::vector<AccuracyCurve>> loadAccuracyCurves(const std::string& dir) {
  std::error_code ec;
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    if (e.path().extension() == ".csv") files.push_back(e.path().string());
  }
  if (ec)
    return core::Status::io(dir + ": cannot list the accuracy directory (" + ec.message() + ")");
  if (files.empty())
    return core::Status::io(dir + ": no *.csv (write them with penumbra-bench accuracy --out DIR)");
  std::sort(files.begin(), files.end());
  std::vector<AccuracyCurve> out;
  for (const std::string& f : files) {
    std::ifstream in(f);
    std::string line;
    if (!std::getline(in, line)) return core::Status::io(f + ": cannot read");
    const std::vector<std::string> head = splitCsv(line);
    std::map<std::string, std::size_t> col;
    for (std::size_t i = 0; i < head.size(); ++i) col[head[i]] = i;
    for (const char* need :
         {"knob", "value", "error_vertex_rel_l2", "error_image_rel_l2", "bake_s", "frame_ms"}) {
      if (!col.count(need))
        return core::Status::invalid(f + ":1: no column '" + need +
                                     "' (not a penumbra-bench accuracy CSV)");
    }
    std::map<std::string, std::size_t> byKnob;  // knob → index in out
    int lineNo = 1;
    while (std::getline(in, line)) {
      ++lineNo;
      if (line.empty()) continue;
      const std::vector<std::string> c = splitCsv(line);
      if (c.size() < head.size())
        return core::Status::invalid(f + ":" + std::to_string(lineNo) + ": " +
                                     std::to_string(c.size()) + " fields, the header has " +
                                     std::to_string(head.size()));
      AccuracyPoint p;
      p.value = c[col["value"]];
      if (!toDouble(c[col["error_vertex_rel_l2"]], &p.errorVertex) ||
          !toDouble(c[col["error_image_rel_l2"]], &p.errorImage) ||
          !toDouble(c[col["bake_s"]], &p.bakeSeconds) || !toDouble(c[col["frame_ms"]], &p.frameMs))
        return core::Status::invalid(f + ":" + std::to_string(lineNo) + ": a number is malformed");
      if (col.count("mesh")) p.mesh = c[col["mesh"]];
      const std::string knob = c[col["knob"]];
      auto it = byKnob.find(knob);
      if (it == byKnob.end()) {
        it = byKnob.emplace(knob, out.size()).first;
        out.push_back({knob, f, {}});
      }
      out[it->second].points.push_back(std::move(p));
    }
  }
  return out;
}

std::vector<AccuracyCurve> curvesForObject(const std::vector<AccuracyCurve>& curves,
                                           const std::string& object, bool* matched) {
  std::vector<AccuracyCurve> out;
  const std::string key = lower(object);
  for (const AccuracyCurve& c : curves) {
    AccuracyCurve k{c.knob, c.file, {}};
    for (const AccuracyPoint& p : c.points)
      if (!key.empty() && lower(p.mesh).find(key) != std::string::npos) k.points.push_back(p);
    if (!k.points.empty()) out.push_back(std::move(k));
  }
  *matched = !out.empty();
  return *matched ? out : curves;
}

}  // namespace penumbra::editor
