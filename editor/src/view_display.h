// Puts the editor's offscreen 3D view (linear RGBA32F, gl::Framebuffer) on screen: copies it into
// a sampled texture and draws it with the same exposure, tone curve and sRGB encoding as
// gl::toneMapToSrgb8 (tone_map.h), in GLSL, under the UI. Screenshots never pass through here.
#pragma once

#include <penumbra/core/status.h>
#include <penumbra/gl/framebuffer.h>
#include <penumbra/gl/program.h>
#include <penumbra/gl/tone_map.h>

namespace penumbra::editor {

class ViewDisplay {
 public:
  static core::Expected<ViewDisplay> create();
  ViewDisplay(ViewDisplay&& o) noexcept;
  ViewDisplay& operator=(ViewDisplay&&) = delete;
  ViewDisplay(const ViewDisplay&) = delete;
  ~ViewDisplay();

  // Draws `view` over the default framebuffer's viewport (x, y, w, h in pixels, GL origin).
  void draw(const gl::Framebuffer& view, const gl::ToneMapSettings& tone, int x, int y, int w,
            int h);
  // For UI images: the texture holding the last drawn view's linear radiance.
  unsigned texture() const { return texture_; }

 private:
  explicit ViewDisplay(gl::Program p) : program_(std::move(p)) {}
  gl::Program program_;
  unsigned fbo_ = 0, texture_ = 0, vao_ = 0;
  int width_ = 0, height_ = 0;
  int locExposure_ = -1, locCurve_ = -1;
};

// An 8-bit sRGB RGB image as a GL texture, for ImGui::Image (lat-long previews).
class PreviewTexture {
 public:
  PreviewTexture() = default;
  PreviewTexture(PreviewTexture&&) = delete;
  ~PreviewTexture();
  void upload(int width, int height, const unsigned char* rgb);
  unsigned id() const { return id_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  unsigned id_ = 0;
  int width_ = 0, height_ = 0;
};

}  // namespace penumbra::editor
