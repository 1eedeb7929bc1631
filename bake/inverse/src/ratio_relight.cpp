// Ratio-image relighting with a guard against dividing by a render near zero (ratio_relight.h).
#include <penumbra/bake/ratio_relight.h>

#include <cmath>
#include <string>

namespace penumbra::bake {

core::Expected<core::ImageRgb> ratioRelight(const core::ImageRgb& photo,
                                            const core::ImageRgb& renderOld,
                                            const core::ImageRgb& renderNew,
                                            const std::vector<std::uint8_t>& covered, double guard,
                                            RatioRelightStats* stats) {
  auto size = [](const core::ImageRgb& i) {
    return std::to_string(i.width) + "x" + std::to_string(i.height);
  };
  if (renderOld.width != photo.width || renderOld.height != photo.height ||
      renderNew.width != photo.width || renderNew.height != photo.height ||
      covered.size() != photo.texels())
    return core::Status::invalid("ratio relighting: the photo is " + size(photo) +
                                 " but the renders are " + size(renderOld) + " and " +
                                 size(renderNew));
  if (!(guard >= 0 && guard < 1))
    return core::Status::invalid("ratio relighting: the guard must lie in [0, 1)");
  RatioRelightStats st;
  glm::dvec3 mean(0.0);
  std::size_t firstBad = 0;
  for (std::size_t i = 0; i < photo.texels(); ++i) {
    if (!covered[i]) continue;
    ++st.covered;
    const float* p = &photo.rgb[i * 3];
    if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])))
      if (st.nonFinite++ == 0) firstBad = i;
    mean += glm::dvec3(renderOld.rgb[i * 3], renderOld.rgb[i * 3 + 1], renderOld.rgb[i * 3 + 2]);
  }
  if (stats) *stats = st;
  if (st.covered == 0)
    return core::Status::invalid("ratio relighting: the model covers no pixel of the view");
  if (st.nonFinite > 0)
    return core::Status::invalid("ratio relighting: " + std::to_string(st.nonFinite) +
                                 " photo pixels on the model are NaN or infinite (first at (" +
                                 std::to_string(firstBad % std::size_t(photo.width)) + ", " +
                                 std::to_string(firstBad / std::size_t(photo.width)) + "))");
  st.threshold = guard * mean / double(st.covered);
  core::ImageRgb out = photo;
  for (std::size_t i = 0; i < photo.texels(); ++i) {
    if (!covered[i]) continue;
    bool guarded = false;
    for (std::size_t c = 0; c < 3; ++c) {
      const double old = renderOld.rgb[i * 3 + c], now = renderNew.rgb[i * 3 + c];
      if (old > st.threshold[int(c)] && old > 0) {
        out.rgb[i * 3 + c] = float(double(photo.rgb[i * 3 + c]) * now / old);
      } else {
        out.rgb[i * 3 + c] = float(now);
        guarded = true;
      }
    }
    st.guarded += guarded;
  }
  if (stats) *stats = st;
  return out;
}

}  // namespace penumbra::bake
