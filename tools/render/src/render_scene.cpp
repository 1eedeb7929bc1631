// Scene upload and frame rendering for penumbra-render (OpenGL 3.3 core through penumbra::gl).
#include "render_scene.h"

#include <glm/ext/scalar_constants.hpp>
#include <glm/vec4.hpp>

#include <cmath>

namespace penumbra::render {

core::Expected<RenderScene> RenderScene::upload(const bake::ImportedScene& scene) {
  RenderScene out;
  for (const bake::MeshObject& m : scene.objects) {
    auto buffers = gl::MeshBuffers::create(m.positions, m.normals, m.indices);
    if (!buffers) {
      return core::Status(buffers.status().errorClass(), scene.source + ": object '" + m.name +
                                                             "': " + buffers.status().message());
    }
    for (const glm::vec3& p : m.positions) {
      out.bounds_.add(glm::dvec3(m.worldFromObject * glm::dvec4(glm::dvec3(p), 1.0)));
    }
    out.objects_.push_back(
        {m.name, std::move(buffers.value()), m.worldFromObject, m.albedo, m.triangleCount()});
  }
  if (out.objects_.empty()) return core::Status::invalid(scene.source + ": no mesh to render");
  return out;
}

std::size_t RenderScene::triangles() const {
  std::size_t n = 0;
  for (const SceneObject& o : objects_) n += o.triangles;
  return n;
}

core::Expected<gl::RgbaImage> renderFrame(SceneShader& shader,
                                          const gl::EnvironmentBackground* background,
                                          const FrameSettings& s) {
  auto fb = gl::Framebuffer::create(s.width, s.height);
  if (!fb) return fb.status();
  fb->clear(glm::vec4(s.clearColor, 1.0f));
  const glm::dmat4 view = s.camera.view();
  const glm::dmat4 projection = s.camera.projection(double(s.width) / double(s.height));
  if (background) background->draw(view, projection, s.envRotation);
  shader.setCamera(view, projection);
  shader.drawScene();
  return fb->readColor();
}

bake::ImportedScene builtinSphere(int rings, int segments, const glm::vec3& albedo) {
  bake::ImportedScene scene;
  scene.source = "builtin:sphere";
  bake::MeshObject m;
  m.name = "sphere";
  m.albedo = albedo;
  const double pi = glm::pi<double>();
  for (int r = 0; r <= rings; ++r) {
    const double theta = pi * r / rings;
    for (int s = 0; s <= segments; ++s) {
      const double phi = 2 * pi * s / segments;
      const glm::vec3 n(float(std::sin(theta) * std::cos(phi)), float(std::cos(theta)),
                        float(-std::sin(theta) * std::sin(phi)));
      m.positions.push_back(n);
      m.normals.push_back(n);
    }
  }
  const auto row = std::uint32_t(segments + 1);
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const std::uint32_t a = std::uint32_t(r) * row + std::uint32_t(s), b = a + row;
      m.indices.insert(m.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
    }
  }
  scene.objects.push_back(std::move(m));
  scene.prep.emplace_back();
  return scene;
}

}  // namespace penumbra::render
