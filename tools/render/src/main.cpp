// penumbra-render: renders an imported scene lit by an environment map's SH irradiance
// (Ramamoorthi & Hanrahan 2001), or a baked .pnb pack's SH PRT objects (Sloan, Kautz & Snyder
// 2002) and all-frequency wavelet objects (Ng, Ramamoorthi & Hanrahan 2003: relit on the CPU,
// colours streamed to the GPU), through a headless EGL context, to a tone-mapped PNG and/or EXR.
#include "camera.h"
#include "image_output.h"
#include "prt_render_scene.h"
#include "render_scene.h"
#include "wavelet_lighting.h"
#include "wavelet_render_scene.h"

#include <penumbra/bake/env_loader.h>
#include <penumbra/bake/import.h>
#include <penumbra/core/sh.h>
#include <penumbra/core/sh_irradiance.h>
#include <penumbra/core/sh_projection.h>
#include <penumbra/gl/environment_background.h>
#include <penumbra/gl/irradiance_shading.h>
#include <penumbra/gl/tone_map.h>
#include <penumbra/gl_headless/headless_context.h>
#include <penumbra/runtime/lighting.h>
#include <penumbra/runtime/pack.h>
#include <penumbra/runtime/prt_scene.h>
#include <penumbra/runtime/wavelet_relight.h>

#include <CLI/CLI.hpp>
#include <glm/ext/scalar_constants.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

namespace penumbra::render {
namespace {

struct Args {
  std::string mesh, pack, env, layout = "auto", window = "auto", shading = "fragment";
  std::string camera = "auto", out, exr, albedo, tone = "aces", background = "env";
  int order = 3, width = 1024, height = 768;
  double rotateYDeg = 0, exposure = 0, fov = 40;
  int terms = 200;
  std::string select = "area";
  int threads = 0;
  // Options given explicitly (combinations that make no sense are usage errors).
  CLI::Option *termsOption = nullptr, *selectOption = nullptr, *cameraOption = nullptr,
              *widthOption = nullptr, *heightOption = nullptr, *fovOption = nullptr;
  bool given(const CLI::Option* o) const { return o && o->count() > 0; }
};

// A pack's two paths in one frame: SH PRT objects, then wavelet objects (either may be absent).
class PackShader : public SceneShader {
 public:
  PackShader(SceneShader* sh, SceneShader* wavelet) : sh_(sh), wavelet_(wavelet) {}
  void setCamera(const glm::dmat4& view, const glm::dmat4& projection) override {
    for (SceneShader* s : {sh_, wavelet_})
      if (s) s->setCamera(view, projection);
  }
  void drawScene() override {
    for (SceneShader* s : {sh_, wavelet_})
      if (s) s->drawScene();
  }

 private:
  SceneShader* sh_;
  SceneShader* wavelet_;
};

core::WaveletPriority priorityOf(const std::string& select) {
  return select == "unweighted"  ? core::WaveletPriority::kUnweighted
         : select == "transport" ? core::WaveletPriority::kTransport
                                 : core::WaveletPriority::kArea;
}

int fail(const core::Status& s) {
  std::fprintf(stderr, "penumbra-render: %s\n", s.message().c_str());
  return s.exitCode() == 0 ? 4 : s.exitCode();
}

// Right-handed rotation about +Y (a light at d moves to R·d), as penumbra-bake's --rotate-y.
glm::dmat3 rotationY(double deg) {
  const double a = deg * glm::pi<double>() / 180.0, c = std::cos(a), s = std::sin(a);
  return glm::dmat3(glm::dvec3(c, 0, -s), glm::dvec3(0, 1, 0), glm::dvec3(s, 0, c));
}

bool parseRgb(const std::string& text, glm::vec3* out) {
  std::istringstream in(text);
  char c1 = 0, c2 = 0;
  float r, g, b;
  std::string rest;
  if (!(in >> r >> c1 >> g >> c2 >> b) || c1 != ',' || c2 != ',' || (in >> rest)) return false;
  *out = {r, g, b};
  return r >= 0 && r <= 1 && g >= 0 && g <= 1 && b >= 0 && b <= 1;
}

// A per-pixel wavelet pack (penumbra-bake wavelet --view): its rows are the pixels of the baked
// view (row y·width + x, row 0 at the top), so the relit rows are the image; no GL is involved.
int renderPixelPack(const Args& a, const runtime::PackView& view, const core::EnvironmentMap& env,
                    const gl::ToneMapSettings& tone, const bake::EnvLoadStats& envStats) {
  for (std::size_t i = 0; i < view.objectCount(); ++i) {
    const runtime::PackWaveletInfo* w = view.wavelet(i);
    if (!w) continue;
    const core::WaveletTransport t = view.copyWaveletTransport(i);
    runtime::WaveletRelighter relighter(t, a.threads);
    const core::EnvironmentMap cube =
        waveletLightingCube(env, int(w->faceSize), rotationY(a.rotateYDeg));
    if (core::Status s = relighter.setLighting(cube); !s) return fail(s);
    runtime::WaveletRelightOptions options;
    options.priority = priorityOf(a.select);
    options.terms = std::min(std::size_t(a.terms), std::size_t(w->lights));
    std::vector<float> rgb(std::size_t(w->rows) * 3);
    const runtime::WaveletFrameStats stats = relighter.relight(options, rgb.data());
    gl::RgbaImage image;
    image.width = int(w->width);
    image.height = int(w->height);
    image.rgba.assign(std::size_t(w->rows) * 4, 1.0f);
    for (std::size_t r = 0; r < w->rows; ++r)
      for (int c = 0; c < 3; ++c) image.rgba[r * 4 + std::size_t(c)] = rgb[r * 3 + std::size_t(c)];
    if (!a.out.empty()) {
      if (auto s = writePng(a.out, image, tone); !s) return fail(s);
    }
    if (!a.exr.empty()) {
      if (auto s = writeLinearExr(a.exr, image); !s) return fail(s);
    }
    std::printf(
        "penumbra-render: per-pixel wavelet view '%s' %ux%u; %s %s (%zu texels); %zu terms (%s) "
        "of %llu, %.2f ms; CPU image, no GL\n",
        std::string(view.object(i).name).c_str(), w->width, w->height, a.env.c_str(),
        envStats.format.c_str(), envStats.texels, stats.terms, a.select.c_str(),
        static_cast<unsigned long long>(w->lights), stats.milliseconds);
    return 0;
  }
  return fail(core::Status::internal("renderPixelPack(): no wavelet object"));
}

int run(const Args& a) {
  // ---- options that need no file ----------------------------------------------------------
  bake::EnvLoadOptions envOptions;
  if (!bake::parseEnvLayout(a.layout, &envOptions.layout)) {
    return fail(core::Status::usage(
        "--layout '" + a.layout + "' is not one of auto, equirect, hcross, vcross, probe, faces"));
  }
  core::ShWindow window;
  if (!core::parseShWindow(a.window, &window)) {
    return fail(
        core::Status::usage("--window '" + a.window + "' is not one of none, hann, lanczos, auto"));
  }
  const bool prt = !a.pack.empty();
  if (prt == !a.mesh.empty()) {
    return fail(core::Status::usage("give exactly one of --mesh MESH and --pack PACK.pnb"));
  }
  const bool waveletOptions = a.given(a.termsOption) || a.given(a.selectOption);
  if (!prt && waveletOptions) {
    return fail(core::Status::usage(
        "--terms and --select apply to --pack packs with wavelet objects, not to --mesh"));
  }
  if (a.given(a.termsOption) && a.terms == 0) {
    return fail(core::Status::usage("--terms must be at least 1"));
  }
  if (prt && !a.albedo.empty()) {
    return fail(core::Status::usage("--albedo applies to --mesh only (a pack's albedo is baked)"));
  }
  if (!prt && (a.order < 1 || a.order > gl::kMaxGlShOrder)) {
    return fail(core::Status::usage("--order " + std::to_string(a.order) + " is outside 1.." +
                                    std::to_string(gl::kMaxGlShOrder) +
                                    " (the GL irradiance shaders' range)"));
  }
  const gl::ShadingRate rate =
      a.shading == "vertex" ? gl::ShadingRate::kPerVertex : gl::ShadingRate::kPerFragment;
  gl::ToneMapSettings tone;
  tone.exposureEv = a.exposure;
  tone.curve = a.tone == "reinhard" ? gl::ToneCurve::kReinhard
               : a.tone == "clamp"  ? gl::ToneCurve::kClamp
                                    : gl::ToneCurve::kAces;
  std::optional<glm::vec3> albedo;
  if (!a.albedo.empty()) {
    glm::vec3 v;
    if (!parseRgb(a.albedo, &v)) {
      return fail(core::Status::usage("--albedo '" + a.albedo + "' is not r,g,b in [0, 1]"));
    }
    albedo = v;
  }
  if (a.out.empty() && a.exr.empty()) {
    return fail(core::Status::usage("nothing to write: give -o OUT.png and/or --exr OUT.exr"));
  }
  if (!std::isfinite(a.rotateYDeg) || !std::isfinite(a.exposure)) {
    return fail(core::Status::usage("--rotate-y and --exposure must be finite"));
  }

  // ---- inputs -----------------------------------------------------------------------------
  envOptions.clampNegative = true;  // lossy EXR codecs leave small negative texels
  bake::EnvLoadStats envStats;
  auto env = bake::loadEnvironment(a.env, envOptions, &envStats);
  if (!env) return fail(env.status());

  bake::ImportedScene imported;
  std::optional<runtime::PrtScene> prtScene;
  std::optional<runtime::PackFile> packFile;
  bool anyWavelet = false, anyVertexWavelet = false;
  if (prt) {
    auto pack = runtime::PackFile::open(a.pack);
    if (!pack) return fail(pack.status());
    packFile.emplace(std::move(pack.value()));
    const runtime::PackView& view = packFile->view();
    bool anyTransfer = false;
    std::size_t pixelObjects = 0;
    for (std::size_t i = 0; i < view.objectCount(); ++i) {
      const runtime::PackWaveletInfo* w = view.wavelet(i);
      anyWavelet = anyWavelet || w;
      anyVertexWavelet = anyVertexWavelet || (w && w->rowKind == runtime::WaveletRows::kVertices);
      pixelObjects += w && w->rowKind == runtime::WaveletRows::kPixels;
      anyTransfer = anyTransfer || view.object(i).hasTransfer();
    }
    if (!anyWavelet && waveletOptions) {
      return fail(core::Status::usage(a.pack +
                                      " is an SH PRT pack: --terms and --select apply to packs "
                                      "with wavelet objects only"));
    }
    if (pixelObjects > 0) {
      if (pixelObjects > 1 || anyVertexWavelet || anyTransfer) {
        return fail(core::Status::usage(
            a.pack +
            ": a per-pixel (--view) wavelet pack must hold that one view only to be "
            "rendered; write its rows with penumbra-bake relight instead"));
      }
      if (a.given(a.cameraOption) || a.given(a.widthOption) || a.given(a.heightOption) ||
          a.given(a.fovOption)) {
        return fail(core::Status::usage(
            a.pack +
            " is a per-pixel (--view) wavelet pack: its camera and size were fixed by "
            "the bake; drop --camera, --fov, --width and --height"));
      }
      return renderPixelPack(a, view, *env, tone, envStats);
    }
    if (anyTransfer) {
      auto scene = runtime::PrtScene::fromPack(view);
      if (!scene)
        return fail(
            core::Status(scene.status().errorClass(), a.pack + ": " + scene.status().message()));
      prtScene.emplace(std::move(scene.value()));  // owns copies
    }
  } else if (a.mesh == "builtin:sphere") {
    imported = builtinSphere(96, 192, albedo.value_or(glm::vec3(0.8f)));
  } else {
    bake::ImportOptions importOptions;
    importOptions.albedoOverride = albedo;
    auto scene = bake::importScene(a.mesh, importOptions);
    if (!scene) return fail(scene.status());
    imported = std::move(scene.value());
  }

  // ---- lighting (CPU): project (to the pack's highest order for PRT), window -------------
  // A pack without SH objects still projects (order 1) for the summary line; it lights nothing.
  const int order = prt ? (prtScene ? prtScene->maxOrder() : 1) : a.order;
  std::vector<glm::dvec3> radiance = core::projectEnvironment(*env, order);
  for (const glm::dvec3& v : radiance) {
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
      return fail(core::Status::invalid(a.env + ": SH projection overflowed (radiance too large)"));
    }
  }
  const core::WindowChoice choice = core::chooseShWindow(window, order, radiance);
  const glm::dmat3 rotation = rotationY(a.rotateYDeg);
  std::vector<glm::dvec3> irradiance;
  std::optional<runtime::Lighting> lighting;
  if (prt && prtScene) {
    // PRT takes radiance: the window multiplies L_lm itself (T already holds the cosine).
    for (std::size_t i = 0; i < radiance.size(); ++i)
      radiance[i] *= choice.factors[std::size_t(core::shBand(int(i)))];
    auto built = runtime::Lighting::Builder().radiance(order, radiance).rotation(rotation).build();
    if (!built) return fail(built.status());
    lighting.emplace(std::move(built.value()));
  } else if (!prt) {
    irradiance = core::irradianceFromRadiance(order, radiance, choice.factors);
  }

  // ---- GL -----------------------------------------------------------------------------------
  auto context = gl::HeadlessContext::create();
  if (!context) return fail(core::Status::internal(context.status().message()));
  std::optional<RenderScene> meshScene;
  std::optional<PrtRenderScene> packScene;
  std::optional<WaveletRenderScene> waveletScene;
  std::unique_ptr<SceneShader> shader;
  Bounds bounds;
  std::size_t objects = 0, triangles = 0, waveletTerms = 0;
  if (prt) {
    if (anyVertexWavelet) {
      auto scene = WaveletRenderScene::upload(packFile->view(), a.pack, a.threads);
      if (!scene) return fail(scene.status());
      waveletScene.emplace(std::move(scene.value()));
      runtime::WaveletRelightOptions options;
      options.priority = priorityOf(a.select);
      options.terms = std::size_t(a.terms);
      waveletScene->setOptions(options);
      if (auto s = waveletScene->setEnvironment(*env, rotation); !s) return fail(s);
      bounds.add(waveletScene->worldBounds().lo);
      bounds.add(waveletScene->worldBounds().hi);
      objects += waveletScene->objectCount();
      triangles += waveletScene->triangles();
      for (std::size_t i = 0; i < waveletScene->objectCount(); ++i)
        waveletTerms = std::max(waveletTerms, waveletScene->termsUsed(i));
    }
    if (prtScene) {
      auto scene = PrtRenderScene::upload(*prtScene, a.pack);
      if (!scene) return fail(scene.status());
      scene->setLighting(*lighting);
      packScene.emplace(std::move(scene.value()));
      // An object with both kinds of data is drawn on the all-frequency path only.
      for (std::size_t i = 0; i < packScene->objectCount(); ++i) {
        const auto found = packFile->view().findObject(packScene->objectName(i));
        if (found && packFile->view().wavelet(*found)) {
          packScene->setVisible(i, false);
          continue;
        }
        ++objects;
      }
      if (objects > (waveletScene ? waveletScene->objectCount() : 0)) {
        bounds.add(packScene->worldBounds().lo);
        bounds.add(packScene->worldBounds().hi);
      }
      triangles += packScene->triangles();
    }
    shader = std::make_unique<PackShader>(packScene ? &*packScene : nullptr,
                                          waveletScene ? &*waveletScene : nullptr);
  } else {
    auto scene = RenderScene::upload(imported);
    if (!scene) return fail(scene.status());
    meshScene.emplace(std::move(scene.value()));
    auto shading = gl::IrradianceShading::create(rate);
    if (!shading) return fail(shading.status());
    if (auto s = shading->setLighting(order, irradiance, rotation); !s) return fail(s);
    shader = std::make_unique<IrradianceSceneShader>(std::move(shading.value()), *meshScene);
    bounds = meshScene->worldBounds();
    objects = meshScene->objects().size();
    triangles = meshScene->triangles();
  }
  SceneShader& sceneShader = *shader;

  FrameSettings frame;
  frame.width = a.width;
  frame.height = a.height;
  frame.envRotation = rotation;
  const double aspect = double(a.width) / double(a.height);
  if (a.camera == "auto") {
    frame.camera = autoCamera(bounds, aspect, a.fov);
  } else {
    auto cam = parseCamera(a.camera, bounds);
    if (!cam) return fail(core::Status::usage(cam.status().message()));
    frame.camera = *cam;
  }

  std::optional<gl::EnvironmentBackground> background;
  if (a.background == "env") {
    auto bg = gl::EnvironmentBackground::create(*env);
    if (!bg) return fail(bg.status());
    background.emplace(std::move(bg.value()));
  }
  auto image = renderFrame(sceneShader, background ? &*background : nullptr, frame);
  if (!image) return fail(image.status());

  if (!a.out.empty()) {
    if (auto s = writePng(a.out, *image, tone); !s) return fail(s);
  }
  if (!a.exr.empty()) {
    if (auto s = writeLinearExr(a.exr, *image); !s) return fail(s);
  }
  std::printf(
      "penumbra-render: %zu objects, %zu triangles; %s %s (%zu texels); order %d, window "
      "%s width %.3g; %s; %s\n",
      objects, triangles, a.env.c_str(), envStats.format.c_str(), envStats.texels, order,
      core::shWindowName(choice.shape), choice.width,
      !prt           ? (std::string(gl::shadingRateName(rate)) + " irradiance shading").c_str()
      : waveletScene ? (std::string(prtScene ? "PRT per-vertex transfer + " : "") + "wavelet " +
                        std::to_string(waveletTerms) + " terms (" + a.select + "), " +
                        gl::streamModeName(gl::StreamMode::kAuto) + " colour streaming")
                           .c_str()
                     : "PRT per-vertex transfer",
      context->describe().c_str());
  return 0;
}

}  // namespace
}  // namespace penumbra::render

int main(int argc, char** argv) {
  using penumbra::render::Args;
  Args a;
  CLI::App app{
      "penumbra-render: render a scene lit by an environment's SH irradiance (headless "
      "OpenGL) to a tone-mapped PNG and/or a linear EXR"};
  app.add_option("--mesh", a.mesh,
                 "scene lit by SH irradiance: glTF/GLB (Draco ok), PLY, OBJ, OFF, STL, or "
                 "builtin:sphere");
  app.add_option("--pack", a.pack,
                 "instead of --mesh: a .pnb pack (penumbra-bake prt / wavelet); SH PRT objects "
                 "are drawn with their transfer (the map projected to the pack's highest order), "
                 "wavelet objects relit on the CPU (the map resampled to the pack's cube); a "
                 "per-pixel (--view) wavelet pack is written as its relit image");
  a.termsOption = app.add_option("--terms", a.terms,
                                 "wavelet objects: lighting terms K (clamped to the cube's lights)")
                      ->check(CLI::Range(1, 1 << 26))
                      ->capture_default_str();
  a.selectOption = app.add_option("--select", a.select,
                                  "wavelet objects: term priority unweighted, transport, area")
                       ->check(CLI::IsMember({"unweighted", "transport", "area"}))
                       ->capture_default_str();
  app.add_option("--threads", a.threads, "wavelet relighting threads (0: all cores)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  app.add_option("--env", a.env,
                 "environment map: EXR or Radiance .hdr (file, directory or %s "
                 "pattern of cube faces)")
      ->required();
  app.add_option("--layout", a.layout, "auto, equirect, hcross, vcross, probe, faces")
      ->capture_default_str();
  app.add_option("--order", a.order, "SH order (bands) of the irradiance, 1..5 (--mesh only)")
      ->capture_default_str();
  app.add_option("--window", a.window, "SH window against ringing: none, hann, lanczos, auto")
      ->capture_default_str();
  app.add_option("--rotate-y", a.rotateYDeg,
                 "rotate the environment about +Y by DEG degrees (wavelet objects: the cube "
                 "texel at direction w looks the map up at R^T w)");
  app.add_option("--shading", a.shading,
                 "irradiance evaluated per vertex or per fragment (--mesh only; PRT is per vertex)")
      ->check(CLI::IsMember({"vertex", "fragment"}))
      ->capture_default_str();
  a.cameraOption =
      app.add_option("--camera", a.camera, "auto, or \"eye=x,y,z;target=x,y,z;fov=deg[;up=x,y,z]\"")
          ->capture_default_str();
  a.fovOption = app.add_option("--fov", a.fov, "vertical field of view of the auto camera, degrees")
                    ->check(CLI::Range(1.0, 170.0))
                    ->capture_default_str();
  a.widthOption = app.add_option("--width", a.width, "image width")
                      ->check(CLI::Range(1, 16384))
                      ->capture_default_str();
  a.heightOption = app.add_option("--height", a.height, "image height")
                       ->check(CLI::Range(1, 16384))
                       ->capture_default_str();
  app.add_option("--exposure", a.exposure,
                 "exposure in EV (multiplies radiance by 2^EV) for the PNG");
  app.add_option("--tone", a.tone, "PNG tone curve: aces (Narkowicz fit), reinhard, clamp")
      ->check(CLI::IsMember({"aces", "reinhard", "clamp"}))
      ->capture_default_str();
  app.add_option("--background", a.background, "env (the map itself) or grey (linear 0.18)")
      ->check(CLI::IsMember({"env", "grey"}))
      ->capture_default_str();
  app.add_option("-o,--output", a.out, "tone-mapped sRGB PNG");
  app.add_option("--exr", a.exr, "linear exit radiance as float RGB OpenEXR");
  app.add_option("--albedo", a.albedo, "linear albedo r,g,b in [0,1] for every object");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::ParseError& e) {
    std::string what = e.what();
    for (char& c : what)
      if (c == '\n') c = ' ';
    std::fprintf(stderr, "penumbra-render: %s (see --help)\n", what.c_str());
    return 1;
  }
  return penumbra::render::run(a);
}
