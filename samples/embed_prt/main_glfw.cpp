// embed_prt_glfw: the sample in a GLFW window (OpenGL 3.3 core through GLX/EGL, libepoxy).
//   embed_prt_glfw PACK.pnb LIGHTING.json [--frames N]   (N = 0: until the window closes)
#include "embed_prt.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <epoxy/gl.h>

#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
  using namespace penumbra;
  if (argc != 3 && !(argc == 5 && std::string(argv[3]) == "--frames")) {
    std::fprintf(stderr, "usage: %s PACK.pnb LIGHTING.json [--frames N]\n", argv[0]);
    return 1;
  }
  const long frames = argc == 5 ? std::atol(argv[4]) : 0;
  if (!glfwInit()) {
    std::fprintf(stderr, "embed_prt_glfw: glfwInit failed (no display?)\n");
    return 4;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_SRGB_CAPABLE, GLFW_TRUE);
  GLFWwindow* window = glfwCreateWindow(640, 480, "Penumbra PRT", nullptr, nullptr);
  if (!window) {
    std::fprintf(stderr, "embed_prt_glfw: no OpenGL 3.3 core window\n");
    glfwTerminate();
    return 4;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(1);
  int rc = 0;
  {  // GL objects die before the context
    auto prt = sample::EmbedPrt::create(argv[1], argv[2]);
    if (!prt) {
      std::fprintf(stderr, "embed_prt_glfw: %s\n", prt.status().message().c_str());
      rc = prt.status().exitCode();
    }
    glEnable(GL_FRAMEBUFFER_SRGB);  // linear radiance out, sRGB-encoded by the window
    for (long f = 0; prt && !glfwWindowShouldClose(window) && (frames == 0 || f < frames); ++f) {
      int w = 0, h = 0;
      glfwGetFramebufferSize(window, &w, &h);
      glViewport(0, 0, w, h);
      glClearColor(0.02f, 0.02f, 0.02f, 1.0f);
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
      if (auto s = prt->drawFrame(glfwGetTime(), double(w) / std::max(h, 1)); !s) {
        std::fprintf(stderr, "embed_prt_glfw: %s\n", s.message().c_str());
        rc = s.exitCode();
        break;
      }
      glfwSwapBuffers(window);
      glfwPollEvents();
    }
    if (prt && glGetError() != GL_NO_ERROR) rc = 4;
  }
  glfwDestroyWindow(window);
  glfwTerminate();
  return rc;
}
