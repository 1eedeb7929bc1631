// Offscreen RGBA32F + depth framebuffer object with readback (OpenGL 3.3 core).
#include <penumbra/gl/framebuffer.h>

#include <epoxy/gl.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>
#include <utility>

namespace penumbra::gl {

core::Expected<Framebuffer> Framebuffer::create(int width, int height) {
  GLint maxSize = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &maxSize);
  if (width <= 0 || height <= 0 || width > maxSize || height > maxSize) {
    return core::Status::invalid("framebuffer size " + std::to_string(width) + "x" +
                                 std::to_string(height) + " is outside 1.." +
                                 std::to_string(maxSize));
  }
  Framebuffer f;
  f.width_ = width;
  f.height_ = height;
  glGenTextures(1, &f.color_);
  glBindTexture(GL_TEXTURE_2D, f.color_);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, width, height, 0, GL_RGBA, GL_FLOAT, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glBindTexture(GL_TEXTURE_2D, 0);
  glGenRenderbuffers(1, &f.depth_);
  glBindRenderbuffer(GL_RENDERBUFFER, f.depth_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
  glBindRenderbuffer(GL_RENDERBUFFER, 0);
  glGenFramebuffers(1, &f.fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, f.fbo_);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, f.color_, 0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, f.depth_);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    return core::Status::internal("RGBA32F framebuffer " + std::to_string(width) + "x" +
                                  std::to_string(height) + " is incomplete (status 0x" +
                                  [&] {
                                    char b[16];
                                    std::snprintf(b, sizeof b, "%04x", unsigned(status));
                                    return std::string(b);
                                  }() +
                                  ")");
  }
  return f;
}

Framebuffer::Framebuffer(Framebuffer&& other) noexcept { *this = std::move(other); }

Framebuffer& Framebuffer::operator=(Framebuffer&& other) noexcept {
  if (this != &other) {
    release();
    fbo_ = std::exchange(other.fbo_, 0u);
    color_ = std::exchange(other.color_, 0u);
    depth_ = std::exchange(other.depth_, 0u);
    width_ = other.width_;
    height_ = other.height_;
  }
  return *this;
}

Framebuffer::~Framebuffer() { release(); }

void Framebuffer::release() {
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  if (color_) glDeleteTextures(1, &color_);
  if (depth_) glDeleteRenderbuffers(1, &depth_);
  fbo_ = color_ = depth_ = 0;
}

void Framebuffer::bind() const {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glViewport(0, 0, width_, height_);
}

void Framebuffer::clear(const glm::vec4& color) const {
  bind();
  glClearColor(color.r, color.g, color.b, color.a);
  glClearDepth(1.0);
  glDepthMask(GL_TRUE);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

RgbaImage Framebuffer::readColor() const {
  bind();
  RgbaImage img;
  img.width = width_;
  img.height = height_;
  img.rgba.resize(std::size_t(width_) * std::size_t(height_) * 4);
  std::vector<float> bottomUp(img.rgba.size());
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_FLOAT, bottomUp.data());
  const std::size_t row = std::size_t(width_) * 4;
  for (int y = 0; y < height_; ++y) {
    std::memcpy(&img.rgba[std::size_t(y) * row], &bottomUp[std::size_t(height_ - 1 - y) * row],
                row * sizeof(float));
  }
  return img;
}

}  // namespace penumbra::gl
