// The layer a game embeds: a baked scene (penumbra-bake scene's OUT_DIR) or a single pack, drawn
// with OpenGL. It owns the packs (mapped, read in place), the GPU buffers, the wavelet relighters
// and each object's path state; per frame the game sets the environment, its rotation and the
// camera, then calls update() and draw(). penumbra-render, penumbra-editor and every sample draw
// through this class, so what the editor previews is what a game draws (tests/gl/same_image_test
// renders one scene through all three and compares the pixels).
//
//   auto scene = scene::Scene::open("out/demo");          // once, GL context current
//   scene->setEnvironment("sunrise");                     // a baked environment, by name
//   every frame:
//     scene->setEnvironmentRotation(core::rotationAboutY(degrees));
//     scene->setCamera(camera, width, height);
//     scene->update();                                    // paths, lighting, CPU relighting
//     scene->draw();                                      // into the bound framebuffer
//
// Paths (runtime/path_choice.h, docs/PATH_CHOICE.md): each drawable (an object's mesh part) is
// drawn with SH PRT on the GPU (Sloan, Kautz & Snyder 2002: transfer in a buffer texture, lighting
// as a uniform array), with all-frequency wavelets relit on the CPU (Ng, Ramamoorthi & Hanrahan
// 2003: streamed vertex colours), or — objects baked as "mesh" (irradiance only) — with SH
// irradiance (Ramamoorthi & Hanrahan 2001). The chooser picks the path, SH order and term count
// per drawable from the lighting's spectrum, the drawable's transfer and its size on screen;
// setPathOverride() fixes it instead.
//
// Lighting: all of it comes from one core::EnvironmentLighting (core/environment_lighting.h) —
// SH objects and irradiance take its windowed SH, heroes and the chooser its cube resampled by
// core::lightingCube at the current rotation. Environments are the scene's baked ones, ones added
// with addEnvironment(), or SH / a cube the game computes (setEnvironmentSh, setEnvironmentCube).
//
// Threads: update() runs the wavelet products on the job system of SceneOptions (default: the one
// shared pool of core/job_system.h); everything else runs on the calling thread, which must hold
// the GL context. draw() issues GL calls only.
//
// GL state: draw() and drawBackground() set what they need (depth test LESS with writes for the
// scene, none for the background) and restore the previous depth, cull and blend state and the
// bound program and vertex array before returning. Each part is drawn with its glTF material
// (runtime::PackMaterial): single-sided parts with back faces culled, the base-colour texture
// multiplied per fragment (a textured part's transfer is baked for ρ = 1 at the receiver), MASK
// parts discarded below their cutoff, BLEND parts after all others, back to front, blended
// (src alpha, one minus src alpha) without depth writes.
//
// Memory: the packs are mapped (not read) and the wavelet transport is read in place; per
// drawable the GPU holds positions, indices and either the transfer (n²·channels floats per
// vertex, padded to whole RGBA texels) or streamed colours (3 × 3 floats per vertex) or normals;
// per hero the CPU holds one RGB output row per vertex. No allocation happens in update() or
// draw() unless the environment, its rotation, a path or an override changes.
#pragma once

#include <penumbra/core/environment_lighting.h>
#include <penumbra/core/job_system.h>
#include <penumbra/core/status.h>
#include <penumbra/runtime/baked_scene.h>
#include <penumbra/runtime/path_choice.h>
#include <penumbra/runtime/reshade.h>
#include <penumbra/runtime/wavelet_relight.h>
#include <penumbra/scene/camera.h>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace penumbra::scene {

struct SceneOptions {
  core::JobSystem* jobs = nullptr;  // wavelet relighting; null: core::defaultJobSystem()
  runtime::PathChooserConfig chooser;
  core::WaveletPriority waveletPriority = core::WaveletPriority::kArea;
  bool perVertexIrradiance = false;  // irradiance evaluated per vertex (else per fragment)
  // Heroes relit by the GPU's compute shader (gl/wavelet_compute.h) where the context has one
  // (OpenGL 4.3): the colours go from the dispatch to the draw without reaching the CPU, and the
  // chooser's cost model takes the GPU terms (PathChooserConfig::waveletDevice). A hero whose
  // transport does not fit the device's storage buffers stays on the CPU; DrawableInfo says which.
  bool gpuWavelets = false;
  runtime::BakedSceneOptions baked;  // pack checks
};

// How a drawable is drawn now.
// kGlossy: glossy PRT (Sloan, Kautz & Snyder 2002 §6, CPCA of Sloan et al. 2003) for parts whose
// SH pack holds glossy transfer: highlights that follow the view, the diffuse PRT term added.
// kTriple: the all-frequency glossy triple product (runtime/triple_relight.h; Ng, Ramamoorthi &
// Hanrahan 2004) for parts whose pack object holds triple data (format 1.6, `penumbra-bake
// wavelet --glossy`): sharp shadows and highlights, relit on the CPU when the lighting or the
// camera's eye changes, drawn as streamed vertex colours.
enum class DrawnPath { kNone, kSh, kWavelet, kIrradiance, kGlossy, kTriple };
// "none", "sh", "wavelet", "irradiance", "glossy", "triple"
const char* drawnPathName(DrawnPath p);

// A fixed path instead of the chooser's (tools, debugging, artists' overrides).
struct PathOverride {
  enum class Mode { kAuto, kSh, kWavelet, kIrradiance, kGlossy, kTriple };
  Mode mode = Mode::kAuto;
  int shOrder = 0;        // kSh: 1..baked order (0: the baked order)
  std::size_t terms = 0;  // kWavelet, kTriple: ≥ 1 (clamped to the lights, 6·N²)
};

// Effects an editor may switch off for the whole scene.
struct SceneEffects {
  bool shadows = true;       // off: SH PRT drawables are drawn with (unshadowed) irradiance
  bool allFrequency = true;  // off: heroes take their SH path (or irradiance)
};

// What a drawable is and how it was drawn in the last update(), for tools.
struct DrawableInfo {
  std::string name;  // the object's name, "object/part" when it has several parts
  std::size_t object = 0, part = 0;
  std::size_t vertices = 0, triangles = 0;
  int bakedOrder = 0;                                 // SH transfer order, 0 when none
  std::size_t lights = 0;                             // wavelet lights 6·N², 0 when none
  int waveletFaceSize = 0;                            // N, 0 when none
  int glossyOrder = 0;                                // glossy transfer order, 0 when none
  std::size_t glossyClusters = 0, glossyVectors = 0;  // CPCA K and N (0: whole matrices)
  int tripleFaceSize = 0;                             // triple product data's N, 0 when none
  glm::dvec3 worldMin{0.0}, worldMax{0.0};
  double screenPixels = 0;     // projected diameter at the last update
  runtime::Decision decision;  // the chooser's, whatever the override
  PathOverride override;
  DrawnPath path = DrawnPath::kNone;
  int shOrder = 0;            // kSh, kIrradiance, kGlossy: order drawn
  std::size_t terms = 0;      // kWavelet, kTriple: K drawn
  double estimatedError = 0;  // of the drawn path (the chooser's model)
  double estimatedCostMs = 0;
  runtime::WaveletFrameStats relight;  // the last relighting (kWavelet; on the GPU: the CPU's
                                       // share, selection and issuing the dispatch)
  bool waveletOnGpu = false;           // relit by the compute shader (SceneOptions::gpuWavelets)
  runtime::TripleFrameStats tripleRelight;  // the last triple relighting (kTriple)
  // With setDrawTiming(true): the GPU time of its latest timed draw (gl/gpu_timer.h: a few
  // frames late), −1 until one came back.
  double gpuMs = -1;
};

// An editable albedo (Scene::editableAlbedos).
struct EditableAlbedo {
  std::size_t drawable = 0;
  std::string name;  // the drawable's
  glm::vec3 albedo{0.0f};
};

class Scene {
 public:
  // Needs a current OpenGL 3.3 core context. `path`: a scene directory, its scene_manifest.pnb,
  // or one .pnb pack (its objects become the scene; it has no environment until one is added).
  // Errors name the file: I/O, invalid packs or manifest, GL programs that do not build.
  static core::Expected<std::unique_ptr<Scene>> open(const std::string& path,
                                                     const SceneOptions& options = {});
  // A scene already opened by runtime::BakedScene (e.g. from bytes in memory).
  static core::Expected<std::unique_ptr<Scene>> create(runtime::BakedScene baked,
                                                       const SceneOptions& options = {});
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  // ---- environments ---------------------------------------------------------------------------
  std::size_t environmentCount() const;
  const core::EnvironmentLighting& environment(std::size_t i) const;
  std::optional<std::size_t> findEnvironment(std::string_view name) const;
  // Adds (or replaces, by name) an environment; validated. Its cube must be at least as large as
  // every hero's face size.
  core::Status addEnvironment(core::EnvironmentLighting lighting);
  // The environment lit with from now on (usage error naming the known ones when unknown).
  core::Status setEnvironment(std::string_view name);
  // SH the game computed itself: order² RGB radiance coefficients (core/sh.h basis, radiance, no
  // 1/π), order 1..8, used as they are (no window). Heroes are lit by these SH evaluated on a
  // small cube (smooth light: the chooser will normally keep them on SH).
  core::Status setEnvironmentSh(int order, const std::vector<glm::dvec3>& radiance);
  // A cube the game captured (kCube map, power-of-two faces): through the one routine
  // core::computeEnvironmentLighting, window auto, at the scene's SH order.
  core::Status setEnvironmentCube(const core::EnvironmentMap& cube);
  // Name of the environment lit with ("" before any was set).
  const std::string& currentEnvironment() const;
  // The environment carried along by R (a light at d moves to R·d); R a proper rotation.
  core::Status setEnvironmentRotation(const glm::dmat3& worldFromMap);
  const glm::dmat3& environmentRotation() const;

  // ---- per frame ------------------------------------------------------------------------------
  void setCamera(const Camera& camera, int viewportWidth, int viewportHeight);
  const Camera& camera() const;
  // Chooses paths, lights SH drawables, relights heroes on the CPU and streams their colours.
  // Fails (invalid input) when no environment is set.
  core::Status update();
  // Draws every drawable with the path update() chose into the bound framebuffer (viewport as
  // set by the caller), linear exit radiance into RGB.
  void draw();
  // The current environment's cube behind the scene (full-screen, depth off); call before draw().
  // `scale` multiplies the radiance.
  core::Status drawBackground(float scale = 1.0f);

  // ---- material edits without a re-bake (runtime/reshade.h) ----------------------------------
  // Drawables whose albedo their SH pack's re-shading expression keeps editable, with the albedo
  // drawn now. A new albedo re-evaluates the rows whose expression involves it (in every
  // drawable of that pack, interreflected light included) and re-uploads only those; invalid
  // input when the drawable is not editable, rho is outside [0, 1], or the pack's transfer is not
  // the expression's (RGB, same order).
  std::vector<EditableAlbedo> editableAlbedos();
  core::Status setEditableAlbedo(std::size_t drawable, const glm::vec3& rho,
                                 runtime::ReshadeUpdateStats* stats = nullptr);

  // ---- tools ----------------------------------------------------------------------------------
  std::size_t drawableCount() const;
  const DrawableInfo& drawable(std::size_t i) const;
  std::optional<std::size_t> findDrawable(std::string_view name) const;
  // Invalid input for an order outside 1..baked, terms 0, or a path the drawable has no data for.
  core::Status setPathOverride(std::size_t drawable, const PathOverride& override);
  void setEffects(const SceneEffects& effects);
  // Times every drawable's draw on the GPU (DrawableInfo::gpuMs), for tools that show what each
  // path costs; off by default (a query per drawable per frame).
  void setDrawTiming(bool on);
  const SceneEffects& effects() const;
  // Error budget and the other chooser knobs; invalid input when PathChooser refuses them.
  core::Status setChooserConfig(const runtime::PathChooserConfig& config);
  const runtime::PathChooserConfig& chooserConfig() const;
  // The spectrum the chooser used for drawables of wavelet face size n at the last update (null
  // before the first one, or when no drawable has that size; n = 0: the SH-only spectrum).
  const runtime::LightingSpectrum* spectrum(int faceSize) const;
  // The latest exit radiance of an all-frequency drawable (rows × 3 floats) or null: the triple
  // product's while it is drawn with kTriple (or has no wavelet transport), else the wavelet
  // relighter's.
  const std::vector<float>* waveletColors(std::size_t drawable) const;
  // The exit radiance per vertex that the last update() prepared for `drawable`, before its
  // base-colour texture, computed on the CPU (tools compare it with references): SH PRT
  // outputScale · Σ L_i T_i at the drawn order; wavelets and triple their relighter's rows;
  // irradiance (ρ/π)·E(Rᵀn) at each vertex normal (per-fragment shading interpolates the normal
  // instead).
  // Invalid input before the first update() or when the drawable was not drawn.
  core::Status vertexRadiance(std::size_t drawable, std::vector<glm::vec3>* out) const;

  const runtime::BakedScene& baked() const;
  Bounds worldBounds() const;
  std::size_t triangles() const;
  // The SH order environments are lit at: the highest baked order (3 when none is baked).
  int lightingOrder() const;
  // The face size a cube needs for every hero: max N (0 without heroes).
  int maxWaveletFaceSize() const;

 private:
  struct Impl;
  explicit Scene(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace penumbra::scene
