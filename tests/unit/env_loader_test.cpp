// bake/env on the real maps of shared/data/envmaps (MANIFEST.txt gives the reference statistics,
// measured there with an independent reader) and on files written here with OpenEXR itself.
#include <penumbra/bake/env_loader.h>
#include <penumbra/bake/exr_writer.h>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <gtest/gtest.h>

#include "run_process.h"
#include "test_data.h"

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <filesystem>

using namespace penumbra;
using core::EquirectMapping;
using core::ImageRgb;

namespace {

double luminance(const glm::vec3& c) { return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z; }

struct MapStats {
  double maxLuminance = 0, energy = 0;  // energy: Σ luminance·ΔΩ
  std::size_t nonZero = 0;
  int lastX = -1, lastY = -1;
};

MapStats equirectStats(const core::EnvironmentMap& env) {
  MapStats s;
  const ImageRgb& img = env.equirect;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const glm::vec3 c = img.at(x, y);
      const double l = luminance(c);
      s.maxLuminance = std::max(s.maxLuminance, l);
      s.energy += l * core::equirectTexelSolidAngle(env.mapping, img.width, img.height, x, y);
      if (c != glm::vec3(0.0f)) {
        ++s.nonZero;
        s.lastX = x, s.lastY = y;
      }
    }
  }
  return s;
}

// This process's own directory, removed at exit (two runs at once, or ctest -j, never share it).
std::string tempDir() {
  static const penumbra::test::TempDir dir;
  return dir.path().string();
}

}  // namespace

TEST(EnvLoader, EveryShippedMapLoads) {
  PENUMBRA_REQUIRE_DATA(dir, "envmaps");
  int loaded = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    bake::EnvLoadStats stats;
    auto env = bake::loadEnvironment(entry.path().string(), {}, &stats);
    ASSERT_TRUE(env) << entry.path() << ": " << env.status().message();
    EXPECT_GT(stats.texels, 100000u) << entry.path();
    EXPECT_EQ(stats.nonfiniteTexels, 0u) << entry.path();
    EXPECT_EQ(env->texels(), stats.texels);
    ++loaded;
  }
  EXPECT_EQ(loaded, 6);  // five maps and the pisa_cube directory
}

TEST(EnvLoader, Spot1LuxHasOneTexelAndUnitEnergy) {
  PENUMBRA_REQUIRE_DATA(path, "envmaps/spot1Lux.hdr");
  bake::EnvLoadStats stats;
  auto env = bake::loadEnvironment(path, {}, &stats);
  ASSERT_TRUE(env) << env.status().message();
  EXPECT_EQ(stats.layout, bake::EnvLayout::kEquirect);
  EXPECT_EQ(env->mapping, EquirectMapping::kThreeJs);
  EXPECT_EQ(env->equirect.width, 1024);
  EXPECT_EQ(env->equirect.height, 512);
  EXPECT_EQ(stats.format.rfind("Radiance", 0), 0u) << stats.format;
  const MapStats s = equirectStats(*env);
  EXPECT_EQ(s.nonZero, 1u);
  EXPECT_EQ(s.lastX, 597);
  EXPECT_EQ(s.lastY, 213);
  EXPECT_EQ(env->equirect.at(597, 213), glm::vec3(26368.0f));
  // MANIFEST: texel solid angle 3.6377e-5 sr, integral 0.959.
  EXPECT_NEAR(core::equirectTexelSolidAngle(EquirectMapping::kThreeJs, 1024, 512, 597, 213),
              3.6377e-5, 1e-9);
  std::printf("spot1Lux: energy %.6f\n", s.energy);
  EXPECT_NEAR(s.energy, 0.959, 0.001);
}

TEST(EnvLoader, RadianceMapsMatchManifestStatistics) {
  PENUMBRA_REQUIRE_DATA(sun, "envmaps/pedestrian_overpass_1k.hdr");
  PENUMBRA_REQUIRE_DATA(soft, "envmaps/royal_esplanade_1k.hdr");
  auto a = bake::loadEnvironment(sun, {});
  auto b = bake::loadEnvironment(soft, {});
  ASSERT_TRUE(a) << a.status().message();
  ASSERT_TRUE(b) << b.status().message();
  EXPECT_NEAR(equirectStats(*a).maxLuminance, 69350, 0.01 * 69350);
  EXPECT_NEAR(equirectStats(*b).maxLuminance, 275, 0.01 * 275);
}

TEST(EnvLoader, DwabCourtyardCountsItsNegativeTexels) {
  PENUMBRA_REQUIRE_DATA(path, "envmaps/blender_courtyard.exr");
  bake::EnvLoadStats stats;
  auto env = bake::loadEnvironment(path, {}, &stats);
  ASSERT_TRUE(env) << env.status().message();
  EXPECT_NE(stats.format.find("DWAB"), std::string::npos) << stats.format;
  EXPECT_NE(stats.format.find("float"), std::string::npos) << stats.format;
  EXPECT_EQ(env->mapping, EquirectMapping::kThreeJs);  // no envmap attribute
  RecordProperty("negative_texels", std::to_string(stats.negativeTexels));
  std::printf("courtyard: %zu negative texels\n", stats.negativeTexels);
  EXPECT_NEAR(double(stats.negativeTexels), 1188.0, 12.0);  // MANIFEST: about 1,188
  EXPECT_NEAR(equirectStats(*env).maxLuminance, 52.9, 0.01 * 52.9);
  std::size_t negatives = 0;
  for (float v : env->equirect.rgb) negatives += v < 0;
  EXPECT_GT(negatives, 0u);  // kept unless asked

  bake::EnvLoadOptions clamp;
  clamp.clampNegative = true;
  bake::EnvLoadStats clamped;
  auto env2 = bake::loadEnvironment(path, clamp, &clamped);
  ASSERT_TRUE(env2);
  EXPECT_EQ(clamped.negativeTexels, stats.negativeTexels);
  for (float v : env2->equirect.rgb) ASSERT_GE(v, 0.0f);
}

TEST(EnvLoader, TiledMipMappedStageUsesOpenExrLatLong) {
  PENUMBRA_REQUIRE_DATA(path, "envmaps/StageEnvLatLong.exr");
  bake::EnvLoadStats stats;
  auto env = bake::loadEnvironment(path, {}, &stats);
  ASSERT_TRUE(env) << env.status().message();
  EXPECT_EQ(env->kind, core::EnvironmentMap::Kind::kEquirect);
  EXPECT_EQ(env->mapping, EquirectMapping::kOpenExrLatLong);
  EXPECT_EQ(env->equirect.width, 1000);  // the full-resolution level
  EXPECT_EQ(env->equirect.height, 500);
  for (const char* word : {"half", "ZIP", "tiled", "mip-mapped", "envmap=latlong"}) {
    EXPECT_NE(stats.format.find(word), std::string::npos) << stats.format;
  }
  EXPECT_NEAR(equirectStats(*env).maxLuminance, 4096, 0.01 * 4096);
}

TEST(EnvLoader, PisaCubeLoadsAsFaces) {
  PENUMBRA_REQUIRE_DATA(dir, "envmaps/pisa_cube");
  for (const std::string& path : {dir, dir + "/%s.hdr"}) {
    bake::EnvLoadStats stats;
    auto env = bake::loadEnvironment(path, {}, &stats);
    ASSERT_TRUE(env) << env.status().message();
    EXPECT_EQ(env->kind, core::EnvironmentMap::Kind::kCube);
    EXPECT_EQ(env->cubeSize(), 256);
    EXPECT_EQ(stats.layout, bake::EnvLayout::kFaces);
    EXPECT_EQ(stats.texels, 6u * 256 * 256);
    double maxL = 0;
    for (const auto& f : env->faces)
      for (int y = 0; y < 256; ++y)
        for (int x = 0; x < 256; ++x) maxL = std::max(maxL, luminance(f.at(x, y)));
    EXPECT_GT(maxL, 1.0);  // HDR data, not clamped to [0, 1]
  }
}

TEST(EnvLoader, ExrFloatIsNotRoundedToHalfAndDataWindowOffsetIsHandled) {
  // Written with Imf directly: a data window that does not start at (0, 0), float values that
  // half cannot hold, and a Y-only file.
  const std::string dir = tempDir();
  const int w = 8, h = 4;
  const Imath::Box2i dw(Imath::V2i(10, 20), Imath::V2i(10 + w - 1, 20 + h - 1));
  std::vector<float> rgb(std::size_t(w) * h * 3);
  for (std::size_t k = 0; k < rgb.size(); ++k) rgb[k] = 1.0f + float(k) * 1e-4f;
  {
    Imf::Header header(Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(40, 40)), dw);
    for (const char* c : {"R", "G", "B"}) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
    Imf::OutputFile file((dir + "/offset.exr").c_str(), header);
    Imf::FrameBuffer fb;
    const char* names[3] = {"R", "G", "B"};
    for (int c = 0; c < 3; ++c) {
      fb.insert(names[c], Imf::Slice::Make(Imf::FLOAT, rgb.data() + c, dw, 12, 12 * w));
    }
    file.setFrameBuffer(fb);
    file.writePixels(h);
  }
  {
    Imf::Header header(w, h);
    header.channels().insert("Y", Imf::Channel(Imf::HALF));
    std::vector<Imath::half> y(std::size_t(w) * h, Imath::half(3.5f));
    Imf::OutputFile file((dir + "/grey.exr").c_str(), header);
    Imf::FrameBuffer fb;
    fb.insert("Y", Imf::Slice(Imf::HALF, reinterpret_cast<char*>(y.data()), 2, 2 * w));
    file.setFrameBuffer(fb);
    file.writePixels(h);
  }
  auto env = bake::loadEnvironment(dir + "/offset.exr", {});
  ASSERT_TRUE(env) << env.status().message();
  ASSERT_EQ(env->equirect.width, w);
  ASSERT_EQ(env->equirect.height, h);
  EXPECT_EQ(env->equirect.rgb, rgb);  // bit-exact: no half rounding, no shift

  bake::EnvLoadStats stats;
  auto grey = bake::loadEnvironment(dir + "/grey.exr", {}, &stats);
  ASSERT_TRUE(grey) << grey.status().message();
  EXPECT_EQ(grey->equirect.at(3, 2), glm::vec3(3.5f));
  EXPECT_NE(stats.format.find("Y only"), std::string::npos);
}

TEST(EnvLoader, WriterRoundTripsFloatExr) {
  const std::string path = tempDir() + "/round.exr";
  ImageRgb img(16, 8);
  for (std::size_t k = 0; k < img.rgb.size(); ++k)
    img.rgb[k] = std::ldexp(1.0f + k * 1e-3f, int(k % 40) - 20);
  ASSERT_TRUE(bake::writeExrRgb(path, img));
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp." + std::to_string(::getpid())));
  auto env = bake::loadEnvironment(path, {});
  ASSERT_TRUE(env) << env.status().message();
  EXPECT_EQ(env->equirect.rgb, img.rgb);
  // A directory that does not exist → I/O error naming the path.
  const core::Status bad = bake::writeExrRgb(tempDir() + "/no/such/dir/x.exr", img);
  EXPECT_EQ(bad.errorClass(), core::ErrorClass::kIo);
  EXPECT_NE(bad.message().find("x.exr"), std::string::npos);
}
