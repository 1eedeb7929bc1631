// What the image bakes share (wavelet_bake.cpp implements them): the surface a view's pixel
// sees and the Blinn–Phong BRDF of WaveletMaterial, so per-pixel wavelet views, reflectance-field
// captures and incident-light-field captures shade the same points the same way.
#pragma once

#include <penumbra/bake/ray_scene.h>
#include <penumbra/bake/wavelet_bake.h>

#include <glm/vec3.hpp>

#include <vector>

namespace penumbra::bake {

struct ViewSurface {
  glm::dvec3 position{0.0};
  glm::dvec3 geometricNormal{0.0};  // unit, on the side the eye sees
  glm::dvec3 normal{0.0};           // unit shading normal, flipped to that side too
  glm::dvec3 toEye{0.0};            // unit
  glm::vec3 origin{0.0f};           // position offset along geometricNormal, for rays leaving it
};

// The first hit of the ray through pixel (x, y)'s centre; false when it misses or hits a
// degenerate triangle.
bool viewSurface(const RayScene& scene, const std::vector<WorldMesh>& world,
                 const WaveletCamera& camera, int x, int y, ViewSurface* out);

// f = kd/π + ks·(e+8)/(8π)·max(n·h, 0)^e, h the half vector of w (to the light) and toEye.
double blinnPhongBrdf(const WaveletMaterial& material, const glm::dvec3& n, const glm::dvec3& w,
                      const glm::dvec3& toEye);

}  // namespace penumbra::bake
