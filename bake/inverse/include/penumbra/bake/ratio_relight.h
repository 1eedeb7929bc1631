// Ratio-image relighting (Marschner & Greenberg 1997, §5): a photo lit by L_old is relit to L_new
// by the ratio of two renders of the model, out = photo × render(L_new) / render(L_old), per pixel
// and channel, so the detail the model lacks (texture, small geometry, the camera's response)
// stays in the result while the lighting changes. L_old is the lighting recovered from the photo
// (inverse_lighting.h); both renders come from the same renderer, so their shared errors cancel.
//
// Guard: a ratio over a render near zero amplifies noise without bound. Where render(L_old)_c <=
// guard × (mean of render(L_old)_c over the covered pixels) — default guard 1e-3, i.e. a pixel
// lit a thousand times less than the model's average — the channel takes render(L_new)_c itself
// (the model's own prediction; the photo says nothing usable there) and the pixel is counted.
// Pixels the model does not cover keep the photo's value (the backdrop is not relit).
#pragma once

#include <penumbra/core/image.h>
#include <penumbra/core/status.h>

#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace penumbra::bake {

inline constexpr double kDefaultRatioGuard = 1e-3;

struct RatioRelightStats {
  std::size_t covered = 0;    // pixels both renders cover
  std::size_t guarded = 0;    // covered pixels where some channel fell back to render(L_new)
  std::size_t nonFinite = 0;  // covered photo pixels that are NaN or infinite (an error)
  glm::dvec3 threshold{0.0};  // guard × mean render(L_old) per channel
};

// All three images the same size; `covered` width·height entries (non-zero = the model is drawn
// there in both renders). Invalid input when sizes differ (both sizes said), the guard is not in
// [0, 1), no pixel is covered, or a covered photo pixel is not finite (counted, first named).
core::Expected<core::ImageRgb> ratioRelight(const core::ImageRgb& photo,
                                            const core::ImageRgb& renderOld,
                                            const core::ImageRgb& renderNew,
                                            const std::vector<std::uint8_t>& covered, double guard,
                                            RatioRelightStats* stats = nullptr);

}  // namespace penumbra::bake
