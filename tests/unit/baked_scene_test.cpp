// runtime::BakedScene on a scene baked here by `penumbra-bake scene`: counts, units and transforms
// against the manifest, the scene's own transforms and the packs; an instance relit through
// worldFromBake() against closed-form unshadowed irradiance; bad or missing files → Status naming
// the file.
#include <penumbra/core/sh.h>
#include <penumbra/runtime/baked_scene.h>
#include <penumbra/runtime/lighting.h>
#include <penumbra/runtime/prt_scene.h>

#include <gtest/gtest.h>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include "run_process.h"
#include "test_data.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

namespace penumbra::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using runtime::BakedScene;

const char* kCube = "/usr/share/assimp/models/OFF/Cube.off";
const char* kStudio = "/usr/share/blender/datafiles/studiolights/world/studio.exr";
const char* kCourtyard = "/usr/share/blender/datafiles/studiolights/world/courtyard.exr";

// The instance's transform in the scene file (quaternion x y z w, uniform scale 1.5).
const glm::dquat kBoxRotation(0.9238795, 0.0, 0.3826834, 0.0);  // w x y z: 45° about +Y
const glm::dquat kBox2Rotation(0.9238795, 0.2705981, 0.2705981, 0.0);

json readJson(const fs::path& p) { return json::parse(readWholeFile(p.string())); }

class BakedSceneTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    const std::string teapot = std::string(PENUMBRA_DATA_DIR) + "/meshes/teapot.obj";
    if (!fs::exists(teapot)) return;  // the test fails below through PENUMBRA_REQUIRE_DATA
    auto q = [](const glm::dquat& r) { return json{r.x, r.y, r.z, r.w}; };
    const json scene = {
        {"version", 1},
        {"name", "unit"},
        {"environments",
         {{{"name", "studio"}, {"map", kStudio}}, {{"name", "courtyard"}, {"map", kCourtyard}}}},
        {"objects",
         {{{"name", "pot"},
           {"mesh", teapot},
           {"hero", true},
           {"effects",
            {{"shadowed", {{"order", 3}, {"rays", 16}}},
             {"all-frequency", {{"cube", 8}, {"bits", 8}}}}}},
          {{"name", "box"},
           {"mesh", kCube},
           {"albedo", {0.6, 0.4, 0.2}},
           {"transform", {{"translation", {10, 0, 0}}, {"rotation", q(kBoxRotation)}}},
           {"effects", {{"shadowed", {{"order", 3}, {"rays", 16}}}}}},
          {{"name", "box2"},
           {"mesh", kCube},
           {"albedo", {0.6, 0.4, 0.2}},
           {"transform",
            {{"translation", {-10, 0, 0}},
             {"rotation", q(kBox2Rotation)},
             {"scale", {1.5, 1.5, 1.5}}}},
           {"effects", {{"shadowed", {{"order", 3}, {"rays", 16}}}}}},
          {{"name", "plain"}, {"mesh", kCube}, {"transform", {{"translation", {0, 0, 10}}}}}}}};
    std::ofstream(dir_->file("scene.json")) << scene.dump(2);
    const ProcessResult r =
        runCommand(shellQuote(PENUMBRA_BAKE) + " scene " + shellQuote(dir_->file("scene.json")) +
                   " -o " + shellQuote(out()) + " --quiet");
    bakeExit_ = r.exitCode;
    bakeErr_ = r.err;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  void SetUp() override {
    PENUMBRA_REQUIRE_DATA(teapot, "meshes/teapot.obj");
    ASSERT_EQ(bakeExit_, 0) << bakeErr_;
  }
  static std::string out() { return dir_->file("out"); }
  // A copy of the bake to break.
  static fs::path copyOut(const std::string& name) {
    const fs::path d = dir_->path() / name;
    fs::remove_all(d);
    fs::copy(out(), d, fs::copy_options::recursive);
    return d;
  }

  static TempDir* dir_;
  static int bakeExit_;
  static std::string bakeErr_;
};
TempDir* BakedSceneTest::dir_ = nullptr;
int BakedSceneTest::bakeExit_ = -1;
std::string BakedSceneTest::bakeErr_;

glm::dmat4 matrixOf(const json& a) {
  glm::dmat4 m(1.0);
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) m[c][r] = a[std::size_t(c * 4 + r)].get<double>();
  return m;
}

void expectNear(const glm::dmat4& a, const glm::dmat4& b, double tol, const std::string& what) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      EXPECT_NEAR(a[c][r], b[c][r], tol) << what << " [" << c << "][" << r << "]";
}

TEST_F(BakedSceneTest, CountsUnitsAndTransformsMatchManifestSceneAndPacks) {
  auto scene = BakedScene::open(out());
  ASSERT_TRUE(scene) << scene.status().message();
  const json manifest = readJson(fs::path(out()) / "scene_manifest.json");
  const json report = readJson(fs::path(out()) / "scene_report.json");
  EXPECT_EQ(scene->name(), "unit");
  ASSERT_EQ(scene->objectCount(), 4u);
  ASSERT_EQ(scene->environmentCount(), 2u);
  std::size_t packUnits = 0;
  for (const json& u : manifest["units"]) packUnits += u["kind"] != "environment";
  EXPECT_EQ(scene->packCount(), packUnits);
  EXPECT_EQ(packUnits, 4u);  // pot.shadowed, pot.wavelet, box.shadowed (shared), plain.mesh

  for (std::size_t i = 0; i < scene->objectCount(); ++i) {
    const runtime::BakedObject& o = scene->object(i);
    const json& mo = manifest["objects"][i];
    const json& ro = report["objects"][i];
    ASSERT_EQ(o.name, mo["name"]);
    EXPECT_EQ(o.hero, mo["hero"].get<bool>());
    ASSERT_EQ(o.parts.size(), mo["parts"].size());
    EXPECT_EQ(o.sh ? o.sh.id : "", mo["units"].value("shadowed", ""));
    EXPECT_EQ(o.wavelet ? o.wavelet.id : "", mo["units"].value("wavelet", ""));
    EXPECT_EQ(o.mesh ? o.mesh.id : "", mo["units"].value("mesh", ""));
    for (std::size_t k = 0; k < o.parts.size(); ++k) {
      expectNear(o.parts[k].worldFromObject, matrixOf(mo["parts"][k]["world_from_object"]), 0,
                 o.name);
      // The pack object the part names: its counts are what the bake report says it imported.
      const runtime::BakedUnit& u = o.sh ? o.sh : o.mesh;
      const std::size_t idx = o.sh ? o.parts[k].sh : o.parts[k].mesh;
      ASSERT_NE(idx, runtime::kNoPackObject);
      const runtime::PackObjectInfo& info = u.pack->view().object(idx);
      EXPECT_EQ(info.name, mo["parts"][k]["pack_object"].get<std::string>());
      EXPECT_EQ(info.vertexCount, ro["vertices"].get<std::uint32_t>()) << o.name;
      EXPECT_EQ(info.triangleCount, ro["triangles"].get<std::uint32_t>()) << o.name;
      EXPECT_EQ(info.hasTransfer(), bool(o.sh)) << o.name;
    }
  }

  const runtime::BakedObject& pot = scene->object(*scene->findObject("pot"));
  EXPECT_TRUE(pot.hero);
  EXPECT_EQ(pot.shEffect, runtime::ShEffect::kShadowed);
  ASSERT_TRUE(pot.hasWavelet());
  const runtime::PackWaveletInfo* w = pot.wavelet.pack->view().wavelet(pot.parts[0].wavelet);
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->faceSize, 8u);
  EXPECT_EQ(w->rows, pot.sh.pack->view().object(pot.parts[0].sh).vertexCount);
  EXPECT_EQ(pot.sh.pack->view().object(pot.parts[0].sh).order, 3u);

  const runtime::BakedObject& plain = scene->object(*scene->findObject("plain"));
  EXPECT_TRUE(plain.meshOnly());
  EXPECT_FALSE(plain.hero);
  EXPECT_EQ(plain.shEffect, runtime::ShEffect::kNone);

  // The instance: its own world transform (from the scene file), the prototype's pack object, and
  // bakedFromWorld = Rᵀ with R = A_box2·A_box⁻¹ / 1.5 (docs/SCENE.md rule 5).
  const runtime::BakedObject& box = scene->object(*scene->findObject("box"));
  const runtime::BakedObject& box2 = scene->object(*scene->findObject("box2"));
  EXPECT_EQ(box2.instanceOf, "box");
  EXPECT_EQ(box2.sh.pack, box.sh.pack);
  EXPECT_EQ(box2.parts[0].sh, box.parts[0].sh);
  const glm::dmat3 a1 = glm::mat3_cast(kBoxRotation);
  const glm::dmat3 a2 = 1.5 * glm::mat3_cast(kBox2Rotation);
  glm::dmat4 want2 = glm::dmat4(a2);
  want2[3] = glm::dvec4(-10, 0, 0, 1);
  expectNear(box2.parts[0].worldFromObject, want2, 2e-7, "box2 world");
  glm::dmat4 want1 = glm::dmat4(a1);
  want1[3] = glm::dvec4(10, 0, 0, 1);
  glm::dmat4 packWorld;
  std::copy(box.sh.pack->view().object(box.parts[0].sh).worldFromObject,
            box.sh.pack->view().object(box.parts[0].sh).worldFromObject + 16, &packWorld[0][0]);
  expectNear(packWorld, want1, 2e-7, "pack records the prototype");
  const glm::dmat3 r = a2 * glm::inverse(a1) / 1.5;
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(box2.bakedFromWorld[c][k], r[k][c], 2e-7);
      EXPECT_NEAR(box2.worldFromBake()[c][k], r[c][k], 2e-7);
      EXPECT_EQ(box.bakedFromWorld[c][k], c == k ? 1.0 : 0.0);
    }

  // Environments: order 3 (the scene's highest PRT order) and the env files' coefficients.
  for (std::size_t e = 0; e < 2; ++e) {
    const runtime::BakedEnvironment& env = scene->environment(e);
    EXPECT_EQ(env.name, manifest["environments"][e]["name"]);
    EXPECT_EQ(env.source, manifest["environments"][e]["source"]);
    const json ej = readJson(env.file);
    ASSERT_EQ(env.order, 3);
    ASSERT_EQ(env.radiance.size(), ej["radiance_sh"].size());
    for (std::size_t i = 0; i < env.radiance.size(); ++i)
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ(env.radiance[i][c], ej["radiance_sh"][i][c].get<double>());
  }
  EXPECT_EQ(scene->findEnvironment("courtyard"), std::optional<std::size_t>(1));
  EXPECT_FALSE(scene->findEnvironment("nope"));
  EXPECT_FALSE(scene->findObject("nope"));

  // partData: the instance's mesh and transfer are the prototype's pack object (as PrtScene reads
  // it) under the instance's own transform; world bounds are those of its transformed vertices.
  auto prt = runtime::PrtScene::fromPack(box2.sh.pack->view());
  ASSERT_TRUE(prt);
  const runtime::PrtObject d = scene->partData(box2, box2.parts[0]);
  const runtime::PrtObject& ref = prt->object(0);
  EXPECT_EQ(d.name, "box2");
  EXPECT_EQ(d.order, 3);
  EXPECT_EQ(d.transfer, ref.transfer);
  EXPECT_EQ(d.positions, ref.positions);
  EXPECT_EQ(d.normals, ref.normals);
  EXPECT_EQ(d.indices, ref.indices);
  EXPECT_EQ(d.outputScale(), ref.outputScale());
  expectNear(d.worldFromObject, want2, 2e-7, "partData world");
  glm::dvec3 lo(1e300), hi(-1e300);
  for (const glm::vec3& p : ref.positions) {
    lo = glm::min(lo, glm::dvec3(want2 * glm::dvec4(glm::dvec3(p), 1.0)));
    hi = glm::max(hi, glm::dvec3(want2 * glm::dvec4(glm::dvec3(p), 1.0)));
  }
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(box2.parts[0].worldMin[c], lo[c], 1e-6);
    EXPECT_NEAR(box2.parts[0].worldMax[c], hi[c], 1e-6);
  }
  const runtime::PrtObject plainData = scene->partData(plain, plain.parts[0]);
  EXPECT_EQ(plainData.order, 0);
  EXPECT_TRUE(plainData.transfer.empty());
  EXPECT_EQ(plainData.vertexCount(),
            plain.mesh.pack->view().object(plain.parts[0].mesh).vertexCount);
  EXPECT_NEAR(plain.parts[0].worldMin.z, 9.5, 1e-6);  // the unit cube at z = 10
  EXPECT_NEAR(plain.parts[0].worldMax.z, 10.5, 1e-6);
  // Scene bounds: the cubes at x = ±10 and z = 10 reach past every teapot vertex on those sides.
  EXPECT_NEAR(scene->worldMax().z, 10.5, 1e-6);
  EXPECT_NEAR(scene->worldMax().x, box.parts[0].worldMax.x, 1e-12);
  EXPECT_NEAR(scene->worldMin().x, box2.parts[0].worldMin.x, 1e-12);
  EXPECT_LT(scene->worldMin().x, -10.0);

  // Opening the manifest path directly gives the same scene.
  auto byFile = BakedScene::open((fs::path(out()) / "scene_manifest.json").string());
  ASSERT_TRUE(byFile) << byFile.status().message();
  EXPECT_EQ(byFile->objectCount(), 4u);
}

// The convex isolated box's transfer is the analytic (ρ/π)·A_l·Y_lm(n) in the prototype's world
// frame. Lit through worldFromBake(), the instance must show the closed-form unshadowed exit
// radiance (ρ/π)·Σ A_l L_lm Y_lm(n_world) at its own world normals; with the rotation transposed
// (or left out) it does not.
TEST_F(BakedSceneTest, InstanceLitThroughWorldFromBakeMatchesClosedForm) {
  auto scene = BakedScene::open(out());
  ASSERT_TRUE(scene) << scene.status().message();
  const runtime::BakedObject& box2 = scene->object(*scene->findObject("box2"));
  auto prt = runtime::PrtScene::fromPack(box2.sh.pack->view());
  ASSERT_TRUE(prt) << prt.status().message();
  const runtime::PrtObject& po = prt->object(0);
  ASSERT_EQ(po.name, box2.parts[0].packObject);
  const runtime::BakedEnvironment& env = scene->environment(0);
  auto lighting = runtime::Lighting::Builder().radiance(env.order, env.radiance).build();
  ASSERT_TRUE(lighting);
  const double kA[3] = {M_PI, 2.0 * M_PI / 3.0, M_PI / 4.0};
  auto closedForm = [&](const glm::dvec3& n) {
    double y[9];
    core::shEvaluate(3, n, y);
    glm::dvec3 b(0.0);
    for (int i = 0; i < 9; ++i) b += kA[core::shBand(i)] * env.radiance[std::size_t(i)] * y[i];
    return glm::dvec3(0.6, 0.4, 0.2) / M_PI * b;
  };
  const glm::dmat3 a2(box2.parts[0].worldFromObject);
  double worst = 0, worstWrong = 0, scale = 0;
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<glm::vec3> l, out;
    lighting->inObjectFrame(pass == 0 ? box2.worldFromBake() : box2.bakedFromWorld, 3, &l);
    prt->relight(0, l, &out);
    for (std::size_t v = 0; v < po.vertexCount(); ++v) {
      const glm::dvec3 want = closedForm(glm::normalize(a2 * glm::dvec3(po.normals[v])));
      const double err = glm::length(glm::dvec3(out[v]) - want);
      scale = std::max(scale, glm::length(want));
      double& w = pass == 0 ? worst : worstWrong;
      w = std::max(w, err);
    }
  }
  EXPECT_LT(worst, 1e-5 * scale + 1e-6) << "scale " << scale;
  EXPECT_GT(worstWrong, 1e-2 * scale) << "the transposed rotation should not match";
}

TEST_F(BakedSceneTest, MissingAndCorruptFilesGiveStatusNamingTheFile) {
  using core::ErrorClass;
  {
    auto s = BakedScene::open(dir_->file("nowhere"));
    ASSERT_FALSE(s);
    EXPECT_EQ(s.status().errorClass(), ErrorClass::kIo);
    EXPECT_NE(s.status().message().find(dir_->file("nowhere") + ": no scene directory"),
              std::string::npos)
        << s.status().message();
  }
  auto expectFails = [](const fs::path& d, ErrorClass cls, const std::string& fragment) {
    auto s = BakedScene::open(d.string());
    ASSERT_FALSE(s) << d;
    EXPECT_EQ(s.status().errorClass(), cls) << s.status().message();
    EXPECT_NE(s.status().message().find(fragment), std::string::npos) << s.status().message();
  };
  auto editManifest = [](const fs::path& d, const std::function<void(json&)>& f) {
    json m = readJson(d / "scene_manifest.json");
    f(m);
    std::ofstream(d / "scene_manifest.json") << m.dump();
  };
  {  // truncated manifest
    const fs::path d = copyOut("trunc");
    const std::string text = readWholeFile((d / "scene_manifest.json").string());
    std::ofstream(d / "scene_manifest.json") << text.substr(0, text.size() / 2);
    expectFails(d, ErrorClass::kInvalidInput,
                (d / "scene_manifest.json").string() + ": not valid JSON");
  }
  {  // a missing pack
    const fs::path d = copyOut("nopack");
    fs::remove(d / "box.shadowed.pnb");
    expectFails(d, ErrorClass::kIo, (d / "box.shadowed.pnb").string());
  }
  {  // a flipped byte inside a pack: the content hash catches it, and without hashes the pack
     // reader
    const fs::path d = copyOut("flip");
    std::string bytes = readWholeFile((d / "pot.shadowed.pnb").string());
    bytes[bytes.size() - 100] ^= 0x40;
    std::ofstream(d / "pot.shadowed.pnb", std::ios::binary) << bytes;
    expectFails(d, ErrorClass::kInvalidInput, (d / "pot.shadowed.pnb").string() + ": content hash");
    runtime::BakedSceneOptions noHash;
    noHash.verifyContentHashes = false;
    auto s = BakedScene::open(d.string(), noHash);
    ASSERT_FALSE(s);
    EXPECT_NE(s.status().message().find("pot.shadowed.pnb"), std::string::npos)
        << s.status().message();
  }
  {  // a rotation that is not one
    const fs::path d = copyOut("rot");
    editManifest(d, [](json& m) { m["objects"][2]["baked_from_world"][0] = 2.0; });
    expectFails(d, ErrorClass::kInvalidInput,
                "/objects/2/baked_from_world: is not a proper rotation");
  }
  {  // an unknown unit, a missing key, a pack object that is not in its pack
    const fs::path d = copyOut("unit");
    editManifest(d, [](json& m) { m["objects"][1]["units"]["shadowed"] = "ghost.shadowed"; });
    expectFails(d, ErrorClass::kInvalidInput,
                "/objects/1/units/shadowed: no pack unit 'ghost.shadowed'");
    editManifest(d, [](json& m) {
      m["objects"][1]["units"]["shadowed"] = "box.shadowed";
      m["objects"][0].erase("hero");
    });
    expectFails(d, ErrorClass::kInvalidInput, "/objects/0/hero: missing");
    editManifest(d, [](json& m) {
      m["objects"][0]["hero"] = true;
      m["objects"][3]["parts"][0]["pack_object"] = "box";
    });
    expectFails(d, ErrorClass::kInvalidInput, "/objects/3/parts/0/pack_object: 'box' is not in");
    editManifest(d, [](json& m) {  // escaping the directory
      m["objects"][3]["parts"][0]["pack_object"] = "plain";
      m["units"][2]["file"] = "../../etc/passwd";  // pot.shadowed
    });
    expectFails(d, ErrorClass::kInvalidInput, "is not a file name inside the scene directory");
  }
  {  // an env file with a wrong coefficient count (content hash off so the parse is reached)
    const fs::path d = copyOut("env");
    json e = readJson(d / "env.studio.json");
    e["radiance_sh"].erase(e["radiance_sh"].begin());
    std::ofstream(d / "env.studio.json") << e.dump();
    runtime::BakedSceneOptions noHash;
    noHash.verifyContentHashes = false;
    auto s = BakedScene::open(d.string(), noHash);
    ASSERT_FALSE(s);
    EXPECT_NE(s.status().message().find((d / "env.studio.json").string() +
                                        ": /radiance_sh: must hold order²"),
              std::string::npos)
        << s.status().message();
    expectFails(d, ErrorClass::kInvalidInput, (d / "env.studio.json").string() + ": content hash");
  }
}

}  // namespace
}  // namespace penumbra::test
