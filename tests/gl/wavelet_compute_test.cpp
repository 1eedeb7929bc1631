// The GPU wavelet relight path (gl::WaveletComputeRelighter, an OpenGL 4.3 compute shader) against
// the CPU relighter (runtime::WaveletRelighter) and an exact double-precision sum taken here from
// the transport's arrays, on a baked teapot at two face sizes and on synthetic transports with
// full runs, quantized and float, for K = 1, 40, 200 and every term; the colour buffer drawn as a
// vertex attribute; and the refusals of bad transports and bad terms.
//
// The bound. Both paths form the same products p = v·c per (row, term): c is the CPU's factor
// (quantized: L̃·scale rounded to 17 significant bits, so v·c with an int8 v is exact; float: L̃,
// and v·c is correctly rounded, which GLSL requires of a multiply). They differ at most in the
// order and rounding of the m − 1 additions of a row's m products and in the final multiply by
// the albedo ρ, so with u = 2⁻²⁴ and S = Σ|p| (Higham's γ bound for any summation order, each
// path once):   |GPU − CPU| ≤ ρ · S · (2m + 2) · u   (+ 1e-30 for a device that flushes
// subnormals). Against the exact double sum E of v·L̃·scale: |GPU − E| ≤ ρ · S · ((m + 2) · u +
// 2⁻¹⁷) (the 2⁻¹⁷: the factor's rounding, quantized only). An IEEE device that sums in the CPU's
// order (the shader does) gives 0: the test reports how many colours are the CPU's exact bytes.
#include "gl_test_context.h"

#include <penumbra/bake/import.h>
#include <penumbra/bake/wavelet_bake.h>
#include <penumbra/core/wavelet_cube.h>
#include <penumbra/core/wavelet_select.h>
#include <penumbra/core/wavelet_sparse.h>
#include <penumbra/gl/framebuffer.h>
#include <penumbra/gl/program.h>
#include <penumbra/gl/wavelet_compute.h>
#include <penumbra/runtime/wavelet_relight.h>

#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "test_data.h"

namespace penumbra {
namespace {

constexpr double kU = 0x1p-24;

class WaveletComputeTest : public test::GlTest {
 protected:
  void SetUp() override {
    test::GlTest::SetUp();
    if (IsSkipped() || HasFatalFailure()) return;
    if (!gl::waveletComputeAvailable()) {
      if (test::ciRequiresGl()) FAIL() << "CI=true but the context has no OpenGL 4.3 compute";
      GTEST_SKIP() << "no OpenGL 4.3 compute shaders in " << context_->describe();
    }
  }
};

// Random lighting wavelets with a heavy tail (a few bright coefficients, as under a sun).
core::CubeWaveletsRgb randomLighting(int n, std::uint32_t seed) {
  core::CubeWaveletsRgb l;
  l.n = n;
  const std::size_t lights = core::cubeWaveletCount(n);
  std::mt19937 rng(seed);
  std::normal_distribution<float> g(0.0f, 1.0f);
  for (auto* ch : {&l.r, &l.g, &l.b}) {
    ch->resize(lights);
    for (float& v : *ch) v = g(rng) * std::exp(1.5f * g(rng));
  }
  return l;
}

std::vector<std::uint32_t> selectTerms(const core::CubeWaveletsRgb& l, std::size_t k) {
  if (k >= l.count()) {
    std::vector<std::uint32_t> all(l.count());
    std::iota(all.begin(), all.end(), 0u);
    return all;
  }
  const std::vector<float> area = core::cubeSupportTexels(l.n);
  std::vector<float> prio;
  core::waveletPriorities(l, core::WaveletPriority::kArea, area.data(), prio);
  return core::selectWaveletTerms(prio, k);
}

struct Agreement {
  std::size_t values = 0, identical = 0;
  double worstCpuRatio = 0;    // max |GPU − CPU| / (ρ·S·u)
  double worstExactRatio = 0;  // max |GPU − E| / (ρ·S·u)
};

// GPU against the CPU relighter and the exact sum, asserting both bounds of the header.
Agreement compare(const core::WaveletTransport& t, const core::CubeWaveletsRgb& l,
                  const std::vector<std::uint32_t>& terms, gl::WaveletComputeRelighter& gpu,
                  const std::string& what) {
  runtime::WaveletRelighter cpu(t, 2);
  EXPECT_TRUE(cpu.setLightingWavelets(l));
  std::vector<float> want(std::size_t(t.rows) * 3), got(want.size(), -1.0f);
  cpu.relightTerms(terms, want.data());
  const core::Status s = gpu.relight(terms, l);
  EXPECT_TRUE(s) << s.message();
  const core::Status r = gpu.readColors(got.data(), got.size());
  EXPECT_TRUE(r) << r.message();

  // E, S and m from the arrays, in double.
  std::vector<double> exact(want.size(), 0.0), absSum(want.size(), 0.0);
  std::vector<int> count(t.rows, 0);
  for (std::uint32_t j : terms) {
    const double c[3] = {l.r[j], l.g[j], l.b[j]};
    for (std::uint64_t h = t.lightRunBegin[j]; h < t.lightRunBegin[j + 1]; ++h)
      for (std::uint64_t e = t.runNnzBegin[h]; e < t.runNnzBegin[h + 1]; ++e) {
        const std::size_t v = std::size_t(t.runBlock[h]) * 256 + t.rowInBlock[e];
        const double value =
            t.quantized ? double(t.qvalue[e]) * double(t.runScale[h]) : double(t.fvalue[e]);
        ++count[v];
        for (int ch = 0; ch < 3; ++ch) {
          exact[3 * v + ch] += value * c[ch];
          absSum[3 * v + ch] += std::fabs(value * c[ch]);
        }
      }
  }
  Agreement a;
  int reported = 0;
  for (std::size_t i = 0; i < want.size(); ++i) {
    const double rho = t.albedo[i];
    const double m = count[i / 3];
    // S of the products actually formed: the 17-bit factor may be up to 2⁻¹⁷ larger.
    const double unit = rho * absSum[i] * (1.0 + 0x1p-16) * kU;
    const double dCpu = std::fabs(double(got[i]) - double(want[i]));
    const double dExact = std::fabs(double(got[i]) - rho * exact[i]);
    const double tolCpu = unit * (2.0 * m + 2.0) + 1e-30;
    const double tolExact = unit * ((m + 2.0) + (t.quantized ? 0x1p-17 / kU : 0.0)) + 1e-30;
    ++a.values;
    a.identical += std::memcmp(&got[i], &want[i], sizeof(float)) == 0;
    if (unit > 0) {
      a.worstCpuRatio = std::max(a.worstCpuRatio, dCpu / unit);
      a.worstExactRatio = std::max(a.worstExactRatio, dExact / unit);
    }
    if ((!(dCpu <= tolCpu) || !(dExact <= tolExact)) && reported++ < 5)
      ADD_FAILURE() << what << ": row " << i / 3 << " channel " << i % 3 << ": GPU " << got[i]
                    << ", CPU " << want[i] << ", exact " << rho * exact[i] << " (m = " << m
                    << ", ρ·S = " << rho * absSum[i] << ", bounds " << tolCpu << " / " << tolExact
                    << ")";
  }
  std::cout << "  " << what << ": " << terms.size() << " terms, " << a.identical << "/" << a.values
            << " colours byte-identical to the CPU, max |GPU−CPU| = " << a.worstCpuRatio
            << " u·ρ·S, max |GPU−exact| = " << a.worstExactRatio << " u·ρ·S\n";
  return a;
}

// A synthetic transport with every case the shader meets: full runs (lights 0–3 non-zero in
// every row), sparse runs of any length, empty lights, blocks without a run, a last partial block.
core::WaveletTransport syntheticTransport(int n, std::uint32_t rows, bool quantize,
                                          std::uint32_t seed) {
  core::WaveletBuildOptions o;
  o.quantize = quantize;
  core::WaveletTransportBuilder b(n, o);
  const std::uint32_t lights = std::uint32_t(core::cubeWaveletCount(n));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> uni(0.0f, 1.0f), alb(0.2f, 0.95f);
  std::normal_distribution<float> g(0.0f, 1.0f);
  std::vector<std::uint32_t> idx;
  std::vector<float> val;
  for (std::uint32_t v = 0; v < rows; ++v) {
    idx.clear();
    val.clear();
    const bool quiet = (v / 256) == 1 && (v % 256) >= 128;  // rows with only the full lights
    for (std::uint32_t j = 0; j < lights; ++j) {
      const bool full = j < 4;
      // Light 7 skips block 1 entirely; lights above 3·lights/4 are never non-zero.
      const bool on =
          full || (!quiet && j < 3 * lights / 4 && !(j == 7 && v / 256 == 1) && uni(rng) < 0.15f);
      if (!on) continue;
      idx.push_back(j);
      // Full lights within a factor 2 of their run's largest value, so none rounds to 0.
      val.push_back(full ? (uni(rng) < 0.5f ? -0.3f : 0.3f) * (1.0f + uni(rng))
                         : g(rng) * std::exp(g(rng)) * 0.05f);
    }
    b.addSparseHaarRow(idx.data(), val.data(), idx.size(), glm::vec3(alb(rng), alb(rng), alb(rng)));
  }
  auto t = b.build();
  EXPECT_TRUE(t) << t.status().message();
  return std::move(t.value());
}

bool hasFullRun(const core::WaveletTransport& t) {
  for (std::size_t h = 0; h < t.runs(); ++h)
    if (t.runNnzBegin[h + 1] - t.runNnzBegin[h] == 256) return true;
  return false;
}

TEST_F(WaveletComputeTest, BakedTeapotEqualsCpuAtTwoFaceSizes) {
  PENUMBRA_REQUIRE_DATA(teapot, "meshes/teapot.obj");
  auto scene = bake::importScene(teapot, {});
  ASSERT_TRUE(scene) << scene.status().message();
  for (int n : {8, 16}) {
    bake::WaveletBakeSettings s;
    s.cubeSize = n;
    s.seed = 5;
    auto r = bake::bakeWaveletTransport(scene->objects, s);
    ASSERT_TRUE(r) << r.status().message();
    ASSERT_FALSE(r->empty());
    const core::WaveletTransport& t = (*r)[0].transport;
    ASSERT_NE(t.rows % 256, 0u) << "the case wants a partial last block";
    ASSERT_TRUE(t.quantized);
    std::cout << "teapot 6×" << n << "²: " << t.rows << " rows, " << t.nonZeros() << " non-zeros, "
              << t.runs() << " runs\n";
    auto gpu = gl::WaveletComputeRelighter::create(t);
    ASSERT_TRUE(gpu) << gpu.status().message();
    EXPECT_EQ(gpu->rows(), t.rows);
    const core::CubeWaveletsRgb l = randomLighting(n, 11 + n);
    for (std::size_t k : {std::size_t(1), std::size_t(40), std::size_t(200), l.count()})
      compare(t, l, selectTerms(l, k), *gpu, "teapot 6×" + std::to_string(n) + "²");
  }
}

TEST_F(WaveletComputeTest, SyntheticWithFullRunsQuantizedAndFloat) {
  for (bool quantize : {true, false})
    for (int n : {4, 8}) {
      const core::WaveletTransport t = syntheticTransport(n, 1000, quantize, 3 + n);
      ASSERT_EQ(t.quantized, quantize);
      ASSERT_TRUE(hasFullRun(t));
      auto gpu = gl::WaveletComputeRelighter::create(t);
      ASSERT_TRUE(gpu) << gpu.status().message();
      const core::CubeWaveletsRgb l = randomLighting(n, 7 * n);
      const std::string what =
          std::string(quantize ? "quantized" : "float") + " 6×" + std::to_string(n) + "²";
      for (std::size_t k : {std::size_t(1), std::size_t(40), std::size_t(200), l.count()})
        compare(t, l, selectTerms(l, k), *gpu, what);
    }
}

// Frames one after another without a readback between them, K growing past the term buffer's
// first capacity and shrinking again: the last frame's colours, as the CPU gives them.
TEST_F(WaveletComputeTest, LastOfManyFramesWins) {
  const core::WaveletTransport t = syntheticTransport(16, 700, true, 21);
  auto gpu = gl::WaveletComputeRelighter::create(t);
  ASSERT_TRUE(gpu) << gpu.status().message();
  const core::CubeWaveletsRgb l = randomLighting(16, 5);
  for (std::size_t k : {std::size_t(200), l.count(), std::size_t(3)})
    ASSERT_TRUE(gpu->relight(selectTerms(l, k), l));
  const Agreement a = compare(t, l, selectTerms(l, 40), *gpu, "after frames of 200, all, 3");
  EXPECT_EQ(a.values, std::size_t(700) * 3);
}

// The colour buffer feeds a draw as it is: one point per pixel, colour from attribute 2 of the
// relighter's buffer, read back from an RGBA32F target equal to readColors().
TEST_F(WaveletComputeTest, DrawReadsTheColourBufferDirectly) {
  const core::WaveletTransport t = syntheticTransport(8, 300, true, 9);
  auto gpu = gl::WaveletComputeRelighter::create(t);
  ASSERT_TRUE(gpu) << gpu.status().message();
  const core::CubeWaveletsRgb l = randomLighting(8, 2);
  ASSERT_TRUE(gpu->relight(selectTerms(l, 200), l));
  constexpr int kW = 20, kH = 15;  // 300 pixels, one per row of the transport
  std::vector<float> xy;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x)
      xy.insert(xy.end(), {2.0f * (x + 0.5f) / kW - 1.0f, 2.0f * (y + 0.5f) / kH - 1.0f});
  auto program = gl::Program::link(
      "colour passthrough",
      {{gl::ShaderStage::kVertex, "points.vert",
        "#version 330 core\nlayout(location = 0) in vec2 p;\nlayout(location = 2) in vec3 c;\n"
        "flat out vec3 vc;\nvoid main() { gl_Position = vec4(p, 0.0, 1.0); vc = c; }\n"},
       {gl::ShaderStage::kFragment, "points.frag",
        "#version 330 core\nflat in vec3 vc;\nout vec4 o;\nvoid main() { o = vec4(vc, 1.0); }\n"}});
  ASSERT_TRUE(program) << program.status().message();
  auto fb = gl::Framebuffer::create(kW, kH);
  ASSERT_TRUE(fb) << fb.status().message();
  fb->clear(glm::vec4(0.0f));
  GLuint vao = 0, pos = 0;
  glGenVertexArrays(1, &vao);
  glGenBuffers(1, &pos);
  glBindVertexArray(vao);
  glBindBuffer(GL_ARRAY_BUFFER, pos);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(xy.size() * sizeof(float)), xy.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
  glBindBuffer(GL_ARRAY_BUFFER, gpu->colorBuffer());
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
  glDisable(GL_DEPTH_TEST);
  program->use();
  glDrawArrays(GL_POINTS, 0, kW * kH);
  glBindVertexArray(0);
  const gl::RgbaImage img = fb->readColor();
  glDeleteBuffers(1, &pos);
  glDeleteVertexArrays(1, &vao);
  std::vector<float> colours(std::size_t(t.rows) * 3);
  ASSERT_TRUE(gpu->readColors(colours.data(), colours.size()));
  int bad = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const std::size_t v = std::size_t(y) * kW + x;
      const float* p = img.at(x, kH - 1 - y);  // row 0 of the image is the top
      for (int c = 0; c < 3; ++c)
        if (p[c] != colours[3 * v + c] && bad++ < 5)
          ADD_FAILURE() << "pixel (" << x << ", " << y << ") channel " << c << ": " << p[c]
                        << ", buffer " << colours[3 * v + c];
    }
}

// Bad transports: each refused as invalid input, naming what is wrong, before any GL work.
TEST_F(WaveletComputeTest, RefusesBadTransports) {
  const core::WaveletTransport good = syntheticTransport(4, 600, true, 1);
  ASSERT_TRUE(gl::WaveletComputeRelighter::create(good));
  auto refused = [&](const char* what, auto edit, const char* needle) {
    core::WaveletTransport t = good;
    edit(t);
    auto r = gl::WaveletComputeRelighter::create(t);
    ASSERT_FALSE(r) << what << " was accepted";
    EXPECT_EQ(r.status().errorClass(), core::ErrorClass::kInvalidInput) << what;
    EXPECT_NE(r.status().message().find(needle), std::string::npos)
        << what << ": " << r.status().message();
  };
  refused(
      "no rows", [](core::WaveletTransport& t) { t = core::WaveletTransport(); }, "empty");
  refused(
      "albedo short", [](core::WaveletTransport& t) { t.albedo.pop_back(); }, "array sizes");
  refused(
      "values short", [](core::WaveletTransport& t) { t.qvalue.pop_back(); }, "array sizes");
  refused(
      "float without values",
      [](core::WaveletTransport& t) {
        t.quantized = false;
        t.fvalue.clear();
      },
      "array sizes");
  refused(
      "16-bit values", [](core::WaveletTransport& t) { t.bits = 16; }, "int8");
  refused(
      "face size", [](core::WaveletTransport& t) { t.faceSize = 5; }, "6·N²");
  refused(
      "light table", [](core::WaveletTransport& t) { t.lightRunBegin.back() -= 1; }, "light table");
  refused(
      "run table", [](core::WaveletTransport& t) { t.runNnzBegin.back() += 1; }, "run table");
  refused(
      "blocks out of order",
      [](core::WaveletTransport& t) {
        // Light 0 has a run in every block (a full light): swap two of its blocks.
        std::swap(t.runBlock[t.lightRunBegin[0]], t.runBlock[t.lightRunBegin[0] + 1]);
      },
      "blocks must increase");
  refused(
      "block past the rows",
      [](core::WaveletTransport& t) { t.runBlock[t.lightRunBegin[1] - 1] = 3; },
      "blocks must increase");
  refused(
      "rows out of order",
      [](core::WaveletTransport& t) {
        std::swap(t.rowInBlock[t.runNnzBegin[0]], t.rowInBlock[t.runNnzBegin[0] + 1]);
      },
      "rows must increase");
  refused(
      "row past the last vertex",
      [](core::WaveletTransport& t) {
        // 600 rows: the third block holds rows 512–599; its full-light run ends at in-block 87.
        const std::uint64_t h = t.lightRunBegin[1] - 1;  // light 0's run in block 2
        t.rowInBlock[t.runNnzBegin[h + 1] - 1] = 200;
      },
      "rows must increase");
  refused(
      "run of 300", [](core::WaveletTransport& t) { t.runNnzBegin[1] = t.runNnzBegin[0] + 300; },
      "more than 256");
}

TEST_F(WaveletComputeTest, RefusesBadTermsAndReads) {
  const core::WaveletTransport t = syntheticTransport(4, 300, true, 2);
  auto gpu = gl::WaveletComputeRelighter::create(t);
  ASSERT_TRUE(gpu) << gpu.status().message();
  const float rgb[9] = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  const std::uint32_t down[3] = {5, 3, 9}, twice[2] = {4, 4}, out[2] = {1, 96};
  for (const auto& [lights, k] :
       {std::pair<const std::uint32_t*, std::size_t>{down, 3}, {twice, 2}, {out, 2}}) {
    const core::Status s = gpu->relightTerms(lights, rgb, k);
    EXPECT_EQ(s.errorClass(), core::ErrorClass::kInvalidInput) << s.message();
    EXPECT_NE(s.message().find("must increase"), std::string::npos) << s.message();
  }
  const std::uint32_t ok[3] = {0, 1, 2};
  float nan[9] = {1, 2, 3, 4, NAN, 6, 7, 8, 9};
  EXPECT_EQ(gpu->relightTerms(ok, nan, 3).errorClass(), core::ErrorClass::kInvalidInput);
  nan[4] = INFINITY;
  EXPECT_EQ(gpu->relightTerms(ok, nan, 3).errorClass(), core::ErrorClass::kInvalidInput);
  EXPECT_TRUE(gpu->relightTerms(ok, rgb, 3));
  EXPECT_TRUE(gpu->relightTerms(nullptr, nullptr, 0));  // no terms: black
  EXPECT_EQ(gpu->relight({0, 1}, randomLighting(8, 1)).errorClass(),
            core::ErrorClass::kInvalidInput);  // lighting of another face size
  std::vector<float> colours(std::size_t(t.rows) * 3, -1.0f);
  EXPECT_EQ(gpu->readColors(colours.data(), colours.size() - 3).errorClass(),
            core::ErrorClass::kInvalidInput);
  ASSERT_TRUE(gpu->readColors(colours.data(), colours.size()));
  EXPECT_TRUE(std::all_of(colours.begin(), colours.end(), [](float c) { return c == 0.0f; }));
}

}  // namespace
}  // namespace penumbra
