// A headless OpenGL context through EGL, for tools (penumbra-render) and GL tests: no window, no
// default framebuffer; render into penumbra::gl::Framebuffer objects.
//
// Display, in order of preference: EGL_MESA_platform_surfaceless (Mesa, e.g. llvmpipe on a machine
// without a GPU), EGL_EXT_platform_device (NVIDIA and other headless drivers, first device), then
// the default display. API: desktop OpenGL, core profile, trying 4.5, 4.3, 4.1 then 3.3; the
// context is made current with no surface (EGL_KHR_surfaceless_context), so libepoxy resolves GL
// entry points in it like in any other context.
#pragma once

#include <penumbra/core/status.h>

#include <string>

namespace penumbra::gl {

struct HeadlessContextOptions {
  int minMajor = 3;  // the oldest core version accepted
  int minMinor = 3;
  bool debug = false;  // request a debug context (EGL_CONTEXT_OPENGL_DEBUG)
};

// Owns an EGL context; move-only. The context is current on the creating thread after create();
// makeCurrent() binds it to another thread. The EGL display is left initialised at destruction
// (other contexts of the process may share it).
class HeadlessContext {
 public:
  // An internal-class Status naming what is missing (no EGL display, no desktop-GL config, no
  // core 3.3 context, no surfaceless support) when a context cannot be made.
  static core::Expected<HeadlessContext> create(const HeadlessContextOptions& options = {});

  HeadlessContext(HeadlessContext&& other) noexcept;
  HeadlessContext& operator=(HeadlessContext&& other) noexcept;
  HeadlessContext(const HeadlessContext&) = delete;
  HeadlessContext& operator=(const HeadlessContext&) = delete;
  ~HeadlessContext();

  core::Status makeCurrent() const;

  int glMajor() const { return glMajor_; }
  int glMinor() const { return glMinor_; }
  // "llvmpipe (LLVM 15.0.6, 256 bits)", GL_VENDOR, and which EGL platform gave the display
  // ("surfaceless", "device", "default").
  const std::string& renderer() const { return renderer_; }
  const std::string& vendor() const { return vendor_; }
  const std::string& platform() const { return platform_; }
  // One line for logs: "OpenGL 4.5 core, llvmpipe (...), Mesa, EGL surfaceless".
  std::string describe() const;

 private:
  HeadlessContext() = default;
  void release();

  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
  int glMajor_ = 0;
  int glMinor_ = 0;
  std::string renderer_;
  std::string vendor_;
  std::string platform_;
};

}  // namespace penumbra::gl
