// runtime::BakedScene on a scene baked here by `penumbra-bake scene`: counts, units and transforms
// against the manifest, the scene's own transforms and the packs; an instance relit through
// worldFromBake() against closed-form unshadowed irradiance; bad or missing files → Status naming
// the file.
#include <penumbra/bake/env_loader.h>
#include <penumbra/bake/pack_writer.h>
#include <penumbra/core/environment_lighting.h>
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

  // Environments: the lighting the one routine computes from each map (order 3, the scene's
  // highest PRT order; a 6×64² cube: max(64, 2 × the hero's 8)), bit for bit.
  const char* maps[2] = {kStudio, kCourtyard};
  for (std::size_t e = 0; e < 2; ++e) {
    const runtime::BakedEnvironment& env = scene->environment(e);
    EXPECT_EQ(env.name, manifest["environments"][e]["name"]);
    EXPECT_EQ(env.source, manifest["environments"][e]["source"]);
    EXPECT_EQ(env.source, fs::path(maps[e]).filename().string());
    bake::EnvLoadOptions lo;
    lo.clampNegative = false;
    auto map = bake::loadEnvironment(maps[e], lo, nullptr);
    ASSERT_TRUE(map) << map.status().message();
    core::EnvironmentLightingSettings ls;
    ls.order = 3;
    ls.cubeFaceSize = 64;
    auto want = core::computeEnvironmentLighting(*map, ls);
    ASSERT_TRUE(want);
    const core::EnvironmentLighting& got = env.lighting;
    ASSERT_EQ(got.order, 3);
    EXPECT_EQ(got.radiance, want->radiance);
    EXPECT_EQ(got.windowed, want->windowed);
    EXPECT_EQ(got.window.factors, want->window.factors);
    EXPECT_EQ(got.totalEnergy, want->totalEnergy);
    ASSERT_EQ(got.cubeFaceSize(), 64);
    for (int f = 0; f < 6; ++f) EXPECT_EQ(got.cube.faces[f].rgb, want->cube.faces[f].rgb);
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
  auto byFile = BakedScene::open((fs::path(out()) / "scene_manifest.pnb").string());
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
  const std::vector<glm::dvec3> radiance(env.lighting.radiance.begin(),
                                         env.lighting.radiance.begin() + 9);
  auto lighting = runtime::Lighting::Builder().radiance(3, radiance).build();
  ASSERT_TRUE(lighting);
  const double kA[3] = {M_PI, 2.0 * M_PI / 3.0, M_PI / 4.0};
  auto closedForm = [&](const glm::dvec3& n) {
    double y[9];
    core::shEvaluate(3, n, y);
    glm::dvec3 b(0.0);
    for (int i = 0; i < 9; ++i) b += kA[core::shBand(i)] * radiance[std::size_t(i)] * y[i];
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

// The binary manifest as the bake wrote it, as a PackSceneDesc to change and write back.
bake::PackSceneDesc descOf(const runtime::SceneManifestView& m) {
  bake::PackSceneDesc d;
  d.name = std::string(m.name);
  d.seed = m.seed;
  for (const auto& u : m.units)
    d.units.push_back({std::string(u.id), u.kind, std::string(u.file), u.headerCrc});
  for (const auto& e : m.environments)
    d.environments.push_back({std::string(e.name), std::string(e.source), e.unit});
  for (const auto& o : m.objects) {
    bake::PackSceneObject bo;
    bo.name = std::string(o.name);
    bo.hero = o.hero;
    bo.instanceOf = std::string(o.instanceOf);
    std::copy(o.bakedFromWorld, o.bakedFromWorld + 9, &bo.bakedFromWorld[0][0]);
    bo.shUnit = o.shUnit;
    bo.waveletUnit = o.waveletUnit;
    bo.meshUnit = o.meshUnit;
    for (std::uint32_t k = 0; k < o.partCount; ++k) {
      const auto& p = m.parts[o.firstPart + k];
      bake::PackScenePart bp;
      bp.name = std::string(p.name);
      bp.packObject = std::string(p.packObject);
      std::copy(p.worldFromObject, p.worldFromObject + 16, &bp.worldFromObject[0][0]);
      bo.parts.push_back(bp);
    }
    d.objects.push_back(std::move(bo));
  }
  return d;
}

TEST_F(BakedSceneTest, MissingAndCorruptFilesGiveStatusNamingTheFile) {
  using core::ErrorClass;
  {
    auto s = BakedScene::open(dir_->file("nowhere"));
    ASSERT_FALSE(s);
    EXPECT_EQ(s.status().errorClass(), ErrorClass::kIo);
    EXPECT_NE(s.status().message().find(dir_->file("nowhere")), std::string::npos)
        << s.status().message();
  }
  auto expectFails = [](const fs::path& d, ErrorClass cls, const std::string& fragment,
                        const runtime::BakedSceneOptions& o = {}) {
    auto s = BakedScene::open(d.string(), o);
    ASSERT_FALSE(s) << d;
    EXPECT_EQ(s.status().errorClass(), cls) << s.status().message();
    EXPECT_NE(s.status().message().find(fragment), std::string::npos) << s.status().message();
  };
  auto editManifest = [](const fs::path& d, const std::function<void(bake::PackSceneDesc&)>& f) {
    auto file = runtime::PackFile::open((d / "scene_manifest.pnb").string());
    ASSERT_TRUE(file) << file.status().message();
    bake::PackSceneDesc desc = descOf(*file->view().scene());
    f(desc);
    bake::PackBuilder b;
    ASSERT_TRUE(b.setScene(desc));
    ASSERT_TRUE(b.write((d / "scene_manifest.pnb").string()));
  };
  runtime::BakedSceneOptions noCrc;
  noCrc.verifyHeaderCrcs = false;
  {  // truncated manifest
    const fs::path d = copyOut("trunc");
    const std::string bytes = readWholeFile((d / "scene_manifest.pnb").string());
    std::ofstream(d / "scene_manifest.pnb", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    expectFails(d, ErrorClass::kInvalidInput, (d / "scene_manifest.pnb").string());
  }
  {  // a directory without a manifest
    const fs::path d = copyOut("noman");
    fs::remove(d / "scene_manifest.pnb");
    expectFails(d, ErrorClass::kIo, "no scene_manifest.pnb there");
  }
  {  // a missing pack
    const fs::path d = copyOut("nopack");
    fs::remove(d / "box.shadowed.pnb");
    expectFails(d, ErrorClass::kIo, (d / "box.shadowed.pnb").string());
  }
  {  // a flipped byte inside a pack: its payload CRC, with or without the header CRC check
    const fs::path d = copyOut("flip");
    std::string bytes = readWholeFile((d / "pot.shadowed.pnb").string());
    bytes[bytes.size() - 100] ^= 0x40;
    std::ofstream(d / "pot.shadowed.pnb", std::ios::binary) << bytes;
    expectFails(d, ErrorClass::kInvalidInput, (d / "pot.shadowed.pnb").string());
    expectFails(d, ErrorClass::kInvalidInput, (d / "pot.shadowed.pnb").string(), noCrc);
  }
  {  // a valid pack from another bake in a unit's place: its header CRC differs
    const fs::path d = copyOut("swap");
    fs::copy_file(d / "box.shadowed.pnb", d / "pot.shadowed.pnb",
                  fs::copy_options::overwrite_existing);
    expectFails(d, ErrorClass::kInvalidInput, "header CRC differs");
    // Without the check the pack is read and the missing pack object is what fails.
    expectFails(d, ErrorClass::kInvalidInput, "'pot' is not in", noCrc);
  }
  {  // an environment file that holds no environment
    const fs::path d = copyOut("env");
    fs::copy_file(d / "box.shadowed.pnb", d / "env.studio.pnb",
                  fs::copy_options::overwrite_existing);
    expectFails(d, ErrorClass::kInvalidInput, "header CRC differs");
    expectFails(d, ErrorClass::kInvalidInput,
                (d / "env.studio.pnb").string() + ": holds no environment lighting", noCrc);
  }
  {  // a pack object that is not in its pack (named, or through another unit)
    const fs::path d = copyOut("unit");
    editManifest(d, [](bake::PackSceneDesc& m) { m.objects[3].parts[0].packObject = "box"; });
    expectFails(d, ErrorClass::kInvalidInput, "object 'plain' part 'plain': 'box' is not in");
    // The box's SH pack for the plain cube: it holds no 'plain'.
    editManifest(d, [](bake::PackSceneDesc& m) {
      m.objects[3].parts[0].packObject = "plain";
      m.objects[3].meshUnit = bake::kNoUnit;
      m.objects[3].shUnit = m.objects[1].shUnit;
    });
    expectFails(d, ErrorClass::kInvalidInput, "'plain' is not in");
  }
}

}  // namespace
}  // namespace penumbra::test
