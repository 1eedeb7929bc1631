// What an SH PRT object's drawn exit radiance misses, estimated from its own transfer under the
// current lighting, without tracing a ray (what an editor shows per object, and what a path chooser
// may use instead of the unshadowed model of path_choice.h).
//
// Per vertex v and channel c, with T the object's transfer (order N, prt_scene.h) and s its output
// scale:
//   B_drawn = s Σ_{i<n²} D_i T_i   the lighting D as drawn: order n, windowed
//   B_N     = s Σ_{i<N²} F_i T_i   every baked term under the unwindowed lighting F
// truncation = ‖B_drawn − B_N‖ / ‖B_N‖ over all vertices and channels — exact for what the drawn
// order and the window leave out of the baked transfer.
//
// tail estimates what order N itself leaves out, from two facts and one model:
//   - Parseval: Σ_i T_i² = (a/π)² ∫ V cos⁺² dω over the visible cosine (a: the albedo inside T,
//     1 otherwise), and ∫ V cos⁺² ≈ (2/3) ∫ V cos⁺ = (2/3) π T_0 / (a Y_00) (exact without
//     occlusion), so the transfer's energy beyond order N is ε = max(0, 2a T_0 / (3π Y_00) −
//     Σ_{i<N²} T_i²).
//   - the lighting's energy per coefficient in bands N and N+1 is known from its order-8 SH
//     (bands beyond 7 take band 7's).
//   - model: the transfer's missing energy meets that lighting with random phase, so
//     E[B_tail²] = s² ε λ, λ the mean per-coefficient lighting energy of bands N and N+1.
// Interreflected transfer carries bounce light beyond the visible cosine; its tail is smooth and
// not counted. The estimate is a model, not a bound: the editor's ray-traced reference measures.
#pragma once

#include <penumbra/runtime/prt_scene.h>

#include <glm/vec3.hpp>

#include <vector>

namespace penumbra::runtime {

struct ShTransferError {
  double truncation = 0;  // exact, see above
  double tail = 0;        // estimated
  double total = 0;       // sqrt(truncation² + tail²)
  double reference = 0;   // ‖B_N‖ / sqrt(vertices · 3): the RMS exit radiance compared against
};

// `drawn`: n² RGB coefficients (the drawn order n ≤ object.order, windowed) and `full`: at least
// object.order² (up to core::kMaxShOrder²) unwindowed radiance coefficients, both in the object's
// bake frame (Lighting::inObjectFrame). All zero when B_N is zero everywhere.
ShTransferError estimateShTransferError(const PrtObject& object,
                                        const std::vector<glm::vec3>& drawn,
                                        const std::vector<glm::vec3>& full);

// ‖a − b‖ / ‖b‖ over every element (0 when both are zero, 1 when only b is).
double relativeL2Difference(const float* a, const float* b, std::size_t count);

}  // namespace penumbra::runtime
