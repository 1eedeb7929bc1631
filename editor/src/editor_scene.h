// What penumbra-editor shows: a scene (a .pnb pack's SH PRT objects, or an imported mesh lit by SH
// irradiance), an environment map and the view settings, rendered exactly as penumbra-render
// renders the same settings (the same penumbra_render_scene code, the same lighting steps:
// project to the scene's order, auto window, rotate about +Y).
#pragma once

#include "camera.h"
#include "prt_render_scene.h"
#include "render_scene.h"
#include "wavelet_render_scene.h"

#include <penumbra/core/environment.h>
#include <penumbra/core/sh_irradiance.h>
#include <penumbra/core/status.h>
#include <penumbra/gl/environment_background.h>
#include <penumbra/gl/framebuffer.h>
#include <penumbra/gl/irradiance_shading.h>
#include <penumbra/gl/mesh_buffers.h>
#include <penumbra/gl/tone_map.h>
#include <penumbra/runtime/baked_scene.h>
#include <penumbra/runtime/lighting_spectrum.h>
#include <penumbra/runtime/path_choice.h>
#include <penumbra/runtime/prt_scene.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace penumbra::editor {

struct Effects {
  bool shadows = true;          // off: pack objects drawn with unshadowed SH irradiance instead
  bool interreflection = true;  // not available: a pack holds one transfer (see available())
  // Objects with wavelet transport drawn on the all-frequency path (as penumbra-render does);
  // off: their SH transfer when the pack has one, else unshadowed SH irradiance.
  bool allFrequency = true;
};

struct ViewSettings {
  double rotateYDeg = 0;  // environment rotated about +Y (a light at d moves to R·d)
  gl::ToneMapSettings tone;
  bool envBackground = true;  // else linear grey 0.18 (penumbra-render --background grey)
  render::Camera camera;
  bool autoCamera = true;  // re-framed (render::autoCamera) on open and on resize until moved
  Effects effects;
};

// Per object, what the panel shows and the override sets.
struct ObjectInfo {
  std::string name;
  int bakedOrder = 0;
  int drawnOrder = 0;
  std::size_t vertices = 0;
  int overrideOrder = 0;                 // sh override order, 0: none
  std::string overrideText = "default";  // default | sh N | wavelet K | auto (chooser applied)
  bool hasSh = false, hasWavelet = false;
  std::size_t waveletLights = 0, drawnTerms = 0;  // drawnTerms 0: not on the wavelet path
  std::string drawnPath;                          // "SH n", "wavelet K", "SH irradiance n"
  // runtime::PathChooser's view (docs/PATH_CHOICE.md), when a map is loaded and the scene is a
  // pack: the drawn order's modelled error and cost, and what the chooser would pick now.
  bool haveEstimate = false;
  double drawnError = 0, drawnCostMs = 0;
  runtime::Decision choice;
  double screenPixels = 0;
};

class EditorScene {
 public:
  // Needs a current GL 3.3 core context. Opens a .pnb pack (by its extension), a baked scene
  // (penumbra-bake scene's OUT_DIR or its scene_manifest.json: runtime::BakedScene) or any mesh
  // penumbra-bake imports.
  static core::Expected<std::unique_ptr<EditorScene>> open(const std::string& path);

  // Loads an EXR/HDR map (penumbra-render's loader options: auto layout, negatives clamped),
  // projects it and uploads the background. On failure the previous map stays.
  core::Status setEnvironment(const std::string& path);
  bool hasEnvironment() const { return env_.has_value(); }
  const std::string& environmentPath() const { return envPath_; }
  const core::EnvironmentMap* environment() const { return env_ ? &*env_ : nullptr; }
  // Windowed radiance SH actually used for the lighting (the map's own frame), order².
  const std::vector<glm::dvec3>& lightingRadiance() const { return windowed_; }
  int lightingOrder() const { return order_; }
  const core::WindowChoice& window() const { return window_; }

  // Object `name` drawn with its first n² coefficients (0 = no override). Invalid input for an
  // unknown object or an order outside 1..baked; usage for packs-only features on a mesh scene.
  core::Status overrideOrder(const std::string& name, int order);
  // Object `name` on the wavelet path with K terms (clamped to its lights); invalid input when it
  // has no wavelet transport.
  core::Status overrideWavelet(const std::string& name, int terms);
  // Object `name` follows runtime::PathChooser's decision every frame (hysteresis included).
  core::Status overrideAuto(const std::string& name);

  // Renders the 3D view (no UI) into `target` with `settings`; lighting follows the settings'
  // rotation and effects.
  void render(const ViewSettings& settings, const gl::Framebuffer& target);

  bool isPack() const { return pack_.has_value() || wavelet_.has_value() || baked_.has_value(); }
  // A baked scene directory: its first environment's map (the manifest's source), else empty.
  bool isBakedScene() const { return baked_.has_value(); }
  const std::string& defaultEnvironment() const { return defaultEnv_; }
  bool hasWaveletObjects() const { return wavelet_.has_value() && wavelet_->objectCount() > 0; }
  const std::string& path() const { return path_; }
  const render::Bounds& bounds() const { return bounds_; }
  // Runs the path chooser once (its hysteresis advances a frame) for the view `settings` of
  // height viewHeight pixels, and reports every object.
  std::vector<ObjectInfo> objects(const ViewSettings& settings, int viewHeight);
  std::vector<ObjectInfo> objects() const;
  // The chooser's global error budget (relative L2 of exit radiance); invalid input if <= 0.
  core::Status setErrorBudget(double budget);
  double errorBudget() const { return chooserConfig_.errorBudget; }
  std::size_t triangles() const { return triangles_; }
  const std::string& packMetadata() const { return meta_; }

 private:
  EditorScene() = default;
  core::Status openBaked(const std::string& path);
  core::Status updateLighting(double rotateYDeg, bool shadows);
  core::Status updateWaveletLighting(double rotateYDeg);
  std::optional<std::size_t> findEntry(const std::string& name, std::string* names) const;
  void choosePaths(const ViewSettings& settings, int viewHeight);
  enum class Override { kNone, kSh, kWavelet, kAuto };
  // Which path entry i takes now (after overrides, effects and the chooser).
  enum class Drawn { kSh, kWavelet, kIrradiance };
  Drawn drawnPath(std::size_t i, const ViewSettings& settings, std::size_t* terms) const;

  std::string path_, meta_, envPath_, defaultEnv_;
  std::optional<runtime::BakedScene> baked_;
  std::optional<runtime::PrtScene> prt_;
  std::optional<render::PrtRenderScene> pack_;
  std::optional<render::RenderScene> meshes_;
  std::optional<render::WaveletRenderScene> wavelet_;
  // Pack objects ("entries"): the PrtScene's objects first (entry i = PRT object i), then wavelet
  // objects without SH transfer. Per entry:
  std::vector<std::string> names_;
  std::vector<int> entrySh_, entryWavelet_;  // index in prt_/pack_ and in wavelet_, or -1
  std::vector<std::size_t> entryVertices_;
  std::vector<glm::vec3> entryAlbedo_;
  std::vector<glm::dmat4> entryWorld_;
  std::vector<Override> overrideKind_;
  std::vector<int> overrideValue_;
  std::vector<runtime::WaveletObjectInfo> waveletInfo_;
  std::vector<runtime::Decision> lastChoice_;
  std::vector<std::size_t> appliedTerms_;  // terms last given to wavelet_ per entry
  std::vector<double> entryPixels_;
  bool haveChoices_ = false;
  double waveletLitRotation_ = 1e300;
  bool waveletDirty_ = true;
  std::vector<gl::MeshBuffers> packMeshes_;  // pack objects as plain meshes for "shadows off"
  std::vector<int> overrides_;
  std::vector<render::Bounds> objectBounds_;  // world space, per pack object
  std::optional<runtime::LightingSpectrum> spectrum_;
  runtime::PathChooserConfig chooserConfig_;
  std::optional<runtime::PathChooser> chooser_;
  std::vector<runtime::PathState> pathStates_;
  std::optional<gl::IrradianceShading> irradiance_;
  std::optional<core::EnvironmentMap> env_;
  std::optional<gl::EnvironmentBackground> background_;
  std::vector<glm::dvec3> windowed_;  // radiance · window factors, order_²
  int order_ = 3;
  core::WindowChoice window_;
  render::Bounds bounds_;
  std::size_t triangles_ = 0;
  // Lighting state last uploaded, to skip work when nothing changed.
  double litRotation_ = 1e300;
  bool litShadows_ = true;
  bool lightingDirty_ = true;
};

// Right-handed rotation about +Y by `deg` degrees, as penumbra-render's --rotate-y.
glm::dmat3 rotationY(double deg);

}  // namespace penumbra::editor
