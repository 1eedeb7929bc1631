// Headless desktop-OpenGL context through EGL (EGL 1.5, EGL_KHR_create_context,
// EGL_KHR_surfaceless_context, EGL_MESA_platform_surfaceless / EGL_EXT_platform_device).
#include <penumbra/gl_headless/headless_context.h>

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <cstring>
#include <string>
#include <utility>
#include <vector>

namespace penumbra::gl {
namespace {

bool hasExtension(const char* list, const char* name) {
  if (!list) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n) {
    const bool startOk = p == list || p[-1] == ' ';
    const bool endOk = p[n] == ' ' || p[n] == '\0';
    if (startOk && endOk) return true;
  }
  return false;
}

std::string eglErrorName(EGLint e) {
  switch (e) {
    case EGL_SUCCESS:
      return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    default:
      return "EGL error " + std::to_string(e);
  }
}

struct DisplayChoice {
  EGLDisplay display = EGL_NO_DISPLAY;
  std::string platform;
};

// Initialises the display and returns it, or EGL_NO_DISPLAY (with `why` filled) on failure.
EGLDisplay initialise(EGLDisplay d, std::string* why) {
  if (d == EGL_NO_DISPLAY) return EGL_NO_DISPLAY;
  EGLint major = 0, minor = 0;
  if (!eglInitialize(d, &major, &minor)) {
    *why += " eglInitialize failed (" + eglErrorName(eglGetError()) + ");";
    return EGL_NO_DISPLAY;
  }
  return d;
}

DisplayChoice chooseDisplay(std::string* why) {
  // Client extensions (EGL_EXT_client_extensions); null on EGL 1.4 implementations without them.
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!client) eglGetError();  // clear EGL_BAD_DISPLAY
  const bool platformBase = hasExtension(client, "EGL_EXT_platform_base");

  if (platformBase && hasExtension(client, "EGL_MESA_platform_surfaceless")) {
    EGLDisplay d = initialise(
        eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr), why);
    if (d != EGL_NO_DISPLAY) return {d, "surfaceless"};
    *why += " surfaceless platform display unusable;";
  }
  if (platformBase && hasExtension(client, "EGL_EXT_platform_device") &&
      hasExtension(client, "EGL_EXT_device_enumeration")) {
    EGLDeviceEXT devices[16];
    EGLint count = 0;
    if (eglQueryDevicesEXT(16, devices, &count) && count > 0) {
      for (EGLint i = 0; i < count; ++i) {
        EGLDisplay d =
            initialise(eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr), why);
        if (d != EGL_NO_DISPLAY) return {d, "device"};
      }
    }
    *why += " no usable EGL device;";
  }
  EGLDisplay d = initialise(eglGetDisplay(EGL_DEFAULT_DISPLAY), why);
  if (d != EGL_NO_DISPLAY) return {d, "default"};
  *why += " no default EGL display;";
  return {};
}

}  // namespace

core::Expected<HeadlessContext> HeadlessContext::create(const HeadlessContextOptions& options) {
  std::string why;
  const DisplayChoice choice = chooseDisplay(&why);
  if (choice.display == EGL_NO_DISPLAY) {
    while (!why.empty() && (why.front() == ' ')) why.erase(why.begin());
    while (!why.empty() && (why.back() == ';' || why.back() == ' ')) why.pop_back();
    return core::Status::internal("no OpenGL context: cannot open an EGL display (" + why +
                                  "); is libegl-mesa0 or a GPU driver installed?");
  }
  EGLDisplay dpy = choice.display;
  const char* ext = eglQueryString(dpy, EGL_EXTENSIONS);
  if (!hasExtension(ext, "EGL_KHR_surfaceless_context")) {
    return core::Status::internal("no OpenGL context: the EGL display (" + choice.platform +
                                  ") lacks EGL_KHR_surfaceless_context");
  }
  if (!eglBindAPI(EGL_OPENGL_API)) {
    return core::Status::internal("no OpenGL context: EGL cannot bind desktop OpenGL (" +
                                  eglErrorName(eglGetError()) + ")");
  }

  EGLConfig config = EGL_NO_CONFIG_KHR;
  if (!hasExtension(ext, "EGL_KHR_no_config_context") &&
      !hasExtension(ext, "EGL_MESA_configless_context")) {
    const EGLint attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, EGL_DONT_CARE,
                              EGL_NONE};
    EGLint n = 0;
    if (!eglChooseConfig(dpy, attribs, &config, 1, &n) || n < 1) {
      return core::Status::internal(
          "no OpenGL context: no EGL config supports desktop OpenGL on "
          "the " +
          choice.platform + " display");
    }
  }

  static const int kVersions[][2] = {{4, 5}, {4, 3}, {4, 1}, {3, 3}};
  EGLContext ctx = EGL_NO_CONTEXT;
  std::string tried;
  for (const auto& v : kVersions) {
    if (v[0] * 10 + v[1] < options.minMajor * 10 + options.minMinor) continue;
    const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                              v[0],
                              EGL_CONTEXT_MINOR_VERSION,
                              v[1],
                              EGL_CONTEXT_OPENGL_PROFILE_MASK,
                              EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                              EGL_CONTEXT_OPENGL_DEBUG,
                              options.debug ? EGL_TRUE : EGL_FALSE,
                              EGL_NONE};
    ctx = eglCreateContext(dpy, config, EGL_NO_CONTEXT, attribs);
    if (ctx != EGL_NO_CONTEXT) break;
    tried += " " + std::to_string(v[0]) + "." + std::to_string(v[1]) + ": " +
             eglErrorName(eglGetError()) + ";";
  }
  if (ctx == EGL_NO_CONTEXT) {
    return core::Status::internal(
        "no OpenGL context: cannot create a core-profile context of "
        "version >= " +
        std::to_string(options.minMajor) + "." + std::to_string(options.minMinor) + " (" + tried +
        ")");
  }
  if (!eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
    const std::string err = eglErrorName(eglGetError());
    eglDestroyContext(dpy, ctx);
    return core::Status::internal("no OpenGL context: eglMakeCurrent without a surface failed (" +
                                  err + ")");
  }

  HeadlessContext out;
  out.display_ = dpy;
  out.context_ = ctx;
  out.platform_ = choice.platform;
  // epoxy_gl_version() parses GL_VERSION through the current context: a check that epoxy can
  // resolve entry points in an EGL context at all.
  const int version = epoxy_gl_version();
  out.glMajor_ = version / 10;
  out.glMinor_ = version % 10;
  const GLubyte* renderer = glGetString(GL_RENDERER);
  const GLubyte* vendor = glGetString(GL_VENDOR);
  out.renderer_ = renderer ? reinterpret_cast<const char*>(renderer) : "";
  out.vendor_ = vendor ? reinterpret_cast<const char*>(vendor) : "";
  if (version < options.minMajor * 10 + options.minMinor) {
    return core::Status::internal("no OpenGL context: got OpenGL " + std::to_string(out.glMajor_) +
                                  "." + std::to_string(out.glMinor_) + " (" + out.renderer_ +
                                  "), need " + std::to_string(options.minMajor) + "." +
                                  std::to_string(options.minMinor) + " core");
  }
  return out;
}

HeadlessContext::HeadlessContext(HeadlessContext&& other) noexcept { *this = std::move(other); }

HeadlessContext& HeadlessContext::operator=(HeadlessContext&& other) noexcept {
  if (this != &other) {
    release();
    display_ = std::exchange(other.display_, nullptr);
    context_ = std::exchange(other.context_, nullptr);
    glMajor_ = other.glMajor_;
    glMinor_ = other.glMinor_;
    renderer_ = std::move(other.renderer_);
    vendor_ = std::move(other.vendor_);
    platform_ = std::move(other.platform_);
  }
  return *this;
}

HeadlessContext::~HeadlessContext() { release(); }

void HeadlessContext::release() {
  if (!context_) return;
  // No eglTerminate: the display is a per-process singleton another context may still use.
  if (eglGetCurrentContext() == static_cast<EGLContext>(context_)) {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
  eglDestroyContext(display_, static_cast<EGLContext>(context_));
  context_ = nullptr;
  display_ = nullptr;
}

core::Status HeadlessContext::makeCurrent() const {
  if (!context_) return core::Status::internal("HeadlessContext::makeCurrent(): no context");
  if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE,
                      static_cast<EGLContext>(context_))) {
    return core::Status::internal("eglMakeCurrent failed (" + eglErrorName(eglGetError()) + ")");
  }
  return core::Status::ok();
}

std::string HeadlessContext::describe() const {
  return "OpenGL " + std::to_string(glMajor_) + "." + std::to_string(glMinor_) + " core, " +
         renderer_ + ", " + vendor_ + ", EGL " + platform_;
}

}  // namespace penumbra::gl
