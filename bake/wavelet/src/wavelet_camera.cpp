// The fixed pinhole camera of image relighting (Ng, Ramamoorthi & Hanrahan 2003, section 4: rows
// are pixels of a fixed view): parsing "eye=x,y,z;target=x,y,z;fov=deg;size=WxH" and pixel rays.
#include <penumbra/bake/wavelet_bake.h>

#include <glm/geometric.hpp>

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace penumbra::bake {
namespace {

bool parseDouble(const std::string& s, double* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  *out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(*out);
}

// Eye and target become float ray origins: Embree asserts (no error) on origins beyond FLT_LARGE
// (1.8e18), and 1e39 is finite as a double but infinite as a float.
constexpr double kMaxCoordinate = 1e18;

bool parseVec3(const std::string& s, glm::dvec3* out) {
  std::stringstream in(s);
  std::string part;
  int k = 0;
  while (std::getline(in, part, ',')) {
    if (k >= 3 || !parseDouble(part, &(*out)[k]) || !(std::abs((*out)[k]) <= kMaxCoordinate))
      return false;
    ++k;
  }
  return k == 3;
}

}  // namespace

core::Expected<WaveletCamera> parseWaveletCamera(const std::string& text) {
  const auto bad = [&](const std::string& why) {
    return core::Status::usage("--view '" + text + "': " + why +
                               " (expected \"eye=x,y,z;target=x,y,z;fov=deg;size=WxH\")");
  };
  WaveletCamera cam;
  cam.text = text;
  bool haveEye = false, haveTarget = false, haveFov = false, haveSize = false;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ';')) {
    if (item.empty()) continue;
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos) return bad("'" + item + "' is not key=value");
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    if (key == "eye") {
      if (!parseVec3(value, &cam.eye))
        return bad("eye needs three numbers of magnitude at most 1e18");
      haveEye = true;
    } else if (key == "target") {
      if (!parseVec3(value, &cam.target))
        return bad("target needs three numbers of magnitude at most 1e18");
      haveTarget = true;
    } else if (key == "fov") {
      if (!parseDouble(value, &cam.fovDeg) || !(cam.fovDeg > 0 && cam.fovDeg < 180))
        return bad("fov must be a number of degrees in (0, 180)");
      haveFov = true;
    } else if (key == "size") {
      const std::size_t x = value.find('x');
      double w = 0, h = 0;
      if (x == std::string::npos || !parseDouble(value.substr(0, x), &w) ||
          !parseDouble(value.substr(x + 1), &h) || w != std::floor(w) || h != std::floor(h) ||
          w < 1 || h < 1 || w > 4096 || h > 4096)
        return bad("size must be WxH with integers in 1..4096");
      cam.width = int(w);
      cam.height = int(h);
      haveSize = true;
    } else {
      return bad("unknown key '" + key + "'");
    }
  }
  if (!haveEye || !haveTarget || !haveFov || !haveSize)
    return bad("eye, target, fov and size are all required");
  // Compared as the tracer sees them: distinct doubles may round to one float.
  if (glm::vec3(cam.target) == glm::vec3(cam.eye)) return bad("eye and target coincide");
  return cam;
}

glm::dvec3 cameraRayDirection(const WaveletCamera& c, int x, int y) {
  const glm::dvec3 forward = glm::normalize(c.target - c.eye);
  const glm::dvec3 up0 = std::abs(forward.y) > 0.999 ? glm::dvec3(0, 0, 1) : glm::dvec3(0, 1, 0);
  const glm::dvec3 right = glm::normalize(glm::cross(forward, up0));
  const glm::dvec3 up = glm::cross(right, forward);
  const double tanHalf = std::tan(c.fovDeg * 3.14159265358979323846 / 360.0);
  const double aspect = double(c.width) / double(c.height);
  const double sx = (2.0 * (x + 0.5) / c.width - 1.0) * tanHalf * aspect;
  const double sy = (1.0 - 2.0 * (y + 0.5) / c.height) * tanHalf;
  return glm::normalize(forward + sx * right + sy * up);
}

}  // namespace penumbra::bake
