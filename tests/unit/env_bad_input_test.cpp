// Bad environment-map inputs, written into a temporary directory here: each must give its Status
// class (I/O 2, invalid input 3) and a message that names the file and the problem.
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
#include <filesystem>
#include <fstream>
#include <limits>

using namespace penumbra;
using core::ErrorClass;
using core::ImageRgb;

namespace {

// This process's own directory, removed at exit (two runs at once, or ctest -j, never share it).
std::string tempDir() {
  static const penumbra::test::TempDir dir;
  return dir.path().string();
}

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string readBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

void writeExrFloat(const std::string& path, const ImageRgb& img) {
  Imf::Header h(img.width, img.height);
  for (const char* c : {"R", "G", "B"}) h.channels().insert(c, Imf::Channel(Imf::FLOAT));
  Imf::OutputFile file(path.c_str(), h);
  Imf::FrameBuffer fb;
  char* base = const_cast<char*>(reinterpret_cast<const char*>(img.rgb.data()));
  const char* names[3] = {"R", "G", "B"};
  for (int c = 0; c < 3; ++c) {
    fb.insert(names[c], Imf::Slice(Imf::FLOAT, base + 4 * c, 12, 12 * std::size_t(img.width)));
  }
  file.setFrameBuffer(fb);
  file.writePixels(img.height);
}

// Loads and expects failure of class `cls` with a message holding `path`'s name and `words`.
void expectFailure(const std::string& path, ErrorClass cls, const std::string& words,
                   bake::EnvLoadOptions o = {}) {
  auto env = bake::loadEnvironment(path, o);
  ASSERT_FALSE(env) << path << " loaded";
  const core::Status s = env.status();
  EXPECT_EQ(s.errorClass(), cls) << s.message();
  EXPECT_NE(s.message().find(std::filesystem::path(path).filename().string()), std::string::npos)
      << s.message();
  EXPECT_NE(s.message().find(words), std::string::npos) << s.message();
}

}  // namespace

TEST(EnvBadInput, MissingFileIsAnIoError) {
  expectFailure(tempDir() + "/missing.hdr", ErrorClass::kIo, "no such file");
  const std::string dir = tempDir() + "/emptyfaces";
  std::filesystem::create_directories(dir);
  expectFailure(dir, ErrorClass::kIo, "face px not found");
}

TEST(EnvBadInput, NonHdrFilesAreRejectedByMagic) {
  const std::string dir = tempDir();
  writeBytes(dir + "/image.png", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16));
  writeBytes(dir + "/notes.hdr", "just some text, not an image\n");
  writeBytes(dir + "/empty.exr", "");
  for (const char* f : {"/image.png", "/notes.hdr"}) {
    expectFailure(dir + f, ErrorClass::kInvalidInput,
                  "not an HDR image (expected OpenEXR or Radiance .hdr)");
  }
  expectFailure(dir + "/empty.exr", ErrorClass::kInvalidInput, "empty file");
}

TEST(EnvBadInput, TruncatedFilesAreInvalid) {
  PENUMBRA_REQUIRE_DATA(hdr, "envmaps/royal_esplanade_1k.hdr");
  const std::string dir = tempDir();
  const std::string full = readBytes(hdr);
  writeBytes(dir + "/cut.hdr", full.substr(0, full.size() / 2));
  expectFailure(dir + "/cut.hdr", ErrorClass::kInvalidInput, "truncated");
  writeBytes(dir + "/cut_header.hdr", full.substr(0, 20));
  expectFailure(dir + "/cut_header.hdr", ErrorClass::kInvalidInput, "Radiance");

  ImageRgb img(64, 32);
  for (std::size_t k = 0; k < img.rgb.size(); ++k) img.rgb[k] = float(k % 97) * 0.37f;
  ASSERT_TRUE(bake::writeExrRgb(dir + "/whole.exr", img));
  const std::string exr = readBytes(dir + "/whole.exr");
  ASSERT_TRUE(bake::loadEnvironment(dir + "/whole.exr", {}));
  for (std::size_t keep : {exr.size() * 3 / 4, exr.size() / 2, std::size_t(40)}) {
    writeBytes(dir + "/cut.exr", exr.substr(0, keep));
    expectFailure(dir + "/cut.exr", ErrorClass::kInvalidInput, "OpenEXR");
  }
}

TEST(EnvBadInput, ZeroAndAbsurdSizes) {
  const std::string dir = tempDir();
  writeBytes(dir + "/zero.hdr", "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 0 +X 0\n");
  expectFailure(dir + "/zero.hdr", ErrorClass::kInvalidInput, "zero size");
  writeBytes(dir + "/huge.hdr", "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 100000 +X 200000\n");
  expectFailure(dir + "/huge.hdr", ErrorClass::kInvalidInput, "absurd image size");
  // A real 70000×1 EXR: one side over the limit although it is small.
  writeExrFloat(dir + "/wide.exr", ImageRgb(70000, 1));
  expectFailure(dir + "/wide.exr", ErrorClass::kInvalidInput, "absurd image size");
}

TEST(EnvBadInput, WrongAspectForTheLayout) {
  const std::string dir = tempDir();
  ASSERT_TRUE(bake::writeExrRgb(dir + "/odd.exr", ImageRgb(30, 7)));
  expectFailure(dir + "/odd.exr", ErrorClass::kInvalidInput, "cannot tell the layout");
  ASSERT_TRUE(bake::writeExrRgb(dir + "/eq.exr", ImageRgb(64, 32)));
  bake::EnvLoadOptions o;
  o.layout = bake::EnvLayout::kHCross;
  expectFailure(dir + "/eq.exr", ErrorClass::kInvalidInput, "hcross needs 4:3", o);
  o.layout = bake::EnvLayout::kProbe;
  expectFailure(dir + "/eq.exr", ErrorClass::kInvalidInput, "probe needs 1:1", o);
  ASSERT_TRUE(bake::writeExrRgb(dir + "/sq.exr", ImageRgb(32, 32)));
  o.layout = bake::EnvLayout::kEquirect;
  expectFailure(dir + "/sq.exr", ErrorClass::kInvalidInput, "equirect needs 2:1", o);
}

TEST(EnvBadInput, NonFiniteTexelsNeedReplaceNonFinite) {
  const std::string dir = tempDir();
  ImageRgb img(16, 8);
  for (float& v : img.rgb) v = 0.5f;
  img.set(3, 2, glm::vec3(std::numeric_limits<float>::quiet_NaN(), 1.0f, 1.0f));
  img.set(5, 5, glm::vec3(1.0f, std::numeric_limits<float>::infinity(), 1.0f));
  img.set(7, 1, glm::vec3(-2.0f, 1.0f, 1.0f));
  writeExrFloat(dir + "/nan.exr", img);
  expectFailure(dir + "/nan.exr", ErrorClass::kInvalidInput, "2 non-finite texels");
  expectFailure(dir + "/nan.exr", ErrorClass::kInvalidInput, "--replace-nonfinite");
  bake::EnvLoadOptions o;
  o.replaceNonFinite = true;
  bake::EnvLoadStats stats;
  auto env = bake::loadEnvironment(dir + "/nan.exr", o, &stats);
  ASSERT_TRUE(env) << env.status().message();
  EXPECT_EQ(stats.nonfiniteTexels, 2u);
  EXPECT_EQ(stats.negativeTexels, 1u);
  EXPECT_EQ(env->equirect.at(3, 2), glm::vec3(0.0f, 1.0f, 1.0f));
  EXPECT_EQ(env->equirect.at(5, 5), glm::vec3(1.0f, 0.0f, 1.0f));
  EXPECT_EQ(env->equirect.at(7, 1).x, -2.0f);  // negative texels are kept unless clampNegative
}

TEST(EnvBadInput, FacesMustBeSquareAndEqual) {
  const std::string dir = tempDir() + "/faces";
  std::filesystem::create_directories(dir);
  for (const char* f : {"px", "nx", "py", "ny", "pz", "nz"}) {
    ASSERT_TRUE(bake::writeExrRgb(dir + "/" + f + ".exr", ImageRgb(8, 8)));
  }
  ASSERT_TRUE(bake::loadEnvironment(dir, {}));
  ASSERT_TRUE(bake::writeExrRgb(dir + "/pz.exr", ImageRgb(16, 16)));
  expectFailure(dir, ErrorClass::kInvalidInput, "faces must be equal-sized");
  ASSERT_TRUE(bake::writeExrRgb(dir + "/pz.exr", ImageRgb(8, 4)));
  // Through a pattern: the message names the face file itself.
  auto env = bake::loadEnvironment(dir + "/%s.exr", {});
  ASSERT_FALSE(env);
  EXPECT_EQ(env.status().errorClass(), ErrorClass::kInvalidInput);
  EXPECT_NE(env.status().message().find("pz.exr: cube face is 8x4, not square"), std::string::npos)
      << env.status().message();
}
