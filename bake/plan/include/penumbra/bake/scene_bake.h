// Baking a scene file into an output directory: imports, plans (scene_plan.h), bakes every unit
// that is not up to date, and writes
//   OUT/<unit id>.pnb        one pack per bake unit (mesh + SH transfer, or mesh + wavelet rows)
//   OUT/env.<name>.pnb       per environment map: core::computeEnvironmentLighting's lighting
//                            (radiance SH, the window at the scene's highest order ≥ 3, ∫|L|²,
//                            the radiance cube of core::defaultCubeFaceSize(largest hero cube))
//   OUT/scene_manifest.pnb   what the runtime loads (binary, pack format 1.2): objects → units,
//                            lighting rotations, each unit's pack header CRC
//   OUT/scene_manifest.json  the same for people, with the content hashes incremental bakes use
//                            (no timings: identical inputs give identical bytes)
//   OUT/scene_report.json    per object what was computed, what was skipped and why; timings
// A unit is up to date when the manifest already in OUT records the same content hash for it and
// its output file still has the recorded hash. Content hash = FNV-1a (content_hash.h) of the tool
// version, the unit's canonical settings JSON and the bytes of every input file of every object in
// its ray scene (file times never count).
#pragma once

#include <penumbra/bake/scene_file.h>
#include <penumbra/core/status.h>

#include <functional>
#include <string>
#include <vector>

namespace penumbra::bake {

struct SceneBakeOptions {
  std::string outDir;
  bool force = false;  // bake every unit even when up to date
  int threads = 0;     // 0: all cores
  std::string toolVersion = "penumbra-bake";
  // Every file reading `meshPath` opens (e.g. a .gltf and its buffers); default: the file itself.
  std::function<std::vector<std::string>(const std::string& meshPath)> inputFilesOf;
  std::function<void(const std::string& line)> log;  // progress lines; may be empty
};

struct SceneBakeOutcome {
  std::string manifestPath;
  std::string reportPath;
  std::vector<std::string> inputs;  // scene file, every mesh input file, every map (sorted, unique)
  std::size_t unitsBaked = 0;
  std::size_t unitsUpToDate = 0;
  // What an artist should know, each naming the object (receivers whose refinement budget left
  // shadow edges unresolved); also in the report's "warnings".
  std::vector<std::string> warnings;
};

// Errors: the scene's objects/maps fail to import or load (Status of the importer, message
// prefixed with the scene file and JSON pointer of the object), a node name matches nothing,
// a bake fails, or an output cannot be written (Status::io). Nothing is left half-written: every
// output goes through an atomic rename, the manifests last.
core::Expected<SceneBakeOutcome> bakeScene(const SceneDesc& scene, const SceneBakeOptions& options);

}  // namespace penumbra::bake
