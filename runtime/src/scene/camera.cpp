// Camera framing and parsing for the scene layer and the tools (look-at + perspective, OpenGL
// clip space).
#include <penumbra/scene/camera.h>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace penumbra::scene {

void Bounds::add(const glm::dvec3& p) {
  lo = glm::min(lo, p);
  hi = glm::max(hi, p);
}

glm::dmat4 Camera::view() const { return glm::lookAt(eye, target, up); }

glm::dmat4 Camera::projection(double aspect) const {
  return glm::perspective(glm::radians(fovYDeg), aspect, zNear, zFar);
}

double Camera::projectedDiameter(const glm::dvec3& centre, double radius,
                                 int viewportHeight) const {
  const double tanHalf = std::tan(glm::radians(fovYDeg) / 2);
  const double dist = std::max(glm::length(eye - centre), 1e-9);
  return 2.0 * radius / (2.0 * dist * tanHalf) * viewportHeight;
}

namespace {

bool parseVec3(const std::string& s, glm::dvec3* out) {
  std::istringstream in(s);
  char c1 = 0, c2 = 0;
  double x, y, z;
  if (!(in >> x >> c1 >> y >> c2 >> z) || c1 != ',' || c2 != ',') return false;
  std::string rest;
  if (in >> rest) return false;
  *out = {x, y, z};
  return std::isfinite(x) && std::isfinite(y) && std::isfinite(z);
}

}  // namespace

void fitClipPlanes(Camera* c, const Bounds& scene) {
  if (scene.empty()) return;
  const glm::dvec3 centre = 0.5 * (scene.lo + scene.hi);
  const double radius = std::max(0.5 * glm::length(scene.hi - scene.lo), 1e-6);
  const double dist = glm::length(c->eye - centre);
  c->zFar = dist + 2 * radius;
  c->zNear = std::max(dist - 2 * radius, c->zFar * 1e-4);
}

core::Expected<Camera> parseCamera(const std::string& spec, const Bounds& scene) {
  Camera c;
  bool haveEye = false, haveTarget = false;
  std::istringstream in(spec);
  for (std::string item; std::getline(in, item, ';');) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    const std::string key = item.substr(0, eq),
                      value = eq == std::string::npos ? "" : item.substr(eq + 1);
    bool ok = eq != std::string::npos;
    if (ok && key == "eye") {
      ok = parseVec3(value, &c.eye);
      haveEye = true;
    } else if (ok && key == "target") {
      ok = parseVec3(value, &c.target);
      haveTarget = true;
    } else if (ok && key == "up") {
      ok = parseVec3(value, &c.up);
    } else if (ok && key == "fov") {
      char* end = nullptr;
      c.fovYDeg = std::strtod(value.c_str(), &end);
      ok = end != value.c_str() && *end == '\0' && c.fovYDeg > 0 && c.fovYDeg < 179;
    } else {
      ok = false;
    }
    if (!ok) {
      return core::Status::invalid("--camera '" + spec + "': cannot use '" + item +
                                   "' (expected eye=x,y,z;target=x,y,z;fov=deg[;up=x,y,z])");
    }
  }
  if (!haveEye || !haveTarget) {
    return core::Status::invalid("--camera '" + spec + "': needs both eye= and target=");
  }
  const glm::dvec3 f = c.target - c.eye;
  if (glm::length(f) < 1e-12 || glm::length(glm::cross(f, c.up)) < 1e-9 * glm::length(f)) {
    return core::Status::invalid("--camera '" + spec + "': eye equals target or looks along up");
  }
  if (!scene.empty()) {
    fitClipPlanes(&c, scene);
  }
  return c;
}

Camera autoCamera(const Bounds& scene, double aspect, double fovYDeg) {
  Camera c;
  c.fovYDeg = fovYDeg;
  if (scene.empty()) return c;
  const glm::dvec3 centre = 0.5 * (scene.lo + scene.hi);
  const double radius = std::max(0.5 * glm::length(scene.hi - scene.lo), 1e-6);
  const double halfY = glm::radians(fovYDeg) / 2;
  const double halfX = std::atan(std::tan(halfY) * aspect);
  const double dist = 1.1 * radius / std::sin(std::min(halfX, halfY));
  c.target = centre;
  c.eye = centre + dist * glm::normalize(glm::dvec3(0.45, 0.35, 1.0));
  fitClipPlanes(&c, scene);
  return c;
}

}  // namespace penumbra::scene
