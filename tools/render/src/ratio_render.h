// penumbra-render --ratio-photo: ratio-image relighting (Marschner & Greenberg 1997) through the
// scene layer. The model is drawn twice in the same view, under the lighting recovered from the
// photo (an SH JSON of penumbra-bake inverse-lighting or irradiance, lit through
// core::environmentLightingFromSh) and under the new environment, and the photo is relit by
// bake/inverse's ratioRelight (photo × new / recovered, guarded; ratio_relight.h).
#pragma once

#include <penumbra/bake/ratio_relight.h>
#include <penumbra/core/image.h>
#include <penumbra/core/status.h>
#include <penumbra/gl/framebuffer.h>
#include <penumbra/scene/scene.h>

#include <string>

namespace penumbra::render {

// Adds the recovered lighting of `shJson` to `s` as environment "recovered", draws the model under
// it and under `newEnvironment` (both without a background, so coverage is where the model is
// drawn), and returns the relit photo as RGBA (alpha 1). The camera must be set already.
core::Expected<gl::RgbaImage> renderRatio(scene::Scene& s, std::string newEnvironment,
                                          const std::string& shJson, const core::ImageRgb& photo,
                                          double guard, bake::RatioRelightStats* stats);

}  // namespace penumbra::render
