// `penumbra-bake wavelet --glossy` end to end on a real mesh (teapot.obj): ggx and blinn-phong
// triple product packs (format 1.6) open with the runtime's reader with the lobes the options and
// the albedo ask for, bakes at 1 and 2 threads are byte-identical, `info` reads them, a bad model
// name is a usage error. The relit pack (TripleRelighter on the PackView's arrays, every lighting
// term) is compared with a brute-force per-vertex sum over cube texels of L·V·ρ̃ computed here:
//   - quantized pack: V and ρ̃ decoded from the stored rows (inverse Haar in double), so the two
//     differ only by float rounding of the Haar-domain triple product (Ng, Ramamoorthi &
//     Hanrahan 2004) against the texel-domain sum it stands for;
//   - float pack with every term kept: ρ̃ from the BRDF formulas (core/glossy_brdf.h) at the texel
//     centres and exact solid angles, independent of the bake's table.
#include <penumbra/core/brdf_table.h>
#include <penumbra/core/environment.h>
#include <penumbra/core/glossy_brdf.h>
#include <penumbra/core/wavelet_cube.h>
#include <penumbra/runtime/pack.h>
#include <penumbra/runtime/triple_relight.h>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "run_process.h"
#include "test_data.h"

namespace penumbra {
namespace {

using test::runCommand;
using test::shellQuote;

constexpr int kCube = 8;  // 384 texels per vertex: the brute force stays cheap
const glm::vec3 kAlbedo(0.6f, 0.5f, 0.4f);

std::string bake() { return shellQuote(PENUMBRA_BAKE_EXE); }

// A sky with a small, very bright sun (sharp shadows and highlights) over a dim gradient, as raw
// texel radiance.
core::EnvironmentMap sharpSky(int n) {
  core::EnvironmentMap env;
  env.kind = core::EnvironmentMap::Kind::kCube;
  const glm::dvec3 sun = glm::normalize(glm::dvec3(0.5, 0.7, 0.4));
  for (int f = 0; f < 6; ++f) {
    env.faces[f] = core::ImageRgb(n, n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const glm::dvec3 d = core::cubeTexelDirection(static_cast<core::CubeFace>(f), n, i, j);
        const double sky = 0.4 + 0.3 * d.y, s = glm::dot(d, sun) > 0.95 ? 80.0 : 0.0;
        env.faces[f].set(i, j, glm::vec3(float(sky + s), float(0.9 * sky + s), float(1.2 * sky)));
      }
  }
  return env;
}

// The texels of a 6×m×m cube that hold d or d nudged by 1e-5 along an axis: the relighter picks
// slots in float, this test in double, and at a texel edge either answer is right.
std::vector<std::uint32_t> candidateSlots(const glm::dvec3& d, int m) {
  const glm::dvec3 u = glm::normalize(d);
  std::vector<std::uint32_t> out = {core::cubeSlotOf(u, m)};
  for (int axis = 0; axis < 3; ++axis)
    for (double e : {-1e-5, 1e-5}) {
      glm::dvec3 w = u;
      w[axis] += e;
      const std::uint32_t s = core::cubeSlotOf(glm::normalize(w), m);
      if (std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
    }
  return out;
}

// A Haar row of a pack back in the texel domain (6N² values, face-major).
std::vector<double> texelsOf(const core::HaarRowsView& rows, std::uint32_t r) {
  std::vector<float> dense(core::cubeWaveletCount(rows.faceSize));
  rows.expandRow(r, dense.data());
  std::vector<double> t(dense.begin(), dense.end());
  core::cubeHaarInverse(t.data(), rows.faceSize);
  return t;
}

enum class Rho { kDecodedRows, kBrdfFormulas };

struct Reference {
  double rgb[3] = {0, 0, 0};
  // Σ_j |Ṽ_j|·|P̃_j,c|, P = L ⊙ Σ_lobes tint·ρ̃ (Haar in double): the float product's rounding
  // scale, far above B where the vertex does not see what its BRDF slice weights most.
  double scale[3] = {0, 0, 0};
};

// B_c(v) = Σ_lobes tint_c Σ_t L_{t,c}·V_t(v)·ρ̃_t(lobe; normal slot ns, view slot vs), summed over
// texels in long double.
Reference referenceFor(const runtime::PackView::TripleView& t, std::uint32_t v, std::uint32_t ns,
                       std::uint32_t vs, const core::EnvironmentMap& sky, Rho rho) {
  const int n = t.visibility.faceSize;
  const core::BrdfTableLayout& lay = t.material.layout;
  const std::size_t faceN = std::size_t(n) * n, m = core::cubeWaveletCount(n);
  const glm::dvec3 nDir = core::cubeSlotDirection(ns, lay.normalFaceSize);
  const glm::dvec3 vDir = core::cubeSlotDirection(vs, lay.viewFaceSize);
  const std::vector<double> vis = texelsOf(t.visibility, v);
  std::vector<double> product(3 * m, 0.0);  // channel-major texels of P
  long double acc[3] = {0, 0, 0};
  for (std::size_t l = 0; l < t.material.lobes.size(); ++l) {
    const core::BrdfLobe& lobe = t.material.lobes[l];
    const std::uint32_t viewSlots = std::uint32_t(core::brdfViewSlots(lay, lobe));
    const std::uint32_t entry = ns * viewSlots + (lobe.viewDependent() ? vs : 0u);
    std::vector<double> r;
    if (rho == Rho::kDecodedRows) r = texelsOf(t.material.tables[l], entry);
    for (int f = 0; f < 6; ++f)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const std::size_t k = f * faceN + std::size_t(j) * n + i;
          double p = 0;
          if (rho == Rho::kDecodedRows) {
            p = r[k];
          } else {
            const glm::dvec3 w = core::cubeTexelDirection(static_cast<core::CubeFace>(f), n, i, j);
            const double cosine = glm::dot(nDir, w);
            if (cosine <= 0) continue;
            p = core::evaluateBrdf(lobe, nDir, w, lobe.viewDependent() ? vDir : nDir) * cosine *
                core::cubeTexelSolidAngle(n, i, j);
          }
          const glm::vec3 L = sky.faces[f].at(i, j);
          for (int c = 0; c < 3; ++c) {
            acc[c] += (long double)L[c] * lobe.tint[c] * vis[k] * p;
            product[c * m + k] += double(L[c]) * lobe.tint[c] * p;
          }
        }
  }
  std::vector<float> haarVis(m);
  t.visibility.expandRow(v, haarVis.data());
  Reference out;
  for (int c = 0; c < 3; ++c) {
    out.rgb[c] = double(acc[c]);
    core::cubeHaarForward(product.data() + c * m, n);
    for (std::size_t j = 0; j < m; ++j)
      out.scale[c] += std::abs(double(haarVis[j]) * product[c * m + j]);
  }
  return out;
}

std::vector<std::uint32_t> allTerms(int n) {
  std::vector<std::uint32_t> t(core::cubeWaveletCount(n));
  for (std::size_t j = 0; j < t.size(); ++j) t[j] = std::uint32_t(j);
  return t;
}

struct Agreement {
  double worst = 1e30;                   // relative error over the lit channels
  std::size_t compared = 0, beyond = 0;  // lit channels; those beyond 1e-5 relative
};

// The pack's one object relit with every lighting term, compared with the brute force: every
// channel within 1e-5 relative or within float rounding of the Haar-domain sum, 1e-6·Σ|Ṽ P̃|
// (a vertex that sees little of its BRDF slice's bright part: B small, the sum's terms not).
Agreement relightAgainstBruteForce(const runtime::PackView& pack, Rho rho, const char* what) {
  const runtime::PackView::TripleView* t = pack.triple(0);
  EXPECT_NE(t, nullptr);
  if (!t) return {};
  const runtime::PackObjectInfo& info = pack.object(0);
  for (int k = 0; k < 16; ++k)  // positions are used as world positions below
    EXPECT_EQ(info.worldFromObject[k], k % 5 == 0 ? 1.0 : 0.0) << k;
  const runtime::Span<float> p = pack.positions(0), nr = pack.normals(0);
  std::vector<glm::vec3> positions, normals;
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (std::size_t v = 0; v < info.vertexCount; ++v) {
    positions.emplace_back(p[3 * v], p[3 * v + 1], p[3 * v + 2]);
    normals.emplace_back(nr[3 * v], nr[3 * v + 1], nr[3 * v + 2]);
    lo = glm::min(lo, positions.back());
    hi = glm::max(hi, positions.back());
  }
  // An eye near the teapot, so the view slot changes across its vertices.
  const glm::vec3 centre = 0.5f * (lo + hi);
  const float radius = 0.5f * glm::length(hi - lo);
  const glm::vec3 eye = centre + radius * glm::vec3(0.9f, 0.6f, 1.3f);
  const core::EnvironmentMap sky = sharpSky(t->visibility.faceSize);
  runtime::TripleRelighter relighter(t->visibility, t->material, positions, normals);
  EXPECT_TRUE(relighter.setLighting(sky));
  std::vector<float> out(3 * positions.size());
  const runtime::TripleFrameStats stats =
      relighter.relightTerms(allTerms(t->visibility.faceSize), eye, out.data());
  EXPECT_GT(stats.entries, 20u) << what;  // the eye is close: many view slots are used
  double worst = 0, worstScaled = 0, peak = 0;
  std::size_t compared = 0, atEdge = 0, beyond = 0;
  const core::BrdfTableLayout& lay = t->material.layout;
  for (std::uint32_t v = 0; v < positions.size(); ++v) {
    // The relighter's view direction is eye − p in float; so is this one before widening.
    const std::vector<std::uint32_t> ns =
        candidateSlots(glm::dvec3(normals[v]), lay.normalFaceSize);
    const std::vector<std::uint32_t> vs =
        candidateSlots(glm::dvec3(eye - positions[v]), lay.viewFaceSize);
    atEdge += ns.size() * vs.size() > 1;
    // The candidate entry the relighter's colour is closest to (the only one off an edge).
    Reference best;
    double bestError = 1e300;
    for (std::uint32_t a : ns)
      for (std::uint32_t b : vs) {
        const Reference r = referenceFor(*t, v, a, b, sky, rho);
        double e = 0;
        for (int c = 0; c < 3; ++c)
          e = std::max(e, std::abs(out[3 * v + c] - r.rgb[c]) / (std::abs(r.rgb[c]) + 1e-30));
        if (e < bestError) bestError = e, best = r;
      }
    for (int c = 0; c < 3; ++c) {
      const double e = best.rgb[c], g = out[3 * v + c];
      peak = std::max(peak, e);
      // 1e-5 relative, or within float rounding of the Haar-domain sum where that is larger.
      EXPECT_LE(std::abs(g - e), std::max(1e-5 * std::abs(e), 1e-6 * best.scale[c]))
          << what << ": vertex " << v << " channel " << c << ": " << g << " against " << e;
      if (e == 0.0) continue;
      ++compared;
      worst = std::max(worst, std::abs(g - e) / std::abs(e));
      if (std::abs(g - e) > 1e-5 * std::abs(e)) {
        ++beyond;
        std::cout << what << ": vertex " << v << " channel " << c << " B " << e << " got " << g
                  << " sum|V~ P~| " << best.scale[c] << "\n";
      }
      if (best.scale[c] > 0) worstScaled = std::max(worstScaled, std::abs(g - e) / best.scale[c]);
    }
  }
  EXPECT_GT(peak, 0.0) << what;
  EXPECT_GT(compared, 2 * 3 * positions.size() / 3) << what;  // most vertices are lit
  std::cout << what << ": " << positions.size() << " vertices (" << atEdge
            << " with a slot at a texel edge), " << stats.entries
            << " BRDF entries; against the brute-force texel sum: worst relative error " << worst
            << ", " << beyond << " of " << compared
            << " channels beyond 1e-5, worst error / sum|V~ P~| " << worstScaled << "\n";
  return {worst, compared, beyond};
}

// Relative L2 error of the pack's object relit with the K largest area-weighted lighting terms
// against every term, for growing K (printed for docs/WAVELETS.md).
std::vector<double> errorAgainstTerms(const runtime::PackView& pack,
                                      const std::vector<std::size_t>& ks) {
  const runtime::PackView::TripleView* t = pack.triple(0);
  const runtime::Span<float> p = pack.positions(0), nr = pack.normals(0);
  std::vector<glm::vec3> positions, normals;
  for (std::size_t v = 0; v < pack.object(0).vertexCount; ++v) {
    positions.emplace_back(p[3 * v], p[3 * v + 1], p[3 * v + 2]);
    normals.emplace_back(nr[3 * v], nr[3 * v + 1], nr[3 * v + 2]);
  }
  runtime::TripleRelighter relighter(t->visibility, t->material, positions, normals);
  EXPECT_TRUE(relighter.setLighting(sharpSky(t->visibility.faceSize)));
  const glm::vec3 eye(4.0f, 3.0f, 5.0f);
  std::vector<float> exact(3 * positions.size()), out(exact.size());
  relighter.relightTerms(allTerms(t->visibility.faceSize), eye, exact.data());
  std::vector<double> errors;
  for (std::size_t k : ks) {
    runtime::TripleRelightOptions o;
    o.terms = k;
    relighter.relight(o, eye, out.data());
    double num = 0, den = 0;
    for (std::size_t i = 0; i < out.size(); ++i) {
      num += double(out[i] - exact[i]) * double(out[i] - exact[i]);
      den += double(exact[i]) * exact[i];
    }
    errors.push_back(std::sqrt(num / den));
  }
  return errors;
}

// The pack's chunks as (type, payload) in table order, without META (docs/PACK_FORMAT.md: chunk
// count at 16, table offset at 24, 32-byte entries with the type at 0, offset 8, size 16).
std::vector<std::pair<std::uint32_t, std::string>> chunksBesidesMeta(const std::string& s) {
  const auto u32 = [&](std::size_t o) {
    std::uint32_t v = 0;
    if (o + 4 <= s.size()) std::memcpy(&v, s.data() + o, 4);
    return v;
  };
  const auto u64 = [&](std::size_t o) {
    std::uint64_t v = 0;
    if (o + 8 <= s.size()) std::memcpy(&v, s.data() + o, 8);
    return v;
  };
  std::uint32_t meta = 0;
  std::memcpy(&meta, "META", 4);
  std::vector<std::pair<std::uint32_t, std::string>> out;
  const std::size_t table = std::size_t(u64(24));
  for (std::uint32_t i = 0; i < u32(16); ++i) {
    const std::size_t e = table + 32 * std::size_t(i);
    const std::size_t off = std::size_t(u64(e + 8)), size = std::size_t(u64(e + 16));
    if (u32(e) == meta || off > s.size() || size > s.size() - off) continue;
    out.emplace_back(u32(e), s.substr(off, size));
  }
  return out;
}

nlohmann::json metadataOf(const std::string& path) {
  auto file = runtime::PackFile::open(path);
  EXPECT_TRUE(file) << file.status().message();
  return file ? nlohmann::json::parse(file->view().metadataJson()) : nlohmann::json();
}

class WaveletGlossyCli : public ::testing::Test {
 protected:
  test::TempDir dir;
  std::string mesh = test::dataPath("meshes/teapot.obj");
  // One teapot bake at 6×8² with a known albedo; its exit status and output.
  test::ProcessResult glossyBake(const std::string& model, const std::string& extra,
                                 const std::string& out) {
    return runCommand(bake() + " wavelet " + shellQuote(mesh) + " --cube " + std::to_string(kCube) +
                      " --albedo 0.6,0.5,0.4 --glossy " + model + " " + extra + " --quiet -o " +
                      shellQuote(out));
  }
};

TEST_F(WaveletGlossyCli, GgxAndBlinnPhongPacksOpenWithTheirLobes) {
  PENUMBRA_REQUIRE_DATA(teapot, "meshes/teapot.obj");
  const std::string ggx = dir.file("ggx.pnb"), ggx1 = dir.file("ggx1.pnb"),
                    phong = dir.file("phong.pnb");
  auto r = glossyBake("ggx", "--roughness 0.4 --threads 2", ggx);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  r = glossyBake("ggx", "--roughness 0.4 --threads 1", ggx1);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  r = glossyBake("blinn-phong", "--exponent 50 --specular 0.3 --threads 2", phong);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::string bytes = test::readWholeFile(ggx), bytes1 = test::readWholeFile(ggx1);
  // Where they differ: the binary chunks, or the META JSON (and in it, which keys).
  EXPECT_TRUE(chunksBesidesMeta(bytes) == chunksBesidesMeta(bytes1))
      << "--threads 1 and 2: the binary chunks differ";
  std::string metaPaths;
  for (const nlohmann::json& op : nlohmann::json::diff(metadataOf(ggx), metadataOf(ggx1)))
    metaPaths += " " + op["path"].get<std::string>();
  EXPECT_TRUE(metaPaths.empty()) << "--threads 1 and 2: META differs at" << metaPaths;
  EXPECT_TRUE(bytes == bytes1) << "--threads 1 and 2 give different packs";

  // Lambert first, tint = the albedo (OBJ: no metallic); then the glossy lobe of the options.
  for (const std::string& path : {ggx, phong}) {
    auto file = runtime::PackFile::open(path);
    ASSERT_TRUE(file) << file.status().message();
    const runtime::PackView& v = file->view();
    EXPECT_EQ(v.versionMinor(), 6u);
    ASSERT_EQ(v.objectCount(), 1u);
    const runtime::PackView::TripleView* t = v.triple(0);
    ASSERT_NE(t, nullptr) << path;
    EXPECT_FALSE(v.object(0).hasWavelet);
    EXPECT_EQ(t->visibility.rows, v.object(0).vertexCount);
    EXPECT_GT(t->visibility.rows, 3000u);  // 3,644 in the file, fewer after welding
    EXPECT_EQ(t->visibility.faceSize, kCube);
    EXPECT_TRUE(t->visibility.quantized);
    EXPECT_EQ(t->visibility.bits, 8);
    const core::BrdfTableLayout& lay = t->material.layout;
    EXPECT_EQ(lay.faceSize, kCube);
    EXPECT_EQ(lay.normalFaceSize, 8);  // the documented defaults
    EXPECT_EQ(lay.viewFaceSize, 4);
    ASSERT_EQ(t->material.lobes.size(), 2u);
    const core::BrdfLobe& diffuse = t->material.lobes[0];
    EXPECT_EQ(diffuse.model, core::BrdfModel::kLambert);
    EXPECT_EQ(diffuse.tint, kAlbedo);
    EXPECT_EQ(t->material.tables[0].rows, 6u * 8 * 8);  // one view slot
    const core::BrdfLobe& glossy = t->material.lobes[1];
    EXPECT_EQ(t->material.tables[1].rows, 6u * 8 * 8 * 6 * 4 * 4);
    for (const core::HaarRowsView& table : t->material.tables)
      for (std::uint32_t e = 0; e < table.rows; e += 97)
        EXPECT_LE(table.rowNonZeros(e), 128u);  // --brdf-terms default
    if (path == ggx) {
      EXPECT_EQ(glossy.model, core::BrdfModel::kGgx);
      EXPECT_FLOAT_EQ(glossy.roughness, 0.4f);
      EXPECT_FLOAT_EQ(glossy.f0, 0.04f);  // a dielectric
      EXPECT_EQ(glossy.tint, glm::vec3(1.0f));
    } else {
      EXPECT_EQ(glossy.model, core::BrdfModel::kBlinnPhong);
      EXPECT_FLOAT_EQ(glossy.exponent, 50.0f);
      EXPECT_EQ(glossy.tint, glm::vec3(0.3f));
    }
  }

  // `info` reads the pack and reports its version and object.
  r = runCommand(bake() + " info " + shellQuote(ggx));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const nlohmann::json info = nlohmann::json::parse(r.out);
  EXPECT_EQ(info["version"], "1.6");
  EXPECT_EQ(info["bytes"].get<std::size_t>(), bytes.size());
  ASSERT_EQ(info["objects"].size(), 1u);
  EXPECT_GT(info["objects"][0]["vertex_count"].get<std::size_t>(), 3000u);
  EXPECT_EQ(info["metadata"]["kind"], "triple-product");

  // A model that does not exist: usage error, one stderr line, no pack.
  const std::string bad = dir.file("bad.pnb");
  r = glossyBake("cook-torrance", "", bad);
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("cook-torrance"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(bad));
}

TEST_F(WaveletGlossyCli, QuantizedPackRelitEqualsTheTexelSumOfItsRows) {
  PENUMBRA_REQUIRE_DATA(teapot, "meshes/teapot.obj");
  const std::string pack = dir.file("q.pnb");
  const auto r = glossyBake("ggx", "--roughness 0.3", pack);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  auto file = runtime::PackFile::open(pack);
  ASSERT_TRUE(file) << file.status().message();
  const Agreement a = relightAgainstBruteForce(file->view(), Rho::kDecodedRows, "8-bit ggx pack");
  EXPECT_LE(a.beyond, a.compared / 1000);  // measured: 1 of 9,582 (1.4e-5)
  EXPECT_LT(a.worst, 1e-4);
  const std::vector<std::size_t> ks = {1, 3, 10, 30, 100, 200, 384};
  const std::vector<double> e = errorAgainstTerms(file->view(), ks);
  // Not a theorem for B (a dropped term may cancel another), but on this fixed bake it holds, as
  // the issue asks: the error does not grow with the terms, and all 6·8² terms are exact.
  for (std::size_t i = 0; i < ks.size(); ++i) {
    std::cout << "8-bit ggx pack, " << ks[i] << " lighting terms: relative L2 error " << e[i]
              << "\n";
    if (i > 0) {
      EXPECT_LE(e[i], e[i - 1] * (1 + 1e-9) + 1e-7) << ks[i] << " terms";
    }
  }
  EXPECT_LT(e.back(), 1e-6);
  EXPECT_GT(e.front(), 0.1);  // one term is far off: the comparison can fail
}

TEST_F(WaveletGlossyCli, FloatPackRelitEqualsTheTexelSumOfTheBrdf) {
  PENUMBRA_REQUIRE_DATA(teapot, "meshes/teapot.obj");
  // Float values and every term: the table is ρ̃ itself, so the reference may use the formulas.
  const std::string pack = dir.file("f.pnb");
  const auto r =
      glossyBake("blinn-phong", "--exponent 30 --bits 0 --brdf-terms 0 --visibility-terms 0", pack);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  auto file = runtime::PackFile::open(pack);
  ASSERT_TRUE(file) << file.status().message();
  const runtime::PackView::TripleView* t = file->view().triple(0);
  ASSERT_NE(t, nullptr);
  EXPECT_FALSE(t->visibility.quantized);
  // One ray per texel: the stored visibility is 0 or 1 per texel, 0 well below the horizon.
  const runtime::Span<float> nr = file->view().normals(0);
  for (std::uint32_t v = 0; v < t->visibility.rows; v += 7) {
    const std::vector<double> vis = texelsOf(t->visibility, v);
    const glm::dvec3 nrm(nr[3 * v], nr[3 * v + 1], nr[3 * v + 2]);
    for (int f = 0; f < 6; ++f)
      for (int j = 0; j < kCube; ++j)
        for (int i = 0; i < kCube; ++i) {
          const double x = vis[(std::size_t(f) * kCube + j) * kCube + i];
          ASSERT_TRUE(std::abs(x) < 1e-5 || std::abs(x - 1) < 1e-5) << v << ": " << x;
          const glm::dvec3 w =
              core::cubeTexelDirection(static_cast<core::CubeFace>(f), kCube, i, j);
          if (glm::dot(w, nrm) < -0.3) {
            ASSERT_LT(std::abs(x), 1e-5) << v << " " << f;
          }
        }
  }
  const Agreement a =
      relightAgainstBruteForce(file->view(), Rho::kBrdfFormulas, "float blinn-phong pack");
  EXPECT_LE(a.beyond, a.compared / 1000);  // measured: 1 of 9,582 (2.8e-5)
  EXPECT_LT(a.worst, 1e-4);
}

}  // namespace
}  // namespace penumbra
