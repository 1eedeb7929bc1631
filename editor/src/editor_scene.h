// What penumbra-editor shows: a scene drawn through the scene layer (penumbra/scene/scene.h) —
// the same code a game and penumbra-render draw with — plus what only an editor needs: a map
// loaded from a file (lit through the one routine core::computeEnvironmentLighting, as
// penumbra-render --env does), per-object overrides, the default policy penumbra-render uses
// (--path baked), and previews of the lighting.
#pragma once

#include <penumbra/bake/env_loader.h>
#include <penumbra/core/environment.h>
#include <penumbra/core/environment_lighting.h>
#include <penumbra/core/status.h>
#include <penumbra/gl/environment_background.h>
#include <penumbra/gl/framebuffer.h>
#include <penumbra/gl/tone_map.h>
#include <penumbra/runtime/path_choice.h>
#include <penumbra/scene/camera.h>
#include <penumbra/scene/scene.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace penumbra::editor {

struct Effects {
  bool shadows = true;          // off: SH PRT objects drawn with unshadowed SH irradiance
  bool interreflection = true;  // not available: a pack holds one transfer
  bool allFrequency = true;     // off: heroes take their SH transfer (or irradiance)
};

struct ViewSettings {
  double rotateYDeg = 0;  // environment rotated about +Y (a light at d moves to R·d)
  gl::ToneMapSettings tone;
  bool envBackground = true;  // else linear grey 0.18 (penumbra-render --background grey)
  scene::Camera camera;
  bool autoCamera = true;  // re-framed (scene::autoCamera) on open and on resize until moved
  Effects effects;
};

// Per object (drawable), what the panel shows and the override sets.
struct ObjectInfo {
  std::string name;
  int bakedOrder = 0;
  int drawnOrder = 0;
  std::size_t vertices = 0;
  std::string overrideText = "default";  // default | sh N | wavelet K | auto (chooser applied)
  bool hasSh = false, hasWavelet = false;
  std::size_t waveletLights = 0, drawnTerms = 0;  // drawnTerms 0: not on the wavelet path
  std::string drawnPath;                          // "SH n", "wavelet K", "SH irradiance n"
  // runtime::PathChooser's view (docs/PATH_CHOICE.md) at the last frame: the drawn path's
  // modelled error and cost, and what the chooser would pick.
  bool haveEstimate = false;
  double drawnError = 0, drawnCostMs = 0;
  runtime::Decision choice;
  double screenPixels = 0;
};

class EditorScene {
 public:
  // Needs a current GL 3.3 core context. A baked scene (penumbra-bake scene's OUT_DIR or its
  // scene_manifest.pnb), a .pnb pack, or any mesh penumbra-bake imports (mesh-only objects).
  static core::Expected<std::unique_ptr<EditorScene>> open(const std::string& path);

  // Loads an EXR/HDR map (penumbra-render's loader options: auto layout, negatives clamped) and
  // lights with it. On failure the previous lighting stays.
  core::Status setEnvironment(const std::string& path);
  // What the loader changed in the loaded map (non-finite texels set to 0, negatives clamped).
  const bake::EnvLoadStats& mapStats() const { return mapStats_; }
  // Lights with a baked environment of the scene, by name.
  core::Status setBakedEnvironment(const std::string& name);
  std::vector<std::string> bakedEnvironments() const;
  bool hasEnvironment() const { return current() != nullptr; }
  const std::string& environmentPath() const { return envPath_; }  // "" for a baked one
  // The radiance the previews show: the loaded map, or a baked environment's cube.
  const core::EnvironmentMap* environment() const;
  // Windowed radiance SH the SH paths are lit with (the map's own frame), order².
  const std::vector<glm::dvec3>& lightingRadiance() const;
  int lightingOrder() const;
  const core::WindowChoice& window() const;

  // Object `name` drawn with its first n² coefficients (0 = back to the default). Invalid input
  // for an unknown object or an order outside 1..baked.
  core::Status overrideOrder(const std::string& name, int order);
  // Object `name` on the wavelet path with K terms; invalid input without wavelet transport.
  core::Status overrideWavelet(const std::string& name, int terms);
  // K lighting terms of the triple product (a hero baked with penumbra-bake wavelet --glossy).
  core::Status overrideTriple(const std::string& name, int terms);
  // Object `name` follows runtime::PathChooser's decision every frame (hysteresis included).
  core::Status overrideAuto(const std::string& name);
  // An override as the scene file's "lighting" writes it: "default", "auto", "sh N", "wavelet K".
  core::Status applyOverride(const std::string& name, const std::string& text);
  // Every object on the chooser ("auto", as a game) or back to the default ("baked").
  core::Status setPolicy(const std::string& policy);

  // One frame (update + draw) of the view `settings` into `target`.
  void render(const ViewSettings& settings, const gl::Framebuffer& target);

  bool isPack() const { return !importedMesh_; }
  bool isBakedScene() const { return baked_; }
  // A baked scene's first environment's name, else empty.
  const std::string& defaultEnvironment() const { return defaultEnv_; }
  bool hasWaveletObjects() const { return scene_->maxWaveletFaceSize() > 0; }
  const std::string& path() const { return path_; }
  const scene::Bounds& bounds() const { return bounds_; }
  // Every object as of the last frame rendered (one update first if none was).
  std::vector<ObjectInfo> objects(const ViewSettings& settings, int viewHeight);
  std::vector<ObjectInfo> objects() const;
  core::Status setErrorBudget(double budget);
  double errorBudget() const { return scene_->chooserConfig().errorBudget; }
  std::size_t triangles() const { return scene_->triangles(); }
  const std::string& packMetadata() const { return meta_; }
  scene::Scene& scene() { return *scene_; }

 private:
  EditorScene() = default;
  core::Status prepare(const ViewSettings& settings, int width, int height);
  std::optional<std::size_t> findEntry(const std::string& name) const;
  const core::EnvironmentLighting* current() const;
  core::Status setOverride(std::size_t i, const scene::PathOverride& o, const std::string& text);

  std::unique_ptr<scene::Scene> scene_;
  std::string path_, meta_, envPath_, defaultEnv_;
  bool baked_ = false, importedMesh_ = false, updated_ = false;
  std::optional<core::EnvironmentMap> map_;  // a loaded map (previews, background)
  bake::EnvLoadStats mapStats_;
  std::optional<gl::EnvironmentBackground> mapBackground_;
  std::vector<scene::PathOverride> defaults_;  // penumbra-render --path baked
  std::vector<std::string> overrideText_;
  scene::Bounds bounds_;
};

}  // namespace penumbra::editor
