// The scene layer (scene.h): opening a baked scene, uploading its drawables from the mapped packs,
// and the environments it can be lit with.
#include "scene_impl.h"

#include <penumbra/core/rotation.h>
#include <penumbra/core/sh.h>

#include <algorithm>
#include <string>

namespace penumbra::scene {

const char* drawnPathName(DrawnPath p) {
  switch (p) {
    case DrawnPath::kSh:
      return "sh";
    case DrawnPath::kWavelet:
      return "wavelet";
    case DrawnPath::kIrradiance:
      return "irradiance";
    case DrawnPath::kGlossy:
      return "glossy";
    case DrawnPath::kTriple:
      return "triple";
    default:
      return "none";
  }
}

namespace {

std::string drawableName(const runtime::BakedObject& o, const runtime::BakedPart& p) {
  return o.parts.size() > 1 ? o.name + "/" + p.name : o.name;
}

core::Status named(const core::Status& s, const std::string& what) {
  return core::Status(s.errorClass(), what + ": " + s.message());
}

}  // namespace

// Every part becomes a drawable: SH transfer uploaded when baked, heroes' transport viewed in
// place with a relighter and a colour stream, mesh-only parts as plain meshes for irradiance.
core::Status Scene::Impl::upload() {
  std::vector<float> staging;  // float16 transfer widened for the upload
  int shOrder = 0;
  for (const runtime::BakedObject& o : baked.objects()) {
    for (const runtime::BakedPart& part : o.parts) {
      auto d = std::make_unique<Drawable>();
      d->object = &o;
      d->part = &part;
      DrawableInfo info;
      info.name = drawableName(o, part);
      info.object = std::size_t(&o - baked.objects().data());
      info.part = std::size_t(&part - o.parts.data());
      info.worldMin = part.worldMin;
      info.worldMax = part.worldMax;
      std::size_t mi = 0;
      const runtime::PackView& mesh = baked.meshPack(o, part, &mi);
      const runtime::PackObjectInfo& minfo = mesh.object(mi);
      d->albedo = glm::vec3(minfo.albedo[0], minfo.albedo[1], minfo.albedo[2]);
      if (core::Status st = bindMaterial(*d, mesh, mi); !st) return named(st, baked.manifestPath());
      info.vertices = minfo.vertexCount;
      info.triangles = minfo.triangleCount;
      const std::string label = baked.manifestPath() + ": " + info.name;
      if (o.sh) {
        const runtime::PackView& v = o.sh.pack->view();
        const runtime::PackObjectInfo& si = v.object(part.sh);
        gl::PrtMeshSource src;
        src.name = info.name;
        src.positions = v.positions(part.sh).data();
        src.vertices = si.vertexCount;
        src.indices = v.indices(part.sh).data();
        src.indexCount = std::size_t(si.triangleCount) * 3;
        src.order = int(si.order);
        src.channels = int(si.channels);
        if (si.storage == runtime::TransferStorage::kFloat32) {
          src.transfer = v.transferFloat32(part.sh).data();
        } else {
          staging.resize(si.transferValueCount());
          v.copyTransferFloat32(part.sh, staging.data(), staging.size());
          src.transfer = staging.data();
        }
        src.outputScale = si.albedoInTransfer ? glm::vec3(1.0f)
                                              : glm::vec3(si.albedo[0], si.albedo[1], si.albedo[2]);
        src.texcoords = d->texcoords;
        auto buffers = gl::PrtMeshBuffers::create(src);
        if (!buffers) return named(buffers.status(), label);
        d->sh.emplace(std::move(*buffers));
        d->caps.maxShOrder = src.order;
        if (v.glossy(part.sh))
          if (core::Status st = uploadGlossy(*d, info, v, part.sh); !st) return named(st, label);
        d->shLighting.reserve(std::size_t(core::kMaxShOrder * core::kMaxShOrder));
        info.bakedOrder = src.order;
        shOrder = std::max(shOrder, src.order);
      }
      if (o.wavelet) {
        const runtime::PackView& v = o.wavelet.pack->view();
        d->transport = runtime::waveletTransportView(v, part.wavelet);
        d->waveletInfo = runtime::describeWaveletTransport(d->transport);
        d->caps.wavelet = &d->waveletInfo;
        d->relighter = std::make_unique<runtime::WaveletRelighter>(d->transport, options.jobs);
        if (options.gpuWavelets && gl::waveletComputeAvailable()) {
          // A transport the device cannot hold (storage-buffer or dispatch limits) stays on
          // the CPU: the same colours, only slower; DrawableInfo::waveletOnGpu says which.
          auto gpu = gl::WaveletComputeRelighter::create(d->transport);
          if (gpu) d->gpu.emplace(std::move(*gpu));
          info.waveletOnGpu = d->gpu.has_value();
        }
        auto stream = gl::StreamedColorMesh::create(
            v.positions(part.wavelet).data(), d->transport.rows, v.indices(part.wavelet).data(),
            v.indices(part.wavelet).size(), gl::StreamMode::kAuto, d->texcoords);
        if (!stream) return named(stream.status(), label);
        d->stream.emplace(std::move(*stream));
        d->rgb.assign(std::size_t(d->transport.rows) * 3, 0.0f);
        info.lights = d->transport.lights;
        info.waveletFaceSize = d->transport.faceSize;
        maxFaceSize = std::max(maxFaceSize, d->transport.faceSize);
      }
      if (core::Status st = uploadTriple(*d, info); !st) return named(st, label);
      if (o.meshOnly())
        if (core::Status st = ensurePlain(*d); !st) return named(st, label);
      d->caps.vertices = info.vertices;
      triangles += info.triangles;
      drawables.push_back(std::move(d));
      infos.push_back(std::move(info));
    }
  }
  lightingOrder = shOrder > 0 ? shOrder : 3;
  return core::Status::ok();
}

core::Status Scene::Impl::bindMaterial(Drawable& d, const runtime::PackView& v, std::size_t i) {
  const runtime::PackObjectInfo& info = v.object(i);
  const runtime::PackMaterial& m = info.material;
  d.singleSided = !m.doubleSided;
  d.blend = m.alphaMode == runtime::PackAlphaMode::kBlend;
  d.surface.alpha = m.alphaMode == runtime::PackAlphaMode::kMask    ? gl::SurfaceAlpha::kMask
                    : m.alphaMode == runtime::PackAlphaMode::kBlend ? gl::SurfaceAlpha::kBlend
                                                                    : gl::SurfaceAlpha::kOpaque;
  d.surface.alphaCutoff = m.alphaCutoff;
  d.surface.baseAlpha = m.baseColorFactor[3];
  if (!info.hasTexture) return core::Status::ok();
  const runtime::PackImage img = v.baseColorImage(i);
  auto& slot = textures[img.srgba8.data()];
  if (!slot) {
    auto t = gl::BaseColorTexture::create(int(img.width), int(img.height), img.srgba8.data());
    if (!t) return t.status();
    slot = std::make_unique<gl::BaseColorTexture>(std::move(*t));
  }
  d.surface.baseColorTexture = slot->id();
  d.texcoords = v.texcoords(i).data();
  d.colorScale = glm::vec3(m.baseColorFactor[0], m.baseColorFactor[1], m.baseColorFactor[2]);
  return core::Status::ok();
}

core::Status Scene::Impl::ensurePlain(Drawable& d) {
  if (d.plain) return core::Status::ok();
  std::size_t i = 0;
  const runtime::PackView& v = baked.meshPack(*d.object, *d.part, &i);
  const runtime::Span<float> pos = v.positions(i), nrm = v.normals(i);
  const runtime::Span<std::uint32_t> idx = v.indices(i);
  auto mesh = gl::MeshBuffers::create(pos.data(), nrm.data(), pos.size() / 3, idx.data(),
                                      idx.size(), d.texcoords);
  if (!mesh) return mesh.status();
  d.plain.emplace(std::move(*mesh));
  return core::Status::ok();
}

Scene::Scene(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Scene::~Scene() = default;

core::Expected<std::unique_ptr<Scene>> Scene::open(const std::string& path,
                                                   const SceneOptions& options) {
  auto baked = runtime::BakedScene::open(path, options.baked);
  if (!baked) return baked.status();
  return create(std::move(*baked), options);
}

core::Expected<std::unique_ptr<Scene>> Scene::create(runtime::BakedScene baked,
                                                     const SceneOptions& options) {
  auto prt = gl::PrtShading::create();
  if (!prt) return prt.status();
  auto colors = gl::VertexColorShading::create();
  if (!colors) return colors.status();
  auto irradiance = gl::IrradianceShading::create(
      options.perVertexIrradiance ? gl::ShadingRate::kPerVertex : gl::ShadingRate::kPerFragment);
  if (!irradiance) return irradiance.status();
  auto chooser = runtime::PathChooser::Builder().config(options.chooser).build();
  if (!chooser) return chooser.status();
  auto impl = std::make_unique<Impl>(options, std::move(baked), std::move(*prt), std::move(*colors),
                                     std::move(*irradiance), std::move(*chooser));
  if (core::Status st = impl->upload(); !st) return st;
  for (std::size_t e = 0; e < impl->baked.environmentCount(); ++e)
    impl->environments.push_back(impl->baked.environment(e).lighting);
  for (const core::EnvironmentLighting& l : impl->environments)
    if (l.cubeFaceSize() < impl->maxFaceSize)
      return core::Status::invalid(
          "environment '" + l.name + "': its cube has " + std::to_string(l.cubeFaceSize()) +
          "-texel faces, fewer than the heroes' " + std::to_string(impl->maxFaceSize));
  std::unique_ptr<Scene> scene(new Scene(std::move(impl)));
  // The chooser's wavelet cost describes the device that relights (the GPU's cost terms of the
  // config, set by the game from its benchmark) when the heroes went to the GPU.
  bool anyGpu = false;
  for (const auto& d : scene->impl_->drawables) anyGpu = anyGpu || d->gpu.has_value();
  if (anyGpu && options.chooser.waveletDevice != runtime::WaveletProductDevice::kGpu) {
    runtime::PathChooserConfig c = options.chooser;
    c.waveletDevice = runtime::WaveletProductDevice::kGpu;
    if (core::Status st = scene->setChooserConfig(c); !st) return st;
  }
  if (!scene->impl_->environments.empty())
    if (core::Status st = scene->setEnvironment(scene->impl_->environments[0].name); !st) return st;
  return scene;
}

// ---- environments ---------------------------------------------------------------------------

std::size_t Scene::environmentCount() const { return impl_->environments.size(); }

const core::EnvironmentLighting& Scene::environment(std::size_t i) const {
  return impl_->environments[i];
}

std::optional<std::size_t> Scene::findEnvironment(std::string_view name) const {
  for (std::size_t i = 0; i < impl_->environments.size(); ++i)
    if (impl_->environments[i].name == name) return i;
  return std::nullopt;
}

core::Status Scene::addEnvironment(core::EnvironmentLighting lighting) {
  if (lighting.name.empty())
    return core::Status::invalid("addEnvironment(): the lighting has no name");
  if (core::Status st = core::validateEnvironmentLighting(lighting); !st) return st;
  if (lighting.cubeFaceSize() < impl_->maxFaceSize)
    return core::Status::invalid("environment '" + lighting.name + "': its cube has " +
                                 std::to_string(lighting.cubeFaceSize()) +
                                 "-texel faces, fewer than the heroes' " +
                                 std::to_string(impl_->maxFaceSize));
  if (const auto i = findEnvironment(lighting.name)) {
    impl_->environments[*i] = std::move(lighting);
    if (!impl_->gameCurrent && impl_->currentIndex == int(*i)) {
      impl_->dirty = true;
      ++impl_->environmentId;
    }
  } else {
    impl_->environments.push_back(std::move(lighting));
  }
  return core::Status::ok();
}

core::Status Scene::setEnvironment(std::string_view name) {
  const auto i = findEnvironment(name);
  if (!i) {
    std::string known;
    for (const core::EnvironmentLighting& l : impl_->environments)
      known += (known.empty() ? "" : ", ") + l.name;
    return core::Status::usage("no environment '" + std::string(name) + "' (the scene has " +
                               (known.empty() ? std::string("none") : known) + ")");
  }
  if (impl_->gameCurrent || impl_->currentIndex != int(*i)) {
    impl_->gameCurrent = false;
    impl_->currentIndex = int(*i);
    impl_->currentName = impl_->environments[*i].name;
    impl_->dirty = true;
    ++impl_->environmentId;
  }
  return core::Status::ok();
}

core::Status Scene::setEnvironmentSh(int order, const std::vector<glm::dvec3>& radiance) {
  const int size = std::max(16, impl_->maxFaceSize);
  auto l = core::environmentLightingFromSh(order, radiance, size);
  if (!l) return l.status();
  l->name = "(SH set by the game)";
  impl_->gameLighting = std::move(*l);
  impl_->gameCurrent = true;
  impl_->currentName = impl_->gameLighting->name;
  impl_->dirty = true;
  ++impl_->environmentId;
  return core::Status::ok();
}

core::Status Scene::setEnvironmentCube(const core::EnvironmentMap& cube) {
  if (cube.kind != core::EnvironmentMap::Kind::kCube)
    return core::Status::invalid("setEnvironmentCube(): not a cube map");
  if (cube.cubeSize() < impl_->maxFaceSize)
    return core::Status::invalid("setEnvironmentCube(): " + std::to_string(cube.cubeSize()) +
                                 "-texel faces, fewer than the heroes' " +
                                 std::to_string(impl_->maxFaceSize));
  core::EnvironmentLightingSettings s;
  s.order = impl_->lightingOrder;
  // A capture is lit at the scene's order and may change every frame: only those bands are
  // projected, on as many threads as the scene's job system offers.
  s.radianceOrder = s.order;
  s.cubeFaceSize = cube.cubeSize();
  s.threads = impl_->options.jobs ? impl_->options.jobs->concurrency() : 0;
  auto l = core::computeEnvironmentLighting(cube, s);
  if (!l) return l.status();
  l->name = "(cube set by the game)";
  impl_->gameLighting = std::move(*l);
  impl_->gameCurrent = true;
  impl_->currentName = impl_->gameLighting->name;
  impl_->dirty = true;
  ++impl_->environmentId;
  return core::Status::ok();
}

const std::string& Scene::currentEnvironment() const { return impl_->currentName; }

core::Status Scene::setEnvironmentRotation(const glm::dmat3& worldFromMap) {
  if (!core::isProperRotation(worldFromMap))
    return core::Status::invalid("setEnvironmentRotation(): not a proper rotation");
  if (worldFromMap != impl_->rotation) {
    impl_->rotation = worldFromMap;
    impl_->dirty = true;
  }
  return core::Status::ok();
}

const glm::dmat3& Scene::environmentRotation() const { return impl_->rotation; }

// ---- tools ----------------------------------------------------------------------------------

std::size_t Scene::drawableCount() const { return impl_->drawables.size(); }
const DrawableInfo& Scene::drawable(std::size_t i) const { return impl_->infos[i]; }

std::optional<std::size_t> Scene::findDrawable(std::string_view name) const {
  for (std::size_t i = 0; i < impl_->infos.size(); ++i)
    if (impl_->infos[i].name == name) return i;
  return std::nullopt;
}

core::Status Scene::setPathOverride(std::size_t i, const PathOverride& o) {
  Drawable& d = *impl_->drawables[i];
  const DrawableInfo& info = impl_->infos[i];
  using Mode = PathOverride::Mode;
  if (o.mode == Mode::kSh && !d.sh)
    return core::Status::invalid("'" + info.name + "' has no SH transfer (use wavelet K or auto)");
  if (o.mode == Mode::kSh && (o.shOrder < 0 || o.shOrder > info.bakedOrder))
    return core::Status::invalid(
        "'" + info.name + "' was baked at order " + std::to_string(info.bakedOrder) + "; sh " +
        std::to_string(o.shOrder) + " is outside 1.." + std::to_string(info.bakedOrder));
  if (o.mode == Mode::kWavelet && !d.relighter)
    return core::Status::invalid("'" + info.name +
                                 "' has no wavelet transport (bake it as a hero with "
                                 "all_frequency, or with penumbra-bake wavelet)");
  if (o.mode == Mode::kGlossy && !d.glossy)
    return core::Status::invalid("'" + info.name +
                                 "' has no glossy transfer (bake it with the glossy effect)");
  if (o.mode == Mode::kTriple && !d.triple)
    return core::Status::invalid("'" + info.name +
                                 "' has no triple product data (bake it with penumbra-bake "
                                 "wavelet --glossy)");
  if ((o.mode == Mode::kWavelet || o.mode == Mode::kTriple) && o.terms == 0)
    return core::Status::invalid("'" + info.name +
                                 "': " + (o.mode == Mode::kTriple ? "triple" : "wavelet") +
                                 " terms must be at least 1");
  d.override = o;
  impl_->infos[i].override = o;
  return core::Status::ok();
}

void Scene::setEffects(const SceneEffects& effects) {
  // The spectra prepared depend on which drawables take a wavelet path.
  if (effects.allFrequency != impl_->effects.allFrequency) impl_->dirty = true;
  impl_->effects = effects;
}
const SceneEffects& Scene::effects() const { return impl_->effects; }
void Scene::setDrawTiming(bool on) { impl_->timeDraws = on; }

core::Status Scene::setChooserConfig(const runtime::PathChooserConfig& config) {
  auto chooser = runtime::PathChooser::Builder().config(config).build();
  if (!chooser) return chooser.status();
  impl_->chooser = std::move(*chooser);
  impl_->options.chooser = config;
  return core::Status::ok();
}

const runtime::PathChooserConfig& Scene::chooserConfig() const { return impl_->options.chooser; }

const runtime::LightingSpectrum* Scene::spectrum(int faceSize) const {
  const SpectrumSlot* s = impl_->slotFor(faceSize);
  return s && s->spectrum ? &*s->spectrum : nullptr;
}

core::Status Drawable::syncColors() const {
  if (!rgbStale) return core::Status::ok();
  if (core::Status st = gpu->readColors(rgb.data(), rgb.size()); !st) return st;
  rgbStale = false;
  return core::Status::ok();
}

const std::vector<float>* Scene::waveletColors(std::size_t i) const {
  const Drawable& d = *impl_->drawables[i];
  if (d.triple && (d.path == DrawnPath::kTriple || !d.relighter)) return &d.triple->rgb;
  if (!d.relighter || !d.syncColors()) return nullptr;
  return &d.rgb;
}

const runtime::BakedScene& Scene::baked() const { return impl_->baked; }

Bounds Scene::worldBounds() const {
  Bounds b;
  b.add(impl_->baked.worldMin());
  b.add(impl_->baked.worldMax());
  return b;
}

std::size_t Scene::triangles() const { return impl_->triangles; }
int Scene::lightingOrder() const { return impl_->lightingOrder; }
int Scene::maxWaveletFaceSize() const { return impl_->maxFaceSize; }

}  // namespace penumbra::scene
