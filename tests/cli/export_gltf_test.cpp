// `penumbra-bake export-gltf`, end to end: real packs (a mono SH teapot, an RGB order-4
// interreflected Suzanne, the 115-object 2CylinderEngine with its node transforms, an order-5
// float16 teapot) written as GLB,
// then
//  - the Khronos glTF validator (npm gltf-validator) reports no error and no warning;
//  - three.js's GLTFLoader (npm three) reads each file back, and every position, normal, index,
//    transfer value (the _PRT_SH<k> VEC4s), world matrix and label equals the pack's, float for
//    float; COLOR_0 equals `penumbra-bake relight`'s exit radiance under the same map, clamped;
//  - bad arguments give their exit class and one line.
#include "export_oracle.h"
#include "run_process.h"
#include "test_data.h"

#include <penumbra/runtime/pack.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

using penumbra::test::ProcessResult;
using penumbra::test::readWholeFile;
using penumbra::test::runCommand;
using penumbra::test::runNodeOracle;
using penumbra::test::shellQuote;
using penumbra::test::TempDir;

ProcessResult bake(const std::string& args) {
  return runCommand(shellQuote(PENUMBRA_BAKE) + " " + args);
}

struct Case {
  std::string name, mesh, prtArgs, env;  // env empty: no COLOR_0
};

// object name → per-vertex RGB of `penumbra-bake relight PACK --env MAP` (CSV, %.9g floats).
std::map<std::string, std::vector<float>> relightCsv(const std::string& pack,
                                                     const std::string& env) {
  const ProcessResult r = bake("relight " + shellQuote(pack) + " --env " + shellQuote(env));
  EXPECT_EQ(r.exitCode, 0) << r.err;
  std::map<std::string, std::vector<float>> out;
  std::istringstream in(r.out);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream s(line);
    for (std::string x; std::getline(s, x, ',');) f.push_back(x);
    if (f.size() != 8) continue;
    for (int c = 5; c < 8; ++c) out[f[0]].push_back(std::strtof(f[c].c_str(), nullptr));
  }
  return out;
}

std::vector<float> floats(const nlohmann::json& a) {
  std::vector<float> out;
  out.reserve(a.size());
  for (const auto& x : a) out.push_back(x.get<float>());
  return out;
}

// The first index where a and b differ, or -1.
long firstDifference(const std::vector<float>& a, const float* b, std::size_t n) {
  if (a.size() != n) return 0;
  for (std::size_t i = 0; i < n; ++i)
    if (a[i] != b[i]) return long(i);
  return -1;
}

class ExportGltf : public ::testing::Test {
 protected:
  // Bakes the case's pack and exports it; returns the .glb path (empty on failure).
  std::string bakeAndExport(const Case& c, const TempDir& dir, std::string* pack) {
    *pack = dir.file(c.name + ".pnb");
    ProcessResult r =
        bake("prt " + shellQuote(c.mesh) + " " + c.prtArgs + " --quiet -o " + shellQuote(*pack));
    EXPECT_EQ(r.exitCode, 0) << r.err;
    const std::string glb = dir.file(c.name + ".glb");
    std::string args = "export-gltf " + shellQuote(*pack) + " -o " + shellQuote(glb);
    if (!c.env.empty()) args += " --env " + shellQuote(c.env);
    r = bake(args);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(r.err, "");
    return r.exitCode == 0 ? glb : "";
  }

  std::vector<Case> cases() {
    const std::string data = PENUMBRA_DATA_DIR;
    return {
        {"teapot", data + "/meshes/teapot.obj", "--mode shadowed --rays 64 --order 3",
         data + "/envmaps/royal_esplanade_1k.hdr"},
        {"suzi", data + "/meshes/suzi_draco.glb",
         "--mode interreflected --bounces 2 --rays 64 --order 4 --rgb",
         data + "/envmaps/pisa_cube"},
        {"engine", data + "/meshes/2CylinderEngine_draco/2CylinderEngine.gltf",
         "--mode unshadowed --order 3", ""},
        {"teapot_half", data + "/meshes/teapot.obj", "--mode unshadowed --order 5 --half", ""},
    };
  }
};

}  // namespace

TEST_F(ExportGltf, KhronosValidatorReportsNoErrors) {
  PENUMBRA_REQUIRE_NODE_ORACLES();
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    ASSERT_TRUE(std::filesystem::exists(c.mesh)) << "test data missing: " << c.mesh;
    TempDir dir;
    std::string pack;
    const std::string glb = bakeAndExport(c, dir, &pack);
    ASSERT_FALSE(glb.empty());
    const ProcessResult r = runNodeOracle("gltf_validate.mjs", shellQuote(glb));
    ASSERT_NE(r.exitCode, 2) << r.err;
    const nlohmann::json report = nlohmann::json::parse(r.out);
    const nlohmann::json& issues = report["issues"];
    std::printf("[measured] %s.glb: validator %s: %d errors, %d warnings, %d infos, %d hints\n",
                c.name.c_str(), report["validatorVersion"].get<std::string>().c_str(),
                issues["numErrors"].get<int>(), issues["numWarnings"].get<int>(),
                issues["numInfos"].get<int>(), issues["numHints"].get<int>());
    EXPECT_EQ(r.exitCode, 0) << issues["messages"].dump(1);
    EXPECT_EQ(issues["numErrors"], 0) << issues["messages"].dump(1);
    EXPECT_EQ(issues["numWarnings"], 0) << issues["messages"].dump(1);
    EXPECT_EQ(report["info"]["version"], "2.0");
  }
}

TEST_F(ExportGltf, ThreeJsReadsBackThePack) {
  PENUMBRA_REQUIRE_NODE_ORACLES();
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    ASSERT_TRUE(std::filesystem::exists(c.mesh)) << "test data missing: " << c.mesh;
    TempDir dir;
    std::string packPath;
    const std::string glb = bakeAndExport(c, dir, &packPath);
    ASSERT_FALSE(glb.empty());
    const ProcessResult r = runNodeOracle("threejs_oracle.mjs", "gltf " + shellQuote(glb));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const nlohmann::json meshes = nlohmann::json::parse(r.out)["meshes"];
    penumbra::core::Expected<penumbra::runtime::PackFile> file =
        penumbra::runtime::PackFile::open(packPath);
    ASSERT_TRUE(file) << file.status().message();
    const penumbra::runtime::PackView& view = file->view();
    ASSERT_EQ(meshes.size(), view.objectCount());
    const auto relit =
        c.env.empty() ? std::map<std::string, std::vector<float>>() : relightCsv(packPath, c.env);
    std::size_t clampedSeen = 0;
    for (std::size_t i = 0; i < view.objectCount(); ++i) {
      const penumbra::runtime::PackObjectInfo& info = view.object(i);
      const nlohmann::json& m = meshes[i];
      SCOPED_TRACE(std::string(info.name));
      ASSERT_EQ(m["name"], std::string(info.name));
      const nlohmann::json& a = m["attributes"];
      const std::size_t n = info.vertexCount;
      EXPECT_EQ(firstDifference(floats(a["position"]["array"]), view.positions(i).data(), 3 * n),
                -1);
      EXPECT_EQ(firstDifference(floats(a["normal"]["array"]), view.normals(i).data(), 3 * n), -1);
      const auto idx = view.indices(i);
      ASSERT_EQ(m["index"].size(), idx.size());
      for (std::size_t k = 0; k < idx.size(); ++k)
        ASSERT_EQ(m["index"][k].get<std::uint32_t>(), idx[k]) << k;
      // GLTFLoader decomposes node.matrix into translation, rotation and scale and composes it
      // again; the engine's matrices are products of the file's float TRS, a few 1e-9 away from
      // any exact TRS in double.
      for (int k = 0; k < 16; ++k)
        EXPECT_NEAR(m["matrixWorld"][k].get<double>(), info.worldFromObject[k],
                    1e-7 * (1 + std::fabs(info.worldFromObject[k])))
            << k;
      // Transfer: _PRT_SH<k> component q holds row value 4k + q (three.js lower-cases the name).
      const nlohmann::json& prt = m["userData"]["penumbra_prt"];
      EXPECT_EQ(prt["order"], info.order);
      EXPECT_EQ(prt["channels"], info.channels);
      EXPECT_EQ(prt["albedo_in_transfer"], info.albedoInTransfer);
      const std::size_t row = info.transferRowSize(), count = (row + 3) / 4;
      ASSERT_EQ(prt["attributes"].size(), count);
      std::vector<float> t(info.transferValueCount());
      view.copyTransferFloat32(i, t.data(), t.size());
      std::vector<float> back(t.size(), -1.0f);
      for (std::size_t k = 0; k < count; ++k) {
        const nlohmann::json& attr = a["_prt_sh" + std::to_string(k)];
        ASSERT_EQ(attr["itemSize"], 4);
        const std::vector<float> v = floats(attr["array"]);
        ASSERT_EQ(v.size(), 4 * n);
        for (std::size_t vert = 0; vert < n; ++vert)
          for (std::size_t q = 0; q < 4; ++q) {
            if (4 * k + q < row)
              back[vert * row + 4 * k + q] = v[4 * vert + q];
            else
              EXPECT_EQ(v[4 * vert + q], 0.0f);  // padding
          }
      }
      EXPECT_EQ(firstDifference(back, t.data(), t.size()), -1);
      if (c.env.empty()) {
        EXPECT_FALSE(a.contains("color"));
        continue;
      }
      ASSERT_TRUE(a.contains("color"));
      const std::vector<float>& b = relit.at(std::string(info.name));
      const std::vector<float> color = floats(a["color"]["array"]);
      ASSERT_EQ(color.size(), b.size());
      for (std::size_t k = 0; k < b.size(); ++k) {
        ASSERT_EQ(color[k], std::clamp(b[k], 0.0f, 1.0f)) << k;
        clampedSeen += color[k] != b[k];
      }
    }
    std::printf(
        "[measured] %s: %zu objects read back float-exact; %zu COLOR_0 components clamped\n",
        c.name.c_str(), view.objectCount(), clampedSeen);
  }
}

TEST(ExportGltfErrors, BadArgumentsGiveTheirExitClass) {
  PENUMBRA_REQUIRE_DATA(teapot, "meshes/teapot.obj");
  PENUMBRA_REQUIRE_DATA(map, "envmaps/royal_esplanade_1k.hdr");
  TempDir dir;
  const std::string pack = dir.file("t.pnb");
  ASSERT_EQ(bake("prt " + shellQuote(teapot) + " --mode unshadowed --quiet -o " + shellQuote(pack))
                .exitCode,
            0);
  std::ofstream(dir.file("junk.pnb")) << "not a pack";
  const std::string out = " -o " + shellQuote(dir.file("x.glb"));
  struct Bad {
    std::string args;
    int exitCode;
    std::string message;
  };
  const Bad bad[] = {
      {"export-gltf " + shellQuote(dir.file("none.pnb")) + out, 2, "none.pnb"},
      {"export-gltf " + shellQuote(dir.file("junk.pnb")) + out, 3, "junk.pnb"},
      {"export-gltf " + shellQuote(pack), 1, "output"},
      {"export-gltf " + shellQuote(pack) + out + " --layout faces", 1, "--layout needs --env"},
      {"export-gltf " + shellQuote(pack) + out + " --env " + shellQuote(dir.file("no.hdr")), 2,
       "no.hdr"},
      {"export-gltf " + shellQuote(pack) + out + " --env " + shellQuote(map) + " --window box", 1,
       "box"},
      {"export-gltf " + shellQuote(pack) + out + " --env " + shellQuote(map) + " --color-scale -1",
       1, "--color-scale"},
      {"export-gltf " + shellQuote(pack) + " -o " + shellQuote(dir.file("no/dir/x.glb")), 2,
       "x.glb"},
      {"export-gltf " + shellQuote(pack) + " -o " + shellQuote(pack), 1, "names an input"},
  };
  for (const Bad& b : bad) {
    SCOPED_TRACE(b.args);
    const ProcessResult r = bake(b.args);
    EXPECT_EQ(r.exitCode, b.exitCode) << r.err;
    EXPECT_NE(r.err.find(b.message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("x.glb")));
  }
}

TEST(ExportGltfErrors, DashWritesTheSameGlbToStdout) {
  PENUMBRA_REQUIRE_DATA(teapot, "meshes/teapot.obj");
  TempDir dir;
  const std::string pack = dir.file("t.pnb"), glb = dir.file("t.glb");
  ASSERT_EQ(bake("prt " + shellQuote(teapot) + " --mode unshadowed --quiet -o " + shellQuote(pack))
                .exitCode,
            0);
  ASSERT_EQ(bake("export-gltf " + shellQuote(pack) + " -o " + shellQuote(glb)).exitCode, 0);
  const ProcessResult r = bake("export-gltf " + shellQuote(pack) + " -o -");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.out, readWholeFile(glb));
  EXPECT_EQ(r.out.substr(0, 4), "glTF");
}
