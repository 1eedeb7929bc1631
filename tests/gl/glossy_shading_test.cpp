// Glossy PRT on the GPU (gl::GlossyShading, glossy_transfer.vert) against the CPU reference
// (runtime::glossyTransferredRadiance + glossyExitRadiance in double), each vertex drawn as one
// pixel: orders 2 to 6, mono and RGB matrices, Phong and GGX lobes, whole matrices (t streamed
// per frame) and clustered PCA (reconstruction in the vertex program), a rotated bake frame, and
// the diffuse PRT term added through prt_transfer.glsl.
#include "gl_test_context.h"

#include <penumbra/bake/cpca.h>
#include <penumbra/core/sh.h>
#include <penumbra/core/sh_lobe.h>
#include <penumbra/gl/framebuffer.h>
#include <penumbra/gl/glossy_mesh_buffers.h>
#include <penumbra/gl/glossy_shading.h>
#include <penumbra/gl/prt_mesh_buffers.h>
#include <penumbra/runtime/glossy_transfer.h>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace penumbra {
namespace {

constexpr int kW = 24, kH = 16;  // one vertex per pixel
constexpr std::size_t kVertices = kW * kH;

struct Grid {
  std::vector<glm::vec3> positions, normals;
  std::vector<std::uint32_t> indices;
};

// Vertices at the pixel centres (NDC, identity camera) with normals spread over the front
// hemisphere, so the reflected directions cover many of the SH's signs.
Grid grid(unsigned seed) {
  Grid g;
  std::mt19937 rng(seed);
  std::normal_distribution<float> n01;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      g.positions.emplace_back(float((2.0 * x + 1) / kW - 1), float(1 - (2.0 * y + 1) / kH), 0.0f);
      glm::vec3 n(n01(rng), n01(rng), std::fabs(n01(rng)) + 0.3f);
      g.normals.push_back(glm::normalize(n));
    }
  for (std::uint32_t v = 0; v + 2 < kVertices; v += 3)
    g.indices.insert(g.indices.end(), {v, v + 1, v + 2});
  return g;
}

// Seeded matrices whose entries shrink with the band, as baked transfer does.
std::vector<float> randomMatrices(int order, int channels, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const int n2 = order * order;
  std::vector<float> m;
  // Smoothly varying over the vertices (a low-rank field plus noise) so CPCA has work to do.
  for (std::size_t v = 0; v < kVertices; ++v)
    for (int i = 0; i < n2; ++i)
      for (int j = 0; j < n2; ++j)
        for (int c = 0; c < channels; ++c) {
          const float decay = 1.0f / float(1 + core::shBand(i) + core::shBand(j));
          const float field = std::sin(0.05f * float(v) * float(1 + (i + j + c) % 5));
          m.push_back((i == j ? 0.5f : 0.0f) + decay * (0.3f * field + 0.05f * u(rng)));
        }
  return m;
}

std::vector<glm::vec3> randomLighting(int order, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  std::vector<glm::vec3> l(std::size_t(order * order));
  for (auto& c : l) c = glm::vec3(u(rng), u(rng), u(rng));
  l[0] = glm::vec3(2.0f, 1.6f, 1.2f);
  return l;
}

class GlossyShadingTest : public test::GlDrawTest {
 protected:
  // Draws the grid with `view` and compares every pixel with the CPU reference; returns the worst
  // |GL − CPU| / Σ_i |λ t_i Y_i|.
  double drawAndCompare(const runtime::GlossyTransferView& view, const Grid& g,
                        const std::vector<glm::vec3>& lighting, const glm::dmat3& bakeFromWorld,
                        const gl::PrtMeshBuffers* diffuse,
                        const std::vector<glm::dvec3>& diffuseRef) {
    gl::GlossyMeshSource src;
    src.name = "grid";
    src.positions = &g.positions[0].x;
    src.normals = &g.normals[0].x;
    src.vertices = kVertices;
    src.indices = g.indices.data();
    src.indexCount = g.indices.size();
    src.glossy = view;
    auto mesh = gl::GlossyMeshBuffers::create(src);
    EXPECT_TRUE(mesh) << mesh.status().message();
    auto shading = gl::GlossyShading::create();
    EXPECT_TRUE(shading) << shading.status().message();
    auto fb = gl::Framebuffer::create(kW, kH);
    if (!mesh || !shading || !fb) return 1e30;
    const std::size_t n2 = view.coefficients();
    std::vector<glm::vec3> projected, t(kVertices * n2);
    if (view.storage == runtime::GlossyStorage::kCpca) {
      projected.resize(std::size_t(view.clusters) * (view.vectors + 1) * n2);
      runtime::projectGlossyLighting(view, lighting.data(), projected.data());
      EXPECT_TRUE(mesh->updateProjected(projected.data(), projected.size()));
    }
    for (std::uint32_t v = 0; v < kVertices; ++v)
      runtime::glossyTransferredRadiance(view, v, lighting.data(), projected.data(), &t[v * n2]);
    if (view.storage == runtime::GlossyStorage::kMatrices) {
      EXPECT_TRUE(mesh->updateTransferred(t.data(), t.size()));
    }
    const std::vector<double> lobe = runtime::glossyLobe(view);
    const glm::dvec3 eye(0.3, -0.2, 3.0);
    EXPECT_TRUE(
        shading->setMaterial(lobe, glm::vec3(view.material.specular[0], view.material.specular[1],
                                             view.material.specular[2])));
    EXPECT_TRUE(shading->setLighting(lighting));
    shading->setCamera(glm::dmat4(1.0), glm::dmat4(1.0), eye);
    fb->clear(glm::vec4(-1000.0f));
    shading->drawPoints(*mesh, glm::dmat4(1.0), bakeFromWorld, diffuse);
    const gl::RgbaImage img = fb->readColor();
    double worst = 0;
    std::vector<double> y(n2);
    for (int py = 0; py < kH; ++py)
      for (int px = 0; px < kW; ++px) {
        const std::size_t v = std::size_t(py * kW + px);
        const glm::dvec3 p(g.positions[v]), n(g.normals[v]);
        const glm::dvec3 r =
            glm::normalize(bakeFromWorld * glm::reflect(-glm::normalize(eye - p), n));
        glm::dvec3 ref =
            runtime::glossyExitRadiance(view.order, lobe, &t[v * n2], r, view.material.specular);
        if (diffuse) ref += diffuseRef[v];
        core::shEvaluate(view.order, r, y.data());
        double mag = 0;
        for (std::size_t i = 0; i < n2; ++i)
          mag += std::fabs(lobe[std::size_t(core::shBand(int(i)))] * y[i]) *
                 glm::length(glm::dvec3(t[v * n2 + i]));
        if (diffuse) mag += glm::length(diffuseRef[v]);
        for (int c = 0; c < 3; ++c)
          worst = std::max(worst, std::fabs(img.at(px, py)[c] - ref[c]) / mag);
      }
    return worst;
  }
};

runtime::GlossyMaterial material(core::LobeKind lobe, float parameter) {
  runtime::GlossyMaterial m;
  m.lobe = lobe;
  m.parameter = parameter;
  m.specular[0] = 0.9f;
  m.specular[1] = 0.6f;
  m.specular[2] = 0.4f;
  return m;
}

runtime::GlossyTransferView matricesView(int order, int channels, const std::vector<float>& m,
                                         const runtime::GlossyMaterial& mat) {
  runtime::GlossyTransferView v;
  v.order = order;
  v.channels = channels;
  v.vertices = kVertices;
  v.storage = runtime::GlossyStorage::kMatrices;
  v.material = mat;
  v.matrices = m.data();
  return v;
}

TEST_F(GlossyShadingTest, WholeMatricesMatchTheCpuAtOrders2To6) {
  const Grid g = grid(1);
  const glm::dmat3 bake(glm::rotate(glm::dmat4(1.0), 0.8, glm::dvec3(0.2, 1.0, -0.4)));
  for (int order = 2; order <= 6; ++order)
    for (int channels : {1, 3}) {
      const std::vector<float> m = randomMatrices(order, channels, unsigned(order * 7 + channels));
      const auto mat = channels == 1 ? material(core::LobeKind::kPhong, 9.0f)
                                     : material(core::LobeKind::kGgx, 0.35f);
      const double e = drawAndCompare(matricesView(order, channels, m, mat), g,
                                      randomLighting(order, unsigned(order)), bake, nullptr, {});
      EXPECT_LT(e, 2e-6) << "order " << order << ", channels " << channels;
      std::printf("[ glossy ] matrices order %d %s: max |GL-CPU| / sum|lambda t Y| = %.3g\n", order,
                  channels == 3 ? "rgb " : "mono", e);
    }
}

TEST_F(GlossyShadingTest, ClusteredPcaReconstructionInTheVertexProgramMatchesTheCpu) {
  const Grid g = grid(2);
  for (int order : {3, 5, 6}) {
    const int channels = order == 5 ? 3 : 1;
    const std::vector<float> m = randomMatrices(order, channels, unsigned(order));
    const std::size_t d = std::size_t(order * order * order * order * channels);
    for (bake::CpcaWeights w : {bake::CpcaWeights::kFloat32, bake::CpcaWeights::kInt16}) {
      bake::CpcaSettings s;
      s.clusters = 7;
      s.vectors = 5;
      s.weights = w;
      auto c = bake::compressCpca(m.data(), kVertices, d, s);
      ASSERT_TRUE(c);
      runtime::GlossyTransferView v;
      v.order = order;
      v.channels = channels;
      v.vertices = kVertices;
      v.storage = runtime::GlossyStorage::kCpca;
      v.material = material(core::LobeKind::kPhong, 20.0f);
      v.clusters = std::uint32_t(c->clusters);
      v.vectors = std::uint32_t(c->vectors);
      v.clusterOf = c->clusterOf.data();
      v.basis = c->basis.data();
      if (w == bake::CpcaWeights::kInt16) {
        v.weightType = runtime::GlossyWeightType::kInt16;
        v.weightsInt16 = c->qweights.data();
        v.weightScale = c->weightScale.data();
      } else {
        v.weightsFloat32 = c->weights.data();
      }
      const double e = drawAndCompare(v, g, randomLighting(order, 5), glm::dmat3(1.0), nullptr, {});
      EXPECT_LT(e, 2e-6) << "order " << order;
      std::printf("[ glossy ] cpca order %d %s %s: max |GL-CPU| / sum|lambda t Y| = %.3g\n", order,
                  channels == 3 ? "rgb " : "mono",
                  w == bake::CpcaWeights::kInt16 ? "int16" : "f32  ", e);
    }
  }
}

TEST_F(GlossyShadingTest, DiffuseTransferIsAddedThroughPrtTransferGlsl) {
  const Grid g = grid(3);
  const int order = 4;
  std::vector<float> diffuse(kVertices * 16);
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(-0.1f, 0.1f);
  for (std::size_t k = 0; k < diffuse.size(); ++k)
    diffuse[k] = k % 16 == 0 ? 0.3f + u(rng) : u(rng);
  gl::PrtMeshSource ps;
  ps.name = "grid";
  ps.positions = &g.positions[0].x;
  ps.vertices = kVertices;
  ps.indices = g.indices.data();
  ps.indexCount = g.indices.size();
  ps.order = order;
  ps.channels = 1;
  ps.transfer = diffuse.data();
  ps.outputScale = glm::vec3(0.8f, 0.5f, 0.3f);
  auto prt = gl::PrtMeshBuffers::create(ps);
  ASSERT_TRUE(prt) << prt.status().message();
  const std::vector<glm::vec3> lighting = randomLighting(order, 4);
  std::vector<glm::dvec3> ref(kVertices, glm::dvec3(0.0));
  for (std::size_t v = 0; v < kVertices; ++v)
    for (int i = 0; i < 16; ++i)
      ref[v] += double(diffuse[v * 16 + std::size_t(i)]) * glm::dvec3(lighting[std::size_t(i)]) *
                glm::dvec3(ps.outputScale);
  const std::vector<float> m = randomMatrices(order, 1, 77);
  const double e = drawAndCompare(matricesView(order, 1, m, material(core::LobeKind::kPhong, 4.0f)),
                                  g, lighting, glm::dmat3(1.0), &*prt, ref);
  EXPECT_LT(e, 2e-6);
}

}  // namespace
}  // namespace penumbra
