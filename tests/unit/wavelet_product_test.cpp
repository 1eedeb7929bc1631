// The sparse light-major product against the dense texel-domain sum B = Σ_texels L·T computed here
// in double (no Haar involved), quantization error bounds, thread-count invariance, bad input.
#include <penumbra/core/environment.h>
#include <penumbra/core/wavelet_cube.h>
#include <penumbra/core/wavelet_sparse.h>
#include <penumbra/runtime/wavelet_relight.h>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <random>
#include <vector>

namespace {

using namespace penumbra;
using core::WaveletTransport;

struct Problem {
  int n = 0;
  std::size_t rows = 0;
  std::vector<float> t;       // rows × 6N², texel domain (mono)
  std::vector<float> albedo;  // rows × 3
  core::EnvironmentMap light;
};

core::EnvironmentMap randomCube(int n, unsigned seed, bool sun) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  core::EnvironmentMap m;
  m.kind = core::EnvironmentMap::Kind::kCube;
  for (auto& f : m.faces) {
    f = core::ImageRgb(n, n);
    for (float& v : f.rgb) v = u(rng);
  }
  if (sun) {  // a bright patch of up to 2×2 texels on +Y
    for (int j = std::min(1, n - 1); j < std::min(3, n); ++j)
      for (int i = n / 2; i < std::min(n, n / 2 + 2); ++i)
        m.faces[2].set(i, j, glm::vec3(500.0f, 450.0f, 400.0f));
  }
  return m;
}

// Dense B_c(v) = albedo_c(v) Σ_texels L_c(texel) T_v(texel), in long double.
std::vector<double> denseProduct(const Problem& p) {
  const std::size_t face = std::size_t(p.n) * p.n, lights = 6 * face;
  std::vector<double> out(p.rows * 3);
  for (std::size_t r = 0; r < p.rows; ++r) {
    long double acc[3] = {0, 0, 0};
    for (std::size_t x = 0; x < lights; ++x) {
      const float* l = &p.light.faces[x / face].rgb[(x % face) * 3];
      const long double t = p.t[r * lights + x];
      for (int c = 0; c < 3; ++c) acc[c] += t * l[c];
    }
    for (int c = 0; c < 3; ++c) out[3 * r + c] = double(acc[c] * p.albedo[3 * r + c]);
  }
  return out;
}

Problem randomSparse(int n, std::size_t rows, unsigned seed) {
  Problem p;
  p.n = n;
  p.rows = rows;
  const std::size_t lights = core::cubeWaveletCount(n);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  p.t.assign(rows * lights, 0.0f);
  for (float& v : p.t)
    if (u(rng) < 0.1f) v = u(rng);
  p.albedo.resize(rows * 3);
  for (float& a : p.albedo) a = 0.2f + 0.8f * u(rng);
  p.light = randomCube(n, seed + 1, true);
  return p;
}

// Unshadowed diffuse transport with ρ = 1: max(n·ω, 0)·ΔΩ/π; with occluders, random rectangles of
// texels on random faces are blacked out (a shadowed-like row).
Problem cosineRows(int n, std::size_t rows, unsigned seed, int occluders) {
  Problem p;
  p.n = n;
  p.rows = rows;
  const std::size_t face = std::size_t(n) * n, lights = 6 * face;
  std::vector<glm::dvec3> dir(lights);
  std::vector<double> omega(lights);
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        dir[f * face + std::size_t(j) * n + i] =
            core::cubeTexelDirection(core::CubeFace(f), n, i, j);
        omega[f * face + std::size_t(j) * n + i] = core::cubeTexelSolidAngle(n, i, j);
      }
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_int_distribution<int> pick(0, n - 1), pf(0, 5);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  p.t.assign(rows * lights, 0.0f);
  for (std::size_t r = 0; r < rows; ++r) {
    const glm::dvec3 nrm = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
    float* row = &p.t[r * lights];
    for (std::size_t x = 0; x < lights; ++x)
      row[x] = float(std::max(glm::dot(nrm, dir[x]), 0.0) * omega[x] / M_PI);
    for (int o = 0; o < occluders; ++o) {
      const int f = pf(rng), i0 = pick(rng), j0 = pick(rng);
      const int i1 = std::min(n, i0 + 1 + pick(rng) / 2), j1 = std::min(n, j0 + 1 + pick(rng) / 2);
      for (int j = j0; j < j1; ++j)
        for (int i = i0; i < i1; ++i) row[f * face + std::size_t(j) * n + i] = 0.0f;
    }
  }
  p.albedo.resize(rows * 3);
  for (float& a : p.albedo) a = 0.2f + 0.8f * u(rng);
  p.light = randomCube(n, seed + 1, true);
  return p;
}

WaveletTransport build(const Problem& p, bool quantize, float threshold = 0.0f) {
  core::WaveletBuildOptions o;
  o.quantize = quantize;
  o.dropThreshold = threshold;
  auto t = core::buildWaveletTransport(p.t.data(), p.rows, p.n, o, p.albedo.data());
  EXPECT_TRUE(t) << t.status().message();
  return std::move(t.value());
}

std::vector<std::uint32_t> allTerms(int n) {
  std::vector<std::uint32_t> all(core::cubeWaveletCount(n));
  std::iota(all.begin(), all.end(), 0u);
  return all;
}

std::vector<float> relightAll(const WaveletTransport& t, const core::EnvironmentMap& light,
                              int threads) {
  runtime::WaveletRelighter r(t, threads);
  EXPECT_TRUE(r.setLighting(light));
  std::vector<float> out(std::size_t(t.rows) * 3, -1.0f);
  r.relightTerms(allTerms(t.faceSize), out.data());
  return out;
}

// ρ_c Σ_j |L̃_jc|·|T̃_j| per value: the scale of float rounding in a product summed in the Haar
// domain, where terms cancel (transforms in double).
std::vector<double> roundingScale(const Problem& p) {
  const std::size_t face = std::size_t(p.n) * p.n, lights = 6 * face;
  std::vector<double> l[3];
  for (int c = 0; c < 3; ++c) {
    l[c].resize(lights);
    for (std::size_t x = 0; x < lights; ++x)
      l[c][x] = p.light.faces[x / face].rgb[(x % face) * 3 + c];
    core::cubeHaarForward(l[c].data(), p.n);
  }
  std::vector<double> out(p.rows * 3), row(lights);
  for (std::size_t r = 0; r < p.rows; ++r) {
    std::copy(p.t.begin() + std::ptrdiff_t(r * lights),
              p.t.begin() + std::ptrdiff_t((r + 1) * lights), row.begin());
    core::cubeHaarForward(row.data(), p.n);
    for (int c = 0; c < 3; ++c) {
      double acc = 0;
      for (std::size_t j = 0; j < lights; ++j) acc += std::fabs(l[c][j] * row[j]);
      out[3 * r + c] = acc * p.albedo[3 * r + c];
    }
  }
  return out;
}

// |got − ref| <= tol·|ref| + 1e-6·(rounding scale): float sums of a few hundred terms each up to
// the size of the scale.
void expectMatchesDense(const std::vector<float>& got, const std::vector<double>& ref,
                        const std::vector<double>& scale, double tol) {
  ASSERT_EQ(got.size(), ref.size());
  for (std::size_t i = 0; i < got.size(); ++i)
    ASSERT_NEAR(got[i], ref[i], tol * std::fabs(ref[i]) + 1e-6 * scale[i])
        << "value " << i << ", rounding scale " << scale[i];
}

TEST(WaveletProduct, AllTermsFloatEqualsDenseRandomSparse) {
  const Problem p = randomSparse(8, 600, 1);  // 3 blocks, the last partial
  const WaveletTransport t = build(p, false);
  EXPECT_FALSE(t.quantized);
  EXPECT_EQ(t.rows, 600u);
  EXPECT_EQ(t.blocks(), 3u);
  const std::vector<double> ref = denseProduct(p);
  expectMatchesDense(relightAll(t, p.light, 1), ref, roundingScale(p), 2e-5);
}

TEST(WaveletProduct, AllTermsFloatEqualsDenseUnshadowed) {
  const Problem p = cosineRows(16, 300, 2, 0);
  const WaveletTransport t = build(p, false);
  expectMatchesDense(relightAll(t, p.light, 2), denseProduct(p), roundingScale(p), 2e-5);
  // Constant unit radiance: B = ρ·E/π = ρ up to the cube's discretisation of the cosine.
  core::EnvironmentMap one = p.light;
  for (auto& f : one.faces) std::fill(f.rgb.begin(), f.rgb.end(), 1.0f);
  const std::vector<float> b = relightAll(t, one, 1);
  for (std::size_t i = 0; i < b.size(); ++i) ASSERT_NEAR(b[i] / p.albedo[i], 1.0, 5e-3) << i;
}

TEST(WaveletProduct, IdenticalAtAnyThreadCount) {
  const Problem p = cosineRows(8, 256 * 140 + 17, 3, 3);  // 141 blocks: several tiles of 64
  const WaveletTransport t = build(p, true);
  const std::vector<float> one = relightAll(t, p.light, 1);
  for (int threads : {2, 3, 8}) {
    const std::vector<float> many = relightAll(t, p.light, threads);
    ASSERT_EQ(0, std::memcmp(one.data(), many.data(), one.size() * sizeof(float))) << threads;
  }
}

TEST(WaveletProduct, LayoutIsTwoBytesPerNonZero) {
  const Problem p = cosineRows(8, 700, 4, 4);
  const WaveletTransport t = build(p, true, 1e-6f);
  static_assert(sizeof(t.rowInBlock[0]) == 1 && sizeof(t.qvalue[0]) == 1, "separate byte arrays");
  EXPECT_EQ(t.qvalue.size(), t.nonZeros());
  EXPECT_TRUE(t.fvalue.empty());
  EXPECT_EQ(t.bytesPerNonZero(), 2u);
  EXPECT_GT(t.density(), 0.0);
  EXPECT_LT(t.density(), 1.0);
  EXPECT_EQ(t.matrixBytes(), 2 * t.nonZeros() + 16 * t.runs() + 16 + 8 * t.lights());
  // Light-major and sorted: runs of a light in increasing block order, rows increasing in a run,
  // no stored zero.
  for (std::size_t j = 0; j < t.lights(); ++j)
    for (std::uint64_t h = t.lightRunBegin[j]; h < t.lightRunBegin[j + 1]; ++h) {
      if (h > t.lightRunBegin[j]) {
        ASSERT_LT(t.runBlock[h - 1], t.runBlock[h]);
      }
      ASSERT_LT(t.runNnzBegin[h], t.runNnzBegin[h + 1]);
      for (std::uint64_t e = t.runNnzBegin[h]; e < t.runNnzBegin[h + 1]; ++e) {
        ASSERT_NE(t.qvalue[e], 0);
        if (e > t.runNnzBegin[h]) {
          ASSERT_LT(t.rowInBlock[e - 1], t.rowInBlock[e]);
        }
      }
    }
}

TEST(WaveletProduct, QuantizedErrorWithinStoredScaleBound) {
  const Problem p = cosineRows(8, 520, 5, 2);
  const WaveletTransport q = build(p, true);
  const std::vector<double> ref = denseProduct(p);
  runtime::WaveletRelighter r(q, 2);
  ASSERT_TRUE(r.setLighting(p.light));
  const core::CubeWaveletsRgb& lw = r.lightingWavelets();
  std::vector<float> out(p.rows * 3);
  r.relightTerms(allTerms(p.n), out.data());
  // Per vertex: |ΔB_c| <= ρ_c Σ_j |L̃_jc|·scale(j, block)/2 (rounded and dropped values alike).
  std::vector<double> bound(p.rows * 3, 0.0);
  for (std::size_t j = 0; j < q.lights(); ++j)
    for (std::uint64_t h = q.lightRunBegin[j]; h < q.lightRunBegin[j + 1]; ++h)
      for (std::uint32_t rr = q.runBlock[h] * 256;
           rr < std::min<std::uint32_t>(q.rows, q.runBlock[h] * 256 + 256); ++rr) {
        const float l[3] = {lw.r[j], lw.g[j], lw.b[j]};
        for (int c = 0; c < 3; ++c)
          bound[3 * rr + c] += std::fabs(l[c]) * q.runScale[h] * 0.5 * p.albedo[3 * rr + c];
      }
  long double e2 = 0, r2 = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double err = std::fabs(out[i] - ref[i]);
    ASSERT_LE(err, bound[i] + 1e-5 * std::fabs(ref[i])) << i;
    e2 += err * err;
    r2 += ref[i] * ref[i];
  }
  const double rel = std::sqrt(double(e2 / r2));
  std::printf("8-bit quantized, all terms: relative L2 error %.4g\n", rel);
  EXPECT_LT(rel, 0.01);  // the bound is loose; the real error is far below it
}

TEST(WaveletProduct, ErrorFallsAsTermsGrow) {
  Problem p = cosineRows(16, 400, 6, 4);
  const WaveletTransport t = build(p, false);
  const std::vector<double> ref = denseProduct(p);
  runtime::WaveletRelighter r(t, 2);
  ASSERT_TRUE(r.setLighting(p.light));
  for (auto prio : {core::WaveletPriority::kUnweighted, core::WaveletPriority::kTransport,
                    core::WaveletPriority::kArea}) {
    double last = 1e30;
    for (std::size_t k : {1u, 10u, 30u, 100u, 300u, 1000u, 1536u}) {
      runtime::WaveletRelightOptions o;
      o.priority = prio;
      o.terms = k;
      std::vector<float> out(p.rows * 3);
      const runtime::WaveletFrameStats s = r.relight(o, out.data());
      EXPECT_EQ(s.terms, k);
      long double e2 = 0, r2 = 0;
      for (std::size_t i = 0; i < out.size(); ++i) {
        e2 += (out[i] - ref[i]) * (out[i] - ref[i]);
        r2 += ref[i] * ref[i];
      }
      const double err = std::sqrt(double(e2 / r2));
      EXPECT_LE(err, last * 1.001 + 1e-6) << "priority " << int(prio) << " terms " << k;
      last = err;
      if (k == 1536) {
        EXPECT_LT(err, 1e-5);
      }
    }
  }
}

TEST(WaveletProduct, StatsCountWhatIsRead) {
  // Sparse runs read index + value bytes; full 256-row runs skip their indices.
  for (const Problem& p : {randomSparse(4, 300, 7), cosineRows(4, 300, 7, 0)}) {
    const WaveletTransport t = build(p, true);
    runtime::WaveletRelighter r(t, 1);
    ASSERT_TRUE(r.setLighting(p.light));
    std::vector<float> out(p.rows * 3);
    const std::vector<std::uint32_t> terms = {0, 5, 17, 95};
    const runtime::WaveletFrameStats s = r.relightTerms(terms, out.data());
    std::uint64_t nnz = 0, bytes = 0;
    for (std::uint32_t j : terms)
      for (std::uint64_t h = t.lightRunBegin[j]; h < t.lightRunBegin[j + 1]; ++h) {
        const std::uint64_t c = t.runNnzBegin[h + 1] - t.runNnzBegin[h];
        nnz += c;
        bytes += (c == 256 ? c : 2 * c) + 16;
      }
    EXPECT_EQ(s.nonZerosTouched, nnz);
    EXPECT_EQ(s.bytesRead, bytes + 300 * 12);
    EXPECT_EQ(s.bytesWritten, 300u * 12);
    EXPECT_GE(s.productMilliseconds, 0.0);
  }
}

TEST(WaveletProduct, HysteresisHoldsTheSelectionUnderSmallChanges) {
  // Lighting perturbed by ±5% per coefficient: with a 25% margin no selected term can be displaced
  // (a newcomer gains at most 5%; a kept term loses at most 5% and has a 25% bonus: 0.95·1.25
  // > 1.05).
  const Problem p = cosineRows(8, 300, 9, 2);
  const WaveletTransport t = build(p, true);
  runtime::WaveletRelighter r(t, 1);
  ASSERT_TRUE(r.setLighting(p.light));
  core::CubeWaveletsRgb base = r.lightingWavelets();
  std::vector<float> out(p.rows * 3);
  runtime::WaveletRelightOptions o;
  o.terms = 100;
  o.priority = core::WaveletPriority::kArea;
  r.relight(o, out.data());
  const std::vector<std::uint32_t> first = r.selection();
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(0.95f, 1.05f);
  std::size_t changedWithout = 0;
  for (int frame = 0; frame < 20; ++frame) {
    core::CubeWaveletsRgb w = base;
    for (std::size_t j = 0; j < w.count(); ++j) {
      const float f = u(rng);
      w.r[j] *= f;
      w.g[j] *= f;
      w.b[j] *= f;
    }
    ASSERT_TRUE(r.setLightingWavelets(w));
    o.hysteresis = 0.25f;
    r.relight(o, out.data());
    EXPECT_EQ(r.selection(), first) << "frame " << frame;
    o.hysteresis = 0.0f;
    runtime::WaveletRelighter fresh(t, 1);
    ASSERT_TRUE(fresh.setLightingWavelets(w));
    fresh.relight(o, out.data());
    changedWithout += fresh.selection() != first;
  }
  std::printf("frames whose top-100 changed without hysteresis: %zu of 20\n", changedWithout);
  EXPECT_GT(changedWithout, 0u);  // the perturbation is large enough to pop terms
}

TEST(WaveletProduct, BadInput) {
  Problem p = randomSparse(2, 10, 8);
  p.t[5 * 24 + 3] = std::nanf("");
  core::WaveletBuildOptions o;
  auto t = core::buildWaveletTransport(p.t.data(), p.rows, 2, o);
  ASSERT_FALSE(t);
  EXPECT_EQ(t.status().errorClass(), core::ErrorClass::kInvalidInput);
  EXPECT_NE(t.status().message().find("row 5"), std::string::npos) << t.status().message();
  EXPECT_FALSE(core::buildWaveletTransport(p.t.data(), p.rows, 3, o));
  p.t[5 * 24 + 3] = 0.0f;
  const WaveletTransport ok = build(p, true);
  runtime::WaveletRelighter r(ok, 1);
  const core::Status s = r.setLighting(randomCube(4, 1, false));
  EXPECT_EQ(s.errorClass(), core::ErrorClass::kInvalidInput);
  EXPECT_NE(s.message().find("baked at 2"), std::string::npos) << s.message();
}

}  // namespace

// The AVX2 + FMA kernels and the SSE2 ones give the same bytes (wavelet_relight.h: same order per
// row, exact quantized products), on quantized transports with full and partial runs, a dropped
// threshold, float transport, top-k selections and all terms, at one and three parts.
TEST(WaveletProduct, InstructionSetsGiveIdenticalBytes) {
  if (!runtime::waveletProductIsaAvailable(runtime::WaveletProductIsa::kAvx2Fma))
    GTEST_SKIP() << "this CPU has no AVX2 + FMA: only the SSE2 kernels can run here";
  const Problem shadowed = cosineRows(16, 700, 11, 3);
  const Problem sparse = randomSparse(8, 600, 12);
  struct Case {
    const Problem* p;
    bool quantize;
    float threshold;
  };
  const Case cases[] = {{&shadowed, true, 0.0f},
                        {&shadowed, true, 1e-6f},
                        {&shadowed, false, 0.0f},
                        {&sparse, true, 0.0f},
                        {&sparse, false, 0.0f}};
  for (const Case& c : cases) {
    const WaveletTransport t = build(*c.p, c.quantize, c.threshold);
    for (int parts : {1, 3}) {
      runtime::WaveletRelighter a(t, parts), b(t, parts);
      ASSERT_TRUE(a.setProductIsa(runtime::WaveletProductIsa::kSse2));
      ASSERT_TRUE(b.setProductIsa(runtime::WaveletProductIsa::kAvx2Fma));
      ASSERT_TRUE(a.setLighting(c.p->light));
      ASSERT_TRUE(b.setLighting(c.p->light));
      for (std::size_t k : {std::size_t(10), std::size_t(200), std::size_t(0)}) {
        std::vector<float> outA(std::size_t(t.rows) * 3, -1.0f), outB(outA.size(), -2.0f);
        if (k == 0) {
          a.relightTerms(allTerms(t.faceSize), outA.data());
          b.relightTerms(allTerms(t.faceSize), outB.data());
        } else {
          runtime::WaveletRelightOptions o;
          o.terms = k;
          a.relight(o, outA.data());
          b.relight(o, outB.data());
          ASSERT_EQ(a.selection(), b.selection());
        }
        EXPECT_EQ(std::memcmp(outA.data(), outB.data(), outA.size() * sizeof(float)), 0)
            << "quantized " << c.quantize << " threshold " << c.threshold << " parts " << parts
            << " terms " << k;
        double sum = 0;
        for (float v : outA) sum += std::fabs(v);
        EXPECT_GT(sum, 0.0);  // a product that ran, not two untouched buffers
      }
    }
  }
}
