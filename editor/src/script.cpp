// Parser and checker of penumbra-editor's --script command files (docs/EDITOR.md).
#include "script.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace penumbra::editor {

bool parseDouble(const std::string& word, double* out) {
  char* end = nullptr;
  const double v = std::strtod(word.c_str(), &end);
  if (word.empty() || end != word.c_str() + word.size() || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

bool parseInt(const std::string& word, int* out) {
  char* end = nullptr;
  const long v = std::strtol(word.c_str(), &end, 10);
  if (word.empty() || end != word.c_str() + word.size() || v < -(1L << 30) || v > (1L << 30))
    return false;
  *out = int(v);
  return true;
}

namespace {

// What one command accepts; returns an empty string when fine, else the problem.
std::string checkCommand(const ScriptCommand& c) {
  const auto n = c.args.size();
  double d = 0;
  int i = 0;
  auto onOff = [](const std::string& w) { return w == "on" || w == "off"; };
  if (c.name == "open" || c.name == "env" || c.name == "accuracy") {
    return n == 1 ? "" : "takes one PATH";
  } else if (c.name == "environment") {
    return n == 1 ? "" : "takes one baked environment NAME";
  } else if (c.name == "path") {
    return n == 1 && (c.args[0] == "auto" || c.args[0] == "baked") ? "" : "takes auto|baked";
  } else if (c.name == "albedo") {
    double g = 0, b = 0;
    return n == 4 && parseDouble(c.args[1], &d) && parseDouble(c.args[2], &g) &&
                   parseDouble(c.args[3], &b) && d >= 0 && d <= 1 && g >= 0 && g <= 1 && b >= 0 &&
                   b <= 1
               ? ""
               : "takes NAME R G B, each in [0, 1]";
  } else if (c.name == "rotate-y" || c.name == "exposure") {
    return n == 1 && parseDouble(c.args[0], &d) ? "" : "takes one number";
  } else if (c.name == "camera") {
    return n == 1 ? "" : "takes auto or eye=x,y,z;target=x,y,z;fov=deg[;up=x,y,z] (no blanks)";
  } else if (c.name == "orbit") {
    double e = 0;
    return n == 2 && parseDouble(c.args[0], &d) && parseDouble(c.args[1], &e)
               ? ""
               : "takes YAW_DEG PITCH_DEG";
  } else if (c.name == "zoom") {
    return n == 1 && parseDouble(c.args[0], &d) && d > 0 ? "" : "takes one factor > 0";
  } else if (c.name == "size") {
    int h = 0;
    return n == 2 && parseInt(c.args[0], &i) && parseInt(c.args[1], &h) && i >= 1 && h >= 1 &&
                   i <= 8192 && h <= 8192
               ? ""
               : "takes W H, each 1..8192";
  } else if (c.name == "frames") {
    return n == 1 && parseInt(c.args[0], &i) && i >= 0 ? "" : "takes a count >= 0";
  } else if (c.name == "effect") {
    const bool known = n == 2 && (c.args[0] == "shadows" || c.args[0] == "interreflection" ||
                                  c.args[0] == "all-frequency");
    return known && onOff(c.args[1]) ? "" : "takes shadows|interreflection|all-frequency on|off";
  } else if (c.name == "override") {
    if (n == 2 && (c.args[1] == "auto" || c.args[1] == "none")) return "";
    if (n == 3 && (c.args[1] == "sh" || c.args[1] == "wavelet" || c.args[1] == "triple") &&
        parseInt(c.args[2], &i) && i >= 1)
      return "";
    return "takes OBJECT sh N | OBJECT wavelet K | OBJECT triple K | OBJECT auto | OBJECT none";
  } else if (c.name == "budget") {
    return n == 1 && parseDouble(c.args[0], &d) && d >= 0 ? "" : "takes one error >= 0";
  } else if (c.name == "background") {
    return n == 1 && (c.args[0] == "env" || c.args[0] == "grey") ? "" : "takes env|grey";
  } else if (c.name == "tone") {
    return n == 1 && (c.args[0] == "aces" || c.args[0] == "reinhard" || c.args[0] == "clamp")
               ? ""
               : "takes aces|reinhard|clamp";
  } else if (c.name == "screenshot") {
    return n == 1 ? "" : "takes one OUT.png or OUT.exr";
  } else if (c.name == "screenshot-window") {
    return n == 1 ? "" : "takes one OUT.png";
  } else if (c.name == "reference") {
    if (n == 2 && c.args[0] == "on" && parseInt(c.args[1], &i) && i >= 1 && i <= 256 &&
        (i & (i - 1)) == 0)
      return "";
    return n == 1 && onOff(c.args[0])
               ? ""
               : "takes on|off, or on N (cube face size, a power of two up to 256)";
  } else if (c.name == "reference-wait") {
    return n == 0 ? "" : "takes no arguments";
  } else if (c.name == "view") {
    return n == 1 && (c.args[0] == "drawn" || c.args[0] == "reference" ||
                      c.args[0] == "difference" || c.args[0] == "split")
               ? ""
               : "takes drawn|reference|difference|split";
  } else if (c.name == "heat-scale") {
    return n == 1 && parseDouble(c.args[0], &d) && d > 0 ? "" : "takes one number > 0";
  } else if (c.name == "panel") {
    return n == 1 && parseInt(c.args[0], &i) && i >= 0 && i <= 8192 ? "" : "takes a width 0..8192";
  } else if (c.name == "select" || c.name == "save-lighting" || c.name == "load-lighting" ||
             c.name == "report") {
    return n == 1 ? "" : "takes one argument";
  } else if (c.name == "quit") {
    return n == 0 ? "" : "takes no arguments";
  }
  return "unknown command (see docs/EDITOR.md)";
}

}  // namespace

core::Expected<std::vector<ScriptCommand>> parseScript(const std::string& text,
                                                       const std::string& label) {
  std::vector<ScriptCommand> out;
  std::istringstream in(text);
  int lineNo = 0;
  for (std::string line; std::getline(in, line);) {
    ++lineNo;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    ScriptCommand c;
    c.line = lineNo;
    if (!(words >> c.name)) continue;
    for (std::string w; words >> w;) c.args.push_back(w);
    if (const std::string problem = checkCommand(c); !problem.empty()) {
      return core::Status::usage(label + ":" + std::to_string(lineNo) + ": '" + c.name +
                                 "': " + problem);
    }
    out.push_back(std::move(c));
  }
  return out;
}

core::Expected<std::vector<ScriptCommand>> loadScript(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return core::Status::io(path + ": cannot read the script");
  std::stringstream s;
  s << in.rdbuf();
  return parseScript(s.str(), path);
}

}  // namespace penumbra::editor
