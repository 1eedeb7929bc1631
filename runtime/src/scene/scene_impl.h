// The scene layer's private state (scene.h): one Drawable per mesh part, the lighting derived
// from the current environment, and the GL programs.
#pragma once

#include <penumbra/gl/environment_background.h>
#include <penumbra/gl/glossy_shading.h>
#include <penumbra/gl/gpu_timer.h>
#include <penumbra/gl/irradiance_shading.h>
#include <penumbra/gl/mesh_buffers.h>
#include <penumbra/gl/prt_mesh_buffers.h>
#include <penumbra/gl/prt_shading.h>
#include <penumbra/gl/streamed_color_mesh.h>
#include <penumbra/gl/vertex_color_shading.h>
#include <penumbra/gl/wavelet_compute.h>
#include <penumbra/runtime/lighting.h>
#include <penumbra/runtime/lighting_spectrum.h>
#include <penumbra/runtime/wavelet_relight.h>
#include <penumbra/scene/scene.h>

#include <penumbra/gl/surface.h>

#include "scene_glossy.h"
#include "scene_triple.h"

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <vector>

namespace penumbra::scene {

struct ReshadeState;  // scene_reshade.cpp

struct Drawable {
  const runtime::BakedObject* object = nullptr;
  const runtime::BakedPart* part = nullptr;
  glm::vec3 albedo{0.8f};  // of the mesh pack object (irradiance path; the factor when textured)
  // Its glTF material (runtime::PackMaterial): the surface every path draws with, culling of
  // single-sided surfaces, BLEND drawn after the opaque ones, and the factor a textured hero's
  // streamed colours (baked for ρ = 1) are multiplied by.
  gl::Surface surface;
  bool singleSided = false, blend = false;
  glm::vec3 colorScale{1.0f};
  const float* texcoords = nullptr;  // in the mesh pack, 2 per vertex, or null

  std::optional<gl::PrtMeshBuffers> sh;  // SH transfer on the GPU
  // Heroes: the transport read in place from the mapped pack, its relighter and colour stream.
  core::WaveletTransportView transport;
  runtime::WaveletObjectInfo waveletInfo;
  std::unique_ptr<runtime::WaveletRelighter> relighter;
  std::optional<gl::StreamedColorMesh> stream;
  mutable std::vector<float> rgb;  // rows × 3, the relighter's output
  // SceneOptions::gpuWavelets: the compute relighter; rgb is then read back only when asked
  // (waveletColors, vertexRadiance), rgbStale saying it must be.
  std::optional<gl::WaveletComputeRelighter> gpu;
  mutable bool rgbStale = false;
  // The CPU copy of the colours (reads the GPU's back when they are newer).
  core::Status syncColors() const;
  std::optional<gl::MeshBuffers> plain;    // irradiance: mesh-only parts, or as a fallback
  std::unique_ptr<GlossyDrawable> glossy;  // glossy PRT (scene_glossy.cpp), or null
  std::unique_ptr<TripleDrawable> triple;  // triple product (scene_triple.cpp), or null

  runtime::ObjectCapabilities caps;
  runtime::PathState state;
  PathOverride override;

  // What update() decided and prepared for draw().
  DrawnPath path = DrawnPath::kNone;
  std::vector<glm::vec3> shLighting;  // order² RGB in the bake frame (SH path)
  std::uint64_t shLitGeneration = 0;
  int shLitOrder = 0;
  std::uint64_t waveletLitGeneration = 0;
  std::size_t waveletLitTerms = 0;
  std::vector<std::uint32_t> terms;  // the K lights relit (increasing), reused every frame
  gl::GpuTimer timer;                // setDrawTiming
};

// Spectrum of the current lighting for drawables of one wavelet face size (0: SH only).
struct SpectrumSlot {
  int faceSize = 0;
  std::optional<runtime::LightingSpectrum> spectrum;
};

struct Scene::Impl {
  Impl(SceneOptions o, runtime::BakedScene b, gl::PrtShading p, gl::VertexColorShading v,
       gl::IrradianceShading i, runtime::PathChooser c)
      : options(std::move(o)),
        baked(std::move(b)),
        prt(std::move(p)),
        vertexColors(std::move(v)),
        irradiance(std::move(i)),
        chooser(std::move(c)) {}

  core::Status upload();
  core::Status prepareLighting();
  core::Status ensurePlain(Drawable& d);
  void choosePath(Drawable& d, DrawableInfo& info);
  core::Status prepare(Drawable& d, DrawableInfo& info);
  // scene_glossy.cpp: the part's glossy transfer (from its SH pack) onto the GPU; per lighting
  // change its projection or product; its draw.
  core::Status uploadGlossy(Drawable& d, DrawableInfo& info, const runtime::PackView& v,
                            std::size_t index);
  core::Status prepareGlossy(Drawable& d, const DrawableInfo& info);
  void drawGlossy(Drawable& d);
  // scene_triple.cpp: the part's triple data (in whichever of its packs holds it) with a relighter
  // and a colour stream; per lighting, K or eye change its relighting; its draw. restream: the
  // stream holds another path's colours (shared with the wavelet path).
  core::Status uploadTriple(Drawable& d, DrawableInfo& info);
  core::Status prepareTriple(Drawable& d, DrawableInfo& info, bool restream);
  void drawTriple(Drawable& d);
  const SpectrumSlot* slotFor(int faceSize) const;

  SceneOptions options;
  runtime::BakedScene baked;
  gl::PrtShading prt;
  gl::VertexColorShading vertexColors;
  gl::IrradianceShading irradiance;
  runtime::PathChooser chooser;
  std::optional<gl::GlossyShading> glossyShading;    // created with the first glossy drawable
  std::vector<std::unique_ptr<Drawable>> drawables;  // stable: caps.wavelet points into them
  std::vector<DrawableInfo> infos;
  int lightingOrder = 3;
  int maxFaceSize = 0;
  std::size_t triangles = 0;
  SceneEffects effects;
  bool timeDraws = false;

  // Environments and the current one.
  std::vector<core::EnvironmentLighting> environments;
  std::optional<core::EnvironmentLighting> gameLighting;  // setEnvironmentSh / Cube
  int currentIndex = -1;                                  // into environments, or
  bool gameCurrent = false;                               // gameLighting
  std::string currentName;
  const core::EnvironmentLighting* current() const {
    return gameCurrent         ? &*gameLighting
           : currentIndex >= 0 ? &environments[std::size_t(currentIndex)]
                               : nullptr;
  }
  std::uint64_t environmentId = 0;  // changes with every environment change
  glm::dmat3 rotation{1.0};

  // Derived from (current, rotation); rebuilt when `dirty`. generation counts rebuilds.
  bool dirty = true;
  std::uint64_t generation = 0;
  std::optional<runtime::Lighting> lighting;  // windowed SH, rotated
  int irradianceOrder = 0;
  std::vector<SpectrumSlot> spectra;

  Camera camera;
  int viewportWidth = 1, viewportHeight = 1;

  // Base-colour textures by the pack bytes they come from (objects may share one image).
  std::map<const std::uint8_t*, std::unique_ptr<gl::BaseColorTexture>> textures;
  core::Status bindMaterial(Drawable& d, const runtime::PackView& v, std::size_t index);

  std::vector<std::pair<double, Drawable*>> blendOrder;  // scratch of draw(), reused

  std::optional<gl::EnvironmentBackground> background;
  std::uint64_t backgroundId = 0;  // environmentId it shows (0: none)

  // Re-shading evaluators of the SH packs that hold an expression, built on first use.
  std::shared_ptr<ReshadeState> reshade;
};

}  // namespace penumbra::scene
