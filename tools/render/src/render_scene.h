// What penumbra-render draws: the scene's objects on the GPU, how they are shaded (a
// SceneShader: SH irradiance now, PRT transfer later), and what lies behind them.
#pragma once

#include "camera.h"

#include <penumbra/bake/scene_mesh.h>
#include <penumbra/core/status.h>
#include <penumbra/gl/environment_background.h>
#include <penumbra/gl/framebuffer.h>
#include <penumbra/gl/irradiance_shading.h>
#include <penumbra/gl/mesh_buffers.h>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace penumbra::render {

struct SceneObject {
  std::string name;
  gl::MeshBuffers mesh;
  glm::dmat4 worldFromObject{1.0};
  glm::vec3 albedo{0.8f};
  std::size_t triangles = 0;
};

class RenderScene {
 public:
  // Uploads every object (a GL context must be current). Invalid input names the object.
  static core::Expected<RenderScene> upload(const bake::ImportedScene& scene);

  const std::vector<SceneObject>& objects() const { return objects_; }
  const Bounds& worldBounds() const { return bounds_; }
  std::size_t triangles() const;

 private:
  std::vector<SceneObject> objects_;
  Bounds bounds_;
};

// What a frame draws after the background: a set of GPU objects and the technique shading them
// (SH irradiance for imported meshes here, SH PRT for packs in prt_render_scene.h).
class SceneShader {
 public:
  virtual ~SceneShader() = default;
  virtual void setCamera(const glm::dmat4& view, const glm::dmat4& projection) = 0;
  virtual void drawScene() = 0;
};

class IrradianceSceneShader : public SceneShader {
 public:
  // `scene` must outlive the shader.
  IrradianceSceneShader(gl::IrradianceShading shading, const RenderScene& scene)
      : shading_(std::move(shading)), scene_(scene) {}
  void setCamera(const glm::dmat4& view, const glm::dmat4& projection) override {
    shading_.setCamera(view, projection);
  }
  void drawScene() override {
    for (const SceneObject& o : scene_.objects())
      shading_.draw(o.mesh, o.worldFromObject, o.albedo);
  }

 private:
  gl::IrradianceShading shading_;
  const RenderScene& scene_;
};

struct FrameSettings {
  int width = 1024, height = 768;
  Camera camera;
  glm::dmat3 envRotation{1.0};  // environment rotated by R (irradiance_shading.h)
  glm::vec3 clearColor{0.18f};  // used when there is no background
};

// Background (optional, else the clear colour), then the shader's scene; returns the linear image.
core::Expected<gl::RgbaImage> renderFrame(SceneShader& shader,
                                          const gl::EnvironmentBackground* background,
                                          const FrameSettings& settings);

// A UV sphere of radius 1 at the origin (exact unit normals): --mesh builtin:sphere.
bake::ImportedScene builtinSphere(int rings, int segments, const glm::vec3& albedo);

}  // namespace penumbra::render
