// Relighting an imported reflectance field for penumbra-render (field_render.h).
#include "field_render.h"

#include <penumbra/bake/hdr_image.h>
#include <penumbra/core/environment_lighting.h>
#include <penumbra/core/rotation.h>
#include <penumbra/gl/wavelet_compute.h>
#include <penumbra/gl_headless/headless_context.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace penumbra::render {

namespace {

// The GPU product per slice and channel, every term, read back and summed in slice order as the
// CPU relighter's caller does (runtime::relightReflectanceField).
core::Status relightOnGpu(const std::vector<std::array<core::WaveletTransportView, 3>>& slices,
                          const std::vector<core::CubeWaveletsRgb>& lighting, float* rgbOut) {
  gl::HeadlessContextOptions co;
  co.minMajor = 4;
  co.minMinor = 3;  // compute shaders
  auto context = gl::HeadlessContext::create(co);
  if (!context) return core::Status::internal("--gpu: " + context.status().message());
  const std::size_t rows = slices[0][0].rows;
  std::fill(rgbOut, rgbOut + rows * 3, 0.0f);
  std::vector<float> rgb(rows * 3);
  for (std::size_t s = 0; s < slices.size(); ++s)
    for (int c = 0; c < 3; ++c) {
      auto gpu = gl::WaveletComputeRelighter::create(slices[s][std::size_t(c)]);
      if (!gpu) return gpu.status();
      std::vector<std::uint32_t> all(gpu->lights());
      std::iota(all.begin(), all.end(), 0u);
      if (core::Status st = gpu->relight(all, lighting[s]); !st) return st;
      if (core::Status st = gpu->readColors(rgb.data(), rgb.size()); !st) return st;
      for (std::size_t p = 0; p < rows; ++p) rgbOut[3 * p + c] += rgb[3 * p + c];
    }
  return core::Status::ok();
}

}  // namespace

core::Expected<FieldRenderResult> renderReflectanceField(const runtime::PackView& pack,
                                                         const runtime::ReflectanceFieldObjects& f,
                                                         const core::EnvironmentMap& env,
                                                         const FieldRenderOptions& o) {
  if (!o.pattern.empty() && f.cells == 1)
    return core::Status::usage("--pattern applies to 4D fields (NAME.s<k>.c objects); '" + f.name +
                               "' is a 2D field");
  core::EnvironmentLightingSettings ls;
  ls.cubeFaceSize = core::defaultCubeFaceSize(f.faceSize);
  auto lighting = core::computeEnvironmentLighting(env, ls);
  if (!lighting) return lighting.status();
  const core::EnvironmentMap cube =
      core::lightingCube(lighting->cube, f.faceSize, core::rotationAboutY(o.rotateYDeg));
  const std::size_t cellCount = std::size_t(f.cells) * std::size_t(f.cells);
  std::vector<core::EnvironmentMap> cells(cellCount, cube);
  if (!o.pattern.empty()) {
    auto pattern = bake::loadHdrImage(o.pattern);
    if (!pattern) return pattern.status();
    auto light = runtime::patternLightField(cube, *pattern, f.cells);
    if (!light)
      return core::Status::invalid("--pattern " + o.pattern + ": " + light.status().message());
    cells = std::move(*light);
  }
  auto wavelets = runtime::lightFieldWavelets(cells, f.faceSize);
  if (!wavelets) return wavelets.status();
  const auto views = runtime::reflectanceFieldViews(pack, f);
  FieldRenderResult out;
  out.image = core::ImageRgb(f.width, f.height);
  const auto t0 = std::chrono::steady_clock::now();
  if (o.gpu) {
    if (core::Status s = relightOnGpu(views, *wavelets, out.image.rgb.data()); !s) return s;
  } else {
    core::JobSystem* jobs = o.threads == 1 ? &core::serialJobSystem() : nullptr;
    if (core::Status s =
            runtime::relightReflectanceField(views, *wavelets, out.image.rgb.data(), jobs);
        !s)
      return s;
  }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::uint64_t nonZeros = 0;
  for (const auto& s : views)
    for (const auto& c : s) nonZeros += c.nonZeros;
  char line[512];
  std::snprintf(line, sizeof line,
                "penumbra-render: reflectance field '%s' %dx%d, %s, cube %d; %zu transports, "
                "%llu non-zeros, every term; relit on the %s in %.2f ms",
                f.name.c_str(), f.width, f.height,
                f.cells > 1 ? (std::to_string(f.cells) + "x" + std::to_string(f.cells) +
                               " light-plane cells (4D)")
                                  .c_str()
                            : "distant light (2D)",
                f.faceSize, views.size() * 3, static_cast<unsigned long long>(nonZeros),
                o.gpu ? "GPU" : "CPU", ms);
  out.summary = line;
  return out;
}

}  // namespace penumbra::render
