// `penumbra-bake scene` with the "glossy" effect (docs/SCENE.md, docs/GLOSSY.md) end to end: the
// teapot's shadowed unit pack carries its glossy transfer, whole (clusters 0) or as clustered PCA;
// the report's compression ratio and error are checked against the bytes and the matrices read
// back from the two packs (the whole pack is the reference the CPCA one is measured against); a
// glossy effect without an SH effect, and values out of range, fail with exit 3 and the pointer.
#include <penumbra/runtime/glossy_transfer.h>
#include <penumbra/runtime/pack.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_process.h"
#include "test_data.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace penumbra::test {
namespace {

using nlohmann::json;

constexpr int kOrder = 4;
constexpr int kRays = 64;
constexpr int kN2 = kOrder * kOrder;
constexpr std::size_t kDim = kN2 * kN2;  // mono: grey albedo, shadowed

// The teapot alone, shadowed without receiver refinement (so its vertices are the file's and both
// bakes trace the same rays at the same vertices).
ProcessResult bakeScene(const TempDir& dir, const json& glossy, const json& effects = nullptr) {
  json pot = {{"name", "pot"}, {"mesh", dataPath("meshes/teapot.obj")}};
  pot["effects"] = effects;
  if (effects.is_null())
    pot["effects"] = {{"shadowed", {{"order", kOrder}, {"rays", kRays}, {"refine", false}}},
                      {"glossy", glossy}};
  json scene = {{"version", 1}, {"objects", json::array({pot})}};
  scene["environments"] =
      json::array({{{"name", "sky"}, {"map", dataPath("envmaps/pedestrian_overpass_1k.hdr")}}});
  std::ofstream(dir.file("scene.json")) << scene.dump(2);
  return runCommand(shellQuote(PENUMBRA_BAKE) + " scene " + shellQuote(dir.file("scene.json")) +
                    " -o " + shellQuote(dir.file("out")) + " --quiet");
}

json readJson(const std::string& p) { return json::parse(readWholeFile(p)); }

// The report's glossy entry of the pot's shadowed unit.
json glossyReport(const TempDir& dir) {
  const json report = readJson(dir.file("out/scene_report.json"));
  for (const json& u : report["units"])
    if (u["id"] == "pot.shadowed") {
      EXPECT_TRUE(u.contains("glossy")) << u.dump();
      return u.contains("glossy") && !u["glossy"].empty() ? u["glossy"][0] : json();
    }
  ADD_FAILURE() << "no unit pot.shadowed";
  return json();
}

// The distinct vertex positions of an OBJ: what the import keeps once it welds the seams (the
// teapot's 3,644 "v" lines hold 3,241 distinct points), so the vertex count the pack must have.
std::size_t objDistinctVertices(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::set<std::array<float, 3>> points;
  while (std::getline(in, line))
    if (line.rfind("v ", 0) == 0) {
      std::array<float, 3> p{};
      std::istringstream(line.substr(2)) >> p[0] >> p[1] >> p[2];
      points.insert(p);
    }
  return points.size();
}

TEST(SceneGlossyCli, WholeAndClusteredTransferBakeIntoTheShadowedPack) {
  PENUMBRA_REQUIRE_DATA(teapot, "meshes/teapot.obj");
  PENUMBRA_REQUIRE_DATA(sky, "envmaps/pedestrian_overpass_1k.hdr");
  TempDir whole, cpca;
  ProcessResult r =
      bakeScene(whole, {{"brdf", "phong"}, {"exponent", 24}, {"order", kOrder}, {"clusters", 0}});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  r = bakeScene(cpca, {{"brdf", "ggx"},
                       {"roughness", 0.25},
                       {"specular", {0.9, 0.6, 0.3}},
                       {"order", kOrder},
                       {"clusters", 16},
                       {"vectors", 8}});
  ASSERT_EQ(r.exitCode, 0) << r.err;

  auto pw = runtime::PackFile::open(whole.file("out/pot.shadowed.pnb"));
  auto pc = runtime::PackFile::open(cpca.file("out/pot.shadowed.pnb"));
  ASSERT_TRUE(pw) << pw.status().message();
  ASSERT_TRUE(pc) << pc.status().message();
  ASSERT_EQ((*pw)->objectCount(), 1u);
  ASSERT_EQ((*pc)->objectCount(), 1u);
  EXPECT_EQ((*pw)->versionMinor(), 5u);  // glossy chunks are format 1.5
  const std::size_t vertices = objDistinctVertices(teapot);
  ASSERT_EQ((*pw)->object(0).vertexCount, vertices);
  // The diffuse SH transfer is still there beside the glossy one.
  EXPECT_EQ((*pw)->object(0).order, std::uint32_t(kOrder));

  ASSERT_NE((*pw)->glossy(0), nullptr);
  const runtime::GlossyTransferView& gw = *(*pw)->glossy(0);
  EXPECT_EQ(gw.order, kOrder);
  EXPECT_EQ(gw.channels, 1);
  EXPECT_EQ(gw.vertices, vertices);
  EXPECT_EQ(gw.storage, runtime::GlossyStorage::kMatrices);
  EXPECT_EQ(gw.mode, runtime::GlossyTransferMode::kShadowed);
  EXPECT_EQ(gw.material.lobe, core::LobeKind::kPhong);
  EXPECT_EQ(gw.material.parameter, 24.0f);
  EXPECT_EQ(gw.compressionError, 0.0f);

  ASSERT_NE((*pc)->glossy(0), nullptr);
  const runtime::GlossyTransferView& gc = *(*pc)->glossy(0);
  EXPECT_EQ(gc.order, kOrder);
  EXPECT_EQ(gc.channels, 1);
  EXPECT_EQ(gc.vertices, vertices);
  EXPECT_EQ(gc.storage, runtime::GlossyStorage::kCpca);
  EXPECT_EQ(gc.clusters, 16u);
  EXPECT_EQ(gc.vectors, 8u);
  EXPECT_EQ(gc.weightType, runtime::GlossyWeightType::kInt16);  // the default
  EXPECT_EQ(gc.material.lobe, core::LobeKind::kGgx);
  EXPECT_EQ(gc.material.parameter, 0.25f);
  EXPECT_EQ(gc.material.specular[2], 0.3f);

  // Whole matrices of the shadowed estimator (4π/R)·Σ H·V·Y_i·Y_j: symmetric, and M_00 =
  // Σ H·V/R (Y_00² = 1/4π) is the fraction of the R directions that are above the horizon and
  // unblocked, so M_00·R is a whole number; over the object its mean is below the unshadowed
  // hemisphere's 1/2 (the spout, handle and lid shadow the body).
  double asym = 0, scale = 0, offCount = 0, m00Max = 0, m00Sum = 0;
  for (std::uint32_t v = 0; v < gw.vertices; ++v) {
    const float* m = gw.matrices + std::size_t(v) * kDim;
    for (int i = 0; i < kN2; ++i)
      for (int j = 0; j < kN2; ++j) {
        asym = std::max(asym, double(std::fabs(m[i * kN2 + j] - m[j * kN2 + i])));
        scale = std::max(scale, double(std::fabs(m[i * kN2 + j])));
      }
    const double count = double(m[0]) * kRays;
    offCount = std::max(offCount, std::fabs(count - std::round(count)));
    m00Max = std::max(m00Max, double(m[0]));
    m00Sum += m[0];
  }
  const double m00Mean = m00Sum / gw.vertices;
  std::printf("M_00: mean %.4f, max %.4f\n", m00Mean, m00Max);
  EXPECT_LT(asym, 1e-6 * scale);
  EXPECT_LT(offCount, 1e-3);
  EXPECT_LE(m00Max, 1.0);
  // Measured 0.402: most of the teapot's outside sees the sky, so the mean stays well above 0.3.
  EXPECT_LT(m00Mean, 0.5);
  EXPECT_GT(m00Mean, 0.3);

  // The same seed and rays in both bakes: the whole matrices are the CPCA's input, so the error
  // against them is computed here from the clustered pack's basis and dequantised weights.
  double num = 0, den = 0;
  std::vector<double> mhat(kDim);
  for (std::uint32_t v = 0; v < gc.vertices; ++v) {
    ASSERT_LT(gc.clusterOf[v], gc.clusters);
    const float* b = gc.basis + std::size_t(gc.clusterOf[v]) * (gc.vectors + 1) * kDim;
    for (std::size_t e = 0; e < kDim; ++e) mhat[e] = b[e];
    for (std::uint32_t k = 0; k < gc.vectors; ++k) {
      const double w = double(gc.weightsInt16[std::size_t(v) * gc.vectors + k]) *
                       gc.weightScale[std::size_t(gc.clusterOf[v]) * gc.vectors + k];
      for (std::size_t e = 0; e < kDim; ++e) mhat[e] += w * b[(k + 1) * kDim + e];
    }
    const float* m = gw.matrices + std::size_t(v) * kDim;
    for (std::size_t e = 0; e < kDim; ++e) {
      num += (mhat[e] - m[e]) * (mhat[e] - m[e]);
      den += double(m[e]) * m[e];
    }
  }
  const double error = std::sqrt(num / den);
  // The simplest compressor as a yardstick: every matrix replaced by the object's mean matrix.
  std::vector<double> mean(kDim, 0.0);
  for (std::uint32_t v = 0; v < gw.vertices; ++v)
    for (std::size_t e = 0; e < kDim; ++e) mean[e] += gw.matrices[std::size_t(v) * kDim + e];
  double meanNum = 0;
  for (std::size_t e = 0; e < kDim; ++e) mean[e] /= gw.vertices;
  for (std::uint32_t v = 0; v < gw.vertices; ++v)
    for (std::size_t e = 0; e < kDim; ++e) {
      const double d = gw.matrices[std::size_t(v) * kDim + e] - mean[e];
      meanNum += d * d;
    }
  const double meanError = std::sqrt(meanNum / den);
  std::printf("error %.6f mean-matrix error %.6f\n", error, meanError);

  // Reports: clusters 0 is the whole matrices (ratio 1, error exactly 0); the CPCA's ratio is the
  // whole float32 bytes over what the pack stores (basis K·(N+1)·n⁴ floats, a uint32 cluster and
  // N int16 weights per vertex, K·N float scales), its error the one measured above.
  const json rw = glossyReport(whole), rc = glossyReport(cpca);
  ASSERT_FALSE(rw.is_null());
  ASSERT_FALSE(rc.is_null());
  EXPECT_EQ(rw["order"], kOrder);
  EXPECT_EQ(rw["mode"], "shadowed");
  EXPECT_EQ(rw["clusters"], 0);
  EXPECT_EQ(rw["relative_error"].get<double>(), 0.0);
  EXPECT_EQ(rw["compression_ratio"].get<double>(), 1.0);
  EXPECT_EQ(rw["bytes"].get<double>(), double(vertices * kDim * 4));
  const double full = double(vertices * kDim * 4);
  const double stored = 16.0 * 9 * kDim * 4 + vertices * 4.0 + vertices * 8 * 2.0 + 16 * 8 * 4.0;
  EXPECT_EQ(rc["clusters"], 16);
  EXPECT_EQ(rc["vectors"], 8);
  EXPECT_EQ(rc["bytes"].get<double>(), stored);
  EXPECT_EQ(rc["uncompressed_bytes"].get<double>(), full);
  EXPECT_NEAR(rc["compression_ratio"].get<double>(), full / stored, 1e-9 * full / stored);
  EXPECT_NEAR(rc["relative_error"].get<double>(), error, 1e-4 * error);
  // 16 clusters × 8 vectors of 256-dimensional order-4 matrices: measured 0.118 at this seed and
  // 64 rays, against 0.690 for the mean matrix (docs/GLOSSY.md's table: 0.081 for the same K, N
  // at 256 rays; noisier matrices compress worse). The bounds leave room for another ray set,
  // not for a broken compressor.
  EXPECT_GT(error, 0.0);
  EXPECT_LT(error, 0.15);
  EXPECT_LT(error, 0.25 * meanError);
}

TEST(SceneGlossyCli, BadGlossyEffectsFailWithTheJsonPointer) {
  PENUMBRA_REQUIRE_DATA(teapot, "meshes/teapot.obj");
  TempDir dir;
  // No SH effect to bake the matrices with.
  ProcessResult r = bakeScene(dir, nullptr, {{"glossy", {{"order", 3}}}});
  EXPECT_EQ(r.exitCode, 3);
  EXPECT_NE(r.err.find("/objects/0/effects/glossy: needs \"shadowed\" or \"interreflected\""),
            std::string::npos)
      << r.err;
  struct Bad {
    json glossy;
    const char* message;
  };
  const Bad cases[] = {
      {{{"order", 7}}, "/objects/0/effects/glossy/order: must be an integer in 2..6"},
      {{{"order", 5}}, "/objects/0/effects/glossy/order: must not exceed the order"},
      {{{"clusters", 70000}}, "/objects/0/effects/glossy/clusters: must be an integer in 0..65536"},
      {{{"vectors", 65}}, "/objects/0/effects/glossy/vectors: must be an integer in 0..64"},
      {{{"brdf", "ggx"}, {"roughness", 0.01}}, "/objects/0/effects/glossy/roughness: must be"},
      {{{"specular", {0.5, 1.5, 0.5}}}, "/objects/0/effects/glossy/specular/1: must lie in [0, 1]"},
      {{{"brdf", "phong"}, {"roughness", 0.3}}, "/objects/0/effects/glossy/roughness: is for"},
  };
  for (const Bad& b : cases) {
    r = bakeScene(dir, b.glossy);
    EXPECT_EQ(r.exitCode, 3) << b.glossy.dump();
    EXPECT_NE(r.err.find(b.message), std::string::npos) << b.glossy.dump() << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("out/pot.shadowed.pnb"))) << b.glossy.dump();
  }
}

}  // namespace
}  // namespace penumbra::test
