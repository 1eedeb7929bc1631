// GPU SH irradiance shading (both rates) against the CPU path: (ρ/π)·core::evaluateIrradiance in
// double, pixel by pixel, including the rotation convention against core::ShRotation.
#include "gl_test_context.h"

#include <penumbra/core/sh.h>
#include <penumbra/core/sh_irradiance.h>
#include <penumbra/core/sh_rotation.h>
#include <penumbra/gl/framebuffer.h>
#include <penumbra/gl/irradiance_shading.h>
#include <penumbra/gl/mesh_buffers.h>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace penumbra {
namespace {

constexpr double kPi = 3.14159265358979323846;
const glm::vec3 kAlbedo(0.8f, 0.55f, 0.3f);

// Radiance SH with a dominant DC term and seeded random higher bands, then the (unwindowed)
// Lambertian convolution of core: the coefficients a renderer would upload.
std::vector<glm::dvec3> testIrradiance(int order, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.35, 0.35);
  std::vector<glm::dvec3> radiance(std::size_t(order * order));
  for (auto& c : radiance) c = glm::dvec3(u(rng), u(rng), u(rng));
  radiance[0] = glm::dvec3(1.6, 1.2, 0.9);
  return core::irradianceFromRadiance(order, radiance,
                                      std::vector<double>(std::size_t(order), 1.0));
}

// Unnormalised face direction of cube face k at face coordinates (u, v) ∈ [−1, 1]²: linear in
// (u, v), so the rasteriser's interpolation of it is exact and each tile covers a sixth of the
// sphere. (Any linear frame per tile would do; these six cover every direction.)
glm::dvec3 faceVector(int k, double u, double v) {
  switch (k) {
    case 0:
      return {1, -v, -u};
    case 1:
      return {-1, -v, u};
    case 2:
      return {u, 1, v};
    case 3:
      return {u, -1, -v};
    case 4:
      return {u, -v, 1};
    default:
      return {-u, -v, -1};
  }
}

constexpr int kTile = 64;            // pixels per tile side
constexpr int kCols = 3, kRows = 2;  // 6 tiles
constexpr int kW = kTile * kCols, kH = kTile * kRows;

struct Tiles {
  std::vector<glm::vec3> positions, normals;
  std::vector<std::uint32_t> indices;
};

// One quad per tile, in NDC (identity matrices = orthographic), corners carry faceVector(±1, ±1).
Tiles makeTiles() {
  Tiles t;
  for (int k = 0; k < 6; ++k) {
    const int c = k % kCols, r = k / kCols;
    const double x0 = -1.0 + 2.0 * c / kCols, x1 = -1.0 + 2.0 * (c + 1) / kCols;
    const double y0 = 1.0 - 2.0 * r / kRows, y1 = 1.0 - 2.0 * (r + 1) / kRows;  // top, bottom
    const auto base = std::uint32_t(t.positions.size());
    // TL, TR, BR, BL; u runs left→right, v top→bottom.
    const double corner[4][4] = {
        {x0, y0, -1, -1}, {x1, y0, 1, -1}, {x1, y1, 1, 1}, {x0, y1, -1, 1}};
    for (const auto& q : corner) {
      t.positions.emplace_back(float(q[0]), float(q[1]), 0.0f);
      t.normals.emplace_back(glm::vec3(faceVector(k, q[2], q[3])));
    }
    for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) t.indices.push_back(base + i);
  }
  return t;
}

// Face coordinates of pixel (x, y)'s centre within its tile.
void pixelFace(int x, int y, int* k, double* u, double* v) {
  const int c = x / kTile, r = y / kTile;
  *k = r * kCols + c;
  *u = -1.0 + 2.0 * (x - c * kTile + 0.5) / kTile;
  *v = -1.0 + 2.0 * (y - r * kTile + 0.5) / kTile;
}

glm::dvec3 cpuRadiance(int order, const std::vector<glm::dvec3>& e, const glm::dvec3& n) {
  return glm::dvec3(kAlbedo) / kPi * core::evaluateIrradiance(order, e, glm::normalize(n));
}

struct ErrorStats {
  double maxAbs = 0, maxRel = 0, scale = 0;
  int count = 0;
  void add(const glm::dvec3& gpu, const glm::dvec3& ref) {
    for (int c = 0; c < 3; ++c) {
      const double d = std::abs(gpu[c] - ref[c]);
      maxAbs = std::max(maxAbs, d);
      scale = std::max(scale, std::abs(ref[c]));
      if (std::abs(ref[c]) > 1e-2) maxRel = std::max(maxRel, d / std::abs(ref[c]));
    }
    ++count;
  }
  void print(const char* what) const {
    std::printf(
        "[ gl ] %s: %d pixels, max |B| %.4g, max abs err %.3g (%.3g of max |B|), max rel "
        "err %.3g\n",
        what, count, scale, maxAbs, maxAbs / scale, maxRel);
  }
};

class IrradianceShadingTest : public test::GlDrawTest {
 protected:
  // Renders the tiles with `rate`, lighting (order, e, R), and compares against `reference(n)`
  // per pixel: per-fragment at the pixel's own normal; per-vertex against the barycentric mix
  // of the CPU values at the quad's corners (what interpolating per-vertex colours must give).
  template <typename Ref>
  ErrorStats renderTiles(gl::ShadingRate rate, int order, const std::vector<glm::dvec3>& e,
                         const glm::dmat3& rotation, Ref reference) {
    auto fb = gl::Framebuffer::create(kW, kH);
    EXPECT_TRUE(fb) << fb.status().message();
    auto shading = gl::IrradianceShading::create(rate);
    EXPECT_TRUE(shading) << shading.status().message();
    const Tiles tiles = makeTiles();
    auto mesh = gl::MeshBuffers::create(tiles.positions, tiles.normals, tiles.indices);
    EXPECT_TRUE(mesh) << mesh.status().message();
    ErrorStats stats;
    if (!fb || !shading || !mesh) return stats;
    EXPECT_TRUE(shading->setLighting(order, e, rotation).isOk());
    shading->setCamera(glm::dmat4(1.0), glm::dmat4(1.0));
    fb->clear(glm::vec4(-100.0f));
    shading->draw(*mesh, glm::dmat4(1.0), kAlbedo);
    const gl::RgbaImage img = fb->readColor();
    for (int y = 0; y < kH; ++y) {
      for (int x = 0; x < kW; ++x) {
        int k;
        double u, v;
        pixelFace(x, y, &k, &u, &v);
        glm::dvec3 ref;
        if (rate == gl::ShadingRate::kPerFragment) {
          ref = reference(faceVector(k, u, v));
        } else {
          const glm::dvec3 tl = reference(faceVector(k, -1, -1)),
                           br = reference(faceVector(k, 1, 1));
          if (u >= v) {  // triangle TL, TR, BR
            ref = tl * ((1 - u) / 2) + br * ((1 + v) / 2) +
                  reference(faceVector(k, 1, -1)) * ((u - v) / 2);
          } else {  // triangle TL, BR, BL
            ref = tl * ((1 - v) / 2) + br * ((1 + u) / 2) +
                  reference(faceVector(k, -1, 1)) * ((v - u) / 2);
          }
        }
        const float* p = img.at(x, y);
        stats.add(glm::dvec3(p[0], p[1], p[2]), ref);
        EXPECT_EQ(p[3], 1.0f);
      }
    }
    return stats;
  }

  // Per-vertex shading checked at the vertices themselves: one pixel-sized quad per test normal,
  // all four corners carrying that normal, so the pixel shows exactly the vertex's value.
  ErrorStats renderVertexSamples(int order, const std::vector<glm::dvec3>& e,
                                 const glm::dmat3& rotation,
                                 const std::vector<glm::dvec3>& expectedPerNormal,
                                 const std::vector<glm::dvec3>& normals, int w, int h) {
    Tiles t;
    for (int i = 0; i < w * h; ++i) {
      const int x = i % w, y = i / w;
      const float x0 = float(2.0 * x / w - 1), x1 = float(2.0 * (x + 1) / w - 1);
      const float y0 = float(1 - 2.0 * y / h), y1 = float(1 - 2.0 * (y + 1) / h);
      const auto base = std::uint32_t(t.positions.size());
      for (const auto& p : {glm::vec3(x0, y0, 0), glm::vec3(x1, y0, 0), glm::vec3(x1, y1, 0),
                            glm::vec3(x0, y1, 0)}) {
        t.positions.push_back(p);
        t.normals.emplace_back(normals[std::size_t(i)]);
      }
      for (std::uint32_t j : {0u, 1u, 2u, 0u, 2u, 3u}) t.indices.push_back(base + j);
    }
    ErrorStats stats;
    auto fb = gl::Framebuffer::create(w, h);
    auto shading = gl::IrradianceShading::create(gl::ShadingRate::kPerVertex);
    auto mesh = gl::MeshBuffers::create(t.positions, t.normals, t.indices);
    EXPECT_TRUE(fb && shading && mesh);
    if (!fb || !shading || !mesh) return stats;
    EXPECT_TRUE(shading->setLighting(order, e, rotation).isOk());
    fb->clear(glm::vec4(-100.0f));
    shading->draw(*mesh, glm::dmat4(1.0), kAlbedo);
    const gl::RgbaImage img = fb->readColor();
    for (int i = 0; i < w * h; ++i) {
      const float* p = img.at(i % w, i / w);
      stats.add(glm::dvec3(p[0], p[1], p[2]), expectedPerNormal[std::size_t(i)]);
    }
    return stats;
  }
};

// Spherical Fibonacci normals (an independent, even covering of the sphere).
std::vector<glm::dvec3> fibonacciNormals(int n) {
  std::vector<glm::dvec3> out;
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n, r = std::sqrt(1.0 - z * z), phi = golden * i;
    out.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  return out;
}

// Per-fragment tolerance: float evaluation of ≤ 25 closed-form terms plus interpolated normals.
constexpr double kFragmentTolerance = 1e-4;  // of max |B| in the image, abs

TEST_F(IrradianceShadingTest, PerFragmentMatchesCpuOrder3) {
  const auto e = testIrradiance(3, 11);
  const auto s = renderTiles(gl::ShadingRate::kPerFragment, 3, e, glm::dmat3(1.0),
                             [&](const glm::dvec3& n) { return cpuRadiance(3, e, n); });
  s.print("per-fragment order 3");
  EXPECT_EQ(s.count, kW * kH);
  EXPECT_LT(s.maxAbs, kFragmentTolerance * s.scale);
  EXPECT_LT(s.maxRel, kFragmentTolerance);
}

TEST_F(IrradianceShadingTest, PerFragmentMatchesCpuOrders1To5) {
  for (int order = 1; order <= 5; ++order) {
    const auto e = testIrradiance(order, 100u + unsigned(order));
    const auto s = renderTiles(gl::ShadingRate::kPerFragment, order, e, glm::dmat3(1.0),
                               [&](const glm::dvec3& n) { return cpuRadiance(order, e, n); });
    char what[64];
    std::snprintf(what, sizeof what, "per-fragment order %d", order);
    s.print(what);
    EXPECT_LT(s.maxAbs, kFragmentTolerance * s.scale) << "order " << order;
  }
}

TEST_F(IrradianceShadingTest, PerVertexMatchesCpuAtVertices) {
  for (int order : {3, 5}) {
    const auto e = testIrradiance(order, 200u + unsigned(order));
    const int w = 64, h = 32;
    const auto normals = fibonacciNormals(w * h);
    std::vector<glm::dvec3> expected;
    for (const auto& n : normals) expected.push_back(cpuRadiance(order, e, n));
    const auto s = renderVertexSamples(order, e, glm::dmat3(1.0), expected, normals, w, h);
    s.print(order == 3 ? "per-vertex at vertices order 3" : "per-vertex at vertices order 5");
    EXPECT_EQ(s.count, w * h);
    EXPECT_LT(s.maxAbs, kFragmentTolerance * s.scale);
  }
}

TEST_F(IrradianceShadingTest, PerVertexInterpolatesLinearly) {
  const auto e = testIrradiance(3, 7);
  const auto s = renderTiles(gl::ShadingRate::kPerVertex, 3, e, glm::dmat3(1.0),
                             [&](const glm::dvec3& n) { return cpuRadiance(3, e, n); });
  s.print("per-vertex interpolated order 3");
  EXPECT_LT(s.maxAbs, kFragmentTolerance * s.scale);
}

// The rotation uniform against core::ShRotation: GPU gets the unrotated E_lm and R, CPU rotates
// the coefficients and evaluates with no rotation. Agreement means both read "rotated by R" the
// same way (E'(n) = E(Rᵀn)).
TEST_F(IrradianceShadingTest, RotationUniformMatchesShRotation) {
  const glm::dmat3 R(glm::rotate(glm::dmat4(1.0), 1.1, glm::normalize(glm::dvec3(0.3, 0.8, -0.5))));
  for (int order : {3, 5}) {
    const auto e = testIrradiance(order, 300u + unsigned(order));
    std::vector<glm::dvec3> rotated(e.size());
    const core::ShRotation rot(order, R);
    for (int c = 0; c < 3; ++c) rot.apply(&e[0][c], &rotated[0][c], 3);
    const auto frag =
        renderTiles(gl::ShadingRate::kPerFragment, order, e, R,
                    [&](const glm::dvec3& n) { return cpuRadiance(order, rotated, n); });
    frag.print(order == 3 ? "rotated per-fragment order 3" : "rotated per-fragment order 5");
    EXPECT_LT(frag.maxAbs, kFragmentTolerance * frag.scale);

    const int w = 64, h = 32;
    const auto normals = fibonacciNormals(w * h);
    std::vector<glm::dvec3> expected;
    for (const auto& n : normals) expected.push_back(cpuRadiance(order, rotated, n));
    const auto vert = renderVertexSamples(order, e, R, expected, normals, w, h);
    vert.print(order == 3 ? "rotated per-vertex order 3" : "rotated per-vertex order 5");
    EXPECT_LT(vert.maxAbs, kFragmentTolerance * vert.scale);
  }
}

// The same convention stated directly, without ShRotation: E evaluated at Rᵀn.
TEST_F(IrradianceShadingTest, RotationEvaluatesAtTransposeTimesNormal) {
  const glm::dmat3 R(glm::rotate(glm::dmat4(1.0), 2.0, glm::normalize(glm::dvec3(-0.6, 0.2, 0.7))));
  const auto e = testIrradiance(3, 400);
  const auto s = renderTiles(gl::ShadingRate::kPerFragment, 3, e, R, [&](const glm::dvec3& n) {
    return cpuRadiance(3, e, glm::transpose(R) * glm::normalize(n));
  });
  EXPECT_LT(s.maxAbs, kFragmentTolerance * s.scale);
  // And the opposite reading (E at R·n) must be far off, or the test could not tell them apart.
  const auto wrong = renderTiles(gl::ShadingRate::kPerFragment, 3, e, R, [&](const glm::dvec3& n) {
    return cpuRadiance(3, e, R * glm::normalize(n));
  });
  EXPECT_GT(wrong.maxAbs, 100 * kFragmentTolerance * wrong.scale);
}

TEST_F(IrradianceShadingTest, ModelTransformRotatesNormals) {
  // A model matrix with rotation and non-uniform scale: normals go through inverse-transpose.
  const glm::dmat4 model =
      glm::scale(glm::rotate(glm::dmat4(1.0), 0.7, glm::dvec3(0, 1, 0)), glm::dvec3(1.0, 2.0, 0.5));
  const glm::dmat3 normalMatrix = glm::transpose(glm::inverse(glm::dmat3(model)));
  const auto e = testIrradiance(3, 500);
  auto fb = gl::Framebuffer::create(kW, kH);
  auto shading = gl::IrradianceShading::create(gl::ShadingRate::kPerFragment);
  const Tiles t = makeTiles();
  // Positions are pre-transformed by model⁻¹ so the tiles still land on the same pixels.
  std::vector<glm::vec3> pos;
  for (const auto& p : t.positions) pos.emplace_back(glm::inverse(model) * glm::dvec4(p, 1.0));
  auto mesh = gl::MeshBuffers::create(pos, t.normals, t.indices);
  ASSERT_TRUE(fb && shading && mesh);
  ASSERT_TRUE(shading->setLighting(3, e).isOk());
  fb->clear(glm::vec4(0.0f));
  shading->draw(*mesh, model, kAlbedo);
  const gl::RgbaImage img = fb->readColor();
  ErrorStats s;
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      int k;
      double u, v;
      pixelFace(x, y, &k, &u, &v);
      const float* p = img.at(x, y);
      s.add(glm::dvec3(p[0], p[1], p[2]), cpuRadiance(3, e, normalMatrix * faceVector(k, u, v)));
    }
  }
  s.print("model transform per-fragment");
  EXPECT_LT(s.maxAbs, 2 * kFragmentTolerance * s.scale);
}

TEST_F(IrradianceShadingTest, RejectsBadLighting) {
  auto shading = gl::IrradianceShading::create(gl::ShadingRate::kPerFragment);
  ASSERT_TRUE(shading) << shading.status().message();
  EXPECT_EQ(shading->setLighting(6, std::vector<glm::dvec3>(36)).errorClass(),
            core::ErrorClass::kInvalidInput);
  EXPECT_EQ(shading->setLighting(3, std::vector<glm::dvec3>(4)).errorClass(),
            core::ErrorClass::kInvalidInput);
  EXPECT_FALSE(gl::MeshBuffers::create({glm::vec3(0)}, {glm::vec3(0, 0, 1)}, {0, 0, 1}));
}

// Readback row 0 is the top of the picture: light only the top half of NDC.
TEST_F(IrradianceShadingTest, ReadbackRowZeroIsTop) {
  auto fb = gl::Framebuffer::create(8, 8);
  auto shading = gl::IrradianceShading::create(gl::ShadingRate::kPerFragment);
  auto mesh = gl::MeshBuffers::create(
      {glm::vec3(-1, 0, 0), glm::vec3(1, 0, 0), glm::vec3(1, 1, 0), glm::vec3(-1, 1, 0)},
      std::vector<glm::vec3>(4, glm::vec3(0, 0, 1)), {0, 1, 2, 0, 2, 3});
  ASSERT_TRUE(fb && shading && mesh);
  ASSERT_TRUE(shading->setLighting(1, {glm::dvec3(kPi / 0.28209479177387814)}).isOk());
  fb->clear(glm::vec4(0.0f));
  shading->draw(*mesh, glm::dmat4(1.0), glm::vec3(1.0f));
  const gl::RgbaImage img = fb->readColor();
  EXPECT_NEAR(img.at(3, 0)[0], 1.0, 1e-5);  // B = (1/π)·π = 1
  EXPECT_NEAR(img.at(3, 3)[0], 1.0, 1e-5);
  EXPECT_EQ(img.at(3, 4)[0], 0.0f);
  EXPECT_EQ(img.at(3, 7)[0], 0.0f);
}

}  // namespace
}  // namespace penumbra
