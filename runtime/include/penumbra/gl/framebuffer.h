// Offscreen render target: RGBA32F colour (linear radiance, unclamped) + 24-bit depth, with
// readback. Needs a current OpenGL 3.3+ core context.
#pragma once

#include <penumbra/core/status.h>

#include <glm/vec4.hpp>

#include <cstddef>
#include <vector>

namespace penumbra::gl {

// Row-major RGBA floats; row 0 is the TOP row of the picture (as in image files), i.e. readback
// flips OpenGL's bottom-up rows. Pixel (x, y) covers window coordinates
// [x, x+1] × [H−1−y, H−y]: its centre is at NDC ((2x+1)/W − 1, 1 − (2y+1)/H).
struct RgbaImage {
  int width = 0;
  int height = 0;
  std::vector<float> rgba;  // width * height * 4
  const float* at(int x, int y) const {
    return &rgba[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4];
  }
};

class Framebuffer {
 public:
  // Invalid input for a non-positive or over-limit size; internal when the FBO is incomplete.
  static core::Expected<Framebuffer> create(int width, int height);

  Framebuffer(Framebuffer&& other) noexcept;
  Framebuffer& operator=(Framebuffer&& other) noexcept;
  Framebuffer(const Framebuffer&) = delete;
  Framebuffer& operator=(const Framebuffer&) = delete;
  ~Framebuffer();

  // Binds as the draw and read framebuffer and sets the viewport to the whole target.
  void bind() const;
  // Binds, then clears colour to `color` and depth to 1.
  void clear(const glm::vec4& color) const;
  // Binds, waits for rendering, reads all pixels (row 0 = top).
  RgbaImage readColor() const;

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  Framebuffer() = default;
  void release();
  unsigned fbo_ = 0;
  unsigned color_ = 0;
  unsigned depth_ = 0;
  int width_ = 0;
  int height_ = 0;
};

}  // namespace penumbra::gl
