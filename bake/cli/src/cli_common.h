// Shared plumbing of penumbra-bake's subcommands: error reporting by exit-code class, JSON output.
#pragma once

#include <penumbra/bake/import.h>
#include <penumbra/core/status.h>

#include <CLI/CLI.hpp>
#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

namespace penumbra::cli {

// A subcommand: its CLI11 registration and what runs when it was chosen. run() returns the
// process exit code (0 ok, 1 usage, 2 I/O, 3 invalid input, 4 internal).
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Command registerIrradiance(CLI::App& root);
Command registerPrt(CLI::App& root);
Command registerInfo(CLI::App& root);
Command registerRelight(CLI::App& root);
Command registerScene(CLI::App& root);
Command registerWavelet(CLI::App& root);

// Prints "penumbra-bake: <message>" on stderr and returns the status's exit code.
int reportFailure(const core::Status& status);

// Writes `doc` (pretty, 2-space indent, trailing newline) to `path`, or to stdout when empty;
// files go through a temporary file and a rename.
core::Status writeJson(const nlohmann::json& doc, const std::string& path);

// JSON array of n² [r, g, b] triples.
nlohmann::json rgbArray(const std::vector<glm::dvec3>& values);

// The progress line of long bakes on stderr: rewritten in place on a terminal (at most every
// 0.2 s), one line every 5 s otherwise, so logs stay readable. Thread-safe.
class ProgressLine {
 public:
  ProgressLine(std::string prefix, bool quiet);
  void update(const char* phase, double fraction);

 private:
  std::string prefix_;
  bool quiet_;
  bool tty_;
  std::chrono::steady_clock::time_point start_;
  double last_ = -1e9;
  std::mutex mutex_;
};

// Imports a mesh file for a bake: optional subdivision of each object to `subdivideTo` vertices
// and an albedo override (`albedo` empty, or R,G,B in [0, 1] — a usage error otherwise).
core::Expected<bake::ImportedScene> importForBake(const std::string& mesh, std::size_t subdivideTo,
                                                  const std::vector<double>& albedo);

// Seconds since `start` on the steady clock.
double secondsSince(const std::chrono::steady_clock::time_point& start);

}  // namespace penumbra::cli
