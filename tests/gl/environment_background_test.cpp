// The background pass against an analytic radiance field: maps are filled from f(d) with the
// texel-centre directions of environment.h (written out here from the spec), then every pixel
// must show f along its own view ray, computed from the camera basis (not from matrices).
#include "gl_test_context.h"

#include <penumbra/core/environment.h>
#include <penumbra/gl/environment_background.h>
#include <penumbra/gl/framebuffer.h>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <cstdio>

namespace penumbra {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Smooth, with every axis sign visible in some channel.
glm::dvec3 field(const glm::dvec3& d) {
  return {1.0 + 0.5 * d.x + 0.3 * d.y * d.y, 2.0 + d.z, 1.5 + 0.7 * d.y};
}

core::EnvironmentMap threeJsMap(int w, int h) {
  core::EnvironmentMap env;
  env.source = "analytic three.js";
  env.equirect = core::ImageRgb(w, h);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const double u = (i + 0.5) / w, v = 1.0 - (j + 0.5) / h;
      const double a = 2 * kPi * (u - 0.5), e = kPi * (v - 0.5);
      env.equirect.set(
          i, j,
          glm::vec3(field({std::cos(e) * std::cos(a), std::sin(e), std::cos(e) * std::sin(a)})));
    }
  }
  return env;
}

core::EnvironmentMap openExrMap(int w, int h) {
  core::EnvironmentMap env;
  env.source = "analytic OpenEXR lat-long";
  env.mapping = core::EquirectMapping::kOpenExrLatLong;
  env.equirect = core::ImageRgb(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double lat = -kPi * (double(y) / (h - 1) - 0.5);
      const double lon = -2 * kPi * (double(x) / (w - 1) - 0.5);
      env.equirect.set(x, y,
                       glm::vec3(field({std::sin(lon) * std::cos(lat), std::sin(lat),
                                        std::cos(lon) * std::cos(lat)})));
    }
  }
  return env;
}

core::EnvironmentMap cubeMap(int n) {
  core::EnvironmentMap env;
  env.source = "analytic cube";
  env.kind = core::EnvironmentMap::Kind::kCube;
  for (int f = 0; f < 6; ++f) {
    core::ImageRgb& face = env.faces[std::size_t(f)];
    face = core::ImageRgb(n, n);
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const double u = 2 * (i + 0.5) / n - 1, v = 2 * (j + 0.5) / n - 1;
        const glm::dvec3 table[6] = {{1, -v, -u}, {-1, -v, u}, {u, 1, v},
                                     {u, -1, -v}, {u, -v, 1},  {-u, -v, -1}};
        face.set(i, j, glm::vec3(field(glm::normalize(table[f]))));
      }
    }
  }
  return env;
}

using GlBackgroundTest = test::GlTest;

void checkMap(const core::EnvironmentMap& env, const glm::dmat3& rotation, double tolerance) {
  constexpr int kW = 48, kH = 32;
  const double fovY = glm::radians(90.0), aspect = double(kW) / kH;
  auto fb = gl::Framebuffer::create(kW, kH);
  auto bg = gl::EnvironmentBackground::create(env);
  ASSERT_TRUE(fb) << fb.status().message();
  ASSERT_TRUE(bg) << bg.status().message();
  const glm::dvec3 eye(3.0, -1.0, 2.0);  // translation must not matter
  const glm::dvec3 forwards[] = {{1, 0, 0},  {-1, 0, 0},      {0, 0, 1},
                                 {0, 0, -1}, {0.3, 0.9, 0.2}, {-0.2, -0.9, 0.3}};
  double maxErr = 0;
  for (const glm::dvec3& fwd0 : forwards) {
    const glm::dvec3 f = glm::normalize(fwd0);
    const glm::dvec3 upHint = std::abs(f.y) > 0.8 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    const glm::dvec3 r = glm::normalize(glm::cross(f, upHint)), up = glm::cross(r, f);
    const glm::dmat4 view = glm::lookAt(eye, eye + f, upHint);
    const glm::dmat4 proj = glm::perspective(fovY, aspect, 0.1, 100.0);
    fb->clear(glm::vec4(0.0f));
    bg->draw(view, proj, rotation, 1.0f);
    const gl::RgbaImage img = fb->readColor();
    const double t = std::tan(fovY / 2);
    for (int y = 0; y < kH; ++y) {
      for (int x = 0; x < kW; ++x) {
        const double nx = (2.0 * x + 1) / kW - 1, ny = 1 - (2.0 * y + 1) / kH;
        const glm::dvec3 d = glm::normalize(f + nx * t * aspect * r + ny * t * up);
        const glm::dvec3 ref = field(glm::transpose(rotation) * d);
        const float* p = img.at(x, y);
        for (int c = 0; c < 3; ++c) {
          const double err = std::abs(p[c] - ref[c]);
          maxErr = std::max(maxErr, err);
          ASSERT_LT(err, tolerance) << env.source << " pixel " << x << "," << y << " channel " << c
                                    << " forward " << f.x << "," << f.y << "," << f.z;
        }
      }
    }
  }
  std::printf("[ gl ] background %s: max abs err %.3g (values 0.5..3.5)\n", env.source.c_str(),
              maxErr);
}

// Bilinear filtering of a smooth field on these grids is good to ~1e-3; a flipped or mirrored
// axis errs by ~0.5 or more.
TEST_F(GlBackgroundTest, ThreeJsEquirect) { checkMap(threeJsMap(256, 128), glm::dmat3(1.0), 5e-3); }
TEST_F(GlBackgroundTest, OpenExrLatLong) { checkMap(openExrMap(257, 129), glm::dmat3(1.0), 5e-3); }
TEST_F(GlBackgroundTest, CubeFaces) { checkMap(cubeMap(64), glm::dmat3(1.0), 5e-3); }
TEST_F(GlBackgroundTest, RotatedEnvironment) {
  const glm::dmat3 R(glm::rotate(glm::dmat4(1.0), 0.9, glm::normalize(glm::dvec3(0.2, 1.0, 0.4))));
  checkMap(threeJsMap(256, 128), R, 5e-3);
}

}  // namespace
}  // namespace penumbra
