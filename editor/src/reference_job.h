// The editor's ground truth, computed in the background: bake::ReferenceRadiance (a visibility
// ray per cube texel per vertex, Embree) over every drawable of the scene, progressively, on a
// thread of its own that feeds the shared job pool. The UI thread posts the current lighting; the
// job restarts on a change and publishes a snapshot after every pass.
#pragma once

#include <penumbra/bake/reference_radiance.h>
#include <penumbra/core/environment.h>
#include <penumbra/core/status.h>

#include <glm/vec3.hpp>

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace penumbra::editor {

struct ReferenceSnapshot {
  std::uint64_t lightingKey = 0;  // what postLighting() was given
  std::uint64_t version = 0;      // grows with every published pass
  std::size_t texelsDone = 0, texelCount = 0;
  int cubeSize = 0;
  std::uint64_t rays = 0;
  double seconds = 0;  // since this lighting's start
  // Per drawable, per vertex: (1/π) Σ L V cos⁺ Δω (times the albedo = exit radiance).
  std::vector<std::vector<glm::vec3>> irradianceOverPi;
  double fraction() const { return texelCount ? double(texelsDone) / double(texelCount) : 0.0; }
  bool done() const { return texelCount > 0 && texelsDone == texelCount; }
};

class ReferenceJob {
 public:
  // `meshes`: one per drawable, in the scene's drawable order, world space.
  explicit ReferenceJob(std::vector<bake::WorldMesh> meshes);
  ~ReferenceJob();  // cancels the pass in flight and joins
  ReferenceJob(const ReferenceJob&) = delete;
  ReferenceJob& operator=(const ReferenceJob&) = delete;

  // The world-frame radiance cube to sum over (core::lightingCube at the environment's rotation),
  // identified by `key`; a different key restarts the sum.
  void postLighting(std::uint64_t key, core::EnvironmentMap cube);
  // The latest snapshot if newer than `version`.
  bool latest(std::uint64_t version, ReferenceSnapshot* out) const;
  // Blocks until the posted lighting's sum is complete or the job failed (scripts and tests).
  core::Status waitUntilDone() const;
  std::string error() const;  // "" unless Embree or the lighting failed

 private:
  void run();

  std::vector<bake::WorldMesh> meshes_;
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::optional<std::pair<std::uint64_t, core::EnvironmentMap>> posted_;
  std::uint64_t postedKey_ = 0;
  ReferenceSnapshot snapshot_;
  std::string error_;
  bool quit_ = false;
  std::atomic<bool> cancel_{false};
  std::thread thread_;
};

// The reference's cube face size for a scene of `vertices` vertices: 32 (6144 texels) while
// vertices × texels / 2 stays below 3·10⁸ rays, halved until it does, at least 8.
int referenceCubeSize(std::size_t vertices);

}  // namespace penumbra::editor
