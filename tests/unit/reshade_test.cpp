// Parameterized re-shading (bake/reshade_bake.h, runtime/reshade.h): an edited albedo evaluated
// from the baked polynomial equals a full interreflected PRT re-bake with that albedo (bakePrt,
// same rays) within 1e-5 relative, for 1–3 bounces and several editable objects; the selective
// update recomputes exactly the rows whose transfer depends on the edited object; the shared
// expression is smaller than the unshared one; bad settings are refused.
#include <penumbra/bake/prt_bake.h>
#include <penumbra/bake/reshade_bake.h>
#include <penumbra/core/sh.h>
#include <penumbra/runtime/reshade.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "quad_scenes.h"

namespace penumbra::bake {
namespace {

PrtSettings prtSettings(int bounces) {
  PrtSettings s;
  s.order = 3;
  s.mode = PrtMode::kInterreflected;
  s.bounces = bounces;
  s.rays = 96;
  s.seed = 7;
  return s;
}

// The reference transfer of every row as RGB (v·n² + i)·3 + c, from a full bakePrt.
std::vector<double> referenceRgb(const std::vector<MeshObject>& objects, const PrtSettings& s) {
  auto r = bakePrt(objects, s);
  EXPECT_TRUE(r) << r.status().message();
  std::vector<double> out;
  if (!r) return out;
  const std::size_t n2 = std::size_t(s.order) * std::size_t(s.order);
  for (const PrtObjectTransfer& o : r->objects) {
    const std::size_t nv = o.transfer.size() / (n2 * std::size_t(r->channels));
    for (std::size_t v = 0; v < nv; ++v)
      for (std::size_t i = 0; i < n2; ++i)
        for (int c = 0; c < 3; ++c)
          out.push_back(o.transfer[(v * n2 + i) * r->channels + (r->channels == 3 ? c : 0)]);
  }
  return out;
}

// Largest |a - b| of a row over the row's largest |b|, over all rows (rows that are all zero in
// both are skipped); also the exit radiance B = Σ L_i T_i under a fixed SH lighting per row.
struct Agreement {
  double transfer = 0, radiance = 0;
  std::size_t rows = 0;
};
Agreement compare(const std::vector<float>& got, const std::vector<double>& ref, std::size_t n2) {
  Agreement a;
  // A lighting with every band present (sky from +Y, a coloured lobe from +X).
  std::vector<double> light(n2 * 3);
  std::vector<double> y(n2);
  core::shEvaluate(3, glm::dvec3(0.3, 0.9, 0.2) / std::sqrt(0.94), y.data());
  for (std::size_t i = 0; i < n2; ++i)
    for (int c = 0; c < 3; ++c) light[i * 3 + c] = y[i] * (1.0 + 0.5 * c) + (i == 0 ? 1.0 : 0.0);
  EXPECT_EQ(got.size(), ref.size());
  for (std::size_t r = 0; r * n2 * 3 < std::min(got.size(), ref.size()); ++r) {
    double scale = 0, diff = 0;
    double bGot[3] = {0, 0, 0}, bRef[3] = {0, 0, 0};
    for (std::size_t j = 0; j < n2 * 3; ++j) {
      const std::size_t k = r * n2 * 3 + j;
      scale = std::max(scale, std::abs(ref[k]));
      diff = std::max(diff, std::abs(double(got[k]) - ref[k]));
      bGot[j % 3] += light[j] * got[k];
      bRef[j % 3] += light[j] * ref[k];
    }
    if (scale == 0 && diff == 0) continue;
    ++a.rows;
    a.transfer = std::max(a.transfer, scale > 0 ? diff / scale : 1.0);
    for (int c = 0; c < 3; ++c)
      if (std::abs(bRef[c]) > 1e-3 * scale)
        a.radiance = std::max(a.radiance, std::abs(bGot[c] - bRef[c]) / std::abs(bRef[c]));
  }
  return a;
}

struct Case {
  int bounces;
  bool coloured;
};

class ReshadeMatchesRebake : public ::testing::TestWithParam<Case> {};

TEST_P(ReshadeMatchesRebake, EditedAlbedosEqualAFullRebake) {
  const Case c = GetParam();
  std::vector<MeshObject> objects = test::boxRoom(4, 6, c.coloured);
  ReshadeSettings rs;
  rs.prt = prtSettings(c.bounces);
  rs.editable = {0, 2, 3, 5};  // floor and three of the four boxes; the wall stays fixed
  auto baked = bakeReshade(objects, rs);
  ASSERT_TRUE(baked) << baked.status().message();
  EXPECT_EQ(baked->channels, c.coloured ? 3 : 1);
  const std::size_t n2 = 9;

  runtime::ReshadeEvaluator eval(runtime::viewOf(baked->data));
  // At the bake's own albedos the expression is bakePrt's transfer.
  const Agreement same = compare(eval.transfer(), referenceRgb(objects, rs.prt), n2);
  EXPECT_GT(same.rows, 300u);
  EXPECT_LT(same.transfer, 1e-5);
  EXPECT_LT(same.radiance, 1e-5);

  // Several edits, one object at a time and several together, each against a re-bake.
  // The first edit is one box: with one bounce only the rows that see it change.
  const std::vector<std::vector<std::pair<int, glm::vec3>>> edits = {
      {{1, glm::vec3(0.9f, 0.2f, 0.1f)}},
      {{0, glm::vec3(0.05f)}, {3, glm::vec3(1.0f, 1.0f, 0.0f)}},
      {{2, glm::vec3(0.0f)}, {0, glm::vec3(0.3f, 0.6f, 0.9f)}}};
  for (std::size_t k = 0; k < edits.size(); ++k) {
    const auto& edit = edits[k];
    for (const auto& [variable, rho] : edit) {
      ASSERT_TRUE(eval.setAlbedo(std::size_t(variable), rho));
      objects[rs.editable[std::size_t(variable)]].albedo = rho;
    }
    const std::vector<float> before = eval.transfer();
    const runtime::ReshadeUpdateStats st = eval.update();
    const Agreement a = compare(eval.transfer(), referenceRgb(objects, rs.prt), n2);
    std::printf(
        "bounces %d %s, edit of %zu objects: %zu rows re-evaluated of %zu, max relative "
        "transfer difference %.3g, exit radiance %.3g\n",
        c.bounces, c.coloured ? "coloured" : "grey", edit.size(), st.rowsEvaluated,
        baked->data.rowSignature.size(), a.transfer, a.radiance);
    EXPECT_LT(a.transfer, 1e-5);
    EXPECT_LT(a.radiance, 1e-5);
    // Rows outside the selective update kept their values; a full evaluation agrees with it.
    std::vector<std::uint8_t> changed(baked->data.rowSignature.size(), 0);
    for (std::uint32_t r : eval.changedRows()) changed[r] = 1;
    runtime::ReshadeEvaluator full(runtime::viewOf(baked->data));
    for (std::size_t e = 0; e < eval.variables(); ++e)
      ASSERT_TRUE(full.setAlbedo(e, eval.albedo(e)));
    full.evaluateAll();
    std::size_t unchangedDiffer = 0;
    for (std::size_t k = 0; k < before.size(); ++k) {
      if (!changed[k / (n2 * 3)] && before[k] != full.transfer()[k]) ++unchangedDiffer;
      ASSERT_EQ(eval.transfer()[k], full.transfer()[k]) << "value " << k;
    }
    EXPECT_EQ(unchangedDiffer, 0u);
    if (k == 0 && c.bounces == 1) {
      EXPECT_LT(st.rowsEvaluated, baked->data.rowSignature.size() / 2);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Bounces, ReshadeMatchesRebake,
                         ::testing::Values(Case{1, false}, Case{2, false}, Case{3, false},
                                           Case{2, true}),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           return std::to_string(i.param.bounces) +
                                  (i.param.coloured ? "Coloured" : "Grey");
                         });

// A row's expression involves an object exactly when its re-baked transfer changes with that
// object's albedo: the selective update's rows are those, for a one-bounce room.
TEST(Reshade, SelectiveUpdateTouchesExactlyTheDependentRows) {
  std::vector<MeshObject> objects = test::boxRoom(4, 4, false);
  ReshadeSettings rs;
  rs.prt = prtSettings(1);
  rs.editable = {2, 3};
  auto baked = bakeReshade(objects, rs);
  ASSERT_TRUE(baked) << baked.status().message();
  runtime::ReshadeEvaluator eval(runtime::viewOf(baked->data));
  const std::vector<double> before = referenceRgb(objects, rs.prt);
  ASSERT_TRUE(eval.setAlbedo(0, glm::vec3(0.05f)));
  objects[2].albedo = glm::vec3(0.05f);
  const std::vector<double> after = referenceRgb(objects, rs.prt);
  eval.update();
  std::vector<std::uint8_t> changed(baked->data.rowSignature.size(), 0);
  for (std::uint32_t r : eval.changedRows()) changed[r] = 1;
  std::size_t dependent = 0;
  for (std::size_t r = 0; r < changed.size(); ++r) {
    bool differs = false;
    for (std::size_t j = 0; j < 27; ++j)
      differs = differs || before[r * 27 + j] != after[r * 27 + j];
    dependent += differs;
    EXPECT_EQ(differs, bool(changed[r])) << "row " << r;
  }
  // The edited box itself (its own ρ) and what sees it; nothing else.
  EXPECT_GE(dependent, objects[2].positions.size());
  EXPECT_LT(dependent, changed.size() / 2);
}

TEST(Reshade, SharingShrinksTheIndexAndTheReportAddsUp) {
  std::vector<MeshObject> objects = test::boxRoom(9, 4, false);
  ReshadeSettings rs;
  rs.prt = prtSettings(2);
  for (std::uint32_t o = 0; o < objects.size(); ++o) rs.editable.push_back(o);
  auto baked = bakeReshade(objects, rs);
  ASSERT_TRUE(baked) << baked.status().message();
  const ReshadeStorage& st = baked->storage;
  std::printf(
      "rows %zu, variables %zu, monomials %zu, signatures %zu, terms %zu (max %zu per "
      "row), coefficients %zu B, index %zu B (unshared %zu B), one RGB transfer %zu B\n",
      st.rows, st.variables, st.monomials, st.signatures, st.terms, st.maxTermsPerRow,
      st.coefficientBytes, st.indexBytes, st.unsharedIndexBytes, st.plainTransferBytes);
  EXPECT_EQ(st.terms, baked->data.coefficients.size() / 9);
  EXPECT_EQ(st.coefficientBytes, st.terms * 9 * 4);
  std::size_t byDegree = 0;
  for (std::size_t n : st.termsPerDegree) byDegree += n;
  EXPECT_EQ(byDegree, st.terms);
  EXPECT_LT(st.signatures, st.rows);
  EXPECT_LT(3 * st.indexBytes, st.unsharedIndexBytes);
  // Every editable receiver's terms carry its own ρ: no constant term survives (degree >= 1).
  EXPECT_EQ(st.termsPerDegree[0], 0u);
  EXPECT_GT(st.termsPerDegree[3], 0u);  // receiver × two bounces
}

TEST(Reshade, BadSettingsAndEditsAreRefused) {
  std::vector<MeshObject> objects = test::boxRoom(2, 2, false);
  ReshadeSettings rs;
  rs.prt = prtSettings(2);
  rs.editable = {9};
  EXPECT_EQ(bakeReshade(objects, rs).status().errorClass(), core::ErrorClass::kUsage);
  rs.editable = {1, 1};
  EXPECT_EQ(bakeReshade(objects, rs).status().errorClass(), core::ErrorClass::kUsage);
  rs.editable = {0, 1, 2};
  rs.maxEditable = 2;
  EXPECT_EQ(bakeReshade(objects, rs).status().errorClass(), core::ErrorClass::kUsage);
  rs.maxEditable = 16;
  rs.prt.bounces = 0;
  EXPECT_EQ(bakeReshade(objects, rs).status().errorClass(), core::ErrorClass::kUsage);
  rs.prt.bounces = 2;
  objects[1].vertexAlbedo.assign(objects[1].positions.size(), glm::vec3(0.5f));
  EXPECT_EQ(bakeReshade(objects, rs).status().errorClass(), core::ErrorClass::kInvalidInput);
  objects[1].vertexAlbedo.clear();
  rs.maxCoefficients = 1000;
  const auto over = bakeReshade(objects, rs);
  EXPECT_EQ(over.status().errorClass(), core::ErrorClass::kInvalidInput);
  EXPECT_NE(over.status().message().find("coefficients"), std::string::npos);
  rs.maxCoefficients = std::size_t{1} << 28;
  auto ok = bakeReshade(objects, rs);
  ASSERT_TRUE(ok) << ok.status().message();
  runtime::ReshadeEvaluator eval(runtime::viewOf(ok->data));
  EXPECT_FALSE(eval.setAlbedo(0, glm::vec3(1.5f, 0, 0)));
  EXPECT_FALSE(eval.setAlbedo(0, glm::vec3(NAN)));
  EXPECT_FALSE(eval.setAlbedo(7, glm::vec3(0.5f)));
}

TEST(Reshade, ByteIdenticalAtAnyThreadCount) {
  std::vector<MeshObject> objects = test::boxRoom(4, 4, true);
  ReshadeSettings rs;
  rs.prt = prtSettings(2);
  rs.editable = {0, 3};
  rs.prt.threads = 1;
  auto a = bakeReshade(objects, rs);
  rs.prt.threads = 3;
  auto b = bakeReshade(objects, rs);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->data.coefficients, b->data.coefficients);
  EXPECT_EQ(a->data.signatureMonomials, b->data.signatureMonomials);
  EXPECT_EQ(a->data.rowSignature, b->data.rowSignature);
  EXPECT_EQ(a->data.monomialParent, b->data.monomialParent);
}

}  // namespace
}  // namespace penumbra::bake
