// Ratio-image relighting in penumbra-render: two draws of the same view, divided (ratio_render.h).
#include "ratio_render.h"

#include <penumbra/bake/sh_lighting_file.h>
#include <penumbra/core/environment_lighting.h>

#include <glm/vec4.hpp>

namespace penumbra::render {
namespace {

// The view drawn under the current environment: linear RGB and where the model covers it.
core::Expected<core::ImageRgb> drawModel(scene::Scene& s, const core::ImageRgb& photo,
                                         std::vector<std::uint8_t>* covered) {
  if (core::Status st = s.update(); !st) return st;
  auto fb = gl::Framebuffer::create(photo.width, photo.height);
  if (!fb) return fb.status();
  fb->clear(glm::vec4(0.0f));  // alpha 0 where nothing is drawn
  s.draw();
  const gl::RgbaImage img = fb->readColor();
  core::ImageRgb rgb(img.width, img.height);
  covered->assign(rgb.texels(), 0);
  for (std::size_t i = 0; i < rgb.texels(); ++i) {
    for (std::size_t c = 0; c < 3; ++c) rgb.rgb[i * 3 + c] = img.rgba[i * 4 + c];
    (*covered)[i] = img.rgba[i * 4 + 3] > 0.0f;
  }
  return rgb;
}

}  // namespace

core::Expected<gl::RgbaImage> renderRatio(scene::Scene& s, std::string newEnvironment,
                                          const std::string& shJson, const core::ImageRgb& photo,
                                          double guard, bake::RatioRelightStats* stats) {
  core::Expected<bake::ShLightingFile> sh = bake::readShLightingFile(shJson);
  if (!sh) return sh.status();
  auto lighting = core::environmentLightingFromSh(
      sh->order, sh->radiance, core::defaultCubeFaceSize(s.maxWaveletFaceSize()));
  if (!lighting) return lighting.status();
  lighting->name = "recovered";
  lighting->source = shJson;
  if (core::Status st = s.addEnvironment(std::move(*lighting)); !st) return st;

  std::vector<std::uint8_t> coveredOld, coveredNew;
  if (core::Status st = s.setEnvironment("recovered"); !st) return st;
  core::Expected<core::ImageRgb> old = drawModel(s, photo, &coveredOld);
  if (!old) return old.status();
  if (core::Status st = s.setEnvironment(newEnvironment); !st) return st;
  core::Expected<core::ImageRgb> now = drawModel(s, photo, &coveredNew);
  if (!now) return now.status();
  for (std::size_t i = 0; i < coveredOld.size(); ++i) coveredOld[i] &= coveredNew[i];

  core::Expected<core::ImageRgb> relit =
      bake::ratioRelight(photo, *old, *now, coveredOld, guard, stats);
  if (!relit) return relit.status();
  gl::RgbaImage out;
  out.width = relit->width;
  out.height = relit->height;
  out.rgba.assign(relit->texels() * 4, 1.0f);
  for (std::size_t i = 0; i < relit->texels(); ++i)
    for (std::size_t c = 0; c < 3; ++c) out.rgba[i * 4 + c] = relit->rgb[i * 3 + c];
  return out;
}

}  // namespace penumbra::render
