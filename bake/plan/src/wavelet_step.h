// The all-frequency step of a scene bake, kept behind one call so the planner does not depend on
// how the wavelet library is built.
#pragma once

#include <penumbra/bake/pack_writer.h>
#include <penumbra/bake/scene_file.h>
#include <penumbra/bake/scene_mesh.h>
#include <penumbra/core/status.h>

#include <cstdint>
#include <string>
#include <vector>

namespace penumbra::bake {

struct WaveletStepResult {
  bool stored = false;  // the transport went into the pack objects
  std::string note;     // why not, when !stored
  std::size_t rows = 0, raysCast = 0, nonZeros = 0, matrixBytes = 0;
};

// Bakes wavelet rows for the `heroes` (names of parts in `scene`, which all occlude) and attaches
// them to `heroPack` (same order as `heroes`) when the pack writer can store them.
core::Expected<WaveletStepResult> runWaveletStep(const std::vector<MeshObject>& scene,
                                                 const std::vector<std::string>& heroes,
                                                 const AllFrequencyEffect& effect,
                                                 std::uint64_t seed, int threads,
                                                 std::vector<PackObject>* heroPack);

}  // namespace penumbra::bake
