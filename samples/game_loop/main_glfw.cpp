// game_loop_glfw OUT_DIR [ENV] [--frames N]: the game loop in a GLFW window (N = 0: until closed).
#include "game_loop.h"

#define GLFW_INCLUDE_NONE  // GL comes from libepoxy
#include <GLFW/glfw3.h>
#include <epoxy/gl.h>
int main(int argc, char** argv) {
  const long frames = argc > 3 ? std::atol(argv[argc - 1]) : 0;
  if (argc < 2 || argc > 5 || !glfwInit())
    return std::puts("usage: game_loop_glfw OUT_DIR [ENV] [--frames N] (needs a display)"), 1;
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_SRGB_CAPABLE, GLFW_TRUE);
  GLFWwindow* window = glfwCreateWindow(640, 480, "Penumbra game loop", nullptr, nullptr);
  if (!window) return std::puts("game_loop_glfw: no OpenGL 3.3 core window"), 4;
  glfwMakeContextCurrent(window);
  auto game = penumbra::sample::GameLoop::create(argv[1], argc % 2 ? "" : argv[2]);
  penumbra::core::Status st = game.status();
  for (long f = 0; st && !glfwWindowShouldClose(window) && (frames == 0 || f < frames); ++f) {
    int w = 0, h = 0;
    glfwGetFramebufferSize(window, &w, &h), glViewport(0, 0, w, h);
    glEnable(GL_FRAMEBUFFER_SRGB);  // linear radiance out, sRGB-encoded by the window
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    st = (*game)->frame(glfwGetTime(), double(w) / std::max(h, 1), h);
    glfwSwapBuffers(window), glfwPollEvents();
  }
  if (!st) std::fprintf(stderr, "game_loop_glfw: %s\n", st.message().c_str());
  if (game) game->reset();  // GL objects go before the context
  glfwTerminate();
  return st.exitCode();
}
