// `penumbra-bake reflectance-field` through its files: a captured field of the teapot (box
// patches that partition the sphere) imported and relit under a uniform sky of radiance 1. For a
// partition, relighting weighs each basis image by the new light's mean over its patch, so under
// L = 1 the relit image is the plain sum of the basis images — summed here from the EXR files the
// capture wrote, independently of the importer, the Haar transport and the relighter. Then the
// manifest's checks as the command reports them (exit class, one line naming the entry or file).
#include <penumbra/bake/hdr_image.h>
#include <penumbra/runtime/pack.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_process.h"
#include "test_data.h"

#include <algorithm>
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

test::ProcessResult bake(const std::string& args) {
  return runCommand(shellQuote(PENUMBRA_BAKE) + " reflectance-field " + args);
}

// A 16×8 equirect Radiance map of radiance 1 everywhere (flat RGBE scanlines: 128 128 128 129).
void writeUniformSky(const std::string& path) {
  std::ofstream f(path, std::ios::binary);
  f << "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 8 +X 16\n";
  for (int i = 0; i < 16 * 8; ++i) f << char(128) << char(128) << char(128) << char(129);
}

class ReflectanceCli : public ::testing::Test {
 protected:
  void SetUp() override {
    mesh_ = test::dataPath("meshes/teapot.obj");
    ASSERT_TRUE(fs::exists(mesh_)) << "test data missing: " << mesh_;
    field_ = dir_.file("field");
    fs::create_directory(field_);
    const auto r = bake("capture " + shellQuote(mesh_) + " --view " + shellQuote(kView) +
                        " --cube 4 --grid 2 --fine-cube 8 --rays 1 -o " + shellQuote(field_));
    ASSERT_EQ(r.exitCode, 0) << r.err;
  }
  json manifest() const {
    std::ifstream f(field_ + "/manifest.json");
    return json::parse(f);
  }
  void writeManifest(const json& m) const { std::ofstream(field_ + "/manifest.json") << m.dump(); }
  test::TempDir dir_;
  std::string mesh_, field_;
};

TEST_F(ReflectanceCli, UniformSkyRelightsToTheSumOfTheBasisImages) {
  const json m = manifest();
  ASSERT_EQ(m["images"].size(), 24u);  // 6 faces × 2×2 patches
  const std::string sky = dir_.file("sky.hdr"), pack = dir_.file("field.pnb"),
                    relit = dir_.file("relit.exr");
  writeUniformSky(sky);
  const auto r = bake("import " + shellQuote(field_) + " --bits 0 -o " + shellQuote(pack) +
                      " --env " + shellQuote(sky) + " --relit " + shellQuote(relit));
  ASSERT_EQ(r.exitCode, 0) << r.err;

  std::vector<double> sum(16 * 12 * 3, 0.0);
  for (const json& im : m["images"]) {
    auto img = bake::loadHdrImage(field_ + "/" + im["file"].get<std::string>());
    ASSERT_TRUE(img) << img.status().message();
    ASSERT_EQ(img->width, 16);
    ASSERT_EQ(img->height, 12);
    for (std::size_t k = 0; k < sum.size(); ++k) sum[k] += img->rgb[k];
  }
  auto out = bake::loadHdrImage(relit);
  ASSERT_TRUE(out) << out.status().message();
  ASSERT_EQ(out->rgb.size(), sum.size());
  double err = 0, norm = 0;
  for (std::size_t k = 0; k < sum.size(); ++k) {
    err += (out->rgb[k] - sum[k]) * (out->rgb[k] - sum[k]);
    norm += sum[k] * sum[k];
  }
  ASSERT_GT(norm, 0.0) << "the teapot is in view";
  std::printf("uniform sky: relit vs sum of %zu basis images, relative L2 %.3g\n",
              m["images"].size(), std::sqrt(err / norm));
  // Float transport, float EXR files: rounding only.
  EXPECT_LT(std::sqrt(err / norm), 1e-5);

  // The pack: three per-pixel wavelet objects, one per channel.
  std::ifstream f(pack, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  auto file = runtime::PackFile::fromMemory(bytes.data(), bytes.size(), pack);
  ASSERT_TRUE(file) << file.status().message();
  ASSERT_EQ(file->view().objectCount(), 3u);
  EXPECT_TRUE(file->view().findObject("field.r") && file->view().findObject("field.g") &&
              file->view().findObject("field.b"));
}

TEST_F(ReflectanceCli, ManifestProblemsAreNamed) {
  const std::string out = " -o " + shellQuote(dir_.file("x.pnb"));
  json m = manifest();
  // A patch covered twice: invalid input naming both images.
  json bad = m;
  bad["images"][1]["basis"]["rect"] = bad["images"][0]["basis"]["rect"];
  writeManifest(bad);
  auto r = bake("import " + shellQuote(field_) + out);
  EXPECT_EQ(r.exitCode, 3) << r.err;
  EXPECT_NE(r.err.find("basis_0.exr"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  // An image that is not there: I/O error naming the file.
  bad = m;
  bad["images"][3]["file"] = "missing.exr";
  writeManifest(bad);
  r = bake("import " + shellQuote(field_) + out);
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("missing.exr"), std::string::npos) << r.err;
  // A stated measure that is not the patch's.
  bad = m;
  bad["images"][2]["measure"] = 2.0 * bad["images"][2]["measure"].get<double>();
  writeManifest(bad);
  r = bake("import " + shellQuote(field_) + out);
  EXPECT_EQ(r.exitCode, 3) << r.err;
  EXPECT_FALSE(fs::exists(dir_.file("x.pnb")));
  // Usage: --relit without --env, an unknown basis.
  writeManifest(m);
  r = bake("import " + shellQuote(field_) + out + " --relit " + shellQuote(dir_.file("r.exr")));
  EXPECT_EQ(r.exitCode, 1) << r.err;
  r = bake("capture " + shellQuote(mesh_) + " --basis hexagons -o " + shellQuote(field_));
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

}  // namespace
}  // namespace penumbra
