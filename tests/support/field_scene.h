// The scene the reflectance-field tests capture (a 4×4 floor and a unit box on it, seen from the
// front and above at 24×18) and their image comparison, shared by reflectance_field_test (2D)
// and light_field_test (4D) so both measure the same subject.
#pragma once

#include <penumbra/bake/wavelet_bake.h>
#include <penumbra/core/image.h>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "quad_scenes.h"

namespace penumbra::test {

inline std::vector<bake::MeshObject> fieldScene() {
  std::vector<bake::MeshObject> o;
  o.push_back(quadObject("floor", {-2, 0, 2}, {4, 0, 0}, {0, 0, -4}, 4, glm::vec3(0.8f)));
  o.push_back(boxObject("box", {-0.5f, 0.0f, -0.5f}, {0.5f, 1.0f, 0.5f}, 2, glm::vec3(0.8f)));
  return o;
}

inline bake::WaveletCamera fieldCamera() {
  auto c = bake::parseWaveletCamera("eye=0,3,4;target=0,0.3,0;fov=50;size=24x18");
  EXPECT_TRUE(c) << c.status().message();
  return c ? *c : bake::WaveletCamera{};
}

// ‖a − ref‖₂ / ‖ref‖₂ over every channel of every pixel.
inline double imageRelativeL2(const core::ImageRgb& a, const core::ImageRgb& ref) {
  double num = 0, den = 0;
  for (std::size_t k = 0; k < ref.rgb.size(); ++k) {
    num += (double(a.rgb[k]) - ref.rgb[k]) * (double(a.rgb[k]) - ref.rgb[k]);
    den += double(ref.rgb[k]) * ref.rgb[k];
  }
  return std::sqrt(num / den);
}

}  // namespace penumbra::test
