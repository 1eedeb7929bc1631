// game_loop_glfw SCENE [--environment NAME] [--environment-pack ENV.pnb] [--frames N]: the game
// loop in a GLFW window, the sky turning 15° a second (N = 0: until the window is closed).
#include "game_loop.h"

#define GLFW_INCLUDE_NONE  // GL comes from libepoxy
#include <GLFW/glfw3.h>
#include <epoxy/gl.h>

#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
  std::string environment, environmentPack;
  long frames = 0;
  bool ok = argc >= 2 && argc % 2 == 0;
  for (int i = 2; ok && i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--environment") {
      environment = argv[i + 1];
    } else if (flag == "--environment-pack") {
      environmentPack = argv[i + 1];
    } else if (flag == "--frames") {
      frames = std::atol(argv[i + 1]);
    } else {
      ok = false;
    }
  }
  if (!ok || frames < 0) {
    std::fprintf(stderr,
                 "usage: game_loop_glfw SCENE [--environment NAME] [--environment-pack ENV.pnb] "
                 "[--frames N]\n");
    return 1;
  }
  if (!glfwInit()) {
    std::fprintf(stderr, "game_loop_glfw: no display\n");
    return 4;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_SRGB_CAPABLE, GLFW_TRUE);
  GLFWwindow* window = glfwCreateWindow(640, 480, "Penumbra game loop", nullptr, nullptr);
  if (!window) {
    std::fprintf(stderr, "game_loop_glfw: no OpenGL 3.3 core window\n");
    glfwTerminate();
    return 4;
  }
  glfwMakeContextCurrent(window);
  penumbra::core::Status status;
  {
    auto game = sample::GameLoop::create(argv[1], environment, environmentPack);
    status = game.status();
    for (long f = 0; status && !glfwWindowShouldClose(window) && (frames == 0 || f < frames); ++f) {
      int width = 0, height = 0;
      glfwGetFramebufferSize(window, &width, &height);
      glViewport(0, 0, width, height);
      glEnable(GL_FRAMEBUFFER_SRGB);  // linear radiance out, sRGB-encoded by the window
      glClearColor(0.18f, 0.18f, 0.18f, 1.0f);
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
      status = game->frame(15.0 * glfwGetTime(), width, height > 0 ? height : 1);
      glfwSwapBuffers(window);
      glfwPollEvents();
    }
  }  // the scene's GL objects go before the context
  if (!status) std::fprintf(stderr, "game_loop_glfw: %s\n", status.message().c_str());
  glfwDestroyWindow(window);
  glfwTerminate();
  return status.exitCode();
}
