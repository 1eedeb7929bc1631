// `penumbra-bake reshade` end to end: a room written as glTF, one box editable, an edit evaluated
// into the pack (--set) against `penumbra-bake prt --mode interreflected` of the same room with
// that albedo in the file (same rays): the stored transfers agree within 1e-5 of each row's
// largest value; the pack holds the expression (format 1.4) and the report its storage; bad
// arguments are usage errors with one line on stderr.
#include <penumbra/runtime/pack.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

#include "gltf_writer.h"
#include "quad_scenes.h"
#include "run_process.h"

namespace penumbra::test {
namespace {

void writeRoom(const std::vector<bake::MeshObject>& objects, const std::string& path) {
  GltfWriter w;
  for (const bake::MeshObject& o : objects) {
    GltfPrimitive p;
    p.positions = o.positions;
    p.normals = o.normals;
    p.indices = o.indices;
    p.material = w.material({{"pbrMetallicRoughness",
                              {{"baseColorFactor", {o.albedo.r, o.albedo.g, o.albedo.b, 1.0}},
                               {"metallicFactor", 0}}}});
    w.node(w.mesh(p), true, {{"name", o.name}});
  }
  w.write(path);
}

std::string bake(const std::string& args) { return std::string(PENUMBRA_BAKE) + " " + args; }

TEST(ReshadeCli, SetEditEqualsABakeOfTheEditedFile) {
  TempDir dir;
  std::vector<bake::MeshObject> room = boxRoom(2, 4, false);
  writeRoom(room, dir.file("room.gltf"));
  room[2].albedo = glm::vec3(0.9f, 0.1f, 0.2f);
  writeRoom(room, dir.file("edited.gltf"));
  const ProcessResult a = runCommand(
      bake("reshade " + shellQuote(dir.file("room.gltf")) +
           " --editable box0,floor --bounces 2 --rays 64 --set box0=0.9,0.1,0.2 --quiet -o " +
           shellQuote(dir.file("a.pnb")) + " --report " + shellQuote(dir.file("a.json"))));
  ASSERT_EQ(a.exitCode, 0) << a.err;
  const ProcessResult b =
      runCommand(bake("prt " + shellQuote(dir.file("edited.gltf")) +
                      " --mode interreflected --bounces 2 --rays 64 --rgb --quiet -o " +
                      shellQuote(dir.file("b.pnb"))));
  ASSERT_EQ(b.exitCode, 0) << b.err;
  auto pa = runtime::PackFile::open(dir.file("a.pnb"));
  auto pb = runtime::PackFile::open(dir.file("b.pnb"));
  ASSERT_TRUE(pa && pb);
  ASSERT_NE((*pa)->reshade(), nullptr);
  EXPECT_EQ((*pa)->reshade()->variables, 2u);
  EXPECT_EQ((*pa)->versionMinor(), 4u);
  ASSERT_EQ((*pa)->objectCount(), (*pb)->objectCount());
  double worst = 0;
  for (std::size_t o = 0; o < (*pa)->objectCount(); ++o) {
    const auto ta = (*pa)->transferFloat32(o), tb = (*pb)->transferFloat32(o);
    ASSERT_EQ(ta.size(), tb.size());
    for (std::size_t r = 0; r < ta.size(); r += 27) {
      double scale = 0, diff = 0;
      for (std::size_t j = r; j < r + 27; ++j) {
        scale = std::max(scale, double(std::abs(tb[j])));
        diff = std::max(diff, double(std::abs(ta[j] - tb[j])));
      }
      if (scale > 0) worst = std::max(worst, diff / scale);
    }
  }
  EXPECT_LT(worst, 1e-5);
  const auto report = nlohmann::json::parse(readWholeFile(dir.file("a.json")));
  EXPECT_EQ(report["storage"]["editable_objects"], 2);
  EXPECT_GT(report["storage"]["monomials"].get<int>(), 2);
  EXPECT_EQ(report["edits"][0]["object"], "box0");
}

TEST(ReshadeCli, BadArgumentsAreUsageErrors) {
  TempDir dir;
  writeRoom(boxRoom(1, 2, false), dir.file("room.gltf"));
  const std::string in = shellQuote(dir.file("room.gltf"));
  const std::string out = " -o " + shellQuote(dir.file("x.pnb"));
  for (const char* args : {"--editable nosuch", "--editable box0 --set wall=0.5,0.5,0.5",
                           "--editable box0 --set box0=2,0,0", "--editable box0 --set box0=0.5",
                           "--editable box0,box0", "--editable box0,floor --max-editable 1"}) {
    const ProcessResult r = runCommand(bake("reshade " + in + " " + args + " --quiet" + out));
    EXPECT_EQ(r.exitCode, 1) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
  }
}

}  // namespace
}  // namespace penumbra::test
