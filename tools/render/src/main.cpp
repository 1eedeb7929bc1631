// penumbra-render: renders through the scene layer (penumbra/scene/scene.h) — what a game draws —
// to a tone-mapped PNG and/or a linear EXR, in a headless EGL context: a baked scene directory,
// a .pnb pack (SH PRT objects, Sloan, Kautz & Snyder 2002; wavelet heroes relit on the CPU, Ng,
// Ramamoorthi & Hanrahan 2003), or an imported mesh lit by SH irradiance (Ramamoorthi & Hanrahan
// 2001). A per-pixel (--view) wavelet pack is written as its relit image without GL, and so is a
// reflectance field, 2D or 4D (field_render.h; --gpu relights it with compute shaders).
#include "builtin_sphere.h"
#include "field_render.h"
#include "ratio_render.h"

#include <penumbra/bake/env_loader.h>
#include <penumbra/bake/image_writer.h>
#include <penumbra/bake/import.h>
#include <penumbra/bake/mesh_pack.h>
#include <penumbra/bake/output_paths.h>
#include <penumbra/bake/photo_input.h>
#include <penumbra/core/environment_lighting.h>
#include <penumbra/core/rotation.h>
#include <penumbra/gl/draw_state.h>
#include <penumbra/gl/environment_background.h>
#include <penumbra/gl/framebuffer.h>
#include <penumbra/gl/irradiance_shading.h>
#include <penumbra/gl/streamed_color_mesh.h>
#include <penumbra/gl/tone_map.h>
#include <penumbra/gl_headless/headless_context.h>
#include <penumbra/runtime/pack.h>
#include <penumbra/runtime/reflectance_relight.h>
#include <penumbra/runtime/wavelet_relight.h>
#include <penumbra/scene/scene.h>

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <new>
#include <optional>
#include <sstream>
#include <string>

namespace penumbra::render {
namespace {

struct Args {
  std::string mesh, pack, sceneDir, env, environment, layout = "auto", window = "auto";
  std::string shading = "fragment", camera = "auto", out, exr, albedo, tone = "aces";
  std::string background = "env", path = "baked", select = "area";
  std::string ratioPhoto, ratioLighting;  // ratio-image relighting (ratio_render.h)
  std::string pattern;                    // 4D reflectance fields (field_render.h)
  bool gpu = false;
  double ratioGuard = bake::kDefaultRatioGuard;
  int order = 3, width = 1024, height = 768, terms = 200, threads = 0;
  double rotateYDeg = 0, exposure = 0, fov = 40, budget = 0.01;
  // Options given explicitly (combinations that make no sense are usage errors).
  CLI::Option *termsOption = nullptr, *selectOption = nullptr, *cameraOption = nullptr,
              *widthOption = nullptr, *heightOption = nullptr, *fovOption = nullptr,
              *orderOption = nullptr;
  bool given(const CLI::Option* o) const { return o && o->count() > 0; }
  std::vector<std::string> setAlbedo;  // NAME=R,G,B: re-shading edits (runtime/reshade.h)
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

bool parseRgb(const std::string& text, glm::vec3* out) {
  std::istringstream in(text);
  char c1 = 0, c2 = 0;
  float r, g, b;
  std::string rest;
  if (!(in >> r >> c1 >> g >> c2 >> b) || c1 != ',' || c2 != ',' || (in >> rest)) return false;
  *out = {r, g, b};
  return r >= 0 && r <= 1 && g >= 0 && g <= 1 && b >= 0 && b <= 1;
}

core::Status writeImages(const Args& a, const gl::RgbaImage& image,
                         const gl::ToneMapSettings& tone) {
  if (!a.out.empty())
    if (core::Status s =
            bake::writePngRgb8(a.out, image.width, image.height, gl::toneMapToSrgb8(image, tone));
        !s)
      return s;
  if (!a.exr.empty())
    if (core::Status s = bake::writeLinearExrRgba(a.exr, image.width, image.height, image.rgba); !s)
      return s;
  return core::Status::ok();
}

// Writes RGB rows (row 0 at the top, rgb width·height·3) as the PNG and/or EXR asked for.
core::Status writeRgbRows(const Args& a, int width, int height, const float* rgb,
                          const gl::ToneMapSettings& tone) {
  gl::RgbaImage image;
  image.width = width;
  image.height = height;
  image.rgba.assign(std::size_t(width) * std::size_t(height) * 4, 1.0f);
  for (std::size_t p = 0; p < std::size_t(width) * std::size_t(height); ++p)
    for (int c = 0; c < 3; ++c) image.rgba[p * 4 + std::size_t(c)] = rgb[p * 3 + std::size_t(c)];
  return writeImages(a, image, tone);
}

// A per-pixel wavelet pack (penumbra-bake wavelet --view): its rows are the pixels of the baked
// view (row y·width + x, row 0 at the top), so the relit rows are the image; no GL is involved.
// The lighting is the one routine's (core::computeEnvironmentLighting + core::lightingCube).
int renderPixelPack(const Args& a, const runtime::PackView& view, const core::EnvironmentMap& env,
                    const gl::ToneMapSettings& tone, const bake::EnvLoadStats& envStats) {
  for (std::size_t i = 0; i < view.objectCount(); ++i) {
    const runtime::PackWaveletInfo* w = view.wavelet(i);
    if (!w) continue;
    core::EnvironmentLightingSettings ls;
    ls.cubeFaceSize = core::defaultCubeFaceSize(int(w->faceSize));
    auto lighting = core::computeEnvironmentLighting(env, ls);
    if (!lighting) return fail(lighting.status());
    const core::WaveletTransportView t = runtime::waveletTransportView(view, i);
    core::JobSystem* jobs = a.threads == 1 ? &core::serialJobSystem() : nullptr;
    runtime::WaveletRelighter relighter(t, jobs, a.threads);
    const core::EnvironmentMap cube =
        core::lightingCube(lighting->cube, int(w->faceSize), core::rotationAboutY(a.rotateYDeg));
    if (core::Status s = relighter.setLighting(cube); !s) return fail(s);
    runtime::WaveletRelightOptions options;
    options.priority = priorityOf(a.select);
    options.terms = std::min(std::size_t(a.terms), std::size_t(w->lights));
    std::vector<float> rgb(std::size_t(w->rows) * 3);
    const runtime::WaveletFrameStats stats = relighter.relight(options, rgb.data());
    if (core::Status s = writeRgbRows(a, int(w->width), int(w->height), rgb.data(), tone); !s)
      return fail(s);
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

// Which paths the drawables take: "baked" — SH objects at their baked order, heroes on wavelets
// with --terms K, mesh-only objects irradiance (the default: every baked effect drawn in full);
// "sh" — every object with SH transfer on it at its baked order (heroes too: the low-frequency
// picture of the same scene); "auto" — runtime::PathChooser, as a game does.
core::Status applyPathPolicy(const Args& a, scene::Scene* s) {
  if (a.path == "auto") return core::Status::ok();
  for (std::size_t i = 0; i < s->drawableCount(); ++i) {
    const scene::DrawableInfo& d = s->drawable(i);
    scene::PathOverride o;
    if (d.lights > 0 && (a.path != "sh" || d.bakedOrder == 0)) {
      o.mode = scene::PathOverride::Mode::kWavelet;
      o.terms = std::size_t(a.terms);
    } else if (d.bakedOrder > 0) {
      o.mode = scene::PathOverride::Mode::kSh;
    } else {
      o.mode = scene::PathOverride::Mode::kIrradiance;
    }
    if (core::Status st = s->setPathOverride(i, o); !st) return st;
  }
  return core::Status::ok();
}

// Usage checks that need no file.
core::Status checkArgs(const Args& a) {
  const int sources = int(!a.mesh.empty()) + int(!a.pack.empty()) + int(!a.sceneDir.empty());
  if (sources != 1)
    return core::Status::usage("give exactly one of --mesh MESH, --pack PACK.pnb, --scene DIR");
  if (a.sceneDir.empty() && a.env.empty())
    return core::Status::usage("--env MAP is required (a baked --scene has its own maps)");
  if (!a.environment.empty() && a.sceneDir.empty())
    return core::Status::usage("--environment NAME picks a map of a baked --scene");
  if (!a.environment.empty() && !a.env.empty())
    return core::Status::usage("give --env MAP or --environment NAME, not both");
  const bool mesh = !a.mesh.empty();
  if (mesh && (a.given(a.termsOption) || a.given(a.selectOption)))
    return core::Status::usage(
        "--terms and --select apply to --pack packs with wavelet objects, not to --mesh");
  if (a.given(a.termsOption) && a.terms == 0)
    return core::Status::usage("--terms must be at least 1");
  if (!mesh && !a.albedo.empty())
    return core::Status::usage("--albedo applies to --mesh only (a pack's albedo is baked)");
  if (!mesh && a.given(a.orderOption))
    return core::Status::usage("--order applies to --mesh only (packs light at their baked order)");
  if (mesh && (a.order < 1 || a.order > gl::kMaxGlShOrder))
    return core::Status::usage("--order " + std::to_string(a.order) + " is outside 1.." +
                               std::to_string(gl::kMaxGlShOrder) +
                               " (the GL irradiance shaders' range)");
  if (a.out.empty() && a.exr.empty())
    return core::Status::usage("nothing to write: give -o OUT.png and/or --exr OUT.exr");
  if (!std::isfinite(a.rotateYDeg) || !std::isfinite(a.exposure))
    return core::Status::usage("--rotate-y and --exposure must be finite");
  if (a.ratioPhoto.empty() != a.ratioLighting.empty())
    return core::Status::usage("ratio relighting needs both --ratio-photo and --ratio-lighting");
  return core::Status::ok();
}

int run(Args a) {
  if (core::Status s = checkArgs(a); !s) return fail(s);
  // Ratio relighting: the photo's size is the view's (a different --width/--height is an error).
  std::optional<core::ImageRgb> ratioPhoto;
  if (!a.ratioPhoto.empty()) {
    auto photo = bake::loadPhoto(a.ratioPhoto);
    if (!photo) return fail(photo.status());
    if ((a.given(a.widthOption) && a.width != photo->width) ||
        (a.given(a.heightOption) && a.height != photo->height))
      return fail(core::Status::invalid(a.ratioPhoto + " is " + std::to_string(photo->width) + "x" +
                                        std::to_string(photo->height) +
                                        " but --width/--height ask for " + std::to_string(a.width) +
                                        "x" + std::to_string(a.height)));
    a.width = photo->width;
    a.height = photo->height;
    ratioPhoto.emplace(std::move(*photo));
  }
  bake::EnvLoadOptions envOptions;
  if (!bake::parseEnvLayout(a.layout, &envOptions.layout))
    return fail(core::Status::usage(
        "--layout '" + a.layout + "' is not one of auto, equirect, hcross, vcross, probe, faces"));
  core::ShWindow window;
  if (!core::parseShWindow(a.window, &window))
    return fail(
        core::Status::usage("--window '" + a.window + "' is not one of none, hann, lanczos, auto"));
  gl::ToneMapSettings tone;
  tone.exposureEv = a.exposure;
  tone.curve = a.tone == "reinhard" ? gl::ToneCurve::kReinhard
               : a.tone == "clamp"  ? gl::ToneCurve::kClamp
                                    : gl::ToneCurve::kAces;
  std::optional<glm::vec3> albedo;
  if (!a.albedo.empty()) {
    glm::vec3 v;
    if (!parseRgb(a.albedo, &v))
      return fail(core::Status::usage("--albedo '" + a.albedo + "' is not r,g,b in [0, 1]"));
    albedo = v;
  }

  // ---- the map -------------------------------------------------------------------------------
  std::optional<core::EnvironmentMap> map;
  bake::EnvLoadStats envStats;
  if (!a.env.empty()) {
    envOptions.clampNegative = true;  // lossy EXR codecs leave small negative texels
    auto env = bake::loadEnvironment(a.env, envOptions, &envStats);
    if (!env) return fail(env.status());
    map.emplace(std::move(*env));
  }

  // ---- what to draw --------------------------------------------------------------------------
  std::optional<runtime::BakedScene> baked;
  if (!a.pack.empty()) {
    auto pack = runtime::PackFile::open(a.pack);
    if (!pack) return fail(pack.status());
    const runtime::PackView& view = pack->view();
    std::size_t pixelObjects = 0, others = 0;
    for (std::size_t i = 0; i < view.objectCount(); ++i) {
      const runtime::PackWaveletInfo* w = view.wavelet(i);
      const bool pixels = w && w->rowKind == runtime::WaveletRows::kPixels;
      pixelObjects += pixels;
      others += !pixels;
    }
    bool anyWavelet = false;
    for (std::size_t i = 0; i < view.objectCount(); ++i) anyWavelet = anyWavelet || view.wavelet(i);
    if (!anyWavelet && (a.given(a.termsOption) || a.given(a.selectOption)))
      return fail(core::Status::usage(a.pack +
                                      " is an SH PRT pack: --terms and --select apply to packs "
                                      "with wavelet objects only"));
    if (pixelObjects > 1 && others == 0 &&
        a.given(a.cameraOption) + a.given(a.widthOption) + a.given(a.heightOption) +
                a.given(a.fovOption) ==
            0) {
      // Several per-pixel objects: a reflectance field (penumbra-bake reflectance-field import).
      auto field = runtime::findReflectanceField(view);
      if (!field) return fail(core::Status::usage(a.pack + ": " + field.status().message()));
      render::FieldRenderOptions fo;
      fo.pattern = a.pattern;
      fo.gpu = a.gpu;
      fo.threads = a.threads;
      fo.rotateYDeg = a.rotateYDeg;
      auto r = render::renderReflectanceField(view, *field, *map, fo);
      if (!r) return fail(r.status());
      if (core::Status s =
              writeRgbRows(a, r->image.width, r->image.height, r->image.rgb.data(), tone);
          !s)
        return fail(s);
      std::printf("%s\n", r->summary.c_str());
      return 0;
    }
    if (!a.pattern.empty() || a.gpu)
      return fail(core::Status::usage("--pattern and --gpu apply to reflectance-field packs only"));
    if (pixelObjects > 0) {
      if (pixelObjects > 1 || others > 0)
        return fail(core::Status::usage(
            a.pack +
            ": a per-pixel (--view) wavelet pack must hold that one view only to be "
            "rendered; write its rows with penumbra-bake relight instead"));
      if (a.given(a.cameraOption) || a.given(a.widthOption) || a.given(a.heightOption) ||
          a.given(a.fovOption))
        return fail(core::Status::usage(
            a.pack +
            " is a per-pixel (--view) wavelet pack: its camera and size were fixed by "
            "the bake; drop --camera, --fov, --width and --height"));
      return renderPixelPack(a, view, *map, tone, envStats);
    }
    auto b = runtime::BakedScene::fromPack(std::move(*pack));
    if (!b) return fail(b.status());
    baked.emplace(std::move(*b));
  } else if (!a.sceneDir.empty()) {
    auto b = runtime::BakedScene::open(a.sceneDir);
    if (!b) return fail(b.status());
    baked.emplace(std::move(*b));
  } else {
    bake::ImportedScene imported;
    if (a.mesh == "builtin:sphere") {
      imported = builtinSphere(96, 192, albedo.value_or(glm::vec3(0.8f)));
    } else {
      bake::ImportOptions importOptions;
      importOptions.albedoOverride = albedo;
      auto scene = bake::importScene(a.mesh, importOptions);
      if (!scene) return fail(scene.status());
      imported = std::move(scene.value());
    }
    auto pack = bake::meshOnlyPack(imported);
    if (!pack) return fail(pack.status());
    auto b = runtime::BakedScene::fromPack(std::move(*pack));
    if (!b) return fail(b.status());
    baked.emplace(std::move(*b));
  }

  // ---- GL and the scene layer ----------------------------------------------------------------
  auto context = gl::HeadlessContext::create();
  if (!context) return fail(core::Status::internal(context.status().message()));
  scene::SceneOptions so;
  so.jobs = a.threads == 1 ? &core::serialJobSystem() : nullptr;
  so.waveletPriority = priorityOf(a.select);
  so.perVertexIrradiance = a.shading == "vertex";
  so.chooser.errorBudget = a.budget;
  auto created = scene::Scene::create(std::move(*baked), so);
  if (!created) return fail(created.status());
  scene::Scene& s = **created;
  if (map) {
    core::EnvironmentLightingSettings ls;
    ls.order = a.mesh.empty() ? s.lightingOrder() : a.order;
    ls.window = window;
    ls.cubeFaceSize = core::defaultCubeFaceSize(s.maxWaveletFaceSize());
    auto lighting = core::computeEnvironmentLighting(*map, ls);
    if (!lighting) return fail(lighting.status());
    lighting->name = std::filesystem::path(a.env).stem().string();
    lighting->source = std::filesystem::path(a.env).filename().string();
    const std::string name = lighting->name;
    if (core::Status st = s.addEnvironment(std::move(*lighting)); !st) return fail(st);
    if (core::Status st = s.setEnvironment(name); !st) return fail(st);
  } else if (!a.environment.empty()) {
    if (core::Status st = s.setEnvironment(a.environment); !st) return fail(st);
  }
  if (core::Status st = s.setEnvironmentRotation(core::rotationAboutY(a.rotateYDeg)); !st)
    return fail(st);
  if (core::Status st = applyPathPolicy(a, &s); !st) return fail(st);
  // Albedo edits through the pack's re-shading expression (penumbra-bake reshade), no re-bake.
  for (const std::string& edit : a.setAlbedo) {
    const std::size_t eq = edit.rfind('=');
    glm::vec3 rho;
    if (eq == std::string::npos || !parseRgb(edit.substr(eq + 1), &rho))
      return fail(core::Status::usage("--set-albedo '" + edit + "' is not NAME=R,G,B"));
    const std::string name = edit.substr(0, eq);
    bool found = false;
    for (const scene::EditableAlbedo& e : s.editableAlbedos()) {
      if (e.name != name) continue;
      found = true;
      if (core::Status st = s.setEditableAlbedo(e.drawable, rho); !st)
        return fail(core::Status::usage("--set-albedo '" + edit + "': " + st.message()));
    }
    if (!found)
      return fail(core::Status::usage("--set-albedo '" + edit + "': '" + name +
                                      "' has no editable albedo in this pack"));
  }

  const double aspect = double(a.width) / double(a.height);
  scene::Camera camera;
  if (a.camera == "auto") {
    camera = scene::autoCamera(s.worldBounds(), aspect, a.fov);
  } else {
    auto cam = scene::parseCamera(a.camera, s.worldBounds());
    if (!cam) return fail(core::Status::usage(cam.status().message()));
    camera = *cam;
  }
  s.setCamera(camera, a.width, a.height);
  if (core::Status st = s.update(); !st) return fail(st);
  if (ratioPhoto) {
    bake::RatioRelightStats stats;
    auto relit =
        renderRatio(s, s.currentEnvironment(), a.ratioLighting, *ratioPhoto, a.ratioGuard, &stats);
    if (!relit) return fail(relit.status());
    if (core::Status st = writeImages(a, *relit, tone); !st) return fail(st);
    std::printf(
        "penumbra-render: ratio relighting of %s: %zu pixels on the model, %zu guarded (render "
        "under the recovered lighting <= %.3g x its mean: the new render used); %s\n",
        a.ratioPhoto.c_str(), stats.covered, stats.guarded, a.ratioGuard,
        context->describe().c_str());
    return 0;
  }

  auto fb = gl::Framebuffer::create(a.width, a.height);
  if (!fb) return fail(fb.status());
  fb->clear(glm::vec4(glm::vec3(0.18f), 1.0f));  // linear grey behind everything
  if (a.background == "env") {
    if (map) {  // the map itself, at its own resolution
      auto bg = gl::EnvironmentBackground::create(*map);
      if (!bg) return fail(bg.status());
      const gl::ScopedDrawState state(gl::kBackgroundState);
      bg->draw(camera.view(), camera.projection(aspect), s.environmentRotation());
    } else if (core::Status st = s.drawBackground(); !st) {
      return fail(st);
    }
  }
  s.draw();
  const gl::RgbaImage image = fb->readColor();
  if (core::Status st = writeImages(a, image, tone); !st) return fail(st);

  std::size_t sh = 0, wavelet = 0, irradiance = 0, maxTerms = 0;
  for (std::size_t i = 0; i < s.drawableCount(); ++i) {
    const scene::DrawableInfo& d = s.drawable(i);
    sh += d.path == scene::DrawnPath::kSh;
    irradiance += d.path == scene::DrawnPath::kIrradiance;
    if (d.path == scene::DrawnPath::kWavelet) {
      ++wavelet;
      maxTerms = std::max(maxTerms, d.terms);
    }
  }
  const core::EnvironmentLighting& env = s.environment(*s.findEnvironment(s.currentEnvironment()));
  std::printf(
      "penumbra-render: %zu objects, %zu triangles; %s (%s); order %d, window %s width %.3g; "
      "%zu SH PRT, %zu wavelet (up to %zu terms, %s), %zu %s irradiance; path %s; %s\n",
      s.drawableCount(), s.triangles(), a.env.empty() ? env.name.c_str() : a.env.c_str(),
      a.env.empty() ? "baked" : envStats.format.c_str(), env.order,
      core::shWindowName(env.window.shape), env.window.width, sh, wavelet, maxTerms,
      a.select.c_str(), irradiance, a.shading == "vertex" ? "per-vertex" : "per-fragment",
      a.path.c_str(), context->describe().c_str());
  return 0;
}

}  // namespace
}  // namespace penumbra::render

#ifndef PENUMBRA_REVISION
#define PENUMBRA_REVISION "unknown"
#endif

int main(int argc, char** argv) {
  using penumbra::render::Args;
  // One line and exit class 4 for an exception escaping a worker thread or a noexcept frame
  // (std::terminate would print two lines and abort).
  std::set_terminate([] {
    std::fprintf(stderr, "penumbra-render: internal error: uncaught exception\n");
    std::_Exit(4);
  });
  Args a;
  CLI::App app{
      "penumbra-render: render a baked scene, a pack or a mesh through Penumbra's scene layer "
      "(headless OpenGL) to a tone-mapped PNG and/or a linear EXR"};
  app.add_option("--scene", a.sceneDir, "a baked scene: penumbra-bake scene's OUT_DIR");
  app.add_option("--pack", a.pack,
                 "a .pnb pack (penumbra-bake prt / wavelet): SH PRT objects with their transfer, "
                 "wavelet objects relit on the CPU; a per-pixel (--view) wavelet pack is written "
                 "as its relit image");
  app.add_option("--mesh", a.mesh,
                 "a mesh lit by SH irradiance: glTF/GLB (Draco ok), PLY, OBJ, OFF, STL, or "
                 "builtin:sphere");
  app.add_option("--env", a.env,
                 "environment map: EXR or Radiance .hdr (file, directory or %s pattern of cube "
                 "faces); required unless --scene");
  app.add_option("--set-albedo", a.setAlbedo,
                 "NAME=R,G,B: a new albedo for an object the pack keeps editable (penumbra-bake "
                 "reshade), interreflections re-evaluated without a re-bake");
  app.add_option("--environment", a.environment, "--scene: the baked map NAME (default: first)");
  app.add_option("--path", a.path,
                 "baked: every baked effect in full (SH at its order, heroes on wavelets with "
                 "--terms); sh: SH transfer wherever baked (heroes too); auto: the path chooser, "
                 "as a game")
      ->check(CLI::IsMember({"baked", "sh", "auto"}))
      ->capture_default_str();
  app.add_option("--budget", a.budget,
                 "--path auto: the path chooser's error budget (relative L2 of exit radiance)")
      ->check(CLI::Range(1e-6, 1.0))
      ->capture_default_str();
  a.termsOption = app.add_option("--terms", a.terms,
                                 "wavelet objects: lighting terms K (clamped to the cube's lights)")
                      ->check(CLI::Range(1, 1 << 26))
                      ->capture_default_str();
  a.selectOption = app.add_option("--select", a.select,
                                  "wavelet objects: term priority unweighted, transport, area")
                       ->check(CLI::IsMember({"unweighted", "transport", "area"}))
                       ->capture_default_str();
  app.add_option("--threads", a.threads,
                 "wavelet relighting parts (0: the shared pool's size; 1: on this thread)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  app.add_option("--layout", a.layout, "auto, equirect, hcross, vcross, probe, faces")
      ->capture_default_str();
  a.orderOption =
      app.add_option("--order", a.order, "SH order (bands) of the irradiance, 1..5 (--mesh only)")
          ->capture_default_str();
  app.add_option("--window", a.window, "SH window against ringing: none, hann, lanczos, auto")
      ->capture_default_str();
  app.add_option("--rotate-y", a.rotateYDeg,
                 "rotate the environment about +Y by DEG degrees (wavelet objects: the cube "
                 "texel at direction w looks the map up at R^T w)");
  app.add_option("--shading", a.shading,
                 "irradiance evaluated per vertex or per fragment (PRT is per vertex)")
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
  app.add_option("--background", a.background,
                 "env (the map; a baked scene's radiance cube) or grey (linear 0.18)")
      ->check(CLI::IsMember({"env", "grey"}))
      ->capture_default_str();
  app.add_option("-o,--output", a.out, "tone-mapped sRGB PNG");
  app.add_option("--exr", a.exr, "linear exit radiance as float RGB OpenEXR");
  app.add_option("--albedo", a.albedo, "linear albedo r,g,b in [0,1] for every object (--mesh)");
  app.add_option("--pattern", a.pattern,
                 "4D reflectance field: an image over the light plane multiplying --env "
                 "(a window's shadow, a projector slide)");
  app.add_flag("--gpu", a.gpu,
               "reflectance field: relight with the compute-shader product (GL 4.3) instead of "
               "the CPU");
  app.add_option("--ratio-photo", a.ratioPhoto,
                 "ratio relighting: a linear photo (EXR/HDR) of the model in this view, relit "
                 "from --ratio-lighting to --env as photo x render(new) / render(recovered)");
  app.add_option("--ratio-lighting", a.ratioLighting,
                 "ratio relighting: the photo's lighting as SH JSON (penumbra-bake "
                 "inverse-lighting -o, or irradiance)");
  app.add_option("--ratio-guard", a.ratioGuard,
                 "ratio relighting: where render(recovered) <= GUARD x its mean over the model, "
                 "the new render is used instead of the ratio")
      ->check(CLI::Range(0.0, 0.5))
      ->capture_default_str();
  app.set_version_flag("--version", "penumbra-render " PENUMBRA_VERSION " (" PENUMBRA_REVISION ")");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string what = e.what();
    for (char& c : what)
      if (c == '\n') c = ' ';
    std::fprintf(stderr, "penumbra-render: %s (see --help)\n", what.c_str());
    return 1;
  }
  // Outputs before any work: none may replace an input or the other output, both must be writable.
  if (penumbra::core::Status s = penumbra::bake::checkOutputPaths(
          {a.mesh, a.pack, a.env, a.sceneDir, a.ratioPhoto, a.ratioLighting},
          {{"-o", a.out}, {"--exr", a.exr}});
      !s) {
    std::fprintf(stderr, "penumbra-render: %s\n", s.message().c_str());
    return s.exitCode();
  }
  try {
    return penumbra::render::run(a);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "penumbra-render: out of memory\n");
    return 4;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "penumbra-render: internal error: %s\n", e.what());
    return 4;
  } catch (...) {
    std::fprintf(stderr, "penumbra-render: internal error: unknown exception\n");
    return 4;
  }
}
