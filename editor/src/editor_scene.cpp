// penumbra-editor's scene: a pack's SH PRT objects (Sloan, Kautz & Snyder 2002) or imported meshes
// under SH irradiance (Ramamoorthi & Hanrahan 2001), lit from an environment map the same way as
// penumbra-render (tools/render/src/main.cpp) so screenshots match its images.
#include "editor_scene.h"

#include <penumbra/bake/env_loader.h>
#include <penumbra/bake/import.h>
#include <penumbra/core/sh.h>
#include <penumbra/core/sh_projection.h>
#include <penumbra/runtime/lighting.h>
#include <penumbra/runtime/pack.h>

#include <glm/ext/scalar_constants.hpp>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <glm/vec4.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace penumbra::editor {

glm::dmat3 rotationY(double deg) {
  const double a = deg * glm::pi<double>() / 180.0, c = std::cos(a), s = std::sin(a);
  return glm::dmat3(glm::dvec3(c, 0, -s), glm::dvec3(0, 1, 0), glm::dvec3(s, 0, c));
}

namespace {

bool hasExtension(const std::string& path, const char* ext) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e == ext;
}

core::Status prefixed(const core::Status& s, const std::string& label) {
  return core::Status(s.errorClass(), label + ": " + s.message());
}

// Irradiance coefficients from windowed radiance of a (possibly higher) order, truncated.
std::vector<glm::dvec3> truncatedIrradiance(const std::vector<glm::dvec3>& windowed, int order) {
  std::vector<glm::dvec3> radiance(windowed.begin(), windowed.begin() + core::shCount(order));
  // The window is already inside `windowed`: pass unit factors.
  return core::irradianceFromRadiance(order, radiance, std::vector<double>(std::size_t(order), 1));
}

}  // namespace

core::Expected<std::unique_ptr<EditorScene>> EditorScene::open(const std::string& path) {
  std::unique_ptr<EditorScene> s(new EditorScene());
  s->path_ = path;
  auto shading = gl::IrradianceShading::create(gl::ShadingRate::kPerFragment);
  if (!shading) return shading.status();
  s->irradiance_.emplace(std::move(shading.value()));
  if (std::filesystem::is_directory(path) || hasExtension(path, ".json")) {
    return core::Status::usage(path +
                               ": scene manifests (penumbra-bake scene) are not available in "
                               "this build yet; open a .pnb pack or a mesh");
  }
  if (hasExtension(path, ".pnb")) {
    auto pack = runtime::PackFile::open(path);
    if (!pack) return pack.status();
    s->meta_ = std::string(pack->view().metadataJson());
    auto scene = runtime::PrtScene::fromPack(pack->view());
    if (!scene) return prefixed(scene.status(), path);
    s->prt_.emplace(std::move(scene.value()));
    auto gpu = render::PrtRenderScene::upload(*s->prt_, path);
    if (!gpu) return gpu.status();
    s->pack_.emplace(std::move(gpu.value()));
    s->bounds_ = s->pack_->worldBounds();
    s->triangles_ = s->pack_->triangles();
    s->order_ = s->prt_->maxOrder();
    for (std::size_t i = 0; i < s->prt_->objectCount(); ++i) {
      const runtime::PrtObject& o = s->prt_->object(i);
      auto mesh = gl::MeshBuffers::create(o.positions, o.normals, o.indices);
      if (!mesh) return prefixed(mesh.status(), path + ": object '" + o.name + "'");
      s->packMeshes_.push_back(std::move(mesh.value()));
      render::Bounds b;
      for (const glm::vec3& p : o.positions)
        b.add(glm::dvec3(o.worldFromObject * glm::dvec4(glm::dvec3(p), 1.0)));
      s->objectBounds_.push_back(b);
    }
    s->pathStates_.assign(s->prt_->objectCount(), runtime::PathState());
    auto chooser = runtime::PathChooser::Builder().config(s->chooserConfig_).build();
    if (chooser) s->chooser_.emplace(std::move(chooser.value()));
    s->overrides_.assign(s->prt_->objectCount(), 0);
  } else {
    auto imported = bake::importScene(path, bake::ImportOptions());
    if (!imported) return imported.status();
    auto gpu = render::RenderScene::upload(*imported);
    if (!gpu) return gpu.status();
    s->meshes_.emplace(std::move(gpu.value()));
    s->bounds_ = s->meshes_->worldBounds();
    s->triangles_ = s->meshes_->triangles();
    s->order_ = 3;  // penumbra-render --mesh's default
  }
  return s;
}

core::Status EditorScene::setEnvironment(const std::string& path) {
  bake::EnvLoadOptions options;
  options.clampNegative = true;  // as penumbra-render: lossy EXR codecs leave small negatives
  auto env = bake::loadEnvironment(path, options, nullptr);
  if (!env) return env.status();
  std::vector<glm::dvec3> radiance = core::projectEnvironment(*env, order_);
  for (const glm::dvec3& v : radiance) {
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
      return core::Status::invalid(path + ": SH projection overflowed (radiance too large)");
  }
  auto bg = gl::EnvironmentBackground::create(*env);
  if (!bg) return bg.status();
  window_ = core::chooseShWindow(core::ShWindow::kAuto, order_, radiance);
  for (std::size_t i = 0; i < radiance.size(); ++i)
    radiance[i] *= window_.factors[std::size_t(core::shBand(int(i)))];
  windowed_ = std::move(radiance);
  env_.emplace(std::move(env.value()));
  background_.emplace(std::move(bg.value()));
  envPath_ = path;
  lightingDirty_ = true;
  // SH band energies do not change with rotation: one spectrum per map. Without it the panel
  // shows no estimates (the lighting itself does not depend on it).
  runtime::LightingSpectrumOptions so;
  so.maxShOrder = std::max(order_, 1);
  auto spectrum = runtime::LightingSpectrum::compute(*env_, so);
  spectrum_.reset();
  if (spectrum) spectrum_.emplace(std::move(spectrum.value()));
  pathStates_.assign(pathStates_.size(), runtime::PathState());
  return core::Status::ok();
}

core::Status EditorScene::overrideOrder(const std::string& name, int order) {
  if (!pack_) return core::Status::usage("override: " + path_ + " is not a pack (no SH paths)");
  for (std::size_t i = 0; i < prt_->objectCount(); ++i) {
    if (pack_->objectName(i) != name) continue;
    if (order < 0 || order > pack_->bakedOrder(i)) {
      return core::Status::invalid("override: object '" + name + "' was baked at order " +
                                   std::to_string(pack_->bakedOrder(i)) + "; sh " +
                                   std::to_string(order) + " is outside 1.." +
                                   std::to_string(pack_->bakedOrder(i)));
    }
    overrides_[i] = order;
    pack_->setOrderLimit(i, order);
    return core::Status::ok();
  }
  std::string names;
  for (std::size_t i = 0; i < prt_->objectCount(); ++i)
    names += (i ? ", " : "") + pack_->objectName(i);
  return core::Status::invalid("override: no object '" + name + "' in " + path_ +
                               " (objects: " + names + ")");
}

core::Status EditorScene::setErrorBudget(double budget) {
  runtime::PathChooserConfig c = chooserConfig_;
  c.errorBudget = budget;
  auto chooser = runtime::PathChooser::Builder().config(c).build();
  if (!chooser) return chooser.status();
  chooserConfig_ = c;
  chooser_.emplace(std::move(chooser.value()));
  return core::Status::ok();
}

std::vector<ObjectInfo> EditorScene::objects(const ViewSettings& settings, int viewHeight) {
  std::vector<ObjectInfo> out = objects();
  if (!pack_ || !spectrum_ || !chooser_) return out;
  const double tanHalf = std::tan(glm::radians(settings.camera.fovYDeg) / 2);
  for (std::size_t i = 0; i < out.size(); ++i) {
    ObjectInfo& o = out[i];
    const render::Bounds& b = objectBounds_[i];
    const glm::dvec3 centre = 0.5 * (b.lo + b.hi);
    const double radius = 0.5 * glm::length(b.hi - b.lo);
    const double dist = std::max(glm::length(settings.camera.eye - centre), 1e-9);
    o.screenPixels = radius / (dist * tanHalf) * viewHeight;  // projected diameter
    runtime::ObjectCapabilities caps;
    caps.maxShOrder = o.bakedOrder;
    caps.vertices = o.vertices;
    o.choice = chooser_->choose(caps, o.screenPixels, *spectrum_, &pathStates_[i]);
    o.drawnError = spectrum_->shDiffuseError(o.drawnOrder);
    o.drawnCostMs = chooserConfig_.shMsPerMillionVertexCoefficients * double(o.vertices) *
                    o.drawnOrder * o.drawnOrder * 1e-6;
    o.haveEstimate = true;
  }
  return out;
}

std::vector<ObjectInfo> EditorScene::objects() const {
  std::vector<ObjectInfo> out;
  if (pack_) {
    for (std::size_t i = 0; i < prt_->objectCount(); ++i) {
      ObjectInfo o;
      o.name = pack_->objectName(i);
      o.bakedOrder = pack_->bakedOrder(i);
      o.drawnOrder = pack_->drawnOrder(i);
      o.vertices = pack_->vertexCount(i);
      o.overrideOrder = overrides_[i];
      out.push_back(std::move(o));
    }
  } else if (meshes_) {
    for (const render::SceneObject& o : meshes_->objects()) {
      ObjectInfo info;
      info.name = o.name;
      info.drawnOrder = order_;
      out.push_back(std::move(info));
    }
  }
  return out;
}

core::Status EditorScene::updateLighting(double rotateYDeg, bool shadows) {
  if (!env_) return core::Status::ok();
  if (!lightingDirty_ && rotateYDeg == litRotation_ && shadows == litShadows_)
    return core::Status::ok();
  const glm::dmat3 rotation = rotationY(rotateYDeg);
  if (pack_ && shadows) {
    auto lighting =
        runtime::Lighting::Builder().radiance(order_, windowed_).rotation(rotation).build();
    if (!lighting) return lighting.status();
    pack_->setLighting(*lighting);
  } else {
    const int n = std::min(order_, gl::kMaxGlShOrder);
    if (auto s = irradiance_->setLighting(n, truncatedIrradiance(windowed_, n), rotation); !s)
      return s;
  }
  litRotation_ = rotateYDeg;
  litShadows_ = shadows;
  lightingDirty_ = false;
  return core::Status::ok();
}

void EditorScene::render(const ViewSettings& settings, const gl::Framebuffer& target) {
  target.clear(glm::vec4(glm::vec3(0.18f), 1.0f));  // penumbra-render's FrameSettings::clearColor
  const glm::dmat4 view = settings.camera.view();
  const glm::dmat4 projection =
      settings.camera.projection(double(target.width()) / double(target.height()));
  const glm::dmat3 rotation = rotationY(settings.rotateYDeg);
  if (background_ && settings.envBackground) background_->draw(view, projection, rotation);
  if (!env_) return;  // nothing lights the scene yet
  const bool shadows = settings.effects.shadows || !pack_;
  if (!updateLighting(settings.rotateYDeg, shadows)) return;
  if (pack_ && shadows) {
    pack_->setCamera(view, projection);
    pack_->drawScene();
  } else if (pack_) {
    irradiance_->setCamera(view, projection);
    for (std::size_t i = 0; i < prt_->objectCount(); ++i) {
      const runtime::PrtObject& o = prt_->object(i);
      irradiance_->draw(packMeshes_[i], o.worldFromObject, o.albedo);
    }
  } else {
    irradiance_->setCamera(view, projection);
    for (const render::SceneObject& o : meshes_->objects())
      irradiance_->draw(o.mesh, o.worldFromObject, o.albedo);
  }
}

}  // namespace penumbra::editor
