// On-screen presentation of the editor's linear 3D view: blit to a texture, then a full-screen
// triangle applying 2^EV, the tone curve (Narkowicz's ACES fit / Reinhard / clamp) and the sRGB
// transfer function of IEC 61966-2-1, matching gl::toneMapToSrgb8 up to 8-bit rounding.
#include "view_display.h"

#include <epoxy/gl.h>

#include <cmath>
#include <utility>

namespace penumbra::editor {
namespace {

const char* kVertex = R"(#version 330 core
out vec2 vUv;
void main() {
  vec2 p = vec2(float((gl_VertexID & 1) << 2) - 1.0, float((gl_VertexID & 2) << 1) - 1.0);
  vUv = 0.5 * p + 0.5;
  gl_Position = vec4(p, 0.0, 1.0);
}
)";

const char* kFragment = R"(#version 330 core
in vec2 vUv;
out vec4 fragColor;
uniform sampler2D uView;
uniform float uExposure;  // 2^EV
uniform int uCurve;       // 0 aces, 1 reinhard, 2 clamp
float curve(float x) {
  if (!(x > 0.0)) return 0.0;  // negatives (ringing) and NaN
  if (uCurve == 0) return clamp(x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
  if (uCurve == 1) return x / (1.0 + x);
  return min(x, 1.0);
}
float srgb(float c) {
  return c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}
void main() {
  vec3 c = texture(uView, vUv).rgb * uExposure;
  fragColor = vec4(srgb(curve(c.r)), srgb(curve(c.g)), srgb(curve(c.b)), 1.0);
}
)";

}  // namespace

core::Expected<ViewDisplay> ViewDisplay::create() {
  auto p = gl::Program::link("editor_view_display",
                             {{gl::ShaderStage::kVertex, "view_display.vert", kVertex},
                              {gl::ShaderStage::kFragment, "view_display.frag", kFragment}});
  if (!p) return core::Status::internal(p.status().message());
  ViewDisplay d(std::move(p.value()));
  d.locExposure_ = d.program_.uniformLocation("uExposure");
  d.locCurve_ = d.program_.uniformLocation("uCurve");
  glGenVertexArrays(1, &d.vao_);
  glGenFramebuffers(1, &d.fbo_);
  glGenTextures(1, &d.texture_);
  return d;
}

ViewDisplay::ViewDisplay(ViewDisplay&& o) noexcept
    : program_(std::move(o.program_)),
      fbo_(std::exchange(o.fbo_, 0)),
      texture_(std::exchange(o.texture_, 0)),
      vao_(std::exchange(o.vao_, 0)),
      width_(o.width_),
      height_(o.height_),
      locExposure_(o.locExposure_),
      locCurve_(o.locCurve_) {}

ViewDisplay::~ViewDisplay() {
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  if (texture_) glDeleteTextures(1, &texture_);
  if (vao_) glDeleteVertexArrays(1, &vao_);
}

void ViewDisplay::draw(const gl::Framebuffer& view, const gl::ToneMapSettings& tone, int x, int y,
                       int w, int h) {
  if (view.width() != width_ || view.height() != height_) {
    width_ = view.width();
    height_ = view.height();
    glBindTexture(GL_TEXTURE_2D, texture_);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, width_, height_, 0, GL_RGBA, GL_FLOAT, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture_, 0);
  }
  view.bind();  // read framebuffer
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo_);
  glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);

  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(x, y, w, h);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  program_.use();
  glUniform1f(locExposure_, float(std::exp2(tone.exposureEv)));
  glUniform1i(locCurve_, tone.curve == gl::ToneCurve::kAces       ? 0
                         : tone.curve == gl::ToneCurve::kReinhard ? 1
                                                                  : 2);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, texture_);
  glBindVertexArray(vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
}

PreviewTexture::~PreviewTexture() {
  if (id_) glDeleteTextures(1, &id_);
}

void PreviewTexture::upload(int width, int height, const unsigned char* rgb) {
  if (!id_) glGenTextures(1, &id_);
  glBindTexture(GL_TEXTURE_2D, id_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, width, height, 0, GL_RGB, GL_UNSIGNED_BYTE, rgb);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  width_ = width;
  height_ = height;
}

}  // namespace penumbra::editor
