// penumbra-scene-paths on the demo scene (samples/scenes/demo.json, baked here): the hero takes the
// wavelet path under a small bright sun (Blender's sunrise) and SH under an overcast sky
// (courtyard); objects without wavelet data never take it; the bake's skips are listed.
#include <gtest/gtest.h>

#include "run_process.h"

#include <map>
#include <sstream>

namespace penumbra::test {
namespace {

// environment → object → first word(s) of its path column ("sh", "wavelet", "irradiance").
std::map<std::string, std::map<std::string, std::string>> parseTables(const std::string& out) {
  std::map<std::string, std::map<std::string, std::string>> t;
  std::istringstream in(out);
  std::string line, env;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string first, second;
    words >> first >> second;
    if (first == "environment")
      env = second;
    else if (!env.empty() && line.rfind("  ", 0) == 0 && first != "object")
      t[env][first] = second;
  }
  return t;
}

TEST(GameLoopPaths, HeroFlipsBetweenSunAndOvercastNonHeroesNeverTakeWavelets) {
  TempDir dir;
  const ProcessResult bake =
      runCommand(shellQuote(PENUMBRA_BAKE) + " scene " +
                 shellQuote(std::string(PENUMBRA_SOURCE_DIR) + "/samples/scenes/demo.json") +
                 " -o " + shellQuote(dir.file("out")) + " --quiet");
  ASSERT_EQ(bake.exitCode, 0) << bake.err;
  const ProcessResult r =
      runCommand(shellQuote(PENUMBRA_SCENE_PATHS) + " " + shellQuote(dir.file("out")));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  std::printf("%s", r.out.c_str());
  const auto t = parseTables(r.out);
  ASSERT_EQ(t.size(), 4u) << r.out;  // courtyard, sunset, studio, sunrise
  EXPECT_EQ(t.at("sunrise").at("wuson"), "wavelet") << r.out;
  EXPECT_EQ(t.at("courtyard").at("wuson"), "sh") << r.out;
  for (const auto& [env, objects] : t) {
    ASSERT_EQ(objects.size(), 5u) << env;
    for (const char* o : {"floor", "crate", "crate2"})
      EXPECT_EQ(objects.at(o), "sh") << env << " " << o;
    EXPECT_EQ(objects.at("engine"), "irradiance") << env;
  }
  EXPECT_NE(r.out.find("crate2     own bake: instance of crate"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("engine     PRT transfer: irradiance only"), std::string::npos) << r.out;

  // A tighter budget than SH can meet anywhere except the sunset: the hero turns to wavelets under
  // courtyard too, still never a non-hero.
  const ProcessResult tight = runCommand(shellQuote(PENUMBRA_SCENE_PATHS) + " " +
                                         shellQuote(dir.file("out")) + " --budget 0.03");
  ASSERT_EQ(tight.exitCode, 0) << tight.err;
  const auto tt = parseTables(tight.out);
  EXPECT_EQ(tt.at("courtyard").at("wuson"), "wavelet") << tight.out;
  EXPECT_EQ(tt.at("courtyard").at("floor"), "sh") << tight.out;

  const ProcessResult bad =
      runCommand(shellQuote(PENUMBRA_SCENE_PATHS) + " " + shellQuote(dir.file("nope")));
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.err.find(dir.file("nope")), std::string::npos) << bad.err;
  EXPECT_EQ(runCommand(shellQuote(PENUMBRA_SCENE_PATHS) + " x --budget -1").exitCode, 1);
}

}  // namespace
}  // namespace penumbra::test
