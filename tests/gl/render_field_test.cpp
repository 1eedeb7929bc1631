// A 4D incident light field end to end: `penumbra-bake reflectance-field capture --cells 2` of
// the teapot (direction patches × light-plane cells), imported into a pack of cell-wavelet slices,
// relit by penumbra-bake and by penumbra-render (CPU and --gpu) under a uniform sky through a
// 2×2 pattern on the plane. For a partition, relighting weighs each basis image by the new light's
// mean over its patch — here the pattern value of its cell — so the relit image is the weighted
// sum of the basis images, summed here from the EXR files the capture wrote, independently of the
// importer, the separable Haar, the relighters and the GPU. Then the usage errors.
#include <penumbra/bake/exr_writer.h>
#include <penumbra/bake/hdr_image.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "gl_test_context.h"
#include "run_process.h"
#include "test_data.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

namespace penumbra {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::runCommand;
using test::shellQuote;

const char* kView = "eye=0.2,3.5,9;target=0.2,1.5,0;fov=45;size=16x12";
const float kPattern[4] = {1.0f, 0.25f, 0.5f, 2.0f};  // cells (0,0), (1,0), (0,1), (1,1)

// A 16×8 equirect Radiance map of radiance 1 everywhere (flat RGBE scanlines: 128 128 128 129).
void writeUniformSky(const std::string& path) {
  std::ofstream f(path, std::ios::binary);
  f << "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 8 +X 16\n";
  for (int i = 0; i < 16 * 8; ++i) f << char(128) << char(128) << char(128) << char(129);
}

double relativeL2(const std::vector<float>& a, const std::vector<double>& ref) {
  double num = 0, den = 0;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    num += (a[k] - ref[k]) * (a[k] - ref[k]);
    den += ref[k] * ref[k];
  }
  return std::sqrt(num / den);
}

class RenderField : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string mesh = test::dataPath("meshes/teapot.obj");
    ASSERT_TRUE(fs::exists(mesh)) << "test data missing: " << mesh;
    field_ = dir_.file("field");
    fs::create_directory(field_);
    const auto r = runCommand(shellQuote(PENUMBRA_BAKE_EXE) + " reflectance-field capture " +
                              shellQuote(mesh) + " --view " + shellQuote(kView) +
                              " --cube 4 --grid 2 --fine-cube 8 --rays 1 --cells 2 --fine-cells 4"
                              " --plane 'origin=-6,7,-6;u=12,0,0;v=0,0,12' -o " +
                              shellQuote(field_));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    sky_ = dir_.file("sky.hdr");
    writeUniformSky(sky_);
    core::ImageRgb p(2, 2);
    for (int i = 0; i < 4; ++i)
      for (int c = 0; c < 3; ++c) p.rgb[3 * i + c] = kPattern[i];
    pattern_ = dir_.file("pattern.exr");
    ASSERT_TRUE(bake::writeExrRgb(pattern_, p));
    pack_ = dir_.file("field.pnb");
  }
  test::TempDir dir_;
  std::string field_, sky_, pattern_, pack_;
};

TEST_F(RenderField, PatternLitFieldIsTheCellWeightedSumOfItsBasisImages) {
  std::ifstream mf(field_ + "/manifest.json");
  const json m = json::parse(mf);
  ASSERT_EQ(m["cells"], 2);
  ASSERT_EQ(m["images"].size(), 96u);  // 6 faces × 2×2 patches × 2×2 cells
  std::vector<double> ref(16 * 12 * 3, 0.0);
  for (const json& im : m["images"]) {
    const auto cells = im["basis"]["cells"].get<std::vector<int>>();
    ASSERT_EQ(cells[2] - cells[0], 1);
    auto img = bake::loadHdrImage(field_ + "/" + im["file"].get<std::string>());
    ASSERT_TRUE(img) << img.status().message();
    const float w = kPattern[cells[1] * 2 + cells[0]];
    for (std::size_t k = 0; k < ref.size(); ++k) ref[k] += w * double(img->rgb[k]);
  }
  const std::string bakeRelit = dir_.file("bake.exr");
  auto r =
      runCommand(shellQuote(PENUMBRA_BAKE_EXE) + " reflectance-field import " + shellQuote(field_) +
                 " --bits 0 -o " + shellQuote(pack_) + " --env " + shellQuote(sky_) +
                 " --pattern " + shellQuote(pattern_) + " --relit " + shellQuote(bakeRelit));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  auto fromBake = bake::loadHdrImage(bakeRelit);
  ASSERT_TRUE(fromBake) << fromBake.status().message();
  const double eBake = relativeL2(fromBake->rgb, ref);

  if (!gl::HeadlessContext::create()) {
    if (test::ciRequiresGl()) FAIL() << "CI=true but no OpenGL context";
    GTEST_SKIP() << "no OpenGL context";
  }
  const std::string cpu = dir_.file("cpu.exr"), gpu = dir_.file("gpu.exr");
  const std::string common = " --pack " + shellQuote(pack_) + " --env " + shellQuote(sky_) +
                             " --pattern " + shellQuote(pattern_) + " --exr ";
  r = runCommand(shellQuote(PENUMBRA_RENDER_EXE) + common + shellQuote(cpu));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("2x2 light-plane cells (4D)"), std::string::npos) << r.out;
  r = runCommand(shellQuote(PENUMBRA_RENDER_EXE) + common + shellQuote(gpu) + " --gpu");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("on the GPU"), std::string::npos) << r.out;
  auto fromCpu = bake::loadHdrImage(cpu), fromGpu = bake::loadHdrImage(gpu);
  ASSERT_TRUE(fromCpu && fromGpu);
  const double eCpu = relativeL2(fromCpu->rgb, ref), eGpu = relativeL2(fromGpu->rgb, ref);
  std::printf(
      "4D field under a patterned sky vs the cell-weighted sum of its 96 basis images: "
      "relative L2 bake %.3g, render CPU %.3g, render GPU %.3g\n",
      eBake, eCpu, eGpu);
  EXPECT_LT(eBake, 1e-6);
  EXPECT_LT(eCpu, 1e-6);
  EXPECT_LT(eGpu, 1e-6);
  // One routine: penumbra-render's CPU image is penumbra-bake's, and the GPU product the CPU's.
  EXPECT_EQ(fromCpu->rgb, fromBake->rgb);
  EXPECT_EQ(fromGpu->rgb, fromCpu->rgb);
}

TEST_F(RenderField, UsageErrorsExitOne) {
  auto r = runCommand(shellQuote(PENUMBRA_BAKE_EXE) + " reflectance-field import " +
                      shellQuote(field_) + " -o " + shellQuote(pack_));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  // --pattern without --relit; a 4D capture with Gaussian bases; a malformed plane.
  r = runCommand(shellQuote(PENUMBRA_BAKE_EXE) + " reflectance-field import " + shellQuote(field_) +
                 " -o " + shellQuote(dir_.file("x.pnb")) + " --pattern " + shellQuote(pattern_));
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_FALSE(fs::exists(dir_.file("x.pnb")));
  const std::string mesh = test::dataPath("meshes/teapot.obj");
  r = runCommand(shellQuote(PENUMBRA_BAKE_EXE) + " reflectance-field capture " + shellQuote(mesh) +
                 " --cells 2 --basis gaussian -o " + shellQuote(field_));
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_NE(r.err.find("--basis box"), std::string::npos) << r.err;
  r = runCommand(shellQuote(PENUMBRA_BAKE_EXE) + " reflectance-field capture " + shellQuote(mesh) +
                 " --cells 2 --plane 'origin=0,1;u=1,0,0;v=0,0,1' -o " + shellQuote(field_));
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_NE(r.err.find("--plane"), std::string::npos) << r.err;
  // penumbra-render: --pattern on a pack that is not a field.
  r = runCommand(shellQuote(PENUMBRA_RENDER_EXE) + " --pack " + shellQuote(pack_) + " --env " +
                 shellQuote(sky_) + " --pattern " + shellQuote(dir_.file("nosuch.exr")) +
                 " --exr " + shellQuote(dir_.file("o.exr")));
  EXPECT_EQ(r.exitCode, 2) << r.err;  // the pattern file is missing: an I/O error naming it
  EXPECT_NE(r.err.find("nosuch.exr"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace penumbra
