// Inverse lighting's bases and photo operator against independent references: the SH smoothness
// against quadrature of |∇L|² over the sphere, the Haar smoothness against counted texel edges and
// the trace of the cube's graph Laplacian, the pixel rays against the renderer's own matrices, the
// operator of a flat diffuse quad against the closed-form unshadowed transfer (ρ/π)·A_l·Y_lm(n),
// and lightings chosen by hand recovered from photos the operator renders.
#include <penumbra/bake/inverse_lighting.h>
#include <penumbra/bake/lighting_basis.h>
#include <penumbra/bake/photo_input.h>
#include <penumbra/bake/photo_operator.h>
#include <penumbra/core/sh.h>

#include <gtest/gtest.h>
#include <stb_image_write.h>

#include "haar_basis.h"
#include "quadrature.h"
#include "run_process.h"
#include "test_meshes.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <random>

namespace penumbra::bake {
namespace {

double quadForm(const std::vector<double>& g, const std::vector<double>& x) {
  double s = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = 0; j < x.size(); ++j) s += x[i] * g[i * x.size() + j] * x[j];
  return s;
}

TEST(LightingBasis, ShSmoothnessIsTheIntegralOfTheSquaredSurfaceGradient) {
  auto basis = LightingBasis::sh(4);
  ASSERT_TRUE(basis);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<double> x(16);
  for (double& v : x) v = n01(rng);
  auto f = [&](double theta, double phi) {
    const glm::dvec3 d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                       std::cos(theta));
    return core::shReconstruct(4, x.data(), d);
  };
  // ∫ (f_θ² + f_φ²/sin²θ) dω: Gauss–Legendre in cos θ, uniform in φ, central differences.
  std::vector<long double> nodes, weights;
  penumbra::test::gaussLegendre(48, &nodes, &weights);
  const int nphi = 96;
  const double h = 1e-5;
  long double integral = 0;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const double theta = std::acos(double(nodes[i]));
    for (int k = 0; k < nphi; ++k) {
      const double phi = 2 * M_PI * (k + 0.5) / nphi;
      const double ft = (f(theta + h, phi) - f(theta - h, phi)) / (2 * h);
      const double fp = (f(theta, phi + h) - f(theta, phi - h)) / (2 * h);
      integral += weights[i] * (2 * M_PI / nphi) *
                  (ft * ft + fp * fp / (std::sin(theta) * std::sin(theta)));
    }
  }
  EXPECT_NEAR(quadForm(basis->smoothnessGram(), x) / double(integral), 1.0, 1e-6);
}

TEST(LightingBasis, HaarTermsRunCoarseToFine) {
  const int n = 8;
  auto six = LightingBasis::haar(n, 6);
  ASSERT_TRUE(six);
  for (int f = 0; f < 6; ++f) EXPECT_EQ(six->haarTerms()[std::size_t(f)], std::uint32_t(f * n * n));
  auto b = LightingBasis::haar(n, 24);
  ASSERT_TRUE(b);
  for (std::size_t t = 6; t < 24; ++t) {
    const std::uint32_t k = b->haarTerms()[t] % (n * n);
    EXPECT_TRUE(k == 1 || k == std::uint32_t(n) || k == std::uint32_t(n + 1)) << k;
  }
  EXPECT_FALSE(LightingBasis::haar(12, 6));
  EXPECT_FALSE(LightingBasis::haar(8, 385));
  EXPECT_FALSE(LightingBasis::sh(9));
}

TEST(LightingBasis, HaarSmoothnessCountsTexelEdges) {
  const int n = 8;
  auto b = LightingBasis::haar(n, 6);
  ASSERT_TRUE(b);
  const std::vector<double> g = b->smoothnessGram();
  // Face +Y lit 1 (its scaling coefficient is N·1), the rest 0: 4 edges of N texel pairs differ
  // by 1.
  std::vector<double> x(6, 0.0);
  x[2] = n;
  EXPECT_NEAR(quadForm(g, x), 4.0 * n, 1e-9);
  // A constant lighting is free.
  std::vector<double> c(6, 3.0 * n);
  EXPECT_NEAR(quadForm(g, c), 0.0, 1e-9);
  // With every term the basis is orthonormal, so the trace is the cube Laplacian's: 4 per texel.
  auto all = LightingBasis::haar(n, 6 * n * n);
  ASSERT_TRUE(all);
  const std::vector<double> ga = all->smoothnessGram();
  double trace = 0;
  for (std::size_t i = 0; i < all->count(); ++i) trace += ga[i * all->count() + i];
  EXPECT_NEAR(trace, 4.0 * 6 * n * n, 1e-6);
}

TEST(LightingBasis, HaarEvaluationIsTheIndependentHaarBasis) {
  const int n = 8;
  auto b = LightingBasis::haar(n, 96);
  ASSERT_TRUE(b);
  std::vector<double> y(96);
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; j += 3)
      for (int i = 0; i < n; i += 3) {
        b->evaluate(core::cubeTexelDirection(core::CubeFace(f), n, i, j), y.data());
        for (std::size_t t = 0; t < 96; ++t) {
          const std::uint32_t jj = b->haarTerms()[t];
          const double ref = int(jj / (n * n)) == f
                                 ? double(penumbra::test::haarBasis(n, int(jj % (n * n)), i, j))
                                 : 0.0;
          EXPECT_NEAR(y[t], ref, 1e-12);
        }
      }
}

scene::Camera frontCamera() {
  scene::Camera c;
  c.eye = {0.2, 0.1, 3.0};
  c.target = {0, 0, 0};
  c.fovYDeg = 35;
  c.zNear = 0.1;
  c.zFar = 10;
  return c;
}

TEST(PhotoOperator, PixelRaysHitThePixelCentresOfTheRenderersProjection) {
  const scene::Camera c = frontCamera();
  const int w = 64, h = 48;
  const glm::dmat4 clip = c.projection(double(w) / h) * c.view();
  for (int y = 0; y < h; y += 7)
    for (int x = 0; x < w; x += 5) {
      const glm::dvec3 p = c.eye + 2.5 * pixelRayDirection(c, w, h, x, y);
      const glm::dvec4 q = clip * glm::dvec4(p, 1.0);
      EXPECT_NEAR(q.x / q.w, (2.0 * x + 1) / w - 1, 1e-12);
      EXPECT_NEAR(q.y / q.w, 1 - (2.0 * y + 1) / h, 1e-12);
    }
}

TEST(PhotoOperator, FlatQuadRowsAreTheClosedFormUnshadowedTransfer) {
  MeshObject quad = test::plane(4, 1.0f, 0.0f, 1.0f, "quad");
  quad.albedo = {0.5f, 0.25f, 1.0f};
  auto basis = LightingBasis::sh(3);
  ASSERT_TRUE(basis);
  PhotoOperatorSettings s;
  s.mode = PrtMode::kUnshadowed;
  auto op = buildPhotoOperator({quad}, frontCamera(), 40, 30, {}, *basis, s);
  ASSERT_TRUE(op) << op.status().message();
  EXPECT_GT(op->counts().used, 100u);
  EXPECT_GT(op->counts().eroded, 0u);
  EXPECT_EQ(op->counts().hit, op->counts().used + op->counts().eroded);
  // n = +Z: Y00 = 0.282095, Y10 = 0.488603, Y20 = 2·0.315392; A_l = π, 2π/3, π/4.
  const double y[9] = {0.282095, 0, 0.488603, 0, 0, 0, 0.630783, 0, 0};
  const double a[9] = {M_PI,     2 * M_PI / 3, 2 * M_PI / 3, 2 * M_PI / 3, M_PI / 4,
                       M_PI / 4, M_PI / 4,     M_PI / 4,     M_PI / 4};
  std::vector<double> row(9);
  for (std::size_t smp = 0; smp < op->samples().size(); smp += 17)
    for (int c = 0; c < 3; ++c) {
      op->row(smp, c, row.data());
      for (int i = 0; i < 9; ++i)
        EXPECT_NEAR(row[std::size_t(i)], quad.albedo[c] / M_PI * a[i] * y[i], 2e-6) << i;
    }
}

TEST(PhotoOperator, RecoversChosenShLightingOfAShadowedScene) {
  // A sphere standing on a floor: the floor's shadow makes every band observable.
  MeshObject ball = test::icosphere(3, 0.6f, false, "ball");
  MeshObject floor = test::plane(12, 2.0f, 0.0f, 1.0f, "floor");
  for (glm::vec3& p : floor.positions) p = {p.x, -0.6f, p.y};
  for (glm::vec3& nrm : floor.normals) nrm = {0, 1, 0};
  for (std::size_t i = 0; i < floor.indices.size(); i += 3)
    std::swap(floor.indices[i + 1], floor.indices[i + 2]);
  auto basis = LightingBasis::sh(3);
  ASSERT_TRUE(basis);
  PhotoOperatorSettings s;
  s.rays = 64;
  scene::Camera cam = frontCamera();
  cam.eye = {0.5, 1.5, 3.0};
  auto op = buildPhotoOperator({ball, floor}, cam, 48, 36, {}, *basis, s);
  ASSERT_TRUE(op) << op.status().message();
  std::vector<glm::dvec3> truth(9);
  for (std::size_t i = 0; i < 9; ++i)
    truth[i] = glm::dvec3(1.0, 0.8, 0.6) * (i == 0 ? 2.0 : 0.3 * std::cos(double(i)));
  core::ImageRgb photo = op->render(truth, glm::vec3(0.0f));
  InverseLightingOptions o;
  o.rule = RegularizationRule::kFixed;
  o.lambda = 0;
  auto r = solveInverseLighting(*op, photo, *basis, o);
  ASSERT_TRUE(r) << r.status().message();
  for (std::size_t i = 0; i < 9; ++i)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(r->coefficients[i][c], truth[i][c], 1e-4) << i;
  // GCV on the same noise-free photo stays as close.
  auto g = solveInverseLighting(*op, photo, *basis, {});
  ASSERT_TRUE(g);
  for (std::size_t i = 0; i < 9; ++i) EXPECT_NEAR(g->coefficients[i].x, truth[i].x, 1e-3) << i;
}

TEST(PhotoOperator, RecoversChosenHaarLightingNonNegative) {
  MeshObject ball = test::icosphere(2, 0.6f, false, "ball");
  auto basis = LightingBasis::haar(8, 24);
  ASSERT_TRUE(basis);
  PhotoOperatorSettings s;
  auto op = buildPhotoOperator({ball}, frontCamera(), 40, 40, {}, *basis, s);
  ASSERT_TRUE(op) << op.status().message();
  // One bright face mean and gentle details: non-negative everywhere.
  std::vector<glm::dvec3> truth(24, glm::dvec3(0.0));
  for (int f = 0; f < 6; ++f) truth[std::size_t(f)] = glm::dvec3(8.0 * (f == 4 ? 3 : 1));
  truth[10] = glm::dvec3(1.0);
  core::ImageRgb photo = op->render(truth, glm::vec3(0.0f));
  InverseLightingOptions o;
  o.rule = RegularizationRule::kFixed;
  o.lambda = 1e-6;
  o.nonNegative = true;
  auto r = solveInverseLighting(*op, photo, *basis, o);
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_GE(r->channels[0].minConstraintAfter, -1e-9);
  // Faces the camera sees are recovered; the photo's residual is at rounding level.
  EXPECT_LT(r->residualRms.x, 1e-5 * r->photoRms.x);
}

TEST(PhotoOperator, NoUsablePixelSaysWhy) {
  MeshObject quad = test::plane(2, 0.5f, 0.0f, 1.0f, "quad");
  auto basis = LightingBasis::sh(2);
  ASSERT_TRUE(basis);
  scene::Camera away = frontCamera();
  away.target = {0, 0, 6};  // looking away from the quad
  auto miss = buildPhotoOperator({quad}, away, 16, 16, {}, *basis, {});
  ASSERT_FALSE(miss);
  EXPECT_NE(miss.status().message().find("shows the model"), std::string::npos);
  std::vector<std::uint8_t> corner(16 * 16, 0);
  corner[0] = 1;
  auto masked = buildPhotoOperator({quad}, frontCamera(), 16, 16, corner, *basis, {});
  ASSERT_FALSE(masked);
  EXPECT_NE(masked.status().message().find("outside the mask"), std::string::npos);
}

TEST(PhotoInput, MaskSizeAndEmptinessAreInvalidInput) {
  penumbra::test::TempDir dir;
  std::vector<unsigned char> px(8 * 4, 0);
  ASSERT_TRUE(stbi_write_png(dir.file("zero.png").c_str(), 8, 4, 1, px.data(), 8));
  auto empty = loadMask(dir.file("zero.png"), 8, 4);
  ASSERT_FALSE(empty);
  EXPECT_NE(empty.status().message().find("excludes every pixel"), std::string::npos);
  auto sized = loadMask(dir.file("zero.png"), 9, 4);
  ASSERT_FALSE(sized);
  EXPECT_NE(sized.status().message().find("8x4"), std::string::npos);
  px[5] = 200;
  ASSERT_TRUE(stbi_write_png(dir.file("one.png").c_str(), 8, 4, 1, px.data(), 8));
  auto one = loadMask(dir.file("one.png"), 8, 4);
  ASSERT_TRUE(one) << one.status().message();
  EXPECT_EQ((*one)[5], 1);
  EXPECT_EQ((*one)[4], 0);
}

}  // namespace
}  // namespace penumbra::bake
