// penumbra-render's reflectance-field path (runtime/reflectance_relight.h): a pack of per-pixel
// wavelet objects imported by `penumbra-bake reflectance-field import` — 2D (NAME.r/.g/.b) or
// 4D (NAME.s<k>.r/.g/.b) — relit into the view it was captured from, on the CPU relighter or,
// with gpu, on gl::WaveletComputeRelighter in a headless GL 4.3 context.
#pragma once

#include <penumbra/core/environment.h>
#include <penumbra/core/image.h>
#include <penumbra/core/status.h>
#include <penumbra/runtime/pack.h>
#include <penumbra/runtime/reflectance_relight.h>

#include <string>

namespace penumbra::render {

struct FieldRenderOptions {
  // 4D fields: an image over the light plane multiplying the map (runtime::patternLightField:
  // a window's shadow, a projector slide). Empty: the map through the whole plane.
  std::string pattern;
  bool gpu = false;
  int threads = 0;        // 1: serial job system; else the shared pool
  double rotateYDeg = 0;  // the map about +Y, as for every other path
};

struct FieldRenderResult {
  core::ImageRgb image;
  std::string summary;  // one line for stdout
};

// `env` is the loaded map (any layout); its lighting cube comes from the one routine
// (core::computeEnvironmentLighting + core::lightingCube) at the field's face size.
core::Expected<FieldRenderResult> renderReflectanceField(const runtime::PackView& pack,
                                                         const runtime::ReflectanceFieldObjects& f,
                                                         const core::EnvironmentMap& env,
                                                         const FieldRenderOptions& options);

}  // namespace penumbra::render
