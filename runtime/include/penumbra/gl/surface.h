// What a draw needs of an object's glTF material (glTF 2.0 §3.9) in Penumbra's programs
// (surface_material.frag): the base-colour texture multiplied per fragment, alpha MASK (discard
// below the cutoff) or BLEND (alpha out for the blend stage). Culling of single-sided surfaces is
// draw state (draw_state.h), set by whoever draws. Needs a current OpenGL 3.3+ core context.
#pragma once

#include <penumbra/core/status.h>

#include <cstdint>

namespace penumbra::gl {

enum class SurfaceAlpha { kOpaque, kMask, kBlend };

// A base-colour texture: RGBA8 with sRGB-encoded colour (GL_SRGB8_ALPHA8: the GPU decodes it),
// mipmapped, trilinear, repeat (glTF's defaults). Move-only.
class BaseColorTexture {
 public:
  // `srgba8`: width·height·4 bytes, row 0 the TOP row (glTF's v = 0; uploaded so that v = 0 samples
  // it). Invalid input for an empty or over-limit size.
  static core::Expected<BaseColorTexture> create(int width, int height, const std::uint8_t* srgba8);
  BaseColorTexture(BaseColorTexture&& other) noexcept;
  BaseColorTexture& operator=(BaseColorTexture&& other) noexcept;
  BaseColorTexture(const BaseColorTexture&) = delete;
  BaseColorTexture& operator=(const BaseColorTexture&) = delete;
  ~BaseColorTexture();
  unsigned id() const { return id_; }

 private:
  BaseColorTexture() = default;
  unsigned id_ = 0;
};

struct Surface {
  unsigned baseColorTexture = 0;  // BaseColorTexture::id(), or 0 for none
  SurfaceAlpha alpha = SurfaceAlpha::kOpaque;
  float alphaCutoff = 0.5f;
  float baseAlpha = 1.0f;  // baseColorFactor.a
};

namespace detail {
// The uniforms of surface_material.frag in one program; apply() binds the texture to unit 1.
struct SurfaceUniforms {
  int texture = -1, flags = -1, cutoff = -1, baseAlpha = -1;
  void locate(unsigned program);
  void apply(const Surface& s) const;
};
}  // namespace detail

}  // namespace penumbra::gl
