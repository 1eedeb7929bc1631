// Reflectance fields (bake/reflectance_field.h, Masselus et al. 2003): a known scene's basis images
// ray traced per patch (synthetic capture), written as EXR + manifest, imported and relit through
// the wavelet transport and runtime::WaveletRelighter, against a direct render of the same rays
// under the same light; box against smooth (Gaussian) bases for a small moving light (the aliasing
// the paper reports); the row/column acquisition; the importer's validation.
#include <penumbra/bake/exr_writer.h>
#include <penumbra/bake/image_writer.h>
#include <penumbra/bake/reflectance_field.h>
#include <penumbra/core/environment.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "field_scene.h"
#include "run_process.h"

namespace penumbra::bake {
namespace {

constexpr int kN = 16;  // direction cube of the bases and of the fine capture

SyntheticCapture capture(const std::vector<LightBasis>& bases) {
  WaveletBakeSettings s;
  s.cubeSize = kN;
  s.raysPerTexel = 4;
  WaveletMaterial m;
  m.ks = 0.0f;
  auto c = captureReflectanceField(test::fieldScene(), test::fieldCamera(), m, s, kN, bases);
  EXPECT_TRUE(c) << c.status().message();
  return c ? std::move(*c) : SyntheticCapture{};
}

// A cube of face size n with radiance f(direction).
template <typename F>
core::EnvironmentMap cubeOf(int n, F f) {
  core::EnvironmentMap m;
  m.kind = core::EnvironmentMap::Kind::kCube;
  m.source = "test";
  for (int face = 0; face < 6; ++face) {
    m.faces[face] = core::ImageRgb(n, n);
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const glm::dvec3 v = f(core::cubeTexelDirection(core::CubeFace(face), n, x, y));
        for (int c = 0; c < 3; ++c) m.faces[face].rgb[3 * (y * n + x) + c] = float(v[c]);
      }
  }
  return m;
}

ReflectanceTransport transport(const ReflectanceField& f) {
  core::WaveletBuildOptions o;
  o.quantize = false;
  auto t = buildReflectanceTransport(f, o);
  EXPECT_TRUE(t) << t.status().message();
  return t ? std::move(*t) : ReflectanceTransport{};
}

core::ImageRgb relit(const ReflectanceTransport& t, const ReflectanceField&,
                     const core::EnvironmentMap& light) {
  auto img = relightReflectance(t, light);
  EXPECT_TRUE(img) << img.status().message();
  return img ? std::move(*img) : core::ImageRgb{};
}

core::ImageRgb relit(const ReflectanceField& f, const core::EnvironmentMap& light) {
  return relit(transport(f), f, light);
}

// Sky from +Y with a warm side from +X: every direction lit, smooth.
glm::dvec3 sky(const glm::dvec3& d) {
  return glm::dvec3(0.3) + glm::dvec3(1.0, 0.9, 0.8) * std::max(d.y, 0.0) +
         glm::dvec3(0.8, 0.3, 0.1) * std::max(d.x, 0.0);
}

TEST(ReflectanceField, TexelPatchesRelitThroughTheFilesEqualTheDirectRender) {
  // One patch per texel: the box basis loses nothing, so relit-from-basis must be the direct
  // render (the same rays) up to float rounding — through EXR files, manifest and importer.
  SyntheticCapture cap = capture(patchBases(kN, kN));
  test::TempDir dir;
  ASSERT_TRUE(writeReflectanceField(cap.field, dir.path().string()));
  auto field = importReflectanceField(dir.path().string(), {});
  ASSERT_TRUE(field) << field.status().message();
  EXPECT_EQ(field->bases.size(), 6u * kN * kN);
  const core::EnvironmentMap light = cubeOf(kN, sky);
  const core::ImageRgb direct = directRender(cap, light);
  const double err = test::imageRelativeL2(relit(*field, light), direct);
  std::printf("texel patches: relit vs direct relative L2 %.3g\n", err);
  EXPECT_LT(err, 2e-6);
  // Exposure is divided out: a field captured at exposure 4 relights the same.
  for (LightBasis& b : cap.field.bases) b.exposure = 4.0;
  test::TempDir dir4;
  ASSERT_TRUE(writeReflectanceField(cap.field, dir4.path().string()));
  auto field4 = importReflectanceField(dir4.path().string(), {});
  ASSERT_TRUE(field4);
  EXPECT_LT(test::imageRelativeL2(relit(*field4, light), direct), 2e-6);
}

// A small bright light (σ = 0.06 rad) swept in azimuth across patches of 4×4 texels.
core::EnvironmentMap spot(double azimuth) {
  const glm::dvec3 c(std::cos(azimuth) * 0.6, 0.8, std::sin(azimuth) * 0.6);
  return cubeOf(kN * 2, [&](const glm::dvec3& d) {
    const double t = std::acos(std::clamp(glm::dot(glm::normalize(d), c), -1.0, 1.0));
    return glm::dvec3(0.02) + glm::dvec3(50.0) * std::exp(-t * t / (2 * 0.06 * 0.06));
  });
}

// A figure's image: clamped to [0, 1] after a fixed exposure, sRGB-encoded, 4× nearest upscale.
core::Status writeFigurePng(const std::string& path, const core::ImageRgb& img) {
  const int k = 4;
  std::vector<std::uint8_t> px(std::size_t(img.width) * k * img.height * k * 3);
  for (int y = 0; y < img.height * k; ++y)
    for (int x = 0; x < img.width * k; ++x)
      for (int c = 0; c < 3; ++c) {
        const double v = std::clamp(
            2.5 * img.rgb[3 * (std::size_t(y / k) * img.width + std::size_t(x / k)) + c], 0.0, 1.0);
        const double s = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
        px[3 * (std::size_t(y) * img.width * k + std::size_t(x)) + c] = std::uint8_t(s * 255 + 0.5);
      }
  return writePngRgb8(path, img.width * k, img.height * k, px);
}

TEST(ReflectanceField, BoxBasesAliasASmallMovingLightAndGaussiansFollowIt) {
  const int grid = 4;  // 4×4 patches per face (16 texels each)
  SyntheticCapture boxes = capture(patchBases(kN, grid));
  SyntheticCapture smooth = capture(gaussianBases(kN, grid, 0.6));
  const auto tBox = transport(boxes.field), tSmooth = transport(smooth.field);
  const int frames = 24;
  std::vector<double> mDirect, mBox, mSmooth;
  double errBox = 0, errSmooth = 0;
  // PENUMBRA_FIGURE_DIR (docs/REFLECTANCE_FIELDS.md's figure, tools/demo/reflectance_figures.sh):
  // the per-frame numbers as CSV and the middle frame's three images as PNG.
  const char* figures = std::getenv("PENUMBRA_FIGURE_DIR");
  std::ofstream csv;
  if (figures) {
    csv.open(std::string(figures) + "/reflectance_aliasing.csv");
    csv << "frame,azimuth_rad,direct_total,box_total,gaussian_total,box_rel_l2,gaussian_rel_l2\n";
  }
  for (int f = 0; f < frames; ++f) {
    const double azimuth = 0.3 + 0.6 * f / frames;
    const core::EnvironmentMap light = spot(azimuth);
    const core::ImageRgb d = directRender(boxes, light);
    const core::ImageRgb b = relit(tBox, boxes.field, light),
                         g = relit(tSmooth, smooth.field, light);
    const double eb = test::imageRelativeL2(b, d), eg = test::imageRelativeL2(g, d);
    errBox += eb / frames;
    errSmooth += eg / frames;
    if (figures && f == frames / 2) {
      for (const auto& [name, img] : {std::pair{"direct", &d}, {"box", &b}, {"gaussian", &g}})
        ASSERT_TRUE(writeFigurePng(std::string(figures) + "/reflectance_" + name + ".png", *img));
    }
    double sd = 0, sb = 0, sg = 0;
    for (std::size_t k = 0; k < d.rgb.size(); ++k) {
      sd += d.rgb[k];
      sb += b.rgb[k];
      sg += g.rgb[k];
    }
    mDirect.push_back(sd);
    mBox.push_back(sb);
    mSmooth.push_back(sg);
    if (csv.is_open())
      csv << f << ',' << azimuth << ',' << sd << ',' << sb << ',' << sg << ',' << eb << ',' << eg
          << '\n';
  }
  // Flicker: the largest frame-to-frame change of the image's total, over the direct render's.
  const auto jump = [](const std::vector<double>& m) {
    double j = 0;
    for (std::size_t f = 1; f < m.size(); ++f)
      j = std::max(j, std::abs(m[f] - m[f - 1]) / m[f - 1]);
    return j;
  };
  std::printf(
      "moving light: mean relative L2 box %.3f, gaussian %.3f; largest frame-to-frame "
      "change direct %.4f, box %.4f, gaussian %.4f\n",
      errBox, errSmooth, jump(mDirect), jump(mBox), jump(mSmooth));
  // Box bases step when the light crosses a patch edge (aliasing); overlapping Gaussians follow the
  // light smoothly, at the price of blur (a larger error per frame).
  EXPECT_GT(jump(mBox), 2.0 * jump(mDirect));
  EXPECT_LT(jump(mSmooth), 0.5 * jump(mBox));
  EXPECT_LT(errBox, 0.1);
  EXPECT_LT(errSmooth, 0.2);
}

TEST(ReflectanceField, RowColumnAcquisitionReconstructsThePatches) {
  const int grid = 4;
  SyntheticCapture full = capture(patchBases(kN, grid));
  SyntheticCapture rc = capture(rowColumnBases(kN, grid));
  test::TempDir dir;
  ASSERT_TRUE(writeReflectanceField(rc.field, dir.path().string()));
  ReflectanceImportOptions opt;
  opt.rowColumn = true;
  auto field = importReflectanceField(dir.path().string(), opt);
  ASSERT_TRUE(field) << field.status().message();
  EXPECT_EQ(field->measuredImages, 6u * 2 * grid);
  EXPECT_EQ(field->reconstructedPatches, 6u * grid * grid);
  // Each reconstructed patch against the patch captured directly, and the relit images.
  double num = 0, den = 0, rowSum = 0, rowRef = 0;
  for (std::size_t k = 0; k < field->bases.size(); ++k) {
    const LightBasis& b = field->bases[k];
    std::size_t match = 0;
    while (full.field.bases[match].face != b.face || full.field.bases[match].x0 != b.x0 ||
           full.field.bases[match].y0 != b.y0)
      ++match;
    for (std::size_t j = 0; j < field->images[k].rgb.size(); ++j) {
      const double e = field->images[k].rgb[j] - full.field.images[match].rgb[j];
      num += e * e;
      den += double(full.field.images[match].rgb[j]) * full.field.images[match].rgb[j];
    }
  }
  // Σ over a row's patches is the measured row (Σ rows = Σ columns = the face's response here).
  for (std::size_t j = 0; j < rc.field.images[0].rgb.size(); ++j) {
    double sum = 0;
    for (std::size_t k = 0; k < std::size_t(grid); ++k) sum += field->images[k].rgb[j];
    rowSum = std::max(rowSum, std::abs(sum - rc.field.images[0].rgb[j]));
    rowRef = std::max(rowRef, double(std::abs(rc.field.images[0].rgb[j])));
  }
  const core::EnvironmentMap light = cubeOf(kN, sky);
  const double relitErr = test::imageRelativeL2(relit(*field, light), relit(full.field, light));
  std::printf("row/column: %zu images for %zu patches, patch images relative L2 %.3g, relit %.3g\n",
              field->measuredImages, field->reconstructedPatches, std::sqrt(num / den), relitErr);
  EXPECT_GT(rowRef, 0.0);
  EXPECT_LT(rowSum, 1e-5 * rowRef);
  EXPECT_LT(std::sqrt(num / den), 0.5);
  EXPECT_LT(relitErr, 0.05);
}

// ---- the importer's checks -------------------------------------------------------------------

class ReflectanceImport : public ::testing::Test {
 protected:
  void SetUp() override {
    ReflectanceField f;
    f.width = 3;
    f.height = 2;
    f.cubeSize = 2;
    f.bases = patchBases(2, 1);  // one box per face
    for (std::size_t k = 0; k < f.bases.size(); ++k) {
      f.images.emplace_back(3, 2);
      std::fill(f.images.back().rgb.begin(), f.images.back().rgb.end(), float(k + 1));
    }
    ASSERT_TRUE(writeReflectanceField(f, dir_.path().string()));
    manifest_ = nlohmann::json::parse(test::readWholeFile(dir_.file("manifest.json")));
  }
  core::Status importWith(const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json m = manifest_;
    edit(m);
    std::ofstream(dir_.file("manifest.json")) << m.dump();
    return importReflectanceField(dir_.path().string(), {}).status();
  }
  test::TempDir dir_;
  nlohmann::json manifest_;
};

TEST_F(ReflectanceImport, ValidFieldImports) {
  auto f = importReflectanceField(dir_.path().string(), {});
  ASSERT_TRUE(f) << f.status().message();
  EXPECT_FLOAT_EQ(f->images[5].rgb[0], 6.0f);
}

TEST_F(ReflectanceImport, EachProblemIsNamed) {
  const struct {
    const char* what;
    std::function<void(nlohmann::json&)> edit;
    const char* message;
  } cases[] = {
      {"overlap", [](nlohmann::json& m) { m["images"][1]["basis"]["face"] = 0; }, "overlap"},
      {"hole", [](nlohmann::json& m) { m["images"].erase(3); }, "lit by no patch"},
      {"measure", [](nlohmann::json& m) { m["images"][0]["measure"] = 1.0; }, "covers"},
      {"exposure", [](nlohmann::json& m) { m["images"][0]["exposure"] = 0.0; }, "exposure"},
      {"rect",
       [](nlohmann::json& m) {
         m["images"][0]["basis"]["rect"] = {0, 0, 3, 2};
       },
       "rectangle"},
      {"size", [](nlohmann::json& m) { m["width"] = 4; }, "is 3x2"},
      {"cube", [](nlohmann::json& m) { m["cube_size"] = 3; }, "power of two"},
      {"kind", [](nlohmann::json& m) { m["images"][0]["basis"]["kind"] = "disc"; },
       "box or gaussian"},
      {"mixed",
       [](nlohmann::json& m) {
         m["images"][0]["basis"] = {{"kind", "gaussian"}, {"direction", {1, 0, 0}}, {"sigma", 0.5}};
       },
       "measure"},
      {"path", [](nlohmann::json& m) { m["images"][0]["file"] = "../x.exr"; }, "plain name"},
      {"format", [](nlohmann::json& m) { m["version"] = 2; }, "version 1"},
      {"missing key", [](nlohmann::json& m) { m.erase("height"); }, "malformed"},
  };
  for (const auto& c : cases) {
    const core::Status s = importWith(c.edit);
    EXPECT_EQ(s.errorClass(), core::ErrorClass::kInvalidInput) << c.what << ": " << s.message();
    EXPECT_NE(s.message().find(c.message), std::string::npos) << c.what << ": " << s.message();
    EXPECT_NE(s.message().find("manifest.json"), std::string::npos) << c.what;
  }
  const core::Status missing =
      importWith([](nlohmann::json& m) { m["images"][0]["file"] = "nosuch.exr"; });
  EXPECT_EQ(missing.errorClass(), core::ErrorClass::kIo) << missing.message();
  // A wrong-size image.
  ASSERT_TRUE(writeExrRgb(dir_.file("basis_0.exr"), core::ImageRgb(2, 2)));
  const core::Status size = importWith([](nlohmann::json&) {});
  EXPECT_NE(size.message().find("is 2x2"), std::string::npos) << size.message();
}

}  // namespace
}  // namespace penumbra::bake
