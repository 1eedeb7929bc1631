// `penumbra-bake inverse-lighting` and `penumbra-render --ratio-photo` on bad inputs: each case
// asserts the exit class (1 usage, 2 I/O, 3 invalid input) and the words of the one-line message.
// The photos are written here (the teapot from the shared data fills the view); none needs GL.
#include <penumbra/bake/exr_writer.h>

#include <gtest/gtest.h>
#include <stb_image_write.h>

#include "run_process.h"
#include "test_data.h"

#include <cmath>
#include <string>

namespace penumbra {
namespace {

using test::runCommand;
using test::shellQuote;

const char* kCamera = "eye=0.2,3.5,9;target=0.2,1.5,0;fov=45";

core::ImageRgb grey(int w, int h) {
  core::ImageRgb img(w, h);
  for (float& v : img.rgb) v = 0.5f;
  return img;
}

class InverseLightingCli : public ::testing::Test {
 protected:
  void SetUp() override {
    mesh_ = test::dataPath("meshes/teapot.obj");
    ASSERT_TRUE(std::filesystem::exists(mesh_)) << "test data missing: " << mesh_;
    photo_ = dir_.file("photo.exr");
    ASSERT_TRUE(bake::writeExrRgb(photo_, grey(40, 30)));
  }
  test::ProcessResult inverse(const std::string& photo, const std::string& extra) {
    return runCommand(shellQuote(PENUMBRA_BAKE) + " inverse-lighting " + shellQuote(mesh_) +
                      " --photo " + shellQuote(photo) + " --camera " + shellQuote(kCamera) +
                      " --transfer unshadowed --quiet -o " + shellQuote(dir_.file("sh.json")) +
                      " " + extra);
  }
  test::TempDir dir_;
  std::string mesh_, photo_;
};

TEST_F(InverseLightingCli, PhotoSizeDiffersFromTheCamera) {
  auto r = inverse(photo_, "--width 64 --height 30");
  EXPECT_EQ(r.exitCode, 3) << r.err;
  EXPECT_NE(r.err.find("40x30"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("64x30"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST_F(InverseLightingCli, AllMaskedIsInvalidInput) {
  std::vector<unsigned char> zero(40 * 30, 0);
  const std::string mask = dir_.file("mask.png");
  ASSERT_TRUE(stbi_write_png(mask.c_str(), 40, 30, 1, zero.data(), 40));
  auto r = inverse(photo_, "--mask " + shellQuote(mask));
  EXPECT_EQ(r.exitCode, 3) << r.err;
  EXPECT_NE(r.err.find("excludes every pixel"), std::string::npos) << r.err;
  // A mask that keeps only a corner the teapot does not cover: no usable pixel, and why.
  zero[0] = 255;
  ASSERT_TRUE(stbi_write_png(mask.c_str(), 40, 30, 1, zero.data(), 40));
  r = inverse(photo_, "--mask " + shellQuote(mask));
  EXPECT_EQ(r.exitCode, 3) << r.err;
  EXPECT_NE(r.err.find("outside the mask"), std::string::npos) << r.err;
  // The wrong size.
  ASSERT_TRUE(stbi_write_png(mask.c_str(), 30, 30, 1, zero.data(), 30));
  r = inverse(photo_, "--mask " + shellQuote(mask));
  EXPECT_EQ(r.exitCode, 3) << r.err;
  EXPECT_NE(r.err.find("30x30"), std::string::npos) << r.err;
}

TEST_F(InverseLightingCli, NanPixelsOnTheModelAreInvalidInput) {
  core::ImageRgb img = grey(40, 30);
  img.set(20, 15, {std::nanf(""), 0.5f, 0.5f});
  img.set(21, 15, {INFINITY, 0.5f, 0.5f});
  const std::string nan = dir_.file("nan.exr");
  ASSERT_TRUE(bake::writeExrRgb(nan, img));
  auto r = inverse(nan, "");
  EXPECT_EQ(r.exitCode, 3) << r.err;
  EXPECT_NE(r.err.find("2 pixels on the model are NaN or infinite"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(20, 15)"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_.file("sh.json")));
}

TEST_F(InverseLightingCli, UsageAndIoErrors) {
  auto r = inverse(dir_.file("missing.exr"), "");
  EXPECT_EQ(r.exitCode, 2) << r.err;
  r = inverse(photo_, "--order 9");
  EXPECT_EQ(r.exitCode, 1) << r.err;
  r = inverse(photo_, "--basis haar --cube 12");
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_NE(r.err.find("power of two"), std::string::npos) << r.err;
  r = inverse(photo_, "--lambda 0.1");
  EXPECT_EQ(r.exitCode, 1) << r.err;
  r = inverse(photo_, "--report " + shellQuote(photo_));  // would replace an input
  EXPECT_EQ(r.exitCode, 1) << r.err;
  r = inverse(dir_.file("../" + dir_.path().filename().string()), "");  // a directory
  EXPECT_EQ(r.exitCode, 2) << r.err;
}

TEST_F(InverseLightingCli, CameraLooksAway) {
  auto r = runCommand(shellQuote(PENUMBRA_BAKE) + " inverse-lighting " + shellQuote(mesh_) +
                      " --photo " + shellQuote(photo_) +
                      " --camera 'eye=0,0,9;target=0,0,20;fov=30' --transfer unshadowed --quiet "
                      "-o " +
                      shellQuote(dir_.file("sh.json")));
  EXPECT_EQ(r.exitCode, 3) << r.err;
  EXPECT_NE(r.err.find("shows the model"), std::string::npos) << r.err;
}

#ifdef PENUMBRA_RENDER
TEST_F(InverseLightingCli, RatioPhotoSizeAndMissingLighting) {
  PENUMBRA_REQUIRE_DATA(map, "envmaps/royal_esplanade_1k.hdr");
  const std::string base =
      shellQuote(PENUMBRA_RENDER) + " --mesh " + shellQuote(mesh_) + " --env " + shellQuote(map) +
      " --exr " + shellQuote(dir_.file("out.exr")) + " --ratio-photo " + shellQuote(photo_);
  auto r = runCommand(base);
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_NE(r.err.find("--ratio-lighting"), std::string::npos) << r.err;
  r = runCommand(base + " --ratio-lighting " + shellQuote(dir_.file("none.json")) +
                 " --width 64 --height 30");
  EXPECT_EQ(r.exitCode, 3) << r.err;
  EXPECT_NE(r.err.find("40x30"), std::string::npos) << r.err;
}
#endif

}  // namespace
}  // namespace penumbra
