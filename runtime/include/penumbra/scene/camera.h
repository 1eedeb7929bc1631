// Pinhole cameras of the scene layer (and of penumbra-render's --camera): explicit
// ("eye=x,y,z;target=x,y,z;fov=deg[;up=x,y,z]") or framed automatically around a world-space
// bounding box. World frame glTF's (+Y up).
#pragma once

#include <penumbra/core/status.h>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <string>

namespace penumbra::scene {

struct Bounds {
  glm::dvec3 lo{1e300}, hi{-1e300};
  bool empty() const { return lo.x > hi.x; }
  void add(const glm::dvec3& p);
};

struct Camera {
  glm::dvec3 eye{0, 0, 3}, target{0, 0, 0}, up{0, 1, 0};
  double fovYDeg = 40;  // vertical field of view
  double zNear = 0.01, zFar = 100;

  glm::dmat4 view() const;
  glm::dmat4 projection(double aspect) const;
  // Diameter in pixels of a sphere of `radius` at `centre` seen in a view `viewportHeight` pixels
  // high (what the path chooser's screen-size rules take).
  double projectedDiameter(const glm::dvec3& centre, double radius, int viewportHeight) const;
};

// Invalid input (naming the spec) for unknown keys, malformed numbers, eye == target or a field
// of view outside (0, 179). Near/far are set from `scene` when not empty.
core::Expected<Camera> parseCamera(const std::string& spec, const Bounds& scene);
// Near/far planes enclosing `scene` from c's eye (no change for an empty box).
void fitClipPlanes(Camera* c, const Bounds& scene);
// Looks at the bounding sphere's centre from the front-right-above (+Z front, glTF's
// convention), far enough that the sphere fits both fields of view with a 10% margin.
Camera autoCamera(const Bounds& scene, double aspect, double fovYDeg = 40);

}  // namespace penumbra::scene
