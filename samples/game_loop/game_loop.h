// samples/game_loop: what a game writes to draw a baked scene (penumbra-bake scene's OUT_DIR, or
// one .pnb pack) with Penumbra. Load once; each frame turn the sky, place the camera, update and
// draw. Shared by the GLFW window (main_glfw.cpp) and its headless twin (main_headless.cpp).
#pragma once

#include <penumbra/core/rotation.h>
#include <penumbra/scene/scene.h>

#include <memory>
#include <string>

namespace sample {

class GameLoop {
 public:
  // Needs a current OpenGL 3.3 core context. `environment`: a baked environment's name, or ""
  // for the scene's first one. `environmentPack`: an env.<name>.pnb to light a lone pack with.
  static penumbra::core::Expected<GameLoop> create(const std::string& scene,
                                                   const std::string& environment,
                                                   const std::string& environmentPack) {
    penumbra::scene::SceneOptions options;
    options.chooser.errorBudget = 0.05;  // 5% relative error of exit radiance per object
    auto opened = penumbra::scene::Scene::open(scene, options);
    if (!opened) return opened.status();
    GameLoop game;
    game.scene_ = std::move(*opened);
    if (!environmentPack.empty()) {
      auto env = penumbra::runtime::BakedScene::loadEnvironment(environmentPack);
      if (!env) return env.status();
      penumbra::core::Status added = game.scene_->addEnvironment(env->lighting);
      if (!added) return added;
      added = game.scene_->setEnvironment(env->name);
      if (!added) return added;
    }
    if (!environment.empty()) {
      penumbra::core::Status chosen = game.scene_->setEnvironment(environment);
      if (!chosen) return chosen;
    }
    return game;
  }

  // One frame with the sky turned by `skyDegrees` about +Y, into the bound framebuffer.
  penumbra::core::Status frame(double skyDegrees, int width, int height) {
    const penumbra::scene::Bounds bounds = scene_->worldBounds();
    const penumbra::scene::Camera camera =
        penumbra::scene::autoCamera(bounds, double(width) / double(height));
    penumbra::core::Status status =
        scene_->setEnvironmentRotation(penumbra::core::rotationAboutY(skyDegrees));
    if (!status) return status;
    scene_->setCamera(camera, width, height);
    status = scene_->update();
    if (!status) return status;
    scene_->draw();
    return penumbra::core::Status::ok();
  }

  const penumbra::scene::Scene& scene() const { return *scene_; }

 private:
  std::unique_ptr<penumbra::scene::Scene> scene_;
};

}  // namespace sample
