// The scene layer's frame (scene.h): lighting derived once per environment or rotation change,
// a path per drawable (runtime::PathChooser, or the override), CPU relighting of heroes on the
// job system, then the draws.
#include "scene_impl.h"

#include <penumbra/core/sh.h>
#include <penumbra/core/sh_irradiance.h>
#include <penumbra/gl/draw_state.h>

#include <epoxy/gl.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <chrono>

namespace penumbra::scene {

const SpectrumSlot* Scene::Impl::slotFor(int faceSize) const {
  for (const SpectrumSlot& s : spectra)
    if (s.faceSize == faceSize) return &s;
  return nullptr;
}

// What (current environment, rotation) gives every path: the rotated windowed SH, the irradiance
// uniform, one spectrum per wavelet face size (the relighters get that spectrum's cube, so the
// chooser's estimate describes what is drawn).
core::Status Scene::Impl::prepareLighting() {
  const core::EnvironmentLighting* env = current();
  if (!env)
    return core::Status::invalid(
        "no environment is set: call setEnvironment(name), setEnvironmentSh or setEnvironmentCube");
  auto built =
      runtime::Lighting::Builder().radiance(env->order, env->windowed).rotation(rotation).build();
  if (!built) return built.status();
  lighting.emplace(std::move(*built));

  irradianceOrder = std::min(env->order, gl::kMaxGlShOrder);
  const std::vector<glm::dvec3> head(env->windowed.begin(),
                                     env->windowed.begin() + core::shCount(irradianceOrder));
  const std::vector<glm::dvec3> e = core::irradianceFromRadiance(
      irradianceOrder, head, std::vector<double>(std::size_t(irradianceOrder), 1.0));
  if (core::Status st = irradiance.setLighting(irradianceOrder, e, rotation); !st) return st;

  // Face sizes wanted: every hero's, and 0 (SH only: the smallest cube there is, 8 or less) when
  // a drawable takes no wavelet path (choosePath reads slot 0 for those).
  spectra.clear();
  bool shOnly = false;
  for (const auto& d : drawables) {
    if ((d->relighter || d->triple) && effects.allFrequency) {
      // A part may have both: the triple visibility's face size need not be the transport's.
      for (const int n : {d->relighter ? d->transport.faceSize : 0,
                          d->triple ? d->triple->view->visibility.faceSize : 0})
        if (n > 0 && !slotFor(n)) spectra.push_back({n, std::nullopt});
    } else {
      shOnly = true;
    }
  }
  if (shOnly || spectra.empty()) spectra.insert(spectra.begin(), {0, std::nullopt});
  for (SpectrumSlot& slot : spectra) {
    runtime::LightingSpectrumOptions so;
    so.maxShOrder = core::kMaxShOrder;
    so.waveletFaceSize = slot.faceSize > 0 ? slot.faceSize : std::min(8, env->cubeFaceSize());
    so.priority = options.waveletPriority == core::WaveletPriority::kUnweighted
                      ? core::WaveletPriority::kUnweighted
                      : core::WaveletPriority::kArea;
    auto s = runtime::LightingSpectrum::compute(*env, rotation, so);
    if (!s) return s.status();
    slot.spectrum.emplace(std::move(*s));
  }
  for (auto& d : drawables)
    if (d->relighter && slotFor(d->transport.faceSize))
      if (core::Status st = d->relighter->setLightingWavelets(
              slotFor(d->transport.faceSize)->spectrum->wavelets());
          !st)
        return st;
  for (auto& d : drawables)
    if (d->triple)
      if (const SpectrumSlot* slot = slotFor(d->triple->view->visibility.faceSize))
        if (core::Status st = d->triple->relighter->setLightingWavelets(slot->spectrum->wavelets());
            !st)
          return st;
  ++generation;
  dirty = false;
  return core::Status::ok();
}

void Scene::Impl::choosePath(Drawable& d, DrawableInfo& info) {
  const glm::dvec3 centre = 0.5 * (d.part->worldMin + d.part->worldMax);
  const double radius = 0.5 * glm::length(d.part->worldMax - d.part->worldMin);
  info.screenPixels = camera.projectedDiameter(centre, radius, viewportHeight);

  runtime::ObjectCapabilities caps = d.caps;
  caps.maxShOrder = d.sh && effects.shadows ? d.caps.maxShOrder : 0;
  caps.wavelet = d.relighter && effects.allFrequency ? &d.waveletInfo : nullptr;
  caps.glossy = d.glossy && effects.shadows ? &d.glossy->info : nullptr;
  caps.triple = d.triple && effects.allFrequency ? &d.triple->info : nullptr;
  const int faceSize = caps.wavelet  ? d.transport.faceSize
                       : caps.triple ? caps.triple->faceSize
                                     : 0;
  // The chooser reads one spectrum: triple data on another face size than the transport's is
  // left to the override.
  if (caps.triple && caps.triple->faceSize != faceSize) caps.triple = nullptr;
  const SpectrumSlot* slot = slotFor(faceSize);
  const runtime::LightingSpectrum& s = *slot->spectrum;
  info.path = DrawnPath::kIrradiance;
  info.shOrder = irradianceOrder;
  info.terms = 0;
  if (caps.maxShOrder > 0 || caps.wavelet || caps.glossy || caps.triple) {
    info.decision = chooser.choose(caps, info.screenPixels, s, &d.state);
    info.path = info.decision.path == runtime::LightingPath::kWavelet  ? DrawnPath::kWavelet
                : info.decision.path == runtime::LightingPath::kGlossy ? DrawnPath::kGlossy
                : info.decision.path == runtime::LightingPath::kTriple ? DrawnPath::kTriple
                                                                       : DrawnPath::kSh;
    info.shOrder = info.decision.shOrder;
    info.terms = info.decision.terms;
  }
  using Mode = PathOverride::Mode;
  switch (d.override.mode) {
    case Mode::kSh:
      if (caps.maxShOrder > 0) {
        info.path = DrawnPath::kSh;
        info.shOrder = d.override.shOrder > 0 ? d.override.shOrder : caps.maxShOrder;
      } else {
        info.path = DrawnPath::kIrradiance;
      }
      break;
    case Mode::kWavelet:
      if (caps.wavelet) {
        info.path = DrawnPath::kWavelet;
        info.terms = std::min(d.override.terms, d.transport.lights);
      } else {
        info.path = caps.maxShOrder > 0 ? DrawnPath::kSh : DrawnPath::kIrradiance;
        info.shOrder = caps.maxShOrder;
      }
      break;
    case Mode::kTriple:
      if (d.triple && effects.allFrequency) {
        info.path = DrawnPath::kTriple;
        info.terms = std::min(d.override.terms, core::cubeWaveletCount(d.triple->info.faceSize));
      } else {
        info.path = caps.maxShOrder > 0 ? DrawnPath::kSh : DrawnPath::kIrradiance;
        info.shOrder = caps.maxShOrder;
      }
      break;
    case Mode::kIrradiance:
      info.path = DrawnPath::kIrradiance;
      break;
    case Mode::kGlossy:
      if (caps.glossy) {
        info.path = DrawnPath::kGlossy;
        info.shOrder = caps.glossy->order;
      } else {
        info.path = caps.maxShOrder > 0 ? DrawnPath::kSh : DrawnPath::kIrradiance;
        info.shOrder = caps.maxShOrder;
      }
      break;
    case Mode::kAuto:
      break;
  }
  switch (info.path) {
    case DrawnPath::kSh:
      info.estimatedError = chooser.shError(s, info.shOrder);
      info.estimatedCostMs = chooser.shCostMs(info.vertices, info.shOrder);
      break;
    case DrawnPath::kWavelet:
      info.estimatedError = chooser.waveletError(caps, s, info.terms, &d.state);
      info.estimatedCostMs = chooser.waveletCostMs(caps, s, info.terms, &d.state);
      break;
    case DrawnPath::kTriple: {
      // Its own face size's spectrum (the override may take triple data the chooser was not
      // given, on another face size).
      const SpectrumSlot* ts = slotFor(d.triple->info.faceSize);
      info.estimatedError = chooser.tripleError(d.triple->info, *ts->spectrum, info.terms);
      info.estimatedCostMs = chooser.tripleCostMs(d.triple->info, info.terms);
      break;
    }
    case DrawnPath::kGlossy:
      info.estimatedError = chooser.glossyError(*caps.glossy, s, info.shOrder);
      info.estimatedCostMs = chooser.glossyCostMs(*caps.glossy, info.vertices, info.shOrder);
      break;
    default:
      info.shOrder = irradianceOrder;
      info.estimatedError = s.shDiffuseError(irradianceOrder);
      info.estimatedCostMs = chooser.shCostMs(info.vertices, irradianceOrder);
      break;
  }
}

core::Status Scene::Impl::prepare(Drawable& d, DrawableInfo& info) {
  const DrawnPath previous = d.path;
  d.path = info.path;
  switch (info.path) {
    case DrawnPath::kSh:
      if (d.shLitGeneration != generation || d.shLitOrder != info.shOrder) {
        lighting->inObjectFrame(d.object->worldFromBake(), info.shOrder, &d.shLighting);
        d.shLitGeneration = generation;
        d.shLitOrder = info.shOrder;
      }
      return core::Status::ok();
    case DrawnPath::kWavelet:
      if (d.waveletLitGeneration != generation || d.waveletLitTerms != info.terms) {
        const SpectrumSlot* slot = slotFor(d.transport.faceSize);
        if (slot && slot->spectrum->priority() == options.waveletPriority) {
          // The spectrum ordered every term by this very priority (ties toward the lower index):
          // its first K are the relighter's own K-set, so the selection is a copy and a sort.
          const auto t0 = std::chrono::steady_clock::now();
          const std::vector<std::uint32_t>& order = slot->spectrum->termOrder();
          const std::size_t k = std::min(info.terms, slot->spectrum->nonZeroTerms());
          d.terms.assign(order.begin(), order.begin() + std::ptrdiff_t(k));
          std::sort(d.terms.begin(), d.terms.end());
          const double selectMs =
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                  .count();
          if (d.gpu) {
            // The colours stay on the GPU: the dispatch writes them, a GPU copy hands them to
            // the draw's stream (no CPU round trip; the product's time is the GPU's).
            const auto t1 = std::chrono::steady_clock::now();
            if (core::Status st = d.gpu->relight(d.terms, d.relighter->lightingWavelets()); !st)
              return st;
            if (core::Status st = d.stream->copyColors(d.gpu->colorBuffer()); !st) return st;
            d.rgbStale = true;
            info.relight = runtime::WaveletFrameStats();
            info.relight.terms = d.terms.size();
            info.relight.productMilliseconds =
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1)
                    .count();
            info.relight.selectMilliseconds = selectMs;
            info.relight.milliseconds = selectMs + info.relight.productMilliseconds;
            d.waveletLitGeneration = generation;
            d.waveletLitTerms = info.terms;
            return core::Status::ok();
          }
          info.relight = d.relighter->relightTerms(d.terms, d.rgb.data());
          info.relight.selectMilliseconds = selectMs;
          info.relight.milliseconds = selectMs + info.relight.productMilliseconds;
        } else {
          runtime::WaveletRelightOptions o;
          o.priority = options.waveletPriority;
          o.terms = info.terms;
          info.relight = d.relighter->relight(o, d.rgb.data());
        }
        if (core::Status st = d.stream->updateColors(d.rgb.data(), d.rgb.size()); !st) return st;
        d.rgbStale = false;
        d.waveletLitGeneration = generation;
        d.waveletLitTerms = info.terms;
      }
      return core::Status::ok();
    case DrawnPath::kGlossy:
      return prepareGlossy(d, info);
    case DrawnPath::kTriple:
      return prepareTriple(d, info, previous != DrawnPath::kTriple);
    default:
      return ensurePlain(d);
  }
}

core::Status Scene::update() {
  Impl& m = *impl_;
  if (m.dirty)
    if (core::Status st = m.prepareLighting(); !st) return st;
  for (std::size_t i = 0; i < m.drawables.size(); ++i) {
    m.choosePath(*m.drawables[i], m.infos[i]);
    if (core::Status st = m.prepare(*m.drawables[i], m.infos[i]); !st)
      return core::Status(st.errorClass(), m.infos[i].name + ": " + st.message());
  }
  return core::Status::ok();
}

void Scene::setCamera(const Camera& camera, int viewportWidth, int viewportHeight) {
  impl_->camera = camera;
  impl_->viewportWidth = std::max(1, viewportWidth);
  impl_->viewportHeight = std::max(1, viewportHeight);
}

const Camera& Scene::camera() const { return impl_->camera; }

void Scene::draw() {
  Impl& m = *impl_;
  const gl::ScopedDrawState state(gl::kOpaqueState);
  const glm::dmat4 view = m.camera.view();
  const glm::dmat4 projection = m.camera.projection(double(m.viewportWidth) / m.viewportHeight);
  bool sh = false, wavelet = false, irradiance = false, glossy = false;
  for (const auto& d : m.drawables) {
    glossy = glossy || d->path == DrawnPath::kGlossy;
    sh = sh || d->path == DrawnPath::kSh;
    wavelet = wavelet || d->path == DrawnPath::kWavelet || d->path == DrawnPath::kTriple;
    irradiance = irradiance || d->path == DrawnPath::kIrradiance;
  }
  if (sh) m.prt.setCamera(view, projection);
  if (wavelet) m.vertexColors.setCamera(view, projection);
  if (irradiance) m.irradiance.setCamera(view, projection);
  if (glossy) m.glossyShading->setCamera(view, projection, m.camera.eye);
  // Opaque and masked drawables first, then BLEND ones back to front over them with depth writes
  // off (glTF's alpha blending: src alpha, one minus src alpha).
  auto drawPath = [&](Drawable& d) {
    const glm::dmat4& world = d.part->worldFromObject;
    if (d.singleSided)
      glEnable(GL_CULL_FACE);
    else
      glDisable(GL_CULL_FACE);
    switch (d.path) {
      case DrawnPath::kSh:
        m.prt.setLighting(d.shLighting);
        m.prt.setSurface(d.surface);
        m.prt.draw(*d.sh, world);
        break;
      case DrawnPath::kWavelet:
        m.vertexColors.setSurface(d.surface, d.colorScale);
        m.vertexColors.draw(*d.stream, world);
        break;
      case DrawnPath::kIrradiance:
        m.irradiance.setSurface(d.surface);
        m.irradiance.draw(*d.plain, world, d.albedo);
        break;
      case DrawnPath::kGlossy:
        m.drawGlossy(d);
        break;
      case DrawnPath::kTriple:
        m.drawTriple(d);
        break;
      case DrawnPath::kNone:
        break;
    }
  };
  auto drawOne = [&](Drawable& d) {
    if (m.timeDraws && d.path != DrawnPath::kNone) d.timer.begin();
    drawPath(d);
    if (m.timeDraws) d.timer.end();
  };
  m.blendOrder.clear();
  for (auto& d : m.drawables) {
    if (d->blend) {
      const glm::dvec3 centre = 0.5 * (d->part->worldMin + d->part->worldMax);
      m.blendOrder.push_back({glm::length(centre - m.camera.eye), d.get()});
      continue;
    }
    drawOne(*d);
  }
  if (!m.blendOrder.empty()) {
    std::sort(m.blendOrder.begin(), m.blendOrder.end(),
              [](const auto& a, const auto& b) { return a.first > b.first; });
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    for (const auto& [distance, d] : m.blendOrder) drawOne(*d);
  }
  if (m.timeDraws)
    for (std::size_t i = 0; i < m.drawables.size(); ++i)
      m.infos[i].gpuMs = m.drawables[i]->timer.lastMs();
}

core::Status Scene::drawBackground(float scale) {
  Impl& m = *impl_;
  const core::EnvironmentLighting* env = m.current();
  if (!env) return core::Status::invalid("drawBackground(): no environment is set");
  if (m.backgroundId != m.environmentId || !m.background) {
    auto bg = gl::EnvironmentBackground::create(env->cube);
    if (!bg) return bg.status();
    m.background.emplace(std::move(*bg));
    m.backgroundId = m.environmentId;
  }
  const gl::ScopedDrawState state(gl::kBackgroundState);
  m.background->draw(m.camera.view(),
                     m.camera.projection(double(m.viewportWidth) / m.viewportHeight), m.rotation,
                     scale);
  return core::Status::ok();
}

}  // namespace penumbra::scene
