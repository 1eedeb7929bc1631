// GPU SH PRT (PrtShading) against the CPU sum runtime::PrtScene::relight for the same vertices,
// each vertex drawn as a one-pixel point so the vertex program's output reaches a pixel unchanged;
// orders 2, 3, 5, 8, mono and RGB, float32 and float16 storage. The rotation test compares with
// lighting coefficients re-projected by quadrature from the rotated radiance function, so it does
// not trust core::ShRotation or Lighting::inObjectFrame.
#include "gl_test_context.h"

#include <penumbra/bake/pack_writer.h>
#include <penumbra/core/sh.h>
#include <penumbra/gl/framebuffer.h>
#include <penumbra/gl/prt_mesh_buffers.h>
#include <penumbra/gl/prt_shading.h>
#include <penumbra/runtime/lighting.h>
#include <penumbra/runtime/pack.h>
#include <penumbra/runtime/prt_scene.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace penumbra {
namespace {

constexpr int kW = 32, kH = 24;  // one vertex per pixel: 768 vertices

// A pack with one object of kW·kH vertices at the pixel centres (NDC, identity camera) and seeded
// random transfer whose DC term dominates, as baked transfer does.
bake::PackObject gridObject(int order, int channels, bake::TransferStorage storage,
                            bool albedoInTransfer, unsigned seed) {
  bake::PackObject o;
  o.name = "grid";
  o.albedo = {0.7f, 0.5f, 0.3f};
  o.albedoInTransfer = albedoInTransfer;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      o.positions.emplace_back(float((2.0 * x + 1) / kW - 1), float(1 - (2.0 * y + 1) / kH), 0.0f);
      o.normals.emplace_back(0.0f, 0.0f, 1.0f);
    }
  for (std::uint32_t v = 0; v + 2 < o.positions.size(); v += 3)
    o.indices.insert(o.indices.end(), {v, v + 1, v + 2});
  o.transferOrder = std::uint32_t(order);
  o.transferChannels = std::uint32_t(channels);
  o.transferStorage = storage;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const int n = core::shCount(order);
  for (std::size_t v = 0; v < o.positions.size(); ++v)
    for (int k = 0; k < n; ++k)
      for (int c = 0; c < channels; ++c) {
        const int l = core::shBand(k);
        o.transfer.push_back(k == 0 ? 0.3f + 0.1f * u(rng) : 0.12f * u(rng) / float(l));
      }
  return o;
}

runtime::PrtScene sceneOf(bake::PackObject object, std::string* bytes) {
  bake::PackBuilder builder;
  EXPECT_TRUE(builder.addObject(std::move(object)));
  auto serialized = builder.serialize();
  EXPECT_TRUE(serialized) << serialized.status().message();
  *bytes = std::move(serialized.value());
  auto view = runtime::PackView::parse(bytes->data(), bytes->size(), "grid");
  EXPECT_TRUE(view) << view.status().message();
  auto scene = runtime::PrtScene::fromPack(*view);
  EXPECT_TRUE(scene) << scene.status().message();
  return std::move(scene.value());
}

std::vector<glm::dvec3> randomRadiance(int order, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  std::vector<glm::dvec3> r(std::size_t(core::shCount(order)));
  for (auto& c : r) c = glm::dvec3(u(rng), u(rng), u(rng));
  r[0] = glm::dvec3(2.0, 1.5, 1.1);
  return r;
}

struct Errors {
  double maxRelToAbsSum = 0;  // |gl − ref| / (scale·Σ|L_i T_i|)
  double maxRelToValue = 0;   // |gl − ref| / |ref|
};

class PrtShadingTest : public test::GlDrawTest {
 protected:
  // Draws `object` of `scene` as points with `lighting` and compares every pixel with `reference`
  // (B per vertex). Returns the worst errors; fails beyond `tolerance` of scale·Σ|L_i T_i|.
  Errors drawAndCompare(const runtime::PrtScene& scene, const std::vector<glm::vec3>& lighting,
                        const std::vector<glm::dvec3>& reference, double tolerance) {
    const runtime::PrtObject& o = scene.object(0);
    auto buffers = gl::PrtMeshBuffers::create(o);
    EXPECT_TRUE(buffers) << buffers.status().message();
    auto shading = gl::PrtShading::create();
    EXPECT_TRUE(shading) << shading.status().message();
    auto fb = gl::Framebuffer::create(kW, kH);
    EXPECT_TRUE(fb);
    if (!buffers || !shading || !fb) return {};
    EXPECT_TRUE(shading->setLighting(lighting));
    fb->clear(glm::vec4(-1000.0f));
    shading->drawPoints(*buffers, glm::dmat4(1.0));
    const gl::RgbaImage img = fb->readColor();
    const int n = core::shCount(o.order);
    const glm::dvec3 scale(o.outputScale());
    Errors e;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        const std::size_t v = std::size_t(y * kW + x);
        const float* t = &o.transfer[v * std::size_t(n * o.channels)];
        glm::dvec3 absSum(0.0);
        // Lighting of a lower order than the object's has fewer terms; the missing ones are zero.
        const int terms = std::min(n, int(lighting.size()));
        for (int k = 0; k < terms; ++k)
          for (int c = 0; c < 3; ++c)
            absSum[c] += std::fabs(double(lighting[std::size_t(k)][c]) *
                                   double(t[k * o.channels + (o.channels == 3 ? c : 0)]));
        for (int c = 0; c < 3; ++c) {
          const double ref = reference[v][c], got = img.at(x, y)[c];
          const double err = std::fabs(got - ref), mag = scale[c] * absSum[c];
          if (!(err <= tolerance * mag)) {
            ADD_FAILURE() << "pixel " << x << "," << y << " channel " << c << ": GL " << got
                          << " vs " << ref << " (tolerance " << tolerance * mag << ")";
            return e;
          }
          e.maxRelToAbsSum = std::max(e.maxRelToAbsSum, err / mag);
          e.maxRelToValue = std::max(e.maxRelToValue, err / std::fabs(ref));
        }
      }
    return e;
  }
};

// GL vs PrtScene::relight: float sums in the vertex program vs double on the CPU.
TEST_F(PrtShadingTest, MatchesCpuRelightAtOrders2358MonoAndRgb) {
  for (int order : {2, 3, 5, 8}) {
    for (int channels : {1, 3}) {
      for (auto storage : {bake::TransferStorage::kFloat32, bake::TransferStorage::kFloat16}) {
        if (storage == bake::TransferStorage::kFloat16 && order != 5) continue;
        SCOPED_TRACE("order " + std::to_string(order) + ", channels " + std::to_string(channels));
        std::string bytes;
        const runtime::PrtScene scene = sceneOf(
            gridObject(order, channels, storage, channels == 3, unsigned(order * 10 + channels)),
            &bytes);
        auto lighting = runtime::Lighting::Builder()
                            .radiance(order, randomRadiance(order, unsigned(order)))
                            .build();
        ASSERT_TRUE(lighting);
        std::vector<glm::vec3> coeffs;
        lighting->inObjectFrame(glm::dmat3(1.0), order, &coeffs);
        std::vector<glm::vec3> cpu;
        scene.relight(0, coeffs, &cpu);
        const std::vector<glm::dvec3> ref(cpu.begin(), cpu.end());
        const Errors e = drawAndCompare(scene, coeffs, ref, 1e-5);
        std::printf("[ prt ] order %d %s %s: max |GL-CPU| / sum|L T| = %.3g, / |B| = %.3g\n", order,
                    channels == 3 ? "rgb " : "mono",
                    storage == bake::TransferStorage::kFloat16 ? "f16" : "f32", e.maxRelToAbsSum,
                    e.maxRelToValue);
      }
    }
  }
}

// Lighting order below the object's: the terms past it are zero (truncation), as on the CPU.
TEST_F(PrtShadingTest, LowerOrderLightingTruncates) {
  std::string bytes;
  const runtime::PrtScene scene =
      sceneOf(gridObject(5, 3, bake::TransferStorage::kFloat32, true, 7), &bytes);
  auto lighting = runtime::Lighting::Builder().radiance(3, randomRadiance(3, 3)).build();
  ASSERT_TRUE(lighting);
  std::vector<glm::vec3> coeffs3, coeffs5;
  lighting->inObjectFrame(glm::dmat3(1.0), 3, &coeffs3);
  lighting->inObjectFrame(glm::dmat3(1.0), 5, &coeffs5);  // zero-padded
  std::vector<glm::vec3> cpu;
  scene.relight(0, coeffs5, &cpu);
  drawAndCompare(scene, coeffs3, std::vector<glm::dvec3>(cpu.begin(), cpu.end()), 1e-5);
}

glm::dmat3 axisRotation(double deg, glm::dvec3 axis) {
  return glm::dmat3(glm::rotate(glm::dmat4(1.0), glm::radians(deg), glm::normalize(axis)));
}

// An environment rotated by R (Lighting's rotation) seen by an object rotated by W since its bake:
// the object-frame radiance is L_map(Rᵀ W ω). Its coefficients are re-projected here by
// Gauss–Legendre × uniform-φ quadrature (exact for the band limit), independent of ShRotation.
TEST_F(PrtShadingTest, RotatedLightingAndObjectMatchQuadrature) {
  constexpr int kOrder = 8;
  const glm::dmat3 r = axisRotation(37, {0.3, 1, -0.2}), w = axisRotation(-71, {1, 0.4, 0.5});
  const std::vector<glm::dvec3> map = randomRadiance(kOrder, 11);
  const int n = core::shCount(kOrder);

  // 24-point Gauss–Legendre nodes on [−1, 1] by Newton on P_24.
  constexpr int kNodes = 24, kPhi = 48;
  std::vector<double> z(kNodes), wt(kNodes);
  for (int i = 0; i < kNodes; ++i) {
    double x = std::cos(3.14159265358979323846 * (i + 0.75) / (kNodes + 0.5)), dp = 0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = x;
      for (int k = 2; k <= kNodes; ++k) {
        const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = kNodes * (x * p1 - p0) / (x * x - 1);
      const double dx = p1 / dp;
      x -= dx;
      if (std::fabs(dx) < 1e-16) break;
    }
    z[std::size_t(i)] = x;
    wt[std::size_t(i)] = 2 / ((1 - x * x) * dp * dp);
  }
  std::vector<glm::dvec3> objectFrame(std::size_t(n), glm::dvec3(0.0));
  std::vector<double> yo(static_cast<std::size_t>(n)), ym(static_cast<std::size_t>(n));
  const glm::dmat3 mapFromObject = glm::transpose(r) * w;
  for (int i = 0; i < kNodes; ++i)
    for (int j = 0; j < kPhi; ++j) {
      const double phi = 2 * 3.14159265358979323846 * (j + 0.5) / kPhi,
                   s = std::sqrt(1 - z[i] * z[i]);
      const glm::dvec3 d(s * std::cos(phi), s * std::sin(phi), z[std::size_t(i)]);
      core::shEvaluate(kOrder, d, yo.data());
      core::shEvaluate(kOrder, mapFromObject * d, ym.data());
      glm::dvec3 radiance(0.0);
      for (int k = 0; k < n; ++k) radiance += map[std::size_t(k)] * ym[std::size_t(k)];
      const double weight = wt[std::size_t(i)] * 2 * 3.14159265358979323846 / kPhi;
      for (int k = 0; k < n; ++k)
        objectFrame[std::size_t(k)] += radiance * yo[std::size_t(k)] * weight;
    }

  auto lighting = runtime::Lighting::Builder().radiance(kOrder, map).rotation(r).build();
  ASSERT_TRUE(lighting);
  std::vector<glm::vec3> coeffs;
  lighting->inObjectFrame(w, kOrder, &coeffs);
  for (int channels : {1, 3}) {
    std::string bytes;
    const runtime::PrtScene scene =
        sceneOf(gridObject(kOrder, channels, bake::TransferStorage::kFloat32, false, 5), &bytes);
    const runtime::PrtObject& o = scene.object(0);
    std::vector<glm::dvec3> ref(o.vertexCount());
    for (std::size_t v = 0; v < o.vertexCount(); ++v) {
      glm::dvec3 b(0.0);
      for (int k = 0; k < n; ++k)
        for (int c = 0; c < 3; ++c)
          b[c] += objectFrame[std::size_t(k)][c] *
                  o.transfer[(v * std::size_t(n) + std::size_t(k)) * std::size_t(channels) +
                             std::size_t(channels == 3 ? c : 0)];
      ref[v] = b * glm::dvec3(o.outputScale());
    }
    // Float lighting coefficients (rounded once) plus float sums: still ~1e-5.
    const Errors e = drawAndCompare(scene, coeffs, ref, 2e-5);
    std::printf(
        "[ prt ] rotated order 8 %s vs quadrature: max err / sum|L T| = %.3g, / |B| = %.3g\n",
        channels == 3 ? "rgb" : "mono", e.maxRelToAbsSum, e.maxRelToValue);
  }
}

TEST_F(PrtShadingTest, TrianglesInterpolateVertexRadiance) {
  // A full-screen quad, T = 1, 2, 3, 4 at its corners, order 1: B is linear on each triangle,
  // T = 2 + x/2 + y/2 on (0,1,2) (below the diagonal) and T = 2 − x/2 + 3y/2 on (0,2,3).
  runtime::PrtObject o;
  o.name = "quad";
  o.order = 1;
  o.channels = 1;
  o.albedoInTransfer = true;
  o.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  o.normals.assign(4, glm::vec3(0, 0, 1));
  o.indices = {0, 1, 2, 0, 2, 3};
  o.transfer = {1.0f, 2.0f, 3.0f, 4.0f};
  auto buffers = gl::PrtMeshBuffers::create(o);
  ASSERT_TRUE(buffers) << buffers.status().message();
  auto shading = gl::PrtShading::create();
  ASSERT_TRUE(shading);
  ASSERT_TRUE(shading->setLighting({glm::vec3(0.5f, 1.0f, 2.0f)}));
  auto fb = gl::Framebuffer::create(64, 64);
  ASSERT_TRUE(fb);
  fb->clear(glm::vec4(0.0f));
  shading->draw(*buffers, glm::dmat4(1.0));
  const gl::RgbaImage img = fb->readColor();
  const struct {
    int x, y;
    double t;
  } probes[] = {{48, 40, 2.125}, {16, 20, 2.78125}};
  for (const auto& p : probes) {
    const float* px = img.at(p.x, p.y);
    EXPECT_NEAR(px[0], 0.5 * p.t, 1e-5) << p.x << "," << p.y;
    EXPECT_NEAR(px[1], 1.0 * p.t, 1e-5) << p.x << "," << p.y;
    EXPECT_NEAR(px[2], 2.0 * p.t, 1e-5) << p.x << "," << p.y;
  }
}

TEST_F(PrtShadingTest, CreateAndSetLightingValidate) {
  runtime::PrtObject o;
  o.name = "bad";
  o.order = 2;
  o.channels = 1;
  o.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  o.normals.assign(3, glm::vec3(0, 0, 1));
  o.indices = {0, 1, 2};
  o.transfer.assign(12, 0.1f);
  ASSERT_TRUE(gl::PrtMeshBuffers::create(o));
  auto expectInvalid = [](const runtime::PrtObject& bad, const char* what) {
    auto r = gl::PrtMeshBuffers::create(bad);
    ASSERT_FALSE(r) << what;
    EXPECT_EQ(r.status().exitCode(), 3) << what;
    EXPECT_NE(r.status().message().find("'bad'"), std::string::npos) << r.status().message();
  };
  runtime::PrtObject b = o;
  b.transfer.pop_back();
  expectInvalid(b, "short transfer");
  b = o;
  b.order = 9;
  expectInvalid(b, "order 9");
  b = o;
  b.channels = 2;
  expectInvalid(b, "2 channels");
  b = o;
  b.indices = {0, 1, 3};
  expectInvalid(b, "index out of range");
  b = o;
  b.indices = {0, 1};
  expectInvalid(b, "index count");
  b = o;
  b.transfer[5] = std::nanf("");
  expectInvalid(b, "NaN transfer");

  auto shading = gl::PrtShading::create();
  ASSERT_TRUE(shading);
  EXPECT_FALSE(shading->setLighting(std::vector<glm::vec3>(10)));
  EXPECT_FALSE(shading->setLighting(std::vector<glm::vec3>(81)));
  EXPECT_FALSE(shading->setLighting({}));
  EXPECT_FALSE(shading->setLighting({glm::vec3(INFINITY)}));
  EXPECT_TRUE(shading->setLighting(std::vector<glm::vec3>(64)));
}

}  // namespace
}  // namespace penumbra
