// Linear RGB float images: the in-memory form of every environment map and cube face.
#pragma once

#include <glm/vec3.hpp>

#include <cstddef>
#include <vector>

namespace penumbra::core {

// Row-major, row 0 is the top row of the image file, 3 floats (linear R, G, B) per texel.
struct ImageRgb {
  int width = 0;
  int height = 0;
  std::vector<float> rgb;  // width * height * 3

  ImageRgb() = default;
  ImageRgb(int w, int h) : width(w), height(h), rgb(std::size_t(w) * std::size_t(h) * 3, 0.0f) {}
  bool empty() const { return width <= 0 || height <= 0; }
  std::size_t texels() const { return std::size_t(width) * std::size_t(height); }
  glm::vec3 at(int x, int y) const {
    const float* p = &rgb[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3];
    return {p[0], p[1], p[2]};
  }
  void set(int x, int y, const glm::vec3& c) {
    float* p = &rgb[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3];
    p[0] = c.x;
    p[1] = c.y;
    p[2] = c.z;
  }
};

}  // namespace penumbra::core
