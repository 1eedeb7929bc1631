// Receiver refinement of `penumbra-bake scene` (scene_file.h ReceiverRefinement): a box on a
// two-triangle plane. Unrefined, the plane's four corner vertices are all it has: each sees the
// open sky (closed form T₀ = ρ·Y₀₀) and the box casts no shadow at all. Refined, vertices appear
// around the box and those beside its walls lose about half of the cosine-weighted sky (a wall
// blocks half the hemisphere), while far ones keep the closed form. A budget too small to resolve
// the shadow is said on stderr and in the report, naming the object.
#include <penumbra/runtime/pack.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_process.h"

#include <algorithm>
#include <cmath>
#include <fstream>

namespace penumbra::test {
namespace {

using nlohmann::json;
constexpr double kY00 = 0.28209479177387814;
constexpr double kRho = 0.5;

// A plane 4 m square (y = 0, normal +y) and a 0.5 m box standing on its centre, as OBJ.
void writeMeshes(const TempDir& dir) {
  std::ofstream(dir.file("plane.obj")) << "v -2 0 -2\nv 2 0 -2\nv 2 0 2\nv -2 0 2\n"
                                          "vn 0 1 0\nf 1//1 3//1 2//1\nf 1//1 4//1 3//1\n";
  std::ofstream box(dir.file("box.obj"));
  const float h = 0.25f;
  for (int i = 0; i < 8; ++i)
    box << "v " << (i & 1 ? h : -h) << ' ' << (i & 2 ? 2 * h : 0.0f) << ' ' << (i & 4 ? h : -h)
        << "\n";
  // Outward counter-clockwise faces of the cube with vertex index bits (x, y, z).
  box << "f 1 2 4\nf 1 4 3\nf 5 7 8\nf 5 8 6\nf 1 5 6\nf 1 6 2\n"
         "f 3 4 8\nf 3 8 7\nf 1 3 7\nf 1 7 5\nf 2 6 8\nf 2 8 4\n";
}

std::string scene(const json& refine) {
  json shadowed = {{"order", 2}, {"rays", 1024}};
  if (!refine.is_null()) shadowed["refine"] = refine;
  const json s = {{"version", 1},
                  {"environments",
                   {{{"name", "studio"},
                     {"map",
                      "/usr/share/blender/datafiles/studiolights/world/"
                      "studio.exr"}}}},
                  {"objects",
                   {{{"name", "plane"},
                     {"mesh", "plane.obj"},
                     {"albedo", {kRho, kRho, kRho}},
                     {"effects", {{"shadowed", shadowed}}}},
                    {{"name", "box"}, {"mesh", "box.obj"}}}}};
  return s.dump(2);
}

struct Plane {
  std::vector<glm::vec3> positions;
  std::vector<float> dc;  // T₀, red channel
};

Plane readPlane(const std::string& pack) {
  Plane p;
  auto f = runtime::PackFile::open(pack);
  EXPECT_TRUE(f) << f.status().message();
  if (!f) return p;
  const runtime::PackView& v = f->view();
  const runtime::PackObjectInfo& o = v.object(0);
  const auto pos = v.positions(0);
  std::vector<float> t(o.transferValueCount());
  v.copyTransferFloat32(0, t.data(), t.size());
  for (std::size_t i = 0; i < o.vertexCount; ++i) {
    p.positions.emplace_back(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]);
    p.dc.push_back(t[i * o.transferRowSize()]);
  }
  return p;
}

ProcessResult bake(const TempDir& dir, const json& refine) {
  std::ofstream(dir.file("scene.json")) << scene(refine);
  return runCommand(shellQuote(PENUMBRA_BAKE) + " scene " + shellQuote(dir.file("scene.json")) +
                    " -o " + shellQuote(dir.file("out")) + " --quiet --force");
}

TEST(ReceiverRefinement, ResolvesTheContactShadowOfABoxOnACoarsePlane) {
  const TempDir dir;
  writeMeshes(dir);
  // Off: four corners, all open sky.
  ProcessResult r = bake(dir, false);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  Plane coarse = readPlane(dir.file("out/plane.shadowed.pnb"));
  ASSERT_EQ(coarse.positions.size(), 4u);
  for (float t : coarse.dc) EXPECT_NEAR(t, kRho * kY00, 0.02 * kRho * kY00);

  // On (the default): vertices beside the box's walls, and the far corners as they were.
  r = bake(dir, json());
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  const Plane fine = readPlane(dir.file("out/plane.shadowed.pnb"));
  ASSERT_GT(fine.positions.size(), 100u);
  float darkest = 1e9f;
  std::size_t beside = 0;
  for (std::size_t i = 0; i < fine.positions.size(); ++i) {
    const glm::vec3& p = fine.positions[i];
    const float dx = std::abs(p.x), dz = std::abs(p.z);
    if (std::max(dx, dz) > 1.9f) {
      EXPECT_NEAR(fine.dc[i], kRho * kY00, 0.05 * kRho * kY00);
    }
    // Just outside the middle of a wall: that wall hides half the hemisphere (its cosine-weighted
    // half: ½), the box's top edge a little less — at most 0.6 of the open sky, at least 0.4.
    if (std::max(dx, dz) > 0.25f && std::max(dx, dz) < 0.3f && std::min(dx, dz) < 0.05f) {
      ++beside;
      EXPECT_LT(fine.dc[i], 0.6 * kRho * kY00) << p.x << "," << p.z;
      EXPECT_GT(fine.dc[i], 0.4 * kRho * kY00) << p.x << "," << p.z;
    }
    darkest = std::min(darkest, fine.dc[i]);
  }
  EXPECT_GT(beside, 0u) << "no vertex ended up beside a wall";
  EXPECT_LT(darkest, 0.6 * kRho * kY00);
  const json report = json::parse(readWholeFile(dir.file("out/scene_report.json")));
  EXPECT_TRUE(report["warnings"].empty()) << report["warnings"].dump();
}

TEST(ReceiverRefinement, ATooSmallBudgetIsSaidNamingTheObject) {
  const TempDir dir;
  writeMeshes(dir);
  const ProcessResult r = bake(dir, {{"max_vertices", 40}});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("warning: object 'plane'"), std::string::npos) << r.err;
  const json report = json::parse(readWholeFile(dir.file("out/scene_report.json")));
  ASSERT_EQ(report["warnings"].size(), 1u);
  EXPECT_NE(report["warnings"][0].get<std::string>().find("'plane'"), std::string::npos);
  const Plane p = readPlane(dir.file("out/plane.shadowed.pnb"));
  EXPECT_LE(p.positions.size(), 40u);
  EXPECT_GT(p.positions.size(), 4u);
}

}  // namespace
}  // namespace penumbra::test
