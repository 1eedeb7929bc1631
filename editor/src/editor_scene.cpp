// penumbra-editor's scene: the scene layer (SH PRT, Sloan, Kautz & Snyder 2002; wavelet heroes,
// Ng, Ramamoorthi & Hanrahan 2003; SH irradiance, Ramamoorthi & Hanrahan 2001) with the editor's
// overrides and map loading on top, so its frames are penumbra-render's and a game's.
#include "editor_scene.h"

#include <penumbra/bake/env_loader.h>
#include <penumbra/bake/import.h>
#include <penumbra/bake/mesh_pack.h>
#include <penumbra/core/rotation.h>
#include <penumbra/gl/draw_state.h>
#include <penumbra/gl/irradiance_shading.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

namespace penumbra::editor {
namespace {

bool hasExtension(const std::string& path, const char* ext) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e == ext;
}

}  // namespace

core::Expected<std::unique_ptr<EditorScene>> EditorScene::open(const std::string& path) {
  std::unique_ptr<EditorScene> s(new EditorScene());
  s->path_ = path;
  std::optional<runtime::BakedScene> baked;
  if (std::filesystem::is_directory(path) || hasExtension(path, ".pnb")) {
    auto b = runtime::BakedScene::open(path);
    if (!b) return b.status();
    baked.emplace(std::move(*b));
    s->baked_ = std::filesystem::is_directory(path) ||
                std::filesystem::path(path).filename() == "scene_manifest.pnb";
  } else {
    auto imported = bake::importScene(path, bake::ImportOptions());
    if (!imported) return imported.status();
    auto pack = bake::meshOnlyPack(*imported);
    if (!pack) return pack.status();
    auto b = runtime::BakedScene::fromPack(std::move(*pack));
    if (!b) return b.status();
    baked.emplace(std::move(*b));
    s->importedMesh_ = true;
  }
  const runtime::BakedScene& b = *baked;
  s->meta_ = "'" + b.name() + "': " + std::to_string(b.objectCount()) + " objects, " +
             std::to_string(b.environmentCount()) + " environments";
  if (b.environmentCount() > 0) s->defaultEnv_ = b.environment(0).name;
  auto scene = scene::Scene::create(std::move(*baked));
  if (!scene) return scene.status();
  s->scene_ = std::move(*scene);
  s->bounds_ = s->scene_->worldBounds();
  for (std::size_t i = 0; i < s->scene_->drawableCount(); ++i) {
    const scene::DrawableInfo& d = s->scene_->drawable(i);
    scene::PathOverride o;
    o.mode = d.lights > 0       ? scene::PathOverride::Mode::kWavelet
             : d.bakedOrder > 0 ? scene::PathOverride::Mode::kSh
                                : scene::PathOverride::Mode::kIrradiance;
    o.terms = 200;  // penumbra-render's --terms default
    s->defaults_.push_back(o);
    s->overrideText_.push_back("default");
    if (core::Status st = s->scene_->setPathOverride(i, o); !st) return st;
  }
  return s;
}

const core::EnvironmentLighting* EditorScene::current() const {
  const auto i = scene_->findEnvironment(scene_->currentEnvironment());
  return i ? &scene_->environment(*i) : nullptr;
}

core::Status EditorScene::setEnvironment(const std::string& path) {
  bake::EnvLoadOptions options;
  options.clampNegative = true;  // as penumbra-render: lossy EXR codecs leave small negatives
  // An artist still sees a map with a few bad texels, and is warned (warnings.h).
  options.replaceNonFinite = true;
  bake::EnvLoadStats stats;
  auto env = bake::loadEnvironment(path, options, &stats);
  if (!env) return env.status();
  core::EnvironmentLightingSettings ls;
  ls.order = importedMesh_ ? std::min(scene_->lightingOrder(), gl::kMaxGlShOrder)
                           : scene_->lightingOrder();
  ls.cubeFaceSize = core::defaultCubeFaceSize(scene_->maxWaveletFaceSize());
  auto lighting = core::computeEnvironmentLighting(*env, ls);
  if (!lighting)
    return core::Status(lighting.status().errorClass(), path + ": " + lighting.status().message());
  auto bg = gl::EnvironmentBackground::create(*env);
  if (!bg) return bg.status();
  lighting->name = "map:" + std::filesystem::path(path).filename().string();
  lighting->source = std::filesystem::path(path).filename().string();
  const std::string name = lighting->name;
  if (core::Status st = scene_->addEnvironment(std::move(*lighting)); !st) return st;
  if (core::Status st = scene_->setEnvironment(name); !st) return st;
  map_.emplace(std::move(*env));
  mapBackground_.emplace(std::move(*bg));
  mapStats_ = stats;
  envPath_ = path;
  return core::Status::ok();
}

core::Status EditorScene::setBakedEnvironment(const std::string& name) {
  if (core::Status st = scene_->setEnvironment(name); !st) return st;
  map_.reset();
  mapBackground_.reset();
  mapStats_ = bake::EnvLoadStats();
  envPath_.clear();
  return core::Status::ok();
}

std::vector<std::string> EditorScene::bakedEnvironments() const {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < scene_->baked().environmentCount(); ++i)
    out.push_back(scene_->baked().environment(i).name);
  return out;
}

const core::EnvironmentMap* EditorScene::environment() const {
  if (map_) return &*map_;
  const core::EnvironmentLighting* l = current();
  return l ? &l->cube : nullptr;
}

const std::vector<glm::dvec3>& EditorScene::lightingRadiance() const {
  static const std::vector<glm::dvec3> kNone(1, glm::dvec3(0.0));
  const core::EnvironmentLighting* l = current();
  return l ? l->windowed : kNone;
}

int EditorScene::lightingOrder() const {
  const core::EnvironmentLighting* l = current();
  return l ? l->order : 1;
}

const core::WindowChoice& EditorScene::window() const {
  static const core::WindowChoice kNone;
  const core::EnvironmentLighting* l = current();
  return l ? l->window : kNone;
}

std::optional<std::size_t> EditorScene::findEntry(const std::string& name) const {
  return scene_->findDrawable(name);
}

core::Status EditorScene::setOverride(std::size_t i, const scene::PathOverride& o,
                                      const std::string& text) {
  if (core::Status st = scene_->setPathOverride(i, o); !st) return st;
  overrideText_[i] = text;
  return core::Status::ok();
}

namespace {
core::Status unknownObject(const scene::Scene& s, const std::string& name,
                           const std::string& path) {
  std::string names;
  for (std::size_t i = 0; i < s.drawableCount(); ++i) names += (i ? ", " : "") + s.drawable(i).name;
  return core::Status::invalid("override: no object '" + name + "' in " + path +
                               " (objects: " + names + ")");
}
}  // namespace

core::Status EditorScene::overrideOrder(const std::string& name, int order) {
  const auto i = findEntry(name);
  if (!i) return unknownObject(*scene_, name, path_);
  if (order == 0) return setOverride(*i, defaults_[*i], "default");
  const scene::DrawableInfo& d = scene_->drawable(*i);
  if (d.bakedOrder == 0)
    return core::Status::invalid("override: object '" + name +
                                 "' has no SH transfer (wavelet only); use wavelet K or auto");
  scene::PathOverride o;
  o.mode = scene::PathOverride::Mode::kSh;
  o.shOrder = order;
  return setOverride(*i, o, "sh " + std::to_string(order));
}

core::Status EditorScene::overrideWavelet(const std::string& name, int terms) {
  const auto i = findEntry(name);
  if (!i) return unknownObject(*scene_, name, path_);
  if (scene_->drawable(*i).lights == 0 || terms < 1)
    return core::Status::invalid("override: object '" + name +
                                 "' has no wavelet transport (bake it with penumbra-bake "
                                 "wavelet)");
  scene::PathOverride o;
  o.mode = scene::PathOverride::Mode::kWavelet;
  o.terms = std::size_t(terms);
  return setOverride(*i, o, "wavelet " + std::to_string(terms));
}

core::Status EditorScene::overrideTriple(const std::string& name, int terms) {
  const auto i = findEntry(name);
  if (!i) return unknownObject(*scene_, name, path_);
  scene::PathOverride o;
  o.mode = scene::PathOverride::Mode::kTriple;
  o.terms = std::size_t(std::max(terms, 0));
  return setOverride(*i, o, "triple " + std::to_string(terms));  // the scene refuses no data
}

core::Status EditorScene::overrideAuto(const std::string& name) {
  const auto i = findEntry(name);
  if (!i) return unknownObject(*scene_, name, path_);
  return setOverride(*i, scene::PathOverride{}, "auto");
}

core::Status EditorScene::applyOverride(const std::string& name, const std::string& text) {
  if (text == "default") return overrideOrder(name, 0);
  if (text == "auto") return overrideAuto(name);
  const auto space = text.find(' ');
  const std::string kind = text.substr(0, space);
  char* end = nullptr;
  const std::string number = space == std::string::npos ? "" : text.substr(space + 1);
  const long n = std::strtol(number.c_str(), &end, 10);
  if (number.empty() || *end != '\0' || n < 1 || n > (1L << 24) ||
      (kind != "sh" && kind != "wavelet" && kind != "triple"))
    return core::Status::invalid("override '" + text + "' for '" + name +
                                 "': use default, auto, sh N, wavelet K or triple K");
  if (kind == "triple") return overrideTriple(name, int(n));
  return kind == "sh" ? overrideOrder(name, int(n)) : overrideWavelet(name, int(n));
}

core::Status EditorScene::setPolicy(const std::string& policy) {
  if (policy != "auto" && policy != "baked")
    return core::Status::usage("path: '" + policy + "' is not auto or baked");
  for (std::size_t i = 0; i < scene_->drawableCount(); ++i)
    if (core::Status st = policy == "auto" ? setOverride(i, scene::PathOverride{}, "auto")
                                           : setOverride(i, defaults_[i], "default");
        !st)
      return st;
  return core::Status::ok();
}

core::Status EditorScene::setErrorBudget(double budget) {
  runtime::PathChooserConfig c = scene_->chooserConfig();
  c.errorBudget = budget;
  return scene_->setChooserConfig(c);
}

core::Status EditorScene::prepare(const ViewSettings& settings, int width, int height) {
  if (!hasEnvironment()) return core::Status::invalid("no environment loaded");
  scene::SceneEffects e;
  e.shadows = settings.effects.shadows;
  e.allFrequency = settings.effects.allFrequency;
  scene_->setEffects(e);
  if (core::Status st = scene_->setEnvironmentRotation(core::rotationAboutY(settings.rotateYDeg));
      !st)
    return st;
  scene_->setCamera(settings.camera, width, height);
  if (core::Status st = scene_->update(); !st) return st;
  updated_ = true;
  return core::Status::ok();
}

void EditorScene::render(const ViewSettings& settings, const gl::Framebuffer& target) {
  target.clear(glm::vec4(glm::vec3(0.18f), 1.0f));                  // penumbra-render's grey
  if (!prepare(settings, target.width(), target.height())) return;  // nothing lights the scene
  if (settings.envBackground) {
    if (mapBackground_) {
      const gl::ScopedDrawState state(gl::kBackgroundState);
      mapBackground_->draw(settings.camera.view(),
                           settings.camera.projection(double(target.width()) / target.height()),
                           scene_->environmentRotation());
    } else {
      scene_->drawBackground();
    }
  }
  scene_->draw();
}

std::vector<ObjectInfo> EditorScene::objects(const ViewSettings& settings, int viewHeight) {
  if (!updated_ && hasEnvironment()) prepare(settings, std::max(1, viewHeight * 4 / 3), viewHeight);
  return objects();
}

std::vector<ObjectInfo> EditorScene::objects() const {
  std::vector<ObjectInfo> out;
  for (std::size_t i = 0; i < scene_->drawableCount(); ++i) {
    const scene::DrawableInfo& d = scene_->drawable(i);
    ObjectInfo o;
    o.name = d.name;
    o.bakedOrder = d.bakedOrder;
    o.vertices = d.vertices;
    o.hasSh = d.bakedOrder > 0;
    o.hasWavelet = d.lights > 0;
    o.waveletLights = d.lights;
    o.overrideText = overrideText_[i];
    if (updated_) {
      o.drawnOrder = d.path == scene::DrawnPath::kSh ? d.shOrder : 0;
      o.drawnTerms = d.path == scene::DrawnPath::kWavelet ? d.terms : 0;
      switch (d.path) {
        case scene::DrawnPath::kSh:
          o.drawnPath = "SH " + std::to_string(d.shOrder);
          break;
        case scene::DrawnPath::kWavelet:
          o.drawnPath = "wavelet " + std::to_string(d.terms);
          break;
        case scene::DrawnPath::kTriple:
          o.drawnPath = "triple " + std::to_string(d.terms);
          break;
        case scene::DrawnPath::kGlossy:
          o.drawnPath = "glossy SH " + std::to_string(d.shOrder);
          break;
        default:
          o.drawnPath = "SH irradiance " + std::to_string(d.shOrder);
      }
      o.haveEstimate = true;
      o.drawnError = d.estimatedError;
      o.drawnCostMs = d.estimatedCostMs;
      o.choice = d.decision;
      o.screenPixels = d.screenPixels;
    }
    out.push_back(std::move(o));
  }
  return out;
}

}  // namespace penumbra::editor
