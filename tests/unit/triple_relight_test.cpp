// The glossy triple product against brute force: with every lighting term, every visibility and
// BRDF coefficient kept (float storage), B equals the per-vertex sum over cube texels of
// L·V·ρ̃ computed here in long double from the BRDF models, the texel directions and solid angles
// (same discretization, nearest table entries); error against the number of terms; thread counts.
#include <penumbra/core/brdf_table.h>
#include <penumbra/core/environment.h>
#include <penumbra/core/glossy_brdf.h>
#include <penumbra/core/haar_rows.h>
#include <penumbra/core/job_system.h>
#include <penumbra/core/wavelet_cube.h>
#include <penumbra/runtime/triple_relight.h>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <cmath>
#include <cstring>
#include <iostream>
#include <random>
#include <vector>

namespace {

using namespace penumbra;

// A sky with a small, very bright sun and a smooth gradient, as texel radiance (6N² RGB).
core::EnvironmentMap sharpSky(int n) {
  core::EnvironmentMap env;
  env.kind = core::EnvironmentMap::Kind::kCube;
  const glm::dvec3 sun = glm::normalize(glm::dvec3(0.4, 0.8, 0.3));
  for (int f = 0; f < 6; ++f) {
    env.faces[f].width = env.faces[f].height = n;
    env.faces[f].rgb.resize(std::size_t(n) * n * 3);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const glm::dvec3 d = core::cubeTexelDirection(static_cast<core::CubeFace>(f), n, i, j);
        const double sky = 0.3 + 0.2 * d.y;
        const double s = glm::dot(d, sun) > std::cos(0.15) ? 200.0 : 0.0;
        float* p = &env.faces[f].rgb[(std::size_t(j) * n + i) * 3];
        p[0] = float(sky + s);
        p[1] = float(sky * 0.9 + s * 0.95);
        p[2] = float(sky * 1.2 + s * 0.8);
      }
  }
  return env;
}

struct Vertex {
  glm::vec3 position, normal;
};

// Visibility in texels: 0 below the horizon, blocked by a few random caps above it.
std::vector<float> visibilityTexels(int n, const glm::dvec3& normal, std::mt19937& rng) {
  const std::size_t m = core::cubeWaveletCount(n);
  std::vector<float> v(m, 0.0f);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<glm::dvec3> caps;
  const int count = int(rng() % 4);
  for (int c = 0; c < count; ++c)
    caps.push_back(glm::normalize(glm::dvec3(u(rng), u(rng), u(rng))));
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const glm::dvec3 d = core::cubeTexelDirection(static_cast<core::CubeFace>(f), n, i, j);
        if (glm::dot(d, normal) <= 0.0) continue;
        bool blocked = false;
        for (const glm::dvec3& c : caps) blocked = blocked || glm::dot(c, d) > 0.85;
        v[std::size_t(f) * n * n + std::size_t(j) * n + i] = blocked ? 0.0f : 1.0f;
      }
  return v;
}

struct Fixture {
  int n;
  core::BrdfTableLayout layout;
  std::vector<core::BrdfLobe> lobes;
  std::vector<core::BrdfTable> tables;
  std::vector<glm::vec3> positions, normals;
  std::vector<std::vector<float>> visTexels;
  core::HaarRows visibility;
  core::EnvironmentMap sky;

  Fixture(int faceSize, std::size_t vertices, bool quantize, std::size_t visTerms = 0,
          std::size_t brdfTerms = 0)
      : n(faceSize) {
    layout.faceSize = n;
    layout.normalFaceSize = 2;
    layout.viewFaceSize = 2;
    core::BrdfLobe diffuse;
    diffuse.model = core::BrdfModel::kLambert;
    diffuse.tint = glm::vec3(0.6f, 0.4f, 0.3f);
    core::BrdfLobe phong;
    phong.model = core::BrdfModel::kBlinnPhong;
    phong.exponent = 40.0f;
    phong.tint = glm::vec3(0.2f);
    core::BrdfLobe ggx;
    ggx.model = core::BrdfModel::kGgx;
    ggx.roughness = 0.3f;
    ggx.f0 = 0.04f;
    ggx.tint = glm::vec3(1.0f, 0.9f, 0.8f);
    lobes = {diffuse, phong, ggx};
    core::HaarRowsOptions o;
    o.quantize = quantize;
    o.maxTerms = brdfTerms;
    for (const core::BrdfLobe& l : lobes) {
      core::Expected<core::BrdfTable> t = core::buildBrdfTable(l, layout, o);
      EXPECT_TRUE(t) << t.status().message();
      tables.push_back(std::move(*t));
    }
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    core::HaarRowsOptions vo;
    vo.quantize = quantize;
    vo.maxTerms = visTerms;
    core::HaarRowsBuilder b(n, vo);
    for (std::size_t v = 0; v < vertices; ++v) {
      glm::vec3 nrm(u(rng), u(rng), u(rng));
      nrm = glm::normalize(nrm + glm::vec3(0.0f, 0.01f, 0.0f));
      positions.emplace_back(u(rng), u(rng), u(rng));
      normals.push_back(nrm);
      visTexels.push_back(visibilityTexels(n, glm::dvec3(nrm), rng));
      b.addTexelRow(visTexels.back().data());
    }
    visibility = std::move(*b.build());
    sky = sharpSky(n);
  }

  // The same texel rows and lobes, re-stored keeping the largest `visTerms` visibility and
  // `brdfTerms` BRDF coefficients per row (0: all).
  void restore(std::size_t visTerms, std::size_t brdfTerms) {
    core::HaarRowsOptions o;
    o.quantize = false;
    o.maxTerms = brdfTerms;
    tables.clear();
    for (const core::BrdfLobe& l : lobes)
      tables.push_back(std::move(*core::buildBrdfTable(l, layout, o)));
    o.maxTerms = visTerms;
    core::HaarRowsBuilder b(n, o);
    for (const std::vector<float>& row : visTexels) b.addTexelRow(row.data());
    visibility = std::move(*b.build());
  }

  // Σ_t L·V·ρ̃ over texels in long double, with the nearest entries picked here.
  std::vector<double> bruteForce(const glm::vec3& eye) const {
    std::vector<double> out(3 * positions.size(), 0.0);
    const std::size_t faceN = std::size_t(n) * n;
    for (std::size_t v = 0; v < positions.size(); ++v) {
      const glm::dvec3 ns = core::cubeSlotDirection(core::cubeSlotOf(glm::dvec3(normals[v]), 2), 2);
      const glm::dvec3 vs = core::cubeSlotDirection(
          core::cubeSlotOf(glm::normalize(glm::dvec3(eye - positions[v])), 2), 2);
      long double acc[3] = {0, 0, 0};
      for (int f = 0; f < 6; ++f)
        for (int j = 0; j < n; ++j)
          for (int i = 0; i < n; ++i) {
            const std::size_t t = f * faceN + std::size_t(j) * n + i;
            const float vis = visTexels[v][t];
            if (vis == 0.0f) continue;
            const glm::dvec3 w = core::cubeTexelDirection(static_cast<core::CubeFace>(f), n, i, j);
            const double cosine = glm::dot(ns, w);
            if (cosine <= 0.0) continue;
            const double dOmega = core::cubeTexelSolidAngle(n, i, j);
            const float* L = &sky.faces[f].rgb[(std::size_t(j) * n + i) * 3];
            for (const core::BrdfLobe& l : lobes) {
              const glm::dvec3 view = l.viewDependent() ? vs : ns;
              const long double rho =
                  (long double)core::evaluateBrdf(l, ns, w, view) * cosine * dOmega * vis;
              for (int c = 0; c < 3; ++c) acc[c] += (long double)L[c] * l.tint[c] * rho;
            }
          }
      for (int c = 0; c < 3; ++c) out[3 * v + c] = double(acc[c]);
    }
    return out;
  }
};

std::vector<std::uint32_t> allTerms(int n) {
  std::vector<std::uint32_t> t(core::cubeWaveletCount(n));
  for (std::size_t j = 0; j < t.size(); ++j) t[j] = std::uint32_t(j);
  return t;
}

double relativeL2(const std::vector<float>& a, const std::vector<double>& ref) {
  double num = 0, den = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    num += (a[i] - ref[i]) * (a[i] - ref[i]);
    den += ref[i] * ref[i];
  }
  return std::sqrt(num / den);
}

TEST(TripleRelight, AllTermsEqualTheBruteForceTexelSum) {
  for (int n : {4, 8, 16}) {
    Fixture fx(n, 120, /*quantize=*/false);
    runtime::TripleRelighter r(core::viewOf(fx.visibility), runtime::tripleMaterialOf(fx.tables),
                               fx.positions, fx.normals);
    ASSERT_TRUE(r.setLighting(fx.sky));
    for (const glm::vec3 eye : {glm::vec3(0.0f, 0.5f, 4.0f), glm::vec3(-3.0f, -2.0f, 1.0f)}) {
      std::vector<float> out(3 * fx.positions.size());
      const runtime::TripleFrameStats s = r.relightTerms(allTerms(n), eye, out.data());
      EXPECT_EQ(s.terms, core::cubeWaveletCount(n));
      const std::vector<double> ref = fx.bruteForce(eye);
      double worst = 0;
      std::size_t lit = 0;
      for (std::size_t i = 0; i < out.size(); ++i) {
        if (ref[i] == 0.0) {
          EXPECT_NEAR(out[i], 0.0, 1e-6) << i;
          continue;
        }
        ++lit;
        worst = std::max(worst, std::abs(out[i] - ref[i]) / std::abs(ref[i]));
      }
      EXPECT_GT(lit, out.size() / 2);
      EXPECT_LT(worst, 1e-5) << "N = " << n << ": worst relative error " << worst;
      std::cout << "N = " << n << ": worst relative error against the texel sum " << worst << "\n";
    }
  }
}

TEST(TripleRelight, ErrorDoesNotIncreaseWithLightingTerms) {
  const int n = 16;
  Fixture fx(n, 300, /*quantize=*/false);
  runtime::TripleRelighter r(core::viewOf(fx.visibility), runtime::tripleMaterialOf(fx.tables),
                             fx.positions, fx.normals);
  ASSERT_TRUE(r.setLighting(fx.sky));
  const glm::vec3 eye(0.0f, 1.0f, 5.0f);
  std::vector<float> exact(3 * fx.positions.size()), out(exact.size());
  r.relightTerms(allTerms(n), eye, exact.data());
  std::vector<double> ref(exact.begin(), exact.end());
  double previous = 1e30;
  for (std::size_t k : {1, 3, 10, 30, 100, 300, 1000, 1536}) {
    runtime::TripleRelightOptions o;
    o.terms = k;
    r.relight(o, eye, out.data());
    const double e = relativeL2(out, ref);
    EXPECT_LE(e, previous * (1 + 1e-9) + 1e-7) << k << " terms";
    previous = e;
  }
  EXPECT_LT(previous, 1e-6);
}

TEST(TripleRelight, ErrorDoesNotIncreaseWithVisibilityAndBrdfTerms) {
  const int n = 16;
  Fixture fx(n, 120, false);
  const glm::vec3 eye(1.0f, 2.0f, 3.0f);
  std::vector<float> exact(3 * fx.positions.size()), out(exact.size());
  {
    runtime::TripleRelighter r(core::viewOf(fx.visibility), runtime::tripleMaterialOf(fx.tables),
                               fx.positions, fx.normals);
    ASSERT_TRUE(r.setLighting(fx.sky));
    r.relightTerms(allTerms(n), eye, exact.data());
  }
  const std::vector<double> ref(exact.begin(), exact.end());
  for (int which = 0; which < 2; ++which) {
    double previous = 1e30;
    for (std::size_t m : {8, 64, 512, 1536}) {
      fx.restore(which == 0 ? m : 0, which == 1 ? m : 0);
      runtime::TripleRelighter r(core::viewOf(fx.visibility), runtime::tripleMaterialOf(fx.tables),
                                 fx.positions, fx.normals);
      ASSERT_TRUE(r.setLighting(fx.sky));
      r.relightTerms(allTerms(n), eye, out.data());
      const double e = relativeL2(out, ref);
      EXPECT_LE(e, previous * (1 + 1e-9) + 1e-7) << (which == 0 ? "visibility " : "BRDF ") << m;
      previous = e;
    }
    EXPECT_LT(previous, 1e-6);
  }
}

TEST(TripleRelight, QuantizedStorageStaysClose) {
  const int n = 16;
  Fixture exact(n, 200, false), q8(n, 200, true);
  const glm::vec3 eye(0.0f, 0.0f, 4.0f);
  std::vector<float> a(3 * 200), b(3 * 200);
  runtime::TripleRelighter ra(core::viewOf(exact.visibility),
                              runtime::tripleMaterialOf(exact.tables), exact.positions,
                              exact.normals);
  runtime::TripleRelighter rb(core::viewOf(q8.visibility), runtime::tripleMaterialOf(q8.tables),
                              q8.positions, q8.normals);
  ASSERT_TRUE(ra.setLighting(exact.sky));
  ASSERT_TRUE(rb.setLighting(q8.sky));
  ra.relightTerms(allTerms(n), eye, a.data());
  rb.relightTerms(allTerms(n), eye, b.data());
  const double e = relativeL2(b, std::vector<double>(a.begin(), a.end()));
  EXPECT_GT(e, 0.0);   // quantization changed something
  EXPECT_LT(e, 0.02);  // 8 bits per (row, face) scale
  std::cout << "8-bit visibility and tables: relative L2 error " << e << "\n";
}

TEST(TripleRelight, HighlightFollowsTheView) {
  // A GGX-only material: moving the eye moves the highlight; a Lambert-only one does not change.
  const int n = 16;
  Fixture fx(n, 150, false);
  for (int lobe : {0, 2}) {
    std::vector<core::BrdfTable> one;
    one.push_back(fx.tables[std::size_t(lobe)]);
    runtime::TripleRelighter r(core::viewOf(fx.visibility), runtime::tripleMaterialOf(one),
                               fx.positions, fx.normals);
    ASSERT_TRUE(r.setLighting(fx.sky));
    std::vector<float> a(3 * 150), b(3 * 150);
    r.relightTerms(allTerms(n), glm::vec3(0, 0, 5), a.data());
    r.relightTerms(allTerms(n), glm::vec3(5, 0, 0), b.data());
    double diff = 0, norm = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      diff += std::abs(a[i] - b[i]);
      norm += std::abs(a[i]);
    }
    if (lobe == 0)
      EXPECT_EQ(diff, 0.0);
    else
      EXPECT_GT(diff, 0.1 * norm);
  }
}

TEST(TripleRelight, ByteIdenticalAtAnyThreadCount) {
  const int n = 16;
  Fixture fx(n, 700, true);
  std::vector<std::vector<float>> outs;
  for (int parts : {1, 2, 3, 8}) {
    runtime::TripleRelighter r(core::viewOf(fx.visibility), runtime::tripleMaterialOf(fx.tables),
                               fx.positions, fx.normals, nullptr, parts);
    ASSERT_TRUE(r.setLighting(fx.sky));
    std::vector<float> out(3 * 700);
    runtime::TripleRelightOptions o;
    o.terms = 100;
    r.relight(o, glm::vec3(0.5f, 1.0f, 3.0f), out.data());
    outs.push_back(out);
  }
  for (std::size_t k = 1; k < outs.size(); ++k)
    EXPECT_EQ(std::memcmp(outs[0].data(), outs[k].data(), outs[0].size() * sizeof(float)), 0) << k;
}

TEST(TripleRelight, InstructionSetsGiveIdenticalBytes) {
  const int n = 16;
  for (bool quantize : {true, false}) {
    Fixture fx(n, 300, quantize);
    runtime::TripleRelighter r(core::viewOf(fx.visibility), runtime::tripleMaterialOf(fx.tables),
                               fx.positions, fx.normals);
    ASSERT_TRUE(r.setLighting(fx.sky));
    if (!r.setProductIsa(runtime::WaveletProductIsa::kAvx2Fma)) {
      GTEST_SKIP() << "no AVX2 on this CPU";
    }
    runtime::TripleRelightOptions o;
    o.terms = 150;
    const glm::vec3 eye(0.3f, 2.0f, 3.0f);
    std::vector<float> a(3 * 300), b(3 * 300);
    r.relight(o, eye, a.data());
    ASSERT_TRUE(r.setProductIsa(runtime::WaveletProductIsa::kSse2));
    EXPECT_EQ(r.productIsa(), runtime::WaveletProductIsa::kSse2);
    r.relight(o, eye, b.data());
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)), 0) << quantize;
    double sum = 0;
    for (float x : a) sum += std::abs(x);
    EXPECT_GT(sum, 0.0);
  }
}

TEST(TripleRelight, InconsistentInputsAreNamed) {
  Fixture fx(8, 10, false);
  runtime::TripleMaterialView m = runtime::tripleMaterialOf(fx.tables);
  EXPECT_TRUE(runtime::checkTripleInputs(core::viewOf(fx.visibility), m, 10, 10));
  const core::Status s = runtime::checkTripleInputs(core::viewOf(fx.visibility), m, 9, 10);
  EXPECT_FALSE(s);
  EXPECT_NE(s.message().find("9 positions"), std::string::npos) << s.message();
  m.tables[1].rows -= 1;
  const core::Status t = runtime::checkTripleInputs(core::viewOf(fx.visibility), m, 10, 10);
  EXPECT_NE(t.message().find("blinn-phong"), std::string::npos) << t.message();
  Fixture other(4, 10, false);
  const core::Status u = runtime::checkTripleInputs(core::viewOf(other.visibility),
                                                    runtime::tripleMaterialOf(fx.tables), 10, 10);
  EXPECT_NE(u.message().find("8-texel cube"), std::string::npos) << u.message();
}

}  // namespace
