// 4D incident light fields (bake/reflectance_field.h, runtime/reflectance_relight.h; Masselus et
// al. 2003): a known scene's response to light crossing a plane, ray traced per (cell, texel),
// basis images of position × direction patches written as EXR + manifest, imported, compressed
// with the separable Haar (cells ⊗ cube) and relit, against a direct render of the same rays under
// the same light field; a local light that a 2D (distant-light) field cannot represent; the
// importer's checks of the partition over cells and texels.
#include <penumbra/bake/reflectance_field.h>
#include <penumbra/core/environment.h>
#include <penumbra/runtime/reflectance_relight.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <glm/geometric.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "field_scene.h"
#include "run_process.h"

namespace penumbra::bake {
namespace {

// A ceiling 3.5 above the floor, 6×6: every upward ray from the floor near the box crosses it.
LightPlane ceiling() {
  LightPlane p;
  p.origin = {-3.0, 3.5, -3.0};
  p.edgeU = {6.0, 0.0, 0.0};
  p.edgeV = {0.0, 0.0, 6.0};
  return p;
}

constexpr int kFineCells = 8, kFineCube = 8;

LightFieldCapture capture(int cells, int cube, int grid, int threads = 0) {
  WaveletBakeSettings s;
  s.cubeSize = kFineCube;
  s.raysPerTexel = 2;
  s.threads = threads;
  WaveletMaterial m;
  m.ks = 0.0f;
  auto c = captureLightField(test::fieldScene(), test::fieldCamera(), m, s, ceiling(), kFineCells,
                             cells, cube, lightFieldBases(cells, 1, cube, grid));
  EXPECT_TRUE(c) << c.status().message();
  return c ? std::move(*c) : LightFieldCapture{};
}

core::ImageRgb relit(const ReflectanceField& f, const std::vector<core::EnvironmentMap>& cells,
                     int bits = 0, std::size_t* nonZeros = nullptr) {
  core::WaveletBuildOptions o;
  o.quantize = bits != 0;
  if (bits) o.quantization.bits = bits;
  auto t = buildReflectanceTransport(f, o);
  EXPECT_TRUE(t) << t.status().message();
  if (!t) return {};
  EXPECT_EQ(t->slices.size(), std::size_t(f.cells) * f.cells);
  if (nonZeros) {
    *nonZeros = 0;
    for (const auto& s : t->slices)
      for (const auto& c : s) *nonZeros += c.nonZeros();
  }
  auto img = relightLightField(*t, cells);
  EXPECT_TRUE(img) << img.status().message();
  return img ? std::move(*img) : core::ImageRgb{};
}

// Radiance constant on each (cell, texel) of a P×P, N grid: a hash of the pair, so that every
// basis sees a different light and a wrong cell or texel order shows.
LightFieldFunction blocks(int cells, int n) {
  return [cells, n](const glm::dvec2& uv, const glm::dvec3& d) {
    const int cx = std::min(cells - 1, int(uv.x * cells)),
              cy = std::min(cells - 1, int(uv.y * cells));
    // The texel of d at face size n.
    const glm::dvec3 a = glm::abs(d);
    int face = 0;
    double u = 0, v = 0;
    if (a.x >= a.y && a.x >= a.z) {
      face = d.x > 0 ? 0 : 1;
      u = d.x > 0 ? -d.z / a.x : d.z / a.x;
      v = -d.y / a.x;
    } else if (a.y >= a.z) {
      face = d.y > 0 ? 2 : 3;
      u = d.x / a.y;
      v = d.y > 0 ? d.z / a.y : -d.z / a.y;
    } else {
      face = d.z > 0 ? 4 : 5;
      u = d.z > 0 ? d.x / a.z : -d.x / a.z;
      v = -d.y / a.z;
    }
    const int i = std::min(n - 1, int((u + 1) / 2 * n)), j = std::min(n - 1, int((v + 1) / 2 * n));
    const unsigned h = unsigned(((cy * cells + cx) * 6 + face) * n * n + j * n + i) * 2654435761u;
    return glm::dvec3(0.2 + (h >> 24) / 255.0, 0.2 + ((h >> 16) & 255) / 255.0,
                      0.2 + ((h >> 8) & 255) / 255.0);
  };
}

TEST(LightField, CubeFaceOfTheTestLightMatchesTheLibrary) {
  // blocks() finds texels itself; it must agree with core::cubeTexelDirection's convention.
  const int n = 4;
  const LightFieldFunction f = blocks(1, n);
  for (int face = 0; face < 6; ++face)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const glm::dvec3 d = core::cubeTexelDirection(core::CubeFace(face), n, i, j);
        const unsigned h = unsigned(face * n * n + j * n + i) * 2654435761u;
        EXPECT_DOUBLE_EQ(f({0.5, 0.5}, glm::normalize(d)).x, 0.2 + (h >> 24) / 255.0)
            << face << " " << i << " " << j;
      }
}

TEST(LightField, PatchConstantLightRelitThroughTheFilesEqualsTheDirectRender) {
  // One basis per (cell, texel) of a 4×4-cell, 4² cube grid (1,536 images): the box basis loses
  // nothing for a light constant on those, so relit-from-basis must equal the direct render of
  // the same rays — through EXR files, the manifest, the importer and the separable Haar.
  const int cells = 4, n = 4;
  LightFieldCapture cap = capture(cells, n, n);
  ASSERT_EQ(cap.field.bases.size(), std::size_t(cells * cells) * 6 * n * n);
  test::TempDir dir;
  ASSERT_TRUE(writeReflectanceField(cap.field, dir.path().string()));
  auto field = importReflectanceField(dir.path().string(), {});
  ASSERT_TRUE(field) << field.status().message();
  EXPECT_EQ(field->cells, cells);
  EXPECT_NEAR(field->plane.origin.y, 3.5, 1e-12);
  const LightFieldFunction light = blocks(cells, n);
  const core::ImageRgb direct =
      directRenderLightField(cap, sampleLightField(light, kFineCells, kFineCube, 1, 1));
  double total = 0;
  for (float v : direct.rgb) total += v;
  ASSERT_GT(total, 0.0);
  std::size_t nnzFloat = 0, nnz8 = 0;
  const auto coarse = sampleLightField(light, cells, n, 1, 1);
  const double err = test::imageRelativeL2(relit(*field, coarse, 0, &nnzFloat), direct);
  const double err8 = test::imageRelativeL2(relit(*field, coarse, 8, &nnz8), direct);
  std::printf(
      "4D patches (%d² cells x 6x%d²): relit vs direct relative L2 %.3g (float), %.3g "
      "(8-bit); %zu non-zeros of %zu\n",
      cells, n, err, err8, nnzFloat,
      std::size_t(field->width * field->height) * 3 * field->bases.size());
  EXPECT_LT(err, 2e-6);
  EXPECT_LT(err8, 0.02);
}

// A projector: a small bright source at S below the ceiling's centre, seen through the plane, so
// the light a point receives depends on where its ray crossed the plane — not a distant light.
LightFieldFunction projector() {
  const glm::dvec3 s(0.8, 5.0, 0.3);
  const LightPlane pl = ceiling();
  return [s, pl](const glm::dvec2& uv, const glm::dvec3& d) {
    const glm::dvec3 x = pl.origin + uv.x * pl.edgeU + uv.y * pl.edgeV;
    const double c = glm::dot(glm::normalize(s - x), d);
    const double t = std::acos(std::clamp(c, -1.0, 1.0));
    return glm::dvec3(0.05) + glm::dvec3(8.0, 6.0, 4.0) * std::exp(-t * t / (2 * 0.35 * 0.35));
  };
}

TEST(LightField, ALocalLightNeedsPositionCellsThatADistantFieldLacks) {
  // The same direction patches (4² per face of a 4² cube) with 1 (a 2D field), 2, 4 and 8 cells:
  // a 2D field can only average the projector over the plane; position cells resolve it.
  const LightFieldFunction light = projector();
  const int ss = 2;  // sub-samples per fine cell and texel side
  LightFieldCapture fine = capture(kFineCells, 4, 4);
  const core::ImageRgb direct =
      directRenderLightField(fine, sampleLightField(light, kFineCells, kFineCube, ss, ss));
  std::vector<double> errs;
  for (int cells : {1, 2, 4, 8}) {
    LightFieldCapture cap = cells == kFineCells ? std::move(fine) : capture(cells, 4, 4);
    // Coarse cells averaged on the same sub-sample lattice as the fine ones.
    const auto coarse =
        sampleLightField(light, cells, 4, ss * kFineCells / cells, ss * kFineCube / 4);
    errs.push_back(test::imageRelativeL2(relit(cap.field, coarse), direct));
    std::printf("projector: %d cell(s) per side, relit vs direct relative L2 %.4f\n", cells,
                errs.back());
  }
  EXPECT_GT(errs[0], 0.1);            // the distant-light field misses where the light falls
  EXPECT_LT(errs[2], 0.5 * errs[0]);  // 4×4 cells
  for (std::size_t k = 1; k < errs.size(); ++k) EXPECT_LT(errs[k], errs[k - 1]);
}

TEST(LightField, CaptureIsTheSameBytesAtAnyThreadCount) {
  const LightFieldCapture a = capture(2, 4, 2, 1), b = capture(2, 4, 2, 2);
  ASSERT_EQ(a.field.images.size(), b.field.images.size());
  for (std::size_t k = 0; k < a.field.images.size(); ++k)
    ASSERT_EQ(a.field.images[k].rgb, b.field.images[k].rgb) << k;
}

TEST(LightField, PackObjectsAreFoundAndCheckedBySlice) {
  // runtime::findReflectanceField reads the names penumbra-bake writes: NAME.s<k>.c.
  const LightFieldCapture cap = capture(2, 2, 1);
  core::WaveletBuildOptions o;
  auto t = buildReflectanceTransport(cap.field, o);
  ASSERT_TRUE(t);
  ASSERT_EQ(t->slices.size(), 4u);
  // The lighting transform: a light constant over the plane has only the cells' scaling slice.
  std::vector<core::EnvironmentMap> same = sampleLightField(
      [](const glm::dvec2&, const glm::dvec3& d) { return glm::dvec3(1.0 + d.y); }, 2, 2, 1, 1);
  auto w = runtime::lightFieldWavelets(same, 2);
  ASSERT_TRUE(w) << w.status().message();
  for (std::size_t s = 1; s < 4; ++s)
    for (float v : (*w)[s].r) EXPECT_NEAR(v, 0.0f, 1e-6f) << s;
  // The cells' scaling coefficient is the sum over the 2×2 cells / 2 (orthonormal Haar).
  auto one = runtime::lightFieldWavelets({same[0]}, 2);
  ASSERT_TRUE(one);
  for (std::size_t j = 0; j < (*w)[0].r.size(); ++j)
    EXPECT_NEAR((*w)[0].r[j], 2.0f * (*one)[0].r[j], 1e-5f);
  EXPECT_FALSE(runtime::lightFieldWavelets({same[0], same[1]}, 2));  // not P²
  EXPECT_FALSE(runtime::lightFieldWavelets(same, 4));                // wrong face size
}

// ---- the importer's checks of a 4D partition -------------------------------------------------

class LightFieldImport : public ::testing::Test {
 protected:
  void SetUp() override {
    ReflectanceField f;
    f.width = 3;
    f.height = 2;
    f.cubeSize = 1;
    f.cells = 2;
    f.bases = lightFieldBases(2, 1, 1, 1);  // one box per face and cell: 24
    for (std::size_t k = 0; k < f.bases.size(); ++k) {
      f.images.emplace_back(3, 2);
      std::fill(f.images.back().rgb.begin(), f.images.back().rgb.end(), float(k + 1));
    }
    ASSERT_TRUE(writeReflectanceField(f, dir_.path().string()));
    manifest_ = nlohmann::json::parse(test::readWholeFile(dir_.file("manifest.json")));
  }
  core::Status importWith(const std::function<void(nlohmann::json&)>& edit,
                          bool rowColumn = false) {
    nlohmann::json m = manifest_;
    edit(m);
    std::ofstream(dir_.file("manifest.json")) << m.dump();
    ReflectanceImportOptions o;
    o.rowColumn = rowColumn;
    return importReflectanceField(dir_.path().string(), o).status();
  }
  test::TempDir dir_;
  nlohmann::json manifest_;
};

TEST_F(LightFieldImport, ValidFieldImportsWithItsCells) {
  auto f = importReflectanceField(dir_.path().string(), {});
  ASSERT_TRUE(f) << f.status().message();
  EXPECT_EQ(f->cells, 2);
  EXPECT_EQ(f->bases.size(), 24u);
  EXPECT_EQ(f->bases[1].cx0, 1);
}

TEST_F(LightFieldImport, EachProblemIsNamed) {
  const struct {
    const char* what;
    std::function<void(nlohmann::json&)> edit;
    const char* message;
  } cases[] = {
      {"overlap in a cell",
       [](nlohmann::json& m) {
         m["images"][1]["basis"]["cells"] = {0, 0, 1, 1};
       },
       "in cell (0, 0)"},
      {"hole in a cell", [](nlohmann::json& m) { m["images"].erase(5); }, "every cell"},
      {"cells outside the grid",
       [](nlohmann::json& m) {
         m["images"][0]["basis"]["cells"] = {0, 0, 3, 1};
       },
       "light-plane grid"},
      {"empty cells",
       [](nlohmann::json& m) {
         m["images"][0]["basis"]["cells"] = {1, 0, 1, 1};
       },
       "light-plane grid"},
      {"cell count", [](nlohmann::json& m) { m["cells"] = 3; }, "power of two"},
      {"plane",
       [](nlohmann::json& m) {
         m["plane"]["v"] = {2, 0, 0};
       },
       "u x v"},
      {"gaussian",
       [](nlohmann::json& m) {
         m["images"][0]["basis"] = {{"kind", "gaussian"}, {"direction", {1, 0, 0}}, {"sigma", 0.5}};
       },
       "directional only"},
  };
  for (const auto& c : cases) {
    const core::Status s = importWith(c.edit);
    EXPECT_EQ(s.errorClass(), core::ErrorClass::kInvalidInput) << c.what << ": " << s.message();
    EXPECT_NE(s.message().find(c.message), std::string::npos) << c.what << ": " << s.message();
  }
  const core::Status rc = importWith([](nlohmann::json&) {}, true);
  EXPECT_NE(rc.message().find("2D field"), std::string::npos) << rc.message();
}

}  // namespace
}  // namespace penumbra::bake
