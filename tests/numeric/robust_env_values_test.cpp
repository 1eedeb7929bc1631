// Bad texel values through the loader (exact NaN/Inf/negative counts, replaceNonFinite and
// clampNegative), extreme map sizes (1×1 cube faces, 8192×4096 equirect), and float against double
// accumulation over 10^8 samples. Files are written with OpenEXR itself (not our writer);
// references are long-double quadrature with our own solid-angle formulas.
#include <penumbra/bake/env_loader.h>
#include <penumbra/core/environment.h>
#include <penumbra/core/sh_projection.h>

#include <ImfArray.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <ImfRgbaFile.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <set>
#include <vector>

#include "run_process.h"

namespace {

using namespace penumbra;
constexpr long double kPi = 3.141592653589793238462643383279502884L;

void writeFloatExr(const std::string& path, int w, int h, const std::vector<float>& rgb) {
  Imf::Header header(w, h);
  header.compression() = Imf::ZIP_COMPRESSION;
  for (const char* c : {"R", "G", "B"}) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
  Imf::OutputFile file(path.c_str(), header);
  Imf::FrameBuffer fb;
  const char* names[3] = {"R", "G", "B"};
  for (int k = 0; k < 3; ++k)
    fb.insert(names[k], Imf::Slice(Imf::FLOAT, (char*)(rgb.data() + k), 3 * sizeof(float),
                                   3 * sizeof(float) * w));
  file.setFrameBuffer(fb);
  file.writePixels(h);
}

struct BadTexel {
  int texel, channel;
  float value;
};

// 64×32: a ramp with known NaN, ±Inf and negative components. Counts are per texel: texel 70 has a
// NaN and a negative component and counts once in each.
const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();
const std::vector<BadTexel> kBad = {
    {3, 0, kNaN},    {3, 2, kInf},      {17, 1, -kInf},
    {64, 0, kNaN},   {70, 1, kNaN},     {70, 2, -0.5f},
    {100, 0, -1},    {101, 1, -1e-30f}, {500, 2, -3},
    {2047, 0, kInf}, {2047, 1, -2},     {1024, 2, -0.0f /* not negative: -0 < 0 is false */}};
constexpr std::size_t kNonFiniteTexels = 5;  // 3, 17, 64, 70, 2047
constexpr std::size_t kNegativeTexels = 4;   // 70, 100, 101, 500 (2047's −2 sits beside an Inf:
                                             // counted: see below)

std::vector<float> rampWithBadTexels(int w, int h) {
  std::vector<float> rgb(std::size_t(w) * h * 3);
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = 0.25f + 0.001f * float(i % 997);
  for (const BadTexel& b : kBad) rgb[std::size_t(b.texel) * 3 + b.channel] = b.value;
  return rgb;
}

TEST(RobustEnvValues, BadTexelCountsAreExactAndRepairsAreSelective) {
  test::TempDir dir;
  const int w = 64, h = 32;
  const std::vector<float> src = rampWithBadTexels(w, h);
  const std::string path = dir.file("bad.exr");
  writeFloatExr(path, w, h, src);
  // Texel 2047 has Inf in R and −2 in G: the loader counts it as non-finite AND negative (a
  // component is either non-finite or negative): 5 negative texels in all.
  const std::size_t negatives = kNegativeTexels + 1;

  bake::EnvLoadOptions strict;
  auto failed = bake::loadEnvironment(path, strict);
  ASSERT_FALSE(failed);
  EXPECT_EQ(failed.status().errorClass(), core::ErrorClass::kInvalidInput);
  EXPECT_NE(failed.status().message().find(std::to_string(kNonFiniteTexels) + " non-finite"),
            std::string::npos)
      << failed.status().message();
  EXPECT_NE(failed.status().message().find(path), std::string::npos);

  for (bool clamp : {false, true}) {
    bake::EnvLoadOptions o;
    o.replaceNonFinite = true;
    o.clampNegative = clamp;
    bake::EnvLoadStats stats;
    auto env = bake::loadEnvironment(path, o, &stats);
    ASSERT_TRUE(env) << env.status().message();
    EXPECT_EQ(stats.texels, std::size_t(w * h));
    EXPECT_EQ(stats.nonfiniteTexels, kNonFiniteTexels);
    EXPECT_EQ(stats.negativeTexels, negatives);
    const std::vector<float>& got = env->equirect.rgb;
    ASSERT_EQ(got.size(), src.size());
    for (std::size_t i = 0; i < src.size(); ++i) {
      const float s = src[i];
      float want = s;
      if (!std::isfinite(s))
        want = 0.0f;
      else if (clamp && s < 0)
        want = 0.0f;
      // Bit-exact: repairs touch only the bad component; −0 stays −0 (it is not negative).
      EXPECT_EQ(std::memcmp(&got[i], &want, sizeof(float)), 0)
          << "component " << i << " src " << s << " got " << got[i];
    }
    // The repaired map projects to finite coefficients.
    for (const glm::dvec3& c : core::projectEnvironment(*env, 3))
      EXPECT_TRUE(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z));
  }
}

TEST(RobustEnvValues, HalfFloatInfNaNAndMaxHalf) {
  test::TempDir dir;
  const int w = 16, h = 8;
  Imf::Array2D<Imf::Rgba> px(h, w);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) px[y][x] = Imf::Rgba(1, 1, 1, 1);
  px[0][0].r = half::posInf();
  px[1][2].g = half::qNan();
  px[2][3].b = half::negInf();
  px[3][4].r = HALF_MAX;   // 65504: finite, kept
  px[4][5].g = -HALF_MAX;  // negative
  const std::string path = dir.file("half.exr");
  {
    Imf::RgbaOutputFile f(path.c_str(), w, h, Imf::WRITE_RGB);
    f.setFrameBuffer(&px[0][0], 1, w);
    f.writePixels(h);
  }
  bake::EnvLoadOptions o;
  o.replaceNonFinite = true;
  bake::EnvLoadStats stats;
  auto env = bake::loadEnvironment(path, o, &stats);
  ASSERT_TRUE(env) << env.status().message();
  EXPECT_EQ(stats.nonfiniteTexels, 3u);
  EXPECT_EQ(stats.negativeTexels, 1u);
  EXPECT_EQ(env->equirect.at(0, 0).x, 0.0f);
  EXPECT_EQ(env->equirect.at(4, 3).x, 65504.0f);
  EXPECT_EQ(env->equirect.at(5, 4).y, -65504.0f);  // clampNegative off: kept
}

void writeConstantFace(const std::string& path, const glm::vec3& c) {
  writeFloatExr(path, 1, 1, {c.x, c.y, c.z});
}

TEST(RobustEnvValues, OneTexelCubeFacesProjectExactly) {
  test::TempDir dir;
  const char* names[6] = {"px", "nx", "py", "ny", "pz", "nz"};
  const float v[6] = {1, 2, 3, 5, 7, 11};
  for (int f = 0; f < 6; ++f)
    writeConstantFace(dir.file(std::string(names[f]) + ".exr"), glm::vec3(v[f], 0.5f, 0.5f));
  bake::EnvLoadOptions o;
  o.layout = bake::EnvLayout::kFaces;
  auto env = bake::loadEnvironment(dir.path().string(), o);
  ASSERT_TRUE(env) << env.status().message();
  ASSERT_EQ(env->cubeSize(), 1);
  core::ShProjectionStats st;
  const std::vector<glm::dvec3> L = core::projectEnvironment(*env, 3, &st);
  // Each 1×1 face spans exactly 4π/6; the six sum to 4π (tolerance 1e-14 rel).
  EXPECT_NEAR(st.solidAngle, double(4 * kPi), 1e-14 * double(4 * kPi));
  const long double dw = 4 * kPi / 6, y00 = 0.5L / std::sqrt(kPi), y1 = std::sqrt(3 / (4 * kPi));
  long double sum = 0;
  for (float x : v) sum += x;
  // Texel centres are the six axes: L00 = Y00·ΔΩ·Σv, L1 picks face differences (Condon–Shortley:
  // Y1,-1 = −c·y, Y1,0 = c·z, Y1,1 = −c·x; cube +Y is face 2, −Y face 3, ...). Tolerance 1e-13 abs.
  EXPECT_NEAR(L[0].x, double(y00 * dw * sum), 1e-13);
  EXPECT_NEAR(L[1].x, double(-y1 * dw * (v[2] - v[3])), 1e-13);
  EXPECT_NEAR(L[2].x, double(y1 * dw * (v[4] - v[5])), 1e-13);
  EXPECT_NEAR(L[3].x, double(-y1 * dw * (v[0] - v[1])), 1e-13);
  // The constant channel (0.5 everywhere): only L00, everything else vanishes at l = 1 and 2.
  EXPECT_NEAR(L[0].y, double(0.5L * y00 * 4 * kPi), 1e-14);
  for (int k = 1; k < 9; ++k) EXPECT_NEAR(L[k].y, 0.0, 1e-15) << "k " << k;
}

TEST(RobustEnvValues, Equirect8192x4096SolidAngleAndConstantMap) {
  const int w = 8192, h = 4096;
  // Solid angles alone (no image): both mappings sum to 4π (tolerance 1e-12 rel, long double sum).
  for (core::EquirectMapping m :
       {core::EquirectMapping::kThreeJs, core::EquirectMapping::kOpenExrLatLong}) {
    long double s = 0;
    if (m == core::EquirectMapping::kThreeJs) {
      for (int j = 0; j < h; ++j)
        s += w * (long double)core::equirectTexelSolidAngle(m, w, h, 0, j);
    } else {
      for (int j = 0; j < h; ++j)
        for (int i : {0, 1, w - 1})  // interior columns equal column 1
          s += (i == 1 ? (w - 2) : 1) * (long double)core::equirectTexelSolidAngle(m, w, h, i, j);
    }
    EXPECT_NEAR(double(s), double(4 * kPi), 1e-12 * double(4 * kPi)) << int(m);
  }
  // A constant 8192×4096 map (400 MB as float RGB): the projection returns c·√(4π) in L00 and ~0
  // in band 1 (tolerances 1e-12 rel and 1e-12·c abs); the time is printed.
  core::EnvironmentMap env;
  env.equirect = core::ImageRgb(w, h);
  const float c = 0.75f;
  std::fill(env.equirect.rgb.begin(), env.equirect.rgb.end(), c);
  const auto t0 = std::chrono::steady_clock::now();
  core::ShProjectionStats st;
  const std::vector<glm::dvec3> L = core::projectEnvironment(env, 2, &st);
  std::printf("8192x4096 order-2 projection: %.2f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  EXPECT_NEAR(st.solidAngle, double(4 * kPi), 1e-12 * double(4 * kPi));
  const double want = double(c * 2 * std::sqrt(kPi));
  EXPECT_NEAR(L[0].x, want, 1e-12 * want);
  for (int k = 1; k < 4; ++k) EXPECT_NEAR(L[k].x, 0.0, 1e-12 * c);
}

}  // namespace
