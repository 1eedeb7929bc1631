// Per-object error numbers the editor shows, each from the object's own data under the current
// lighting (docs/EDITOR.md, "Honest numbers"):
//   - estimate: SH PRT objects — runtime::estimateShTransferError (the exact truncation of the
//     drawn order and window against every baked term, plus the modelled tail beyond the baked
//     order); wavelet heroes — the drawn K terms against all 6·N² terms of its own transport,
//     exact (a second relighting with every term); irradiance-only objects — the chooser's
//     unshadowed model (they have no transfer to ask).
//   - measured: the drawn per-vertex exit radiance (scene::Scene::vertexRadiance) against the
//     ray-traced reference (reference_job.h) times the object's albedo, relative L2 over its
//     vertices and channels, with the fraction of texels summed so far.
//   - cost: the GPU time of its draw (scene::Scene::setDrawTiming) plus, for heroes, the CPU
//     relighting of the frame; the chooser's model beside it.
#pragma once

#include "reference_job.h"

#include <penumbra/runtime/transfer_error.h>
#include <penumbra/runtime/wavelet_relight.h>
#include <penumbra/scene/scene.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace penumbra::editor {

struct ObjectError {
  bool haveEstimate = false;
  const char* model = "";           // "transfer", "all terms", "unshadowed model"
  double estimate = 0;              // relative L2
  double truncation = 0, tail = 0;  // "transfer" only
  bool haveMeasured = false;
  double measured = 0;           // against the reference
  double referenceFraction = 0;  // of its texels summed
  double measuredMs = -1;        // GPU draw + CPU relight, −1 until timed
};

class ObjectErrors {
 public:
  // Recomputes what changed since the last call: estimates when the lighting, its rotation or a
  // drawn path changed; measured errors when the reference published a pass. Call after
  // scene.update() (and draw(), for the timings).
  void update(scene::Scene& scene);
  const std::vector<ObjectError>& errors() const { return errors_; }

  // The ray-traced reference: started on first use (builds its ray scene from the drawables),
  // following the scene's lighting from then on.
  // cubeSize 0: referenceCubeSize() of the scene's vertex count.
  void setReference(bool on, const scene::Scene& scene, int cubeSize = 0);
  bool referenceOn() const { return reference_ != nullptr; }
  // Blocks until the reference of the current lighting is complete (scripts, tests).
  core::Status waitForReference(scene::Scene& scene);
  const ReferenceSnapshot& reference() const { return snapshot_; }
  // Per drawable, per vertex: the reference exit radiance (albedo applied), or empty.
  const std::vector<glm::vec3>& referenceRadiance(std::size_t drawable) const;
  const std::vector<glm::vec3>& drawnRadiance(std::size_t drawable) const;

 private:
  void estimate(scene::Scene& scene);
  void measure(const scene::Scene& scene);
  void postLighting(const scene::Scene& scene);

  std::vector<ObjectError> errors_;
  std::uint64_t estimateKey_ = 0, referenceKey_ = 0;
  int referenceCube_ = 0;
  std::vector<std::unique_ptr<runtime::WaveletRelighter>> allTerms_;  // per drawable (heroes)
  std::vector<float> scratch_;
  std::unique_ptr<ReferenceJob> reference_;
  ReferenceSnapshot snapshot_;
  std::uint64_t measuredVersion_ = 0, measuredKey_ = 0;
  std::vector<glm::vec3> albedo_;                    // per drawable (pack object's)
  std::vector<std::vector<glm::vec3>> refRadiance_;  // per drawable
  std::vector<std::vector<glm::vec3>> drawn_;        // per drawable, as measured
};

// A key of what the drawn lighting depends on: environment, rotation, effects, and each
// drawable's path, order and terms.
std::uint64_t drawnKey(const scene::Scene& scene);
// A key of the lighting alone (environment and rotation).
std::uint64_t lightingKey(const scene::Scene& scene);

}  // namespace penumbra::editor
