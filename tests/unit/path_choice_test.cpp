// Path choice (runtime/path_choice.h, runtime/lighting_spectrum.h): the spectrum against analytic
// spectra, the SH ↔ wavelet flip between a real overcast map and a one-texel light with its
// hysteresis, non-heroes and small objects, and the error estimates against measured errors: SH
// on an unshadowed diffuse sphere vs brute-force irradiance over the map, wavelets with k terms vs
// all terms on a dense unshadowed transport.
#include <penumbra/bake/env_loader.h>
#include <penumbra/core/brdf_table.h>
#include <penumbra/core/environment.h>
#include <penumbra/core/haar_rows.h>
#include <penumbra/core/sh.h>
#include <penumbra/core/sh_projection.h>
#include <penumbra/core/wavelet_sparse.h>
#include <penumbra/runtime/lighting_spectrum.h>
#include <penumbra/runtime/path_choice.h>
#include <penumbra/runtime/triple_relight.h>
#include <penumbra/runtime/wavelet_relight.h>

#include <gtest/gtest.h>
#include <test_data.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <vector>

namespace {

using namespace penumbra;
using runtime::Decision;
using runtime::LightingPath;
using runtime::LightingSpectrum;
using runtime::PathChooser;
using runtime::PathChooserConfig;
using runtime::PathState;

constexpr double kPi = 3.14159265358979323846;
constexpr int kN = 32;            // lighting cube / transport face size
constexpr double kBudget = 0.01;  // 1% relative L2

// A_l = 2π ∫_0^1 P_l(t)·t dt by Gauss–Legendre-free brute force: midpoint rule in long double
// with the Legendre recurrence (independent of core::lambertZonal).
double clampedCosineZonal(int l) {
  const int steps = 200000;
  long double sum = 0;
  for (int s = 0; s < steps; ++s) {
    const long double t = (s + 0.5L) / steps;
    long double p0 = 1, p1 = t;
    long double p = l == 0 ? p0 : p1;
    for (int k = 2; k <= l; ++k) {
      p = ((2 * k - 1) * t * p1 - (k - 1) * p0) / k;
      p0 = p1;
      p1 = p;
    }
    sum += p * t;
  }
  return double(2 * kPi * sum / steps);
}

std::vector<glm::dvec3> fibonacciSphere(int count) {
  std::vector<glm::dvec3> out(static_cast<std::size_t>(count));
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < count; ++i) {
    const double y = 1.0 - 2.0 * (i + 0.5) / count, r = std::sqrt(1.0 - y * y);
    out[std::size_t(i)] = {r * std::cos(golden * i), y, r * std::sin(golden * i)};
  }
  return out;
}

const core::EnvironmentMap& loadMap(const char* relative) {
  static std::vector<std::pair<std::string, std::unique_ptr<core::EnvironmentMap>>> cache;
  for (auto& [name, map] : cache)
    if (name == relative) return *map;
  const std::string path = test::dataPath(relative);
  auto env = bake::loadEnvironment(path, {});
  EXPECT_TRUE(env) << env.status().message();
  cache.emplace_back(relative, std::make_unique<core::EnvironmentMap>(
                                   env ? std::move(*env) : core::EnvironmentMap{}));
  return *cache.back().second;
}

const LightingSpectrum& spectrumOf(const char* relative) {
  static std::vector<std::pair<std::string, std::unique_ptr<LightingSpectrum>>> cache;
  for (auto& [name, s] : cache)
    if (name == relative) return *s;
  runtime::LightingSpectrumOptions o;
  o.waveletFaceSize = kN;
  auto s = LightingSpectrum::compute(loadMap(relative), o);
  EXPECT_TRUE(s) << s.status().message();
  cache.emplace_back(relative, std::make_unique<LightingSpectrum>(std::move(*s)));
  return *cache.back().second;
}

// Dense unshadowed diffuse transport over the cube's texels: T = max(n·ω, 0)·ΔΩ/π (ρ = 1).
struct DenseTransport {
  std::size_t rows = 0;
  std::vector<float> texels;  // rows × 6N²
  std::unique_ptr<core::WaveletTransport> wavelet;
  runtime::WaveletObjectInfo info;
};

const DenseTransport& heroTransport() {
  static DenseTransport t;
  if (t.wavelet) return t;
  const std::size_t face = std::size_t(kN) * kN, lights = 6 * face;
  std::vector<glm::dvec3> dir(lights);
  std::vector<double> omega(lights);
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < kN; ++j)
      for (int i = 0; i < kN; ++i) {
        dir[f * face + std::size_t(j) * kN + i] =
            core::cubeTexelDirection(core::CubeFace(f), kN, i, j);
        omega[f * face + std::size_t(j) * kN + i] = core::cubeTexelSolidAngle(kN, i, j);
      }
  const auto normals = fibonacciSphere(600);
  t.rows = normals.size();
  t.texels.assign(t.rows * lights, 0.0f);
  for (std::size_t r = 0; r < t.rows; ++r)
    for (std::size_t x = 0; x < lights; ++x)
      t.texels[r * lights + x] =
          float(std::max(glm::dot(normals[r], dir[x]), 0.0) * omega[x] / kPi);
  core::WaveletBuildOptions o;
  o.quantize = false;
  auto built = core::buildWaveletTransport(t.texels.data(), t.rows, kN, o);
  EXPECT_TRUE(built) << built.status().message();
  t.wavelet = std::make_unique<core::WaveletTransport>(std::move(*built));
  t.info = runtime::describeWaveletTransport(*t.wavelet);
  return t;
}

PathChooser makeChooser(PathChooserConfig c = {}) {
  c.errorBudget = kBudget;
  auto ch = PathChooser::Builder().config(c).build();
  EXPECT_TRUE(ch) << ch.status().message();
  return *ch;
}

double relativeL2(const std::vector<float>& a, const std::vector<float>& ref) {
  long double e = 0, r = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    e += (long double)(a[i] - ref[i]) * (a[i] - ref[i]);
    r += (long double)ref[i] * ref[i];
  }
  return double(std::sqrt(e / r));
}

}  // namespace

// Independent spectra: a constant map holds everything in band 0; a one-texel light of weight
// w = L·ΔΩ has E_l = w²(2l+1)/(4π) per channel (addition theorem) and 1 + 3·log2 N Haar terms.
TEST(LightingSpectrum, ConstantAndOneTexelLightMatchAnalyticSpectra) {
  core::EnvironmentMap constant;
  constant.equirect = core::ImageRgb(256, 128);
  for (int j = 0; j < 128; ++j)
    for (int i = 0; i < 256; ++i) constant.equirect.set(i, j, glm::vec3(1, 2, 3));
  auto c = LightingSpectrum::compute(constant);
  ASSERT_TRUE(c) << c.status().message();
  EXPECT_NEAR(c->totalEnergy(), 4 * kPi * 14, 1e-9 * 4 * kPi * 14);
  EXPECT_NEAR(c->bandEnergy(0), 4 * kPi * 14, 1e-6 * 4 * kPi * 14);
  EXPECT_LT(c->shLightingError(1), 1e-3);
  EXPECT_LT(c->shDiffuseError(1), 1e-3);
  EXPECT_LT(c->waveletLightingError(6), 1e-3);  // six face scaling functions

  PENUMBRA_REQUIRE_DATA(spotPath, "envmaps/spot1Lux.hdr");
  const core::EnvironmentMap& spot = loadMap("envmaps/spot1Lux.hdr");
  const LightingSpectrum& s = spectrumOf("envmaps/spot1Lux.hdr");
  {
    PENUMBRA_REQUIRE_DATA(overcastPath, "envmaps/royal_esplanade_1k.hdr");
    const core::EnvironmentMap& overcast = loadMap("envmaps/royal_esplanade_1k.hdr");
    const auto t0 = std::chrono::steady_clock::now();
    auto timed = LightingSpectrum::compute(overcast);
    ASSERT_TRUE(timed);
    std::printf(
        "spectrum of royal_esplanade 1024x512 (order 8, 6x32^2 cube): %.0f ms\n",
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  const double omega = core::equirectTexelSolidAngle(spot.mapping, 1024, 512, 597, 213);
  const glm::vec3 l = spot.equirect.at(597, 213);
  double w2 = 0;
  for (int ch = 0; ch < 3; ++ch) w2 += double(l[ch]) * l[ch] * omega * omega;
  EXPECT_NEAR(s.totalEnergy(), w2 / omega, 1e-9 * w2 / omega);
  for (int band = 0; band < 8; ++band)
    EXPECT_NEAR(s.bandEnergy(band), w2 * (2 * band + 1) / (4 * kPi), 1e-4 * w2 * (2 * band + 1));
  EXPECT_EQ(s.nonZeroTerms(), std::size_t(1 + 3 * 5));
  EXPECT_GT(s.waveletLightingError(15), 0.0);
  EXPECT_EQ(s.waveletLightingError(16), 0.0);
  // The splat keeps ∫L: one cube texel carrying the whole light.
  double integral = 0;
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < kN; ++j)
      for (int i = 0; i < kN; ++i)
        integral += double(s.cube().faces[f].at(i, j).x) * core::cubeTexelSolidAngle(kN, i, j);
  EXPECT_NEAR(integral, double(l.x) * omega, 1e-6 * double(l.x) * omega);
}

TEST(LightingSpectrum, RejectsBadInput) {
  core::EnvironmentMap bad;
  bad.source = "sky.hdr";
  bad.equirect = core::ImageRgb(8, 4);
  bad.equirect.rgb[5] = std::nanf("");
  auto s = LightingSpectrum::compute(bad);
  ASSERT_FALSE(s);
  EXPECT_NE(s.status().message().find("sky.hdr"), std::string::npos);
  runtime::LightingSpectrumOptions o;
  o.waveletFaceSize = 48;
  bad.equirect.rgb[5] = 0;
  EXPECT_FALSE(LightingSpectrum::compute(bad, o));
  PathChooserConfig c;
  c.hysteresis = 0.5;
  EXPECT_FALSE(PathChooser::Builder().config(c).build());
  c = {};
  c.shOrderPixels = {10, 5};
  EXPECT_FALSE(PathChooser::Builder().config(c).build());
}

// Overcast → SH; a one-texel light → wavelets after M frames; back after M frames; a lighting
// that alternates every frame never flips.
TEST(PathChooser, FlipsBetweenShAndWaveletsWithHysteresis) {
  PENUMBRA_REQUIRE_DATA(overcastPath, "envmaps/royal_esplanade_1k.hdr");
  PENUMBRA_REQUIRE_DATA(spotPath, "envmaps/spot1Lux.hdr");
  const LightingSpectrum& overcast = spectrumOf("envmaps/royal_esplanade_1k.hdr");
  const LightingSpectrum& spot = spectrumOf("envmaps/spot1Lux.hdr");
  const DenseTransport& hero = heroTransport();
  PathChooserConfig cfg;
  cfg.switchFrames = 6;
  const PathChooser chooser = makeChooser(cfg);
  runtime::ObjectCapabilities obj;
  obj.maxShOrder = 8;
  obj.vertices = hero.rows;
  obj.wavelet = &hero.info;
  const double px = 400;

  PathState st;
  Decision d = chooser.choose(obj, px, overcast, &st);
  std::printf("overcast: %s\n", d.reason.c_str());
  EXPECT_EQ(d.path, LightingPath::kSh);
  EXPECT_TRUE(d.withinBudget);
  for (int f = 0; f < 10; ++f) d = chooser.choose(obj, px, overcast, &st);
  EXPECT_EQ(d.path, LightingPath::kSh);
  const int overcastOrder = d.shOrder;

  for (int f = 1; f <= cfg.switchFrames; ++f) {
    d = chooser.choose(obj, px, spot, &st);
    if (f < cfg.switchFrames) {
      EXPECT_EQ(d.path, LightingPath::kSh) << "frame " << f;
      EXPECT_EQ(d.pendingFrames, f);
    }
  }
  std::printf("spot:     %s\n", d.reason.c_str());
  EXPECT_EQ(d.path, LightingPath::kWavelet);
  EXPECT_TRUE(d.changed);
  EXPECT_TRUE(d.withinBudget);
  EXPECT_GT(d.shCandidateError, cfg.hysteresis * kBudget);

  for (int f = 1; f <= cfg.switchFrames; ++f) {
    d = chooser.choose(obj, px, overcast, &st);
    if (f < cfg.switchFrames) {
      EXPECT_EQ(d.path, LightingPath::kWavelet) << "frame " << f;
    }
  }
  std::printf("overcast: %s\n", d.reason.c_str());
  EXPECT_EQ(d.path, LightingPath::kSh);
  EXPECT_EQ(d.shOrder, overcastOrder);

  // Alternating every frame: the pending count restarts each overcast frame.
  int changes = 0;
  for (int f = 0; f < 60; ++f) {
    d = chooser.choose(obj, px, f % 2 ? spot : overcast, &st);
    changes += d.changed;
    EXPECT_EQ(d.path, LightingPath::kSh);
  }
  EXPECT_EQ(changes, 0);
  std::printf("alternating 60 frames: %d changes, last: %s\n", changes, d.reason.c_str());

  // Without hysteresis (M = 1) the same alternation flips every frame: the gate is what holds.
  cfg.switchFrames = 1;
  const PathChooser eager = makeChooser(cfg);
  PathState st2;
  changes = 0;
  for (int f = 0; f < 20; ++f)
    changes += eager.choose(obj, px, f % 2 ? spot : overcast, &st2).changed;
  EXPECT_EQ(changes, 20);
}

TEST(PathChooser, NonHeroNeverTakesWavelets) {
  PENUMBRA_REQUIRE_DATA(spotPath, "envmaps/spot1Lux.hdr");
  const LightingSpectrum& spot = spectrumOf("envmaps/spot1Lux.hdr");
  const PathChooser chooser = makeChooser();
  runtime::ObjectCapabilities obj;
  obj.maxShOrder = 6;
  obj.vertices = 50000;
  PathState st;
  for (int f = 0; f < 30; ++f) {
    const Decision d = chooser.choose(obj, 2000, spot, &st);
    ASSERT_EQ(d.path, LightingPath::kSh);
    EXPECT_EQ(d.shOrder, 6);  // the best it has, though over budget
    EXPECT_FALSE(d.withinBudget);
    EXPECT_EQ(d.waveletCandidateTerms, 0u);
    if (f == 0) std::printf("non-hero under the spot: %s\n", d.reason.c_str());
  }
}

TEST(PathChooser, SmallOnScreenGetsLowerOrderAndNoWavelets) {
  PENUMBRA_REQUIRE_DATA(overcastPath, "envmaps/royal_esplanade_1k.hdr");
  PENUMBRA_REQUIRE_DATA(spotPath, "envmaps/spot1Lux.hdr");
  const LightingSpectrum& overcast = spectrumOf("envmaps/royal_esplanade_1k.hdr");
  const LightingSpectrum& spot = spectrumOf("envmaps/spot1Lux.hdr");
  const DenseTransport& hero = heroTransport();
  const PathChooser chooser = makeChooser();
  runtime::ObjectCapabilities obj;
  obj.maxShOrder = 8;
  obj.vertices = hero.rows;
  obj.wavelet = &hero.info;
  PathState big, small;
  const Decision db = chooser.choose(obj, 1000, overcast, &big);
  const Decision ds = chooser.choose(obj, 8, overcast, &small);
  std::printf("1000 px: %s\n   8 px: %s\n", db.reason.c_str(), ds.reason.c_str());
  EXPECT_EQ(ds.path, LightingPath::kSh);
  EXPECT_LE(ds.shOrder, 2);
  EXPECT_LT(ds.shOrder, db.shOrder);
  PathState smallSpot;
  const Decision dss = chooser.choose(obj, 30, spot, &smallSpot);
  EXPECT_EQ(dss.path, LightingPath::kSh) << dss.reason;

  // A size oscillating across a threshold (32 px: order 3 vs 4) inside the dead band keeps the
  // order; a lasting change of size lowers it after M frames.
  PathState osc;
  Decision d = chooser.choose(obj, 1000, overcast, &osc);
  const int high = d.shOrder;
  ASSERT_GE(high, 4);
  for (int f = 0; f < 40; ++f) d = chooser.choose(obj, f % 2 ? 30 : 1000, overcast, &osc);
  EXPECT_EQ(d.shOrder, high);
  for (int f = 0; f < chooser.config().switchFrames; ++f)
    d = chooser.choose(obj, 20, overcast, &osc);
  EXPECT_EQ(d.shOrder, 3);
}

// Glossy objects: the glossy path above glossyMinPixels (whatever SH would cost), SH below it
// after M frames, kept inside the dead band; the cost is the documented multiply-add count.
TEST(PathChooser, GlossyTakesTheGlossyPathWhenLargeEnoughWithHysteresis) {
  PENUMBRA_REQUIRE_DATA(overcastPath, "envmaps/royal_esplanade_1k.hdr");
  const LightingSpectrum& overcast = spectrumOf("envmaps/royal_esplanade_1k.hdr");
  const PathChooser chooser = makeChooser();
  runtime::GlossyObjectInfo g;
  g.order = 5;
  g.rows = 64 * 9;  // 64 clusters of mean + 8 vectors
  g.vectors = 8;
  g.compressionError = 0.02;
  runtime::ObjectCapabilities obj;
  obj.maxShOrder = 5;
  obj.vertices = 20000;
  obj.glossy = &g;
  const PathChooserConfig& c = chooser.config();
  EXPECT_NEAR(chooser.glossyCostMs(g, 20000, 5),
              c.glossyMsPerMillionMultiplyAdds * 576 * 625 * 3 * 1e-6 +
                  c.shMsPerMillionVertexCoefficients * 20000 * 25 * 10 * 1e-6,
              1e-12);
  EXPECT_NEAR(chooser.glossyError(g, overcast, 4), chooser.shError(overcast, 4) + 0.02, 1e-12);
  PathState st;
  Decision d = chooser.choose(obj, 400, overcast, &st);
  EXPECT_EQ(d.path, LightingPath::kGlossy) << d.reason;
  EXPECT_EQ(d.shOrder, 5);
  // Just below the threshold but inside the dead band: stays glossy.
  for (int f = 0; f < 20; ++f) d = chooser.choose(obj, c.glossyMinPixels / 1.1, overcast, &st);
  EXPECT_EQ(d.path, LightingPath::kGlossy) << d.reason;
  // Clearly smaller: SH after switchFrames frames.
  for (int f = 0; f < c.switchFrames - 1; ++f) {
    d = chooser.choose(obj, 4, overcast, &st);
    EXPECT_EQ(d.path, LightingPath::kGlossy) << "frame " << f;
  }
  d = chooser.choose(obj, 4, overcast, &st);
  EXPECT_EQ(d.path, LightingPath::kSh) << d.reason;
  PathState fresh;
  EXPECT_EQ(chooser.choose(obj, 4, overcast, &fresh).path, LightingPath::kSh);
}

// SH estimate vs measurement on an unshadowed diffuse sphere: T_lm(n) = A_l·Y_lm(n)/π, exact for
// any order, against E(n)/π by brute force over every texel of the map.
TEST(PathChooser, ShErrorEstimateWithinFactorOfBruteForce) {
  PENUMBRA_REQUIRE_DATA(overcastPath, "envmaps/royal_esplanade_1k.hdr");
  PENUMBRA_REQUIRE_DATA(spotPath, "envmaps/spot1Lux.hdr");
  PENUMBRA_REQUIRE_DATA(sunPath, "envmaps/pedestrian_overpass_1k.hdr");
  std::vector<double> zonal(8);
  for (int l = 0; l < 8; ++l) zonal[std::size_t(l)] = clampedCosineZonal(l);
  const auto normals = fibonacciSphere(300);
  const PathChooser chooser = makeChooser();
  double worst = 1;
  for (const char* name : {"envmaps/royal_esplanade_1k.hdr", "envmaps/spot1Lux.hdr",
                           "envmaps/pedestrian_overpass_1k.hdr"}) {
    const core::EnvironmentMap& env = loadMap(name);
    const LightingSpectrum& s = spectrumOf(name);
    const int w = env.equirect.width, h = env.equirect.height;
    // Brute-force exit radiance B(n) = (1/π) Σ_texels L·max(n·ω,0)·ΔΩ in long double.
    std::vector<long double> exact(normals.size() * 3, 0.0L);
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) {
        const glm::vec3 l = env.equirect.at(i, j);
        if (l == glm::vec3(0.0f)) continue;
        const glm::dvec3 d = core::equirectTexelDirection(env.mapping, w, h, i, j);
        const long double om = core::equirectTexelSolidAngle(env.mapping, w, h, i, j) / kPi;
        for (std::size_t v = 0; v < normals.size(); ++v) {
          const double c = glm::dot(normals[v], d);
          if (c <= 0) continue;
          for (int ch = 0; ch < 3; ++ch) exact[3 * v + ch] += (long double)l[ch] * c * om;
        }
      }
    const auto coeffs = core::projectEnvironment(env, 8);
    std::printf("%s\n order  estimate  measured  est/meas  lighting-side\n", name);
    for (int order = 1; order <= 8; ++order) {
      long double e2 = 0, r2 = 0;
      std::vector<double> y(std::size_t(order * order));
      for (std::size_t v = 0; v < normals.size(); ++v) {
        core::shEvaluate(order, normals[v], y.data());
        for (int ch = 0; ch < 3; ++ch) {
          long double b = 0;
          for (int i = 0; i < order * order; ++i)
            b += (long double)coeffs[std::size_t(i)][ch] * zonal[std::size_t(core::shBand(i))] /
                 kPi * y[std::size_t(i)];
          e2 += (b - exact[3 * v + ch]) * (b - exact[3 * v + ch]);
          r2 += exact[3 * v + ch] * exact[3 * v + ch];
        }
      }
      const double measured = double(std::sqrt(e2 / r2));
      const double estimate = chooser.shError(s, order);
      std::printf(" %5d  %8.4f%%  %8.4f%%  %8.3f  %8.3f%%\n", order, 100 * estimate, 100 * measured,
                  estimate / measured, 100 * s.shLightingError(order));
      if (measured > 1e-4) {
        EXPECT_GT(estimate / measured, 0.25) << name << " order " << order;
        EXPECT_LT(estimate / measured, 4.0) << name << " order " << order;
        worst = std::max(worst, std::max(estimate / measured, measured / estimate));
      }
    }
  }
  std::printf("worst SH factor %.3f\n", worst);
}

// Wavelet estimate vs measurement: k terms of the spectrum's order vs all terms, relit with the
// wavelet library's product on a dense unshadowed transport (exact float layout).
TEST(PathChooser, WaveletErrorEstimateWithinFactorOfAllTerms) {
  PENUMBRA_REQUIRE_DATA(overcastPath, "envmaps/royal_esplanade_1k.hdr");
  PENUMBRA_REQUIRE_DATA(spotPath, "envmaps/spot1Lux.hdr");
  PENUMBRA_REQUIRE_DATA(sunPath, "envmaps/pedestrian_overpass_1k.hdr");
  const DenseTransport& hero = heroTransport();
  const PathChooser chooser = makeChooser();
  runtime::ObjectCapabilities obj;
  obj.maxShOrder = 8;
  obj.vertices = hero.rows;
  obj.wavelet = &hero.info;
  runtime::WaveletObjectInfo noNorms = hero.info;
  noNorms.columnNorm.clear();
  runtime::ObjectCapabilities objNoNorms = obj;
  objNoNorms.wavelet = &noNorms;
  double worst = 1;
  for (const char* name : {"envmaps/royal_esplanade_1k.hdr", "envmaps/spot1Lux.hdr",
                           "envmaps/pedestrian_overpass_1k.hdr"}) {
    const LightingSpectrum& s = spectrumOf(name);
    runtime::WaveletRelighter relighter(*hero.wavelet, 2);
    ASSERT_TRUE(relighter.setLightingWavelets(s.wavelets()));
    std::vector<std::uint32_t> all(s.lights());
    for (std::size_t j = 0; j < all.size(); ++j) all[j] = std::uint32_t(j);
    std::vector<float> ref(hero.rows * 3), out(hero.rows * 3);
    relighter.relightTerms(all, ref.data());
    PathState st, stNoNorms;
    const Decision chosen = chooser.choose(obj, 1000, s, &st);
    std::printf("%s: %s\n     k  estimate  measured  est/meas  lighting-only est/meas\n", name,
                chosen.reason.c_str());
    std::vector<std::size_t> ks = {1, 2, 4, 6, 8, 10, 12, 15, 20, 40, 100, 200, 400, 1000};
    if (chosen.terms > 0) ks.push_back(chosen.terms);
    std::sort(ks.begin(), ks.end());
    ks.erase(std::unique(ks.begin(), ks.end()), ks.end());
    for (std::size_t k : ks) {
      std::vector<std::uint32_t> terms(s.termOrder().begin(),
                                       s.termOrder().begin() + std::ptrdiff_t(k));
      std::sort(terms.begin(), terms.end());
      relighter.relightTerms(terms, out.data());
      const double measured = relativeL2(out, ref);
      const double estimate = chooser.waveletError(obj, s, k, &st);
      const double lightingOnly = chooser.waveletError(objNoNorms, s, k, &stNoNorms);
      std::printf(" %5zu  %8.4f%%  %8.4f%%  %8.3f  %8.3f%s\n", k, 100 * estimate, 100 * measured,
                  measured > 0 ? estimate / measured : 0.0,
                  measured > 0 ? lightingOnly / measured : 0.0,
                  k == chosen.terms ? "  <- chosen" : "");
      if (measured > 1e-4) {
        EXPECT_GT(estimate / measured, 0.25) << name << " k " << k;
        EXPECT_LT(estimate / measured, 4.0) << name << " k " << k;
        worst = std::max(worst, std::max(estimate / measured, measured / estimate));
        // Measured here, not a theorem: ignoring the transport's low pass overestimates.
        EXPECT_GE(lightingOnly, estimate) << name << " k " << k;
      }
      if (k == chosen.terms) {
        EXPECT_LE(measured, 4 * kBudget) << name;
      }
    }
  }
  std::printf("worst wavelet factor %.3f\n", worst);
}

// Triple product objects: the triple path above tripleMinPixels with the fewest terms whose
// estimate meets the budget (bisection checked against the neighbours), the documented cost, SH
// below the threshold after M frames; and the estimate against the measured error of k terms
// against all terms on visibility and BRDF tables built here (a sharp and a soft map).
TEST(PathChooser, TripleTakesTheTriplePathWithTheFewestTermsWithinBudget) {
  PENUMBRA_REQUIRE_DATA(sunPath, "envmaps/pedestrian_overpass_1k.hdr");
  PENUMBRA_REQUIRE_DATA(overcastPath, "envmaps/royal_esplanade_1k.hdr");
  // 300 vertices on a sphere, visibility 1 above the horizon with two blocking caps.
  const std::size_t face = std::size_t(kN) * kN, lights = 6 * face;
  const auto normals = fibonacciSphere(300);
  core::HaarRowsOptions vo;
  vo.quantize = false;
  core::HaarRowsBuilder vb(kN, vo);
  std::vector<glm::vec3> positions, nrm;
  for (const glm::dvec3& n : normals) {
    std::vector<float> v(lights, 0.0f);
    for (int f = 0; f < 6; ++f)
      for (int j = 0; j < kN; ++j)
        for (int i = 0; i < kN; ++i) {
          const glm::dvec3 d = core::cubeTexelDirection(core::CubeFace(f), kN, i, j);
          const bool blocked = glm::dot(d, glm::normalize(glm::dvec3(1, 1, 0))) > 0.9 ||
                               glm::dot(d, glm::dvec3(0, 0, 1)) > 0.95;
          v[f * face + std::size_t(j) * kN + i] = glm::dot(d, n) > 0 && !blocked ? 1.0f : 0.0f;
        }
    vb.addTexelRow(v.data());
    positions.emplace_back(n);
    nrm.emplace_back(n);
  }
  const core::HaarRows vis = std::move(*vb.build());
  core::BrdfTableLayout layout;
  layout.faceSize = kN;
  layout.normalFaceSize = 2;
  layout.viewFaceSize = 2;
  core::BrdfLobe lambert, ggx;
  lambert.tint = glm::vec3(0.5f);
  ggx.model = core::BrdfModel::kGgx;
  ggx.roughness = 0.3f;
  std::vector<core::BrdfTable> tables;
  for (const core::BrdfLobe& l : {lambert, ggx})
    tables.push_back(std::move(*core::buildBrdfTable(l, layout, vo)));
  const runtime::TripleMaterialView material = runtime::tripleMaterialOf(tables);
  const runtime::TripleObjectInfo info =
      runtime::describeTripleProduct(core::viewOf(vis), material);
  EXPECT_EQ(info.rows, 300u);
  EXPECT_EQ(info.tableEntries, 24u * 24u);
  EXPECT_DOUBLE_EQ(info.visibilityNonZeros, double(vis.nonZeros()));

  const PathChooser chooser = makeChooser();
  const PathChooserConfig& c = chooser.config();
  runtime::ObjectCapabilities obj;
  obj.maxShOrder = 4;
  obj.vertices = 300;
  obj.triple = &info;
  EXPECT_NEAR(chooser.tripleCostMs(info, 100),
              c.waveletFixedMs + c.tripleMsPerMillionNonZeros *
                                     (info.visibilityNonZeros + 300 * (info.entryNonZeros + 200)) *
                                     1e-6,
              1e-12);
  for (const char* name :
       {"envmaps/pedestrian_overpass_1k.hdr", "envmaps/royal_esplanade_1k.hdr"}) {
    const LightingSpectrum& s = spectrumOf(name);
    PathState st;
    Decision d = chooser.choose(obj, 400, s, &st);
    ASSERT_EQ(d.path, LightingPath::kTriple) << d.reason;
    ASSERT_GT(d.terms, 0u);
    if (d.withinBudget && d.terms > 1) {
      EXPECT_LE(chooser.tripleError(info, s, d.terms), kBudget);
      EXPECT_GT(chooser.tripleError(info, s, d.terms - 1), kBudget);
    }
    // The estimate against the measured error of the chosen and a few other term counts.
    runtime::TripleRelighter r(core::viewOf(vis), material, positions, nrm);
    ASSERT_TRUE(r.setLightingWavelets(s.wavelets()));
    std::vector<std::uint32_t> all(s.lights());
    for (std::size_t j = 0; j < all.size(); ++j) all[j] = std::uint32_t(j);
    const glm::vec3 eye(0, 1, 4);
    std::vector<float> ref(900), out(900);
    r.relightTerms(all, eye, ref.data());
    std::printf("%s: %s\n     k  estimate  measured\n", name, d.reason.c_str());
    for (std::size_t k : std::initializer_list<std::size_t>{10, 30, 100, 300, d.terms}) {
      std::vector<std::uint32_t> terms(s.termOrder().begin(),
                                       s.termOrder().begin() + std::ptrdiff_t(k));
      std::sort(terms.begin(), terms.end());
      r.relightTerms(terms, eye, out.data());
      const double measured = relativeL2(out, ref), estimate = chooser.tripleError(info, s, k);
      std::printf(" %5zu  %8.4f%%  %8.4f%%\n", k, 100 * estimate, 100 * measured);
      // The lighting's truncation error bounds the product's here (the transport is a low pass);
      // measured, not a theorem.
      EXPECT_LE(measured, 1.5 * estimate + 1e-6) << name << " k " << k;
    }
    // Small on screen: SH after switchFrames frames.
    for (int f = 0; f < c.switchFrames; ++f) d = chooser.choose(obj, 8, s, &st);
    EXPECT_EQ(d.path, LightingPath::kSh) << d.reason;
  }
}
