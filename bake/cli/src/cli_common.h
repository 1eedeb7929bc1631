// Shared plumbing of penumbra-bake's subcommands: error reporting by exit-code class, JSON output.
#pragma once

#include <penumbra/bake/import.h>
#include <penumbra/bake/output_paths.h>
#include <penumbra/bake/pack_writer.h>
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
Command registerMerge(CLI::App& root);
Command registerWavelet(CLI::App& root);
Command registerExportGltf(CLI::App& root);
Command registerInverseLighting(CLI::App& root);
Command registerReshade(CLI::App& root);
Command registerReflectanceField(CLI::App& root);

// Prints "penumbra-bake: <message>" on stderr and returns the status's exit code.
int reportFailure(const core::Status& status);

// "penumbra-bake 0.2.0 (<git describe --always --dirty>)", what --version prints.
const char* versionText();

// Writes `doc` (pretty, 2-space indent, trailing newline) to `path`, or to stdout when `path` is
// empty or "-"; files go through writeFileAtomic (bake/io).
core::Status writeJson(const nlohmann::json& doc, const std::string& path);
// The same for text (CSV): stdout for "" or "-".
core::Status writeText(const std::string& path, const std::string& text);
inline bool isStdout(const std::string& path) { return path.empty() || path == "-"; }

// What a subcommand writes, checked before any work starts (bake/io's output_paths.h): an output
// naming an input or another output is a usage error, an unwritable one an I/O error.
using bake::NamedPath;
inline core::Status checkOutputs(const std::vector<std::string>& inputs,
                                 const std::vector<NamedPath>& outputs) {
  return bake::checkOutputPaths(inputs, outputs);
}

// A pack to `path`, or to stdout for "-" (binary, as written to a file).
core::Status writePack(const bake::PackBuilder& pack, const std::string& path);

// JSON array of n² [r, g, b] triples.
nlohmann::json rgbArray(const std::vector<glm::dvec3>& values);

// The progress line of long bakes on stderr: rewritten in place on a terminal (at most every
// 0.2 s), one line every 5 s otherwise, so logs stay readable; from 1 % on it says the time left,
// extrapolated linearly from the fraction done so far. Thread-safe.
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

// Faces the mesh readers dropped, said once on stderr ("penumbra-bake: warning: ...") after a bake
// succeeded (a failure stays one line), --quiet or not.
void warnDroppedFaces(const bake::ImportedScene& scene);

// What identifies a bake's input in pack metadata without saying where it lives: the file's name
// and the FNV-1a of every file it reads (inputFilesOf: a .gltf's buffers and images too, each
// hashed with its path relative to the input's directory). Packs from the same bytes are the same
// bytes wherever the input was.
nlohmann::json sourceJson(const std::string& input);

// Seconds since `start` on the steady clock.
double secondsSince(const std::chrono::steady_clock::time_point& start);

}  // namespace penumbra::cli
