// The UV sphere of penumbra-render --mesh builtin:sphere.
#include "builtin_sphere.h"

#include <glm/ext/scalar_constants.hpp>

#include <cmath>

namespace penumbra::render {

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
