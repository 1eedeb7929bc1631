// penumbra-editor: preview and tweak the lighting of a baked pack or a mesh in a GLFW window with
// Dear ImGui panels; --script runs commands (docs/EDITOR.md) and exits, for tests and batch shots.
#include "editor_app.h"
#include "script.h"

#include <penumbra/bake/image_writer.h>

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <new>
#include <string>
#include <vector>

namespace {

using penumbra::core::Status;

struct Args {
  std::string scene, env, script, accuracy, sceneFile;
  int width = 1280, height = 720;
};

std::vector<std::string> gDropped;  // filled by the GLFW drop callback, drained once a frame

void onDrop(GLFWwindow*, int count, const char** paths) {
  for (int i = 0; i < count; ++i) gDropped.emplace_back(paths[i]);
}

int fail(const Status& s) {
  std::fprintf(stderr, "penumbra-editor: %s\n", s.message().c_str());
  return s.exitCode() == 0 ? 4 : s.exitCode();
}

int runWindow(const Args& a, const std::vector<penumbra::editor::ScriptCommand>* script) {
  using namespace penumbra::editor;
  if (!glfwInit()) return fail(Status::internal("glfwInit failed (no display? try xvfb-run)"));
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  GLFWwindow* window = glfwCreateWindow(a.width, a.height, "Penumbra editor", nullptr, nullptr);
  if (!window) {
    glfwTerminate();
    return fail(Status::internal("no OpenGL 3.3 core window"));
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(script ? 0 : 1);  // scripts measure frame time, not the display's rate
  glfwSetDropCallback(window, onDrop);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini beside the user's files
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");

  int rc = 0;
  {  // GL objects die before the context
    auto created = EditorApp::create();
    if (!created) {
      rc = fail(created.status());
    }
    std::unique_ptr<EditorApp> app = created ? std::move(created.value()) : nullptr;
    int fbW = 0, fbH = 0;
    glfwGetFramebufferSize(window, &fbW, &fbH);
    if (app) app->setWindowSize(fbW, fbH);
    if (app && !a.scene.empty()) {
      if (auto s = app->openScene(a.scene); !s) rc = fail(s);
    }
    if (app && rc == 0 && !a.accuracy.empty()) {
      if (auto s = app->openAccuracy(a.accuracy); !s) rc = fail(s);
    }
    if (app && rc == 0 && !a.env.empty()) {
      if (auto s = app->openEnvironment(a.env); !s) rc = fail(s);
    }
    if (app && rc == 0 && !a.sceneFile.empty()) {
      app->setSceneFile(a.sceneFile);
      // A scene file without a "lighting" yet is where the first save goes.
      if (auto s = app->loadLighting(a.sceneFile, false); !s) rc = fail(s);
    }
    std::size_t next = 0;
    int wait = 0;
    bool quit = rc != 0 || !app;
    double lastX = 0, lastY = 0;
    glfwGetCursorPos(window, &lastX, &lastY);
    while (!quit && !glfwWindowShouldClose(window)) {
      const auto start = std::chrono::steady_clock::now();
      glfwPollEvents();
      for (const std::string& p : gDropped) {
        if (auto s = app->openDropped(p); !s)
          std::fprintf(stderr, "penumbra-editor: %s\n", s.message().c_str());
      }
      gDropped.clear();
      // Script commands run between frames until one asks for frames or the script ends.
      while (script && wait == 0 && !quit) {
        if (next == script->size()) {
          quit = true;
          break;
        }
        int w = 0, h = 0;
        if (auto s = app->execute((*script)[next++], &wait, &quit); !s) {
          rc = fail(s);
          quit = true;
        }
        if (app->fixedSize(&w, &h)) {
          int ww = 0, wh = 0;
          glfwGetWindowSize(window, &ww, &wh);
          if (ww != w || wh != h) glfwSetWindowSize(window, w, h);
        }
      }
      if (quit) break;
      if (wait > 0) --wait;

      glfwGetFramebufferSize(window, &fbW, &fbH);
      app->setWindowSize(fbW, fbH);
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      const ImGuiIO& io = ImGui::GetIO();
      double x = 0, y = 0;
      glfwGetCursorPos(window, &x, &y);
      if (!io.WantCaptureMouse && app->overView(x, y)) {
        const double dx = x - lastX, dy = y - lastY;
        const bool left = glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
        const bool right = glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS ||
                           glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS;
        if (left && io.KeyAlt) {
          app->rotateEnvironmentBy(dx * 0.5);
        } else if (right || (left && io.KeyShift)) {
          app->pan(dx, dy);
        } else if (left) {
          app->orbit(dx, dy);
        }
        if (io.MouseWheel != 0) app->zoom(std::pow(0.9, double(io.MouseWheel)));
      }
      lastX = x;
      lastY = y;
      app->drawUi();
      ImGui::Render();

      if (auto s = app->renderView(); !s) {
        rc = fail(s);
        break;
      }
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      glViewport(0, 0, fbW, fbH);
      glClearColor(0.05f, 0.05f, 0.05f, 1);
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
      app->presentView(fbW, fbH);
      glViewport(0, 0, fbW, fbH);
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      if (std::string shot; app->windowScreenshotDue(&shot)) {
        // The whole window as shown, UI included (row 0 of GL is the bottom).
        std::vector<unsigned char> rgb(std::size_t(fbW) * std::size_t(fbH) * 3),
            flipped(rgb.size());
        glPixelStorei(GL_PACK_ALIGNMENT, 1);
        glReadBuffer(GL_BACK);
        glReadPixels(0, 0, fbW, fbH, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
        const std::size_t row = std::size_t(fbW) * 3;
        for (int y = 0; y < fbH; ++y)
          std::copy_n(&rgb[std::size_t(fbH - 1 - y) * row], row, &flipped[std::size_t(y) * row]);
        if (auto s = penumbra::bake::writePngRgb8(shot, fbW, fbH, flipped); !s) {
          rc = fail(s);
          break;
        }
      }
      glfwSwapBuffers(window);
      app->recordFrameTime(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count());
    }
    if (app && script && rc == 0) {
      std::printf(
          "penumbra-editor: script done; %zu frames, mean frame time %.2f ms (view %dx%d)\n",
          app->framesRecorded(), app->meanFrameMs(), app->viewWidth(), app->viewHeight());
    }
    if (rc == 0 && glGetError() != GL_NO_ERROR) rc = fail(Status::internal("OpenGL error"));
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  }
  glfwDestroyWindow(window);
  glfwTerminate();
  return rc;
}

}  // namespace

#ifndef PENUMBRA_REVISION
#define PENUMBRA_REVISION "unknown"
#endif

int main(int argc, char** argv) {
  // One line and exit class 4 for an exception escaping a worker thread or a noexcept frame.
  std::set_terminate([] {
    std::fprintf(stderr, "penumbra-editor: internal error: uncaught exception\n");
    std::_Exit(4);
  });
  Args a;
  CLI::App cli{"penumbra-editor: preview and tweak the lighting of a baked pack or a mesh"};
  cli.add_option(
      "SCENE_OR_PACK", a.scene,
      "a .pnb pack (penumbra-bake prt / wavelet), a penumbra-bake scene OUT_DIR or a mesh");
  cli.add_option("--env", a.env, "environment map (EXR or Radiance .hdr)");
  cli.add_option("--accuracy", a.accuracy,
                 "a penumbra-bench accuracy --out DIR: error vs frame time of the selected object");
  cli.add_option("--script", a.script,
                 "run the commands of FILE (docs/EDITOR.md), then exit (0, or non-zero with a "
                 "message on a bad command)");
  cli.add_option("--scene-file", a.sceneFile,
                 "the scene JSON the bake read: its \"lighting\" is loaded, and saved there");
  cli.add_option("--width", a.width, "window width")->check(CLI::Range(64, 8192));
  cli.add_option("--height", a.height, "window height")->check(CLI::Range(64, 8192));
  cli.set_version_flag("--version", "penumbra-editor " PENUMBRA_VERSION " (" PENUMBRA_REVISION ")");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << cli.help();
    return 0;
  } catch (const CLI::CallForVersion& e) {
    return cli.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "penumbra-editor: %s (see --help)\n", e.what());
    return 1;
  }
  try {
    std::vector<penumbra::editor::ScriptCommand> commands;
    if (!a.script.empty()) {
      auto loaded = penumbra::editor::loadScript(a.script);
      if (!loaded) return fail(loaded.status());  // checked before any window opens
      commands = std::move(loaded.value());
    }
    return runWindow(a, a.script.empty() ? nullptr : &commands);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "penumbra-editor: out of memory\n");
    return 4;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "penumbra-editor: internal error: %s\n", e.what());
    return 4;
  } catch (...) {
    std::fprintf(stderr, "penumbra-editor: internal error: unknown exception\n");
    return 4;
  }
}
