// Reproducible bakes: `penumbra-bake prt` packs are byte-identical at --threads 1, 2 and 8
// (shadowed and interreflected, on the teapot and on Suzanne from a Draco GLB), so are
// `penumbra-bake wavelet` packs (teapot, 6·8² lights, dithered 8-bit), and
// `penumbra-bake irradiance` JSON is identical between runs byte for byte (timing enters it only
// with --timing; the projection has no thread option: it uses every core, with fixed 8-row blocks
// reduced in order), and a pack's bytes do not depend on the directory its input lives in.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "run_process.h"
#include "test_data.h"

namespace {

using namespace penumbra::test;

std::string bake(const std::string& args) {
  const ProcessResult r = runCommand(std::string(PENUMBRA_BAKE) + " " + args);
  EXPECT_EQ(r.exitCode, 0) << args << "\n" << r.err;
  return r.out;
}

void expectPacksIdentical(const std::string& mesh, const std::string& settings,
                          const std::string& command = "prt") {
  TempDir dir;
  std::vector<std::string> packs;
  for (int threads : {1, 2, 8}) {
    const std::string out = dir.file("t" + std::to_string(threads) + ".pnb");
    bake(command + " " + shellQuote(mesh) + " " + settings + " --quiet --threads " +
         std::to_string(threads) + " -o " + shellQuote(out));
    packs.push_back(readWholeFile(out));
    ASSERT_GT(packs.back().size(), 1000u);
  }
  EXPECT_TRUE(packs[0] == packs[1]) << settings << ": --threads 1 and 2 differ";
  EXPECT_TRUE(packs[0] == packs[2]) << settings << ": --threads 1 and 8 differ";
}

TEST(Determinism, TeapotShadowedPackAtAnyThreadCount) {
  PENUMBRA_REQUIRE_DATA(mesh, "meshes/teapot.obj");
  expectPacksIdentical(mesh, "--mode shadowed --order 4 --rays 256");
}

TEST(Determinism, TeapotInterreflectedPackAtAnyThreadCount) {
  PENUMBRA_REQUIRE_DATA(mesh, "meshes/teapot.obj");
  expectPacksIdentical(
      mesh, "--mode interreflected --bounces 2 --order 3 --rays 128 --albedo 0.9,0.5,0.2");
}

TEST(Determinism, SuzanneDracoInterreflectedHalfPackAtAnyThreadCount) {
  PENUMBRA_REQUIRE_DATA(mesh, "meshes/suzi_draco.glb");
  expectPacksIdentical(mesh, "--mode interreflected --bounces 1 --rays 64 --half");
}

TEST(Determinism, TeapotWaveletPackAtAnyThreadCount) {
  PENUMBRA_REQUIRE_DATA(mesh, "meshes/teapot.obj");
  expectPacksIdentical(mesh, "--cube 8 --bits 8 --dither", "wavelet");
}

TEST(Determinism, SeedChangesThePack) {
  // The comparison above can fail: a different seed gives different bytes.
  PENUMBRA_REQUIRE_DATA(mesh, "meshes/teapot.obj");
  TempDir dir;
  bake("prt " + shellQuote(mesh) + " --rays 64 --quiet --seed 1 -o " + shellQuote(dir.file("a")));
  bake("prt " + shellQuote(mesh) + " --rays 64 --quiet --seed 2 -o " + shellQuote(dir.file("b")));
  EXPECT_NE(readWholeFile(dir.file("a")), readWholeFile(dir.file("b")));
}

TEST(Determinism, IrradianceJsonIdenticalBetweenRuns) {
  // Byte for byte: timing enters the JSON only with --timing.
  for (const char* rel : {"envmaps/pedestrian_overpass_1k.hdr", "envmaps/StageEnvLatLong.exr"}) {
    PENUMBRA_REQUIRE_DATA(map, rel);
    std::vector<std::string> docs;
    for (int run = 0; run < 3; ++run)
      docs.push_back(bake("irradiance " + shellQuote(map) + " --order 5 --window auto"));
    EXPECT_EQ(docs[0], docs[1]) << rel;
    EXPECT_EQ(docs[0], docs[2]) << rel;
    EXPECT_EQ(docs[0].find("seconds"), std::string::npos) << rel;
    nlohmann::json timed = nlohmann::json::parse(
        bake("irradiance " + shellQuote(map) + " --order 5 --window auto --timing"));
    ASSERT_TRUE(timed.contains("seconds"));
    timed.erase("seconds");
    EXPECT_EQ(timed, nlohmann::json::parse(docs[0])) << rel;
  }
}

TEST(Determinism, PackBytesDoNotDependOnWhereTheInputLives) {
  // META names the input and hashes its bytes; it holds no absolute path.
  PENUMBRA_REQUIRE_DATA(mesh, "meshes/teapot.obj");
  TempDir a, b;
  std::filesystem::create_directories(b.file("deeper/still"));
  std::filesystem::copy_file(mesh, a.file("teapot.obj"));
  std::filesystem::copy_file(mesh, b.file("deeper/still/teapot.obj"));
  bake("prt " + shellQuote(a.file("teapot.obj")) + " --mode unshadowed --quiet -o " +
       shellQuote(a.file("p.pnb")));
  bake("prt " + shellQuote(b.file("deeper/still/teapot.obj")) + " --mode unshadowed --quiet -o " +
       shellQuote(b.file("p.pnb")));
  const std::string pa = readWholeFile(a.file("p.pnb")), pb = readWholeFile(b.file("p.pnb"));
  ASSERT_FALSE(pa.empty());
  EXPECT_EQ(pa, pb);
  EXPECT_EQ(pa.find(a.path().string()), std::string::npos) << "an absolute path in the pack";
  EXPECT_NE(pa.find("\"fnv1a64\""), std::string::npos);
}

}  // namespace
