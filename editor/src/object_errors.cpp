// Per-object estimated and measured errors and costs (object_errors.h).
#include "object_errors.h"

#include <penumbra/core/environment_lighting.h>
#include <penumbra/core/hash.h>
#include <penumbra/core/sh.h>
#include <penumbra/runtime/lighting.h>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include <cmath>

namespace penumbra::editor {
namespace {

template <typename T>
std::uint64_t mix(std::uint64_t h, const T& v) {
  return core::fnv1a64(&v, sizeof v, h);
}

std::uint64_t lightingKeyOf(const scene::Scene& s) {
  std::uint64_t h = core::fnv1a64(s.currentEnvironment().data(), s.currentEnvironment().size());
  const glm::dmat3& r = s.environmentRotation();
  for (int c = 0; c < 3; ++c) h = mix(h, r[c]);
  return h;
}

const core::EnvironmentLighting* currentLighting(const scene::Scene& s) {
  const auto i = s.findEnvironment(s.currentEnvironment());
  return i ? &s.environment(*i) : nullptr;
}

// Per-vertex world-space mesh of a drawable, for the reference's ray scene.
bake::WorldMesh worldMesh(const runtime::PrtObject& o) {
  bake::WorldMesh w;
  const glm::dmat4& m = o.worldFromObject;
  const glm::dmat3 normalMatrix = glm::transpose(glm::inverse(glm::dmat3(m)));
  for (const glm::vec3& p : o.positions) w.positions.push_back(glm::vec3(m * glm::dvec4(p, 1.0)));
  for (std::size_t v = 0; v < o.positions.size(); ++v) {
    const glm::dvec3 n =
        v < o.normals.size() ? normalMatrix * glm::dvec3(o.normals[v]) : glm::dvec3(0.0);
    const double len = glm::length(n);
    w.normals.push_back(len > 0 && std::isfinite(len) ? glm::vec3(n / len) : glm::vec3(0.0f));
  }
  w.indices = o.indices;
  return w;
}

double relativeL2(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b) {
  if (a.size() != b.size() || a.empty()) return -1;
  return runtime::relativeL2Difference(&a[0].x, &b[0].x, a.size() * 3);
}

}  // namespace

std::uint64_t lightingKey(const scene::Scene& s) { return lightingKeyOf(s); }

std::uint64_t drawnKey(const scene::Scene& s) {
  std::uint64_t h = lightingKeyOf(s);
  h = mix(h, s.effects().shadows);
  h = mix(h, s.effects().allFrequency);
  for (std::size_t i = 0; i < s.drawableCount(); ++i) {
    const scene::DrawableInfo& d = s.drawable(i);
    h = mix(h, d.path);
    h = mix(h, d.shOrder);
    h = mix(h, d.terms);
  }
  return h;
}

void ObjectErrors::update(scene::Scene& scene) {
  errors_.resize(scene.drawableCount());
  if (albedo_.size() != scene.drawableCount()) {
    albedo_.clear();
    for (std::size_t i = 0; i < scene.drawableCount(); ++i) {
      const scene::DrawableInfo& d = scene.drawable(i);
      const runtime::BakedObject& o = scene.baked().object(d.object);
      albedo_.push_back(scene.baked().partData(o, o.parts[d.part]).albedo);
    }
  }
  const std::uint64_t key = drawnKey(scene);
  if (key != estimateKey_) {
    estimate(scene);
    estimateKey_ = key;
  }
  for (std::size_t i = 0; i < errors_.size(); ++i) {
    const scene::DrawableInfo& d = scene.drawable(i);
    const double cpu = d.path == scene::DrawnPath::kWavelet ? d.relight.milliseconds : 0.0;
    errors_[i].measuredMs = d.gpuMs >= 0 ? d.gpuMs + cpu : -1;
  }
  if (reference_) {
    postLighting(scene);
    ReferenceSnapshot s;
    if (reference_->latest(measuredVersion_, &s)) {
      snapshot_ = std::move(s);
      measuredVersion_ = snapshot_.version;
      measuredKey_ = 0;  // remeasure
    }
    if (snapshot_.lightingKey == referenceKey_ && measuredKey_ != key) {
      measure(scene);
      measuredKey_ = key;
    }
  }
}

void ObjectErrors::estimate(scene::Scene& scene) {
  const core::EnvironmentLighting* env = currentLighting(scene);
  allTerms_.resize(scene.drawableCount());
  for (std::size_t i = 0; i < scene.drawableCount(); ++i) {
    ObjectError& e = errors_[i];
    e.haveEstimate = false;
    const scene::DrawableInfo& d = scene.drawable(i);
    if (!env || d.path == scene::DrawnPath::kNone) continue;
    const runtime::BakedObject& object = scene.baked().object(d.object);
    const runtime::BakedPart& part = object.parts[d.part];
    if (d.path == scene::DrawnPath::kSh) {
      const runtime::PrtObject o = scene.baked().partData(object, part);
      auto windowed = runtime::Lighting::Builder()
                          .radiance(env->order, env->windowed)
                          .rotation(scene.environmentRotation())
                          .build();
      auto full = runtime::Lighting::Builder()
                      .radiance(core::kMaxShOrder, env->radiance)
                      .rotation(scene.environmentRotation())
                      .build();
      if (!windowed || !full) continue;
      std::vector<glm::vec3> drawn, all;
      windowed->inObjectFrame(object.worldFromBake(), d.shOrder, &drawn);
      full->inObjectFrame(object.worldFromBake(), core::kMaxShOrder, &all);
      const runtime::ShTransferError t = runtime::estimateShTransferError(o, drawn, all);
      e.model = "transfer";
      e.estimate = t.total;
      e.truncation = t.truncation;
      e.tail = t.tail;
      e.haveEstimate = true;
    } else if (d.path == scene::DrawnPath::kWavelet) {
      const std::vector<float>* drawn = scene.waveletColors(i);
      const runtime::LightingSpectrum* spectrum = scene.spectrum(d.waveletFaceSize);
      if (!drawn || !spectrum) continue;
      if (!allTerms_[i]) {
        const runtime::PackView& view = object.wavelet.pack->view();
        allTerms_[i] = std::make_unique<runtime::WaveletRelighter>(
            runtime::waveletTransportView(view, part.wavelet));
      }
      if (!allTerms_[i]->setLightingWavelets(spectrum->wavelets())) continue;
      runtime::WaveletRelightOptions all;
      all.terms = d.lights;
      all.priority = core::WaveletPriority::kUnweighted;
      scratch_.assign(drawn->size(), 0.0f);
      allTerms_[i]->relight(all, scratch_.data());
      e.model = "all terms";
      e.estimate = runtime::relativeL2Difference(drawn->data(), scratch_.data(), scratch_.size());
      e.haveEstimate = true;
    } else {
      const runtime::LightingSpectrum* spectrum = scene.spectrum(0);
      if (!spectrum) continue;
      e.model = "unshadowed model";
      e.estimate = spectrum->shDiffuseError(d.shOrder);
      e.haveEstimate = true;
    }
  }
}

void ObjectErrors::setReference(bool on, const scene::Scene& scene, int cubeSize) {
  if (!on) {
    reference_.reset();
    snapshot_ = ReferenceSnapshot();
    referenceKey_ = 0;
    for (ObjectError& e : errors_) e.haveMeasured = false;
    return;
  }
  if (reference_ && cubeSize == referenceCube_) return;
  reference_.reset();
  referenceKey_ = 0;
  referenceCube_ = cubeSize;
  std::vector<bake::WorldMesh> meshes;
  for (std::size_t i = 0; i < scene.drawableCount(); ++i) {
    const scene::DrawableInfo& d = scene.drawable(i);
    const runtime::BakedObject& o = scene.baked().object(d.object);
    meshes.push_back(worldMesh(scene.baked().partData(o, o.parts[d.part])));
  }
  reference_ = std::make_unique<ReferenceJob>(std::move(meshes));
  measuredVersion_ = 0;
  postLighting(scene);
}

void ObjectErrors::postLighting(const scene::Scene& scene) {
  const std::uint64_t key = lightingKeyOf(scene);
  if (key == referenceKey_) return;
  const core::EnvironmentLighting* env = currentLighting(scene);
  if (!env) return;
  std::size_t vertices = 0;
  for (std::size_t i = 0; i < scene.drawableCount(); ++i) vertices += scene.drawable(i).vertices;
  const int m = referenceCube_ > 0 ? referenceCube_ : referenceCubeSize(vertices);
  reference_->postLighting(key, core::lightingCube(env->cube, m, scene.environmentRotation()));
  referenceKey_ = key;
}

core::Status ObjectErrors::waitForReference(scene::Scene& scene) {
  if (!reference_) return core::Status::usage("the reference is off (script: reference on)");
  postLighting(scene);
  if (core::Status st = reference_->waitUntilDone(); !st) return st;
  update(scene);
  return core::Status::ok();
}

void ObjectErrors::measure(const scene::Scene& scene) {
  refRadiance_.resize(scene.drawableCount());
  drawn_.resize(scene.drawableCount());
  for (std::size_t i = 0; i < scene.drawableCount(); ++i) {
    ObjectError& e = errors_[i];
    e.haveMeasured = false;
    if (i >= snapshot_.irradianceOverPi.size()) continue;
    std::vector<glm::vec3>& ref = refRadiance_[i];
    ref = snapshot_.irradianceOverPi[i];
    for (glm::vec3& r : ref) r *= albedo_[i];
    if (!scene.vertexRadiance(i, &drawn_[i])) continue;
    const double err = relativeL2(drawn_[i], ref);
    if (err < 0) continue;
    e.measured = err;
    e.referenceFraction = snapshot_.fraction();
    e.haveMeasured = true;
  }
}

const std::vector<glm::vec3>& ObjectErrors::referenceRadiance(std::size_t i) const {
  static const std::vector<glm::vec3> kNone;
  return i < refRadiance_.size() ? refRadiance_[i] : kNone;
}

const std::vector<glm::vec3>& ObjectErrors::drawnRadiance(std::size_t i) const {
  static const std::vector<glm::vec3> kNone;
  return i < drawn_.size() ? drawn_[i] : kNone;
}

}  // namespace penumbra::editor
