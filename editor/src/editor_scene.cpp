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
#include <glm/gtc/type_ptr.hpp>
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
    if (core::Status st = s->openBaked(path); !st) return st;
    return s;
  }
  if (hasExtension(path, ".pnb")) {
    auto pack = runtime::PackFile::open(path);
    if (!pack) return pack.status();
    const runtime::PackView& view = pack->view();
    s->meta_ = std::string(view.metadataJson());
    if (render::WaveletRenderScene::hasPixelObjects(view))
      return core::Status::usage(path +
                                 ": per-pixel (--view) wavelet packs are images, not "
                                 "scenes; render them with penumbra-render");
    bool anyTransfer = false;
    for (std::size_t i = 0; i < view.objectCount(); ++i)
      anyTransfer = anyTransfer || view.object(i).hasTransfer();
    if (anyTransfer) {
      auto scene = runtime::PrtScene::fromPack(view);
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
        s->names_.push_back(o.name);
        s->entrySh_.push_back(int(i));
        s->entryWavelet_.push_back(-1);
        s->entryVertices_.push_back(o.vertexCount());
        s->entryAlbedo_.push_back(o.albedo);
        s->entryWorld_.push_back(o.worldFromObject);
      }
    }
    auto wavelet = render::WaveletRenderScene::upload(view, path);
    if (!wavelet) return wavelet.status();
    if (wavelet->objectCount() > 0) {
      s->wavelet_.emplace(std::move(wavelet.value()));
      if (!anyTransfer) s->order_ = 3;  // the SH fallback: penumbra-render --mesh's default
      for (std::size_t w = 0; w < s->wavelet_->objectCount(); ++w) {
        const std::size_t pi = s->wavelet_->packIndex(w);
        const runtime::PackObjectInfo& info = view.object(pi);
        auto found = std::find(s->names_.begin(), s->names_.end(), std::string(info.name));
        if (found != s->names_.end()) {
          s->entryWavelet_[std::size_t(found - s->names_.begin())] = int(w);
          continue;
        }
        const auto pos = view.positions(pi), nrm = view.normals(pi);
        const auto idx = view.indices(pi);
        std::vector<glm::vec3> positions(info.vertexCount), normals(info.vertexCount);
        for (std::size_t v = 0; v < positions.size(); ++v) {
          positions[v] = {pos[3 * v], pos[3 * v + 1], pos[3 * v + 2]};
          normals[v] = {nrm[3 * v], nrm[3 * v + 1], nrm[3 * v + 2]};
        }
        auto mesh = gl::MeshBuffers::create(positions, normals,
                                            std::vector<std::uint32_t>(idx.begin(), idx.end()));
        if (!mesh)
          return prefixed(mesh.status(), path + ": object '" + std::string(info.name) + "'");
        s->packMeshes_.push_back(std::move(mesh.value()));
        const glm::dmat4 world = glm::make_mat4(info.worldFromObject);
        render::Bounds b;
        for (const glm::vec3& p : positions) {
          b.add(glm::dvec3(world * glm::dvec4(glm::dvec3(p), 1.0)));
          s->bounds_.add(glm::dvec3(world * glm::dvec4(glm::dvec3(p), 1.0)));
        }
        s->objectBounds_.push_back(b);
        s->names_.push_back(std::string(info.name));
        s->entrySh_.push_back(-1);
        s->entryWavelet_.push_back(int(w));
        s->entryVertices_.push_back(info.vertexCount);
        s->entryAlbedo_.push_back(glm::vec3(info.albedo[0], info.albedo[1], info.albedo[2]));
        s->entryWorld_.push_back(world);
        s->triangles_ += info.triangleCount;
      }
    }
    const std::size_t n = s->names_.size();
    for (std::size_t i = 0; i < n; ++i) {
      s->waveletInfo_.push_back(s->entryWavelet_[i] >= 0
                                    ? runtime::describeWaveletTransport(
                                          s->wavelet_->transport(std::size_t(s->entryWavelet_[i])))
                                    : runtime::WaveletObjectInfo());
    }
    s->pathStates_.assign(n, runtime::PathState());
    s->lastChoice_.assign(n, runtime::Decision());
    s->overrideKind_.assign(n, Override::kNone);
    s->overrideValue_.assign(n, 0);
    s->appliedTerms_.assign(n, 0);
    auto chooser = runtime::PathChooser::Builder().config(s->chooserConfig_).build();
    if (chooser) s->chooser_.emplace(std::move(chooser.value()));
    s->overrides_.assign(n, 0);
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

// A penumbra-bake scene: one entry per (object, part). SH parts go to one PrtRenderScene, each lit
// in its bake frame (instances: worldFromBake, the prototype's pose); every distinct wavelet pack
// is appended once to one WaveletRenderScene (heroes never share a bake, so its pack transforms
// are the objects' own); mesh-only parts (and every part, for the irradiance fallback) get plain
// meshes drawn with SH irradiance in world space.
core::Status EditorScene::openBaked(const std::string& path) {
  auto scene = runtime::BakedScene::open(path);
  if (!scene) return scene.status();
  baked_.emplace(std::move(scene.value()));
  const runtime::BakedScene& b = *baked_;
  if (b.environmentCount() > 0) {
    defaultEnv_ = b.environment(0).source;
    // A relative map path: relative to the current directory, else to the scene directory.
    namespace fs = std::filesystem;
    if (!defaultEnv_.empty() && fs::path(defaultEnv_).is_relative() && !fs::exists(defaultEnv_) &&
        fs::exists(fs::path(b.directory()) / defaultEnv_))
      defaultEnv_ = (fs::path(b.directory()) / defaultEnv_).string();
  }
  meta_ = "scene '" + b.name() + "': " + std::to_string(b.objectCount()) + " objects, " +
          std::to_string(b.environmentCount()) + " environments (" + b.manifestPath() + ")";
  std::vector<runtime::PrtObject> shObjects;
  std::vector<glm::dmat3> shFrames;
  std::vector<std::pair<const runtime::PackFile*, std::size_t>> waveletFirst;  // pack → first w
  int maxOrder = 0;
  for (const runtime::BakedObject& o : b.objects()) {
    if (o.wavelet) {
      bool seen = false;
      for (const auto& wf : waveletFirst) seen = seen || wf.first == o.wavelet.pack;
      if (!seen) {
        if (!wavelet_) {
          auto w = render::WaveletRenderScene::upload(o.wavelet.pack->view(), path);
          if (!w) return w.status();
          wavelet_.emplace(std::move(w.value()));
          waveletFirst.push_back({o.wavelet.pack, 0});
        } else {
          waveletFirst.push_back({o.wavelet.pack, wavelet_->objectCount()});
          if (core::Status st = wavelet_->append(o.wavelet.pack->view(), path); !st) return st;
        }
      }
    }
    for (const runtime::BakedPart& part : o.parts) {
      runtime::PrtObject data = b.partData(o, part);
      const std::string name = o.parts.size() > 1 ? o.name + "/" + part.name : o.name;
      auto mesh = gl::MeshBuffers::create(data.positions, data.normals, data.indices);
      if (!mesh) return prefixed(mesh.status(), path + ": object '" + name + "'");
      packMeshes_.push_back(std::move(mesh.value()));
      render::Bounds bb;
      bb.add(part.worldMin);
      bb.add(part.worldMax);
      objectBounds_.push_back(bb);
      bounds_.add(part.worldMin);
      bounds_.add(part.worldMax);
      names_.push_back(name);
      entryVertices_.push_back(data.vertexCount());
      entryAlbedo_.push_back(data.albedo);
      entryWorld_.push_back(part.worldFromObject);
      triangles_ += data.indices.size() / 3;
      int w = -1;
      if (o.wavelet && part.wavelet != runtime::kNoPackObject && wavelet_) {
        std::size_t first = 0;
        for (const auto& wf : waveletFirst)
          if (wf.first == o.wavelet.pack) first = wf.second;
        for (std::size_t k = first; k < wavelet_->objectCount(); ++k)
          if (wavelet_->packIndex(k) == part.wavelet) {
            w = int(k);
            break;
          }
      }
      entryWavelet_.push_back(w);
      if (o.sh && part.sh != runtime::kNoPackObject && data.order > 0) {
        entrySh_.push_back(int(shObjects.size()));
        maxOrder = std::max(maxOrder, data.order);
        data.name = name;
        shObjects.push_back(std::move(data));
        shFrames.push_back(o.worldFromBake());
      } else {
        entrySh_.push_back(-1);
      }
    }
  }
  if (!shObjects.empty()) {
    auto gpu = render::PrtRenderScene::upload(shObjects, shFrames, path);
    if (!gpu) return gpu.status();
    pack_.emplace(std::move(gpu.value()));
  }
  if (wavelet_) {  // pack objects no scene part maps to (none expected) stay hidden
    for (std::size_t k = 0; k < wavelet_->objectCount(); ++k)
      if (std::find(entryWavelet_.begin(), entryWavelet_.end(), int(k)) == entryWavelet_.end())
        wavelet_->setVisible(k, false);
  }
  order_ = maxOrder > 0 ? maxOrder : 3;  // irradiance only: penumbra-render --mesh's default
  const std::size_t n = names_.size();
  for (std::size_t i = 0; i < n; ++i)
    waveletInfo_.push_back(
        entryWavelet_[i] >= 0
            ? runtime::describeWaveletTransport(wavelet_->transport(std::size_t(entryWavelet_[i])))
            : runtime::WaveletObjectInfo());
  pathStates_.assign(n, runtime::PathState());
  lastChoice_.assign(n, runtime::Decision());
  overrideKind_.assign(n, Override::kNone);
  overrideValue_.assign(n, 0);
  appliedTerms_.assign(n, 0);
  overrides_.assign(n, 0);
  auto chooser = runtime::PathChooser::Builder().config(chooserConfig_).build();
  if (chooser) chooser_.emplace(std::move(chooser.value()));
  return core::Status::ok();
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
  waveletDirty_ = true;
  // SH band energies do not change with rotation: one spectrum per map. Without it the panel
  // shows no estimates (the lighting itself does not depend on it).
  runtime::LightingSpectrumOptions so;
  so.maxShOrder = std::max(order_, 1);
  if (hasWaveletObjects()) so.waveletFaceSize = wavelet_->transport(0).faceSize;
  auto spectrum = runtime::LightingSpectrum::compute(*env_, so);
  spectrum_.reset();
  if (spectrum) spectrum_.emplace(std::move(spectrum.value()));
  pathStates_.assign(pathStates_.size(), runtime::PathState());
  return core::Status::ok();
}

std::optional<std::size_t> EditorScene::findEntry(const std::string& name,
                                                  std::string* names) const {
  for (std::size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return i;
  for (std::size_t i = 0; i < names_.size(); ++i) *names += (i ? ", " : "") + names_[i];
  return std::nullopt;
}

core::Status EditorScene::overrideOrder(const std::string& name, int order) {
  if (!isPack()) return core::Status::usage("override: " + path_ + " is not a pack (no SH paths)");
  std::string names;
  const auto i = findEntry(name, &names);
  if (!i)
    return core::Status::invalid("override: no object '" + name + "' in " + path_ +
                                 " (objects: " + names + ")");
  const int sh = entrySh_[*i];
  if (sh < 0)
    return core::Status::invalid("override: object '" + name +
                                 "' has no SH transfer (wavelet only); use wavelet K or auto");
  if (order < 0 || order > pack_->bakedOrder(std::size_t(sh))) {
    return core::Status::invalid("override: object '" + name + "' was baked at order " +
                                 std::to_string(pack_->bakedOrder(std::size_t(sh))) + "; sh " +
                                 std::to_string(order) + " is outside 1.." +
                                 std::to_string(pack_->bakedOrder(std::size_t(sh))));
  }
  overrides_[*i] = order;
  overrideKind_[*i] = order > 0 ? Override::kSh : Override::kNone;
  overrideValue_[*i] = order;
  pack_->setOrderLimit(std::size_t(sh), order);
  return core::Status::ok();
}

core::Status EditorScene::overrideWavelet(const std::string& name, int terms) {
  if (!isPack()) return core::Status::usage("override: " + path_ + " is not a pack");
  std::string names;
  const auto i = findEntry(name, &names);
  if (!i)
    return core::Status::invalid("override: no object '" + name + "' in " + path_ +
                                 " (objects: " + names + ")");
  if (entryWavelet_[*i] < 0 || terms < 1)
    return core::Status::invalid("override: object '" + name +
                                 "' has no wavelet transport (bake it with penumbra-bake "
                                 "wavelet)");
  overrideKind_[*i] = Override::kWavelet;
  overrideValue_[*i] = terms;
  overrides_[*i] = 0;
  if (entrySh_[*i] >= 0) pack_->setOrderLimit(std::size_t(entrySh_[*i]), 0);
  return core::Status::ok();
}

core::Status EditorScene::overrideAuto(const std::string& name) {
  if (!isPack()) return core::Status::usage("override: " + path_ + " is not a pack");
  std::string names;
  const auto i = findEntry(name, &names);
  if (!i)
    return core::Status::invalid("override: no object '" + name + "' in " + path_ +
                                 " (objects: " + names + ")");
  overrideKind_[*i] = Override::kAuto;
  overrideValue_[*i] = 0;
  return core::Status::ok();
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

void EditorScene::choosePaths(const ViewSettings& settings, int viewHeight) {
  if (!isPack() || !spectrum_ || !chooser_) return;
  const double tanHalf = std::tan(glm::radians(settings.camera.fovYDeg) / 2);
  for (std::size_t i = 0; i < names_.size(); ++i) {
    const render::Bounds& b = objectBounds_[i];
    const glm::dvec3 centre = 0.5 * (b.lo + b.hi);
    const double radius = 0.5 * glm::length(b.hi - b.lo);
    const double dist = std::max(glm::length(settings.camera.eye - centre), 1e-9);
    const double px = radius / (dist * tanHalf) * viewHeight;  // projected diameter
    runtime::ObjectCapabilities caps;
    caps.maxShOrder = entrySh_[i] >= 0 ? pack_->bakedOrder(std::size_t(entrySh_[i])) : 0;
    caps.vertices = entryVertices_[i];
    if (entryWavelet_[i] >= 0 && settings.effects.allFrequency) caps.wavelet = &waveletInfo_[i];
    if (caps.maxShOrder == 0 && !caps.wavelet) caps.maxShOrder = order_;  // irradiance fallback
    lastChoice_[i] = chooser_->choose(caps, px, *spectrum_, &pathStates_[i]);
    if (entryPixels_.size() != names_.size()) entryPixels_.assign(names_.size(), 0.0);
    entryPixels_[i] = px;
  }
  haveChoices_ = true;
}

EditorScene::Drawn EditorScene::drawnPath(std::size_t i, const ViewSettings& settings,
                                          std::size_t* terms) const {
  *terms = 0;
  const bool wavelet = entryWavelet_[i] >= 0;
  const bool sh = entrySh_[i] >= 0 && settings.effects.shadows;
  auto onWavelet = [&](std::size_t k) {
    *terms = k;
    return Drawn::kWavelet;
  };
  switch (overrideKind_[i]) {
    case Override::kWavelet:
      return onWavelet(std::size_t(overrideValue_[i]));
    case Override::kSh:
      return sh ? Drawn::kSh : Drawn::kIrradiance;
    case Override::kAuto:
      if (haveChoices_ && lastChoice_[i].path == runtime::LightingPath::kWavelet && wavelet &&
          settings.effects.allFrequency)
        return onWavelet(lastChoice_[i].terms);
      return sh ? Drawn::kSh : Drawn::kIrradiance;
    case Override::kNone:
      break;
  }
  if (wavelet && settings.effects.allFrequency) return onWavelet(0);  // penumbra-render's K
  return sh ? Drawn::kSh : Drawn::kIrradiance;
}

std::vector<ObjectInfo> EditorScene::objects(const ViewSettings& settings, int viewHeight) {
  if (!haveChoices_) choosePaths(settings, viewHeight);
  std::vector<ObjectInfo> out = objects();
  if (!isPack()) return out;
  for (std::size_t i = 0; i < out.size(); ++i) {
    ObjectInfo& o = out[i];
    std::size_t terms = 0;
    const Drawn d = drawnPath(i, settings, &terms);
    if (d == Drawn::kWavelet) {
      const std::size_t w = std::size_t(entryWavelet_[i]);
      o.drawnTerms = wavelet_->termsUsed(w);
      o.drawnPath = "wavelet " + std::to_string(o.drawnTerms);
    } else if (d == Drawn::kSh) {
      o.drawnPath = "SH " + std::to_string(o.drawnOrder);
    } else {
      o.drawnPath = "SH irradiance " + std::to_string(std::min(order_, gl::kMaxGlShOrder));
    }
    if (!spectrum_ || !chooser_ || !haveChoices_) continue;
    o.choice = lastChoice_[i];
    o.screenPixels = i < entryPixels_.size() ? entryPixels_[i] : 0;
    if (d == Drawn::kWavelet) {
      runtime::ObjectCapabilities caps;
      caps.wavelet = &waveletInfo_[i];
      caps.vertices = entryVertices_[i];
      o.drawnError = chooser_->waveletError(caps, *spectrum_, o.drawnTerms, &pathStates_[i]);
      o.drawnCostMs = chooser_->waveletCostMs(caps, *spectrum_, o.drawnTerms, &pathStates_[i]);
    } else {
      const int n = d == Drawn::kSh ? o.drawnOrder : std::min(order_, gl::kMaxGlShOrder);
      o.drawnError = spectrum_->shDiffuseError(n);
      o.drawnCostMs =
          chooserConfig_.shMsPerMillionVertexCoefficients * double(o.vertices) * n * n * 1e-6;
    }
    o.haveEstimate = true;
  }
  return out;
}

std::vector<ObjectInfo> EditorScene::objects() const {
  std::vector<ObjectInfo> out;
  if (isPack()) {
    for (std::size_t i = 0; i < names_.size(); ++i) {
      ObjectInfo o;
      o.name = names_[i];
      const int sh = entrySh_[i];
      o.hasSh = sh >= 0;
      o.hasWavelet = entryWavelet_[i] >= 0;
      o.bakedOrder = sh >= 0 ? pack_->bakedOrder(std::size_t(sh)) : 0;
      o.drawnOrder = sh >= 0 ? pack_->drawnOrder(std::size_t(sh)) : 0;
      o.waveletLights = o.hasWavelet ? wavelet_->lights(std::size_t(entryWavelet_[i])) : 0;
      o.vertices = entryVertices_[i];
      o.overrideOrder = overrides_[i];
      o.overrideText = overrideKind_[i] == Override::kSh ? "sh " + std::to_string(overrideValue_[i])
                       : overrideKind_[i] == Override::kWavelet
                           ? "wavelet " + std::to_string(overrideValue_[i])
                       : overrideKind_[i] == Override::kAuto ? "auto"
                                                             : "default";
      out.push_back(std::move(o));
    }
  } else if (meshes_) {
    for (const render::SceneObject& o : meshes_->objects()) {
      ObjectInfo info;
      info.name = o.name;
      info.drawnOrder = order_;
      info.drawnPath = "SH irradiance " + std::to_string(order_);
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

core::Status EditorScene::updateWaveletLighting(double rotateYDeg) {
  if (!env_ || !hasWaveletObjects()) return core::Status::ok();
  if (!waveletDirty_ && rotateYDeg == waveletLitRotation_) return core::Status::ok();
  if (auto s = wavelet_->setEnvironment(*env_, rotationY(rotateYDeg)); !s) return s;
  waveletLitRotation_ = rotateYDeg;
  waveletDirty_ = false;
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
  if (!isPack()) {
    if (!updateLighting(settings.rotateYDeg, false)) return;
    irradiance_->setCamera(view, projection);
    for (const render::SceneObject& o : meshes_->objects())
      irradiance_->draw(o.mesh, o.worldFromObject, o.albedo);
    return;
  }
  choosePaths(settings, target.height());  // one chooser frame per rendered frame
  // Both SH programs may be needed (transfer for some objects, irradiance for others): light
  // the irradiance fallback first, then the transfer.
  if (!updateLighting(settings.rotateYDeg, false)) return;
  const bool needTransfer = pack_.has_value() && settings.effects.shadows;
  if (needTransfer) {
    lightingDirty_ = true;  // force the transfer lighting too (cheap: order² per object)
    if (!updateLighting(settings.rotateYDeg, true)) return;
  }
  if (!updateWaveletLighting(settings.rotateYDeg)) return;
  std::vector<Drawn> drawn(names_.size());
  for (std::size_t i = 0; i < names_.size(); ++i) {
    std::size_t terms = 0;
    drawn[i] = drawnPath(i, settings, &terms);
    if (entrySh_[i] >= 0) pack_->setVisible(std::size_t(entrySh_[i]), drawn[i] == Drawn::kSh);
    if (entryWavelet_[i] >= 0) {
      const std::size_t w = std::size_t(entryWavelet_[i]);
      wavelet_->setVisible(w, drawn[i] == Drawn::kWavelet);
      if (drawn[i] == Drawn::kWavelet && appliedTerms_[i] != terms + 1) {
        wavelet_->setTerms(w, terms);  // relights only when K changes
        appliedTerms_[i] = terms + 1;
      }
    }
  }
  if (pack_ && needTransfer) {
    pack_->setCamera(view, projection);
    pack_->drawScene();
  }
  if (wavelet_) {
    wavelet_->setCamera(view, projection);
    wavelet_->drawScene();
  }
  irradiance_->setCamera(view, projection);
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (drawn[i] == Drawn::kIrradiance)
      irradiance_->draw(packMeshes_[i], entryWorld_[i], entryAlbedo_[i]);
  }
}

}  // namespace penumbra::editor
