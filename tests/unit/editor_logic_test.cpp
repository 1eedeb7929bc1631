// The editor's window-independent parts: the panel/view split, the accuracy plot's log ticks and
// the lighting setup saved into a scene file (every other key kept, in order).
#include "layout.h"
#include "lighting_setup.h"
#include "plot_ticks.h"
#include "run_process.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

namespace penumbra::editor {
namespace {

TEST(EditorLayout, TheViewIsTheWindowRightOfThePanel) {
  const Region v = viewRegion(1280, 720, 430);
  EXPECT_EQ(v.x, 430);
  EXPECT_EQ(v.width, 850);
  EXPECT_EQ(v.height, 720);
  const Region p = panelRegion(1280, 720, 430);
  EXPECT_EQ(p.x + p.width, v.x);
  // Too wide a panel leaves the view its minimum; too narrow a one is widened.
  EXPECT_EQ(viewRegion(1000, 600, 5000).width, kMinViewWidth);
  EXPECT_EQ(panelRegion(1000, 600, 10).width, kMinPanelWidth);
  // A window narrower than both: the view keeps its minimum.
  EXPECT_EQ(viewRegion(300, 200, 430).width, kMinViewWidth);
  EXPECT_EQ(panelRegion(300, 200, 430).width, 300 - kMinViewWidth);
}

TEST(EditorPlot, DecadeTicksAndFinerOnesOnShortAxes) {
  EXPECT_EQ(logTicks(-3.2, -0.1), (std::vector<double>{-3, -2, -1}));
  // Under three decades inside: 2× and 5× marks are added.
  const std::vector<double> t = logTicks(-0.9, 0.9);
  EXPECT_NE(std::find(t.begin(), t.end(), 0.0), t.end());
  auto has = [&](double x) {
    return std::any_of(t.begin(), t.end(), [&](double y) { return std::abs(x - y) < 1e-12; });
  };
  EXPECT_TRUE(has(std::log10(2.0)));
  EXPECT_TRUE(has(std::log10(5.0)));
  EXPECT_TRUE(has(std::log10(0.2)));
  EXPECT_TRUE(std::is_sorted(t.begin(), t.end()));
  EXPECT_FALSE(logTicks(0.31, 0.32).empty());
  EXPECT_EQ(tickLabel(-3), "0.001");
  EXPECT_EQ(tickLabel(-5), "1e-05");
  EXPECT_EQ(tickLabel(std::log10(2.0)), "2");
  EXPECT_EQ(tickLabel(2), "100");
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(EditorLightingSetup, SavedIntoTheSceneFileKeepingEverythingElse) {
  test::TempDir dir;
  const std::string scene = dir.file("scene.json");
  const std::string original = R"({"version": 1, "name": "demo",
    "environments": [{"name": "sky", "map": "sky.exr"}],
    "objects": [{"name": "pot", "mesh": "pot.obj", "effects": {"shadowed": {"order": 4}}}],
    "zzz_last": [1, 2, {"b": 1, "a": 2}]})";
  std::ofstream(scene) << original;
  LightingSetup s;
  s.environment = "sky";
  s.rotationYDeg = 37.5;
  s.exposureEv = -0.25;
  s.tone = "reinhard";
  s.overrides = {{"pot", "sh 2"}};
  ASSERT_TRUE(bool(writeLightingSetup(scene, s)));
  const nlohmann::ordered_json saved = nlohmann::ordered_json::parse(read(scene));
  nlohmann::ordered_json without = saved;
  without.erase("lighting");
  EXPECT_EQ(without, nlohmann::ordered_json::parse(original));  // order included
  EXPECT_EQ(saved.back(), saved["lighting"]);                   // appended at the end
  auto back = readLightingSetup(scene);
  ASSERT_TRUE(back && *back) << back.status().message();
  EXPECT_EQ((*back)->environment, "sky");
  EXPECT_EQ((*back)->rotationYDeg, 37.5);
  EXPECT_EQ((*back)->exposureEv, -0.25);
  EXPECT_EQ((*back)->tone, "reinhard");
  ASSERT_EQ((*back)->overrides.size(), 1u);
  EXPECT_EQ((*back)->overrides[0].second, "sh 2");
  // Saved again: replaced, not added twice; nothing left beside the file.
  s.rotationYDeg = 10;
  ASSERT_TRUE(bool(writeLightingSetup(scene, s)));
  EXPECT_EQ(nlohmann::ordered_json::parse(read(scene))["lighting"]["rotation_y_deg"], 10.0);
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    files += e.is_regular_file();
  EXPECT_EQ(files, 1u);
}

TEST(EditorLightingSetup, MalformedOnesAreRefusedNamingTheKey) {
  test::TempDir dir;
  const std::string scene = dir.file("scene.json");
  auto expectBad = [&](const std::string& lighting, const std::string& what) {
    std::ofstream(scene, std::ios::trunc) << R"({"version": 1, "lighting": )" << lighting << "}";
    auto r = readLightingSetup(scene);
    ASSERT_FALSE(r) << lighting;
    EXPECT_NE(r.status().message().find(what), std::string::npos) << r.status().message();
  };
  expectBad(R"({"rotation": 3})", "/lighting/rotation: unknown key");
  expectBad(R"({"environment": "a", "map": "b.exr"})", "not both");
  expectBad(R"({"tone": "filmic"})", "/lighting/tone");
  expectBad(R"({"exposure_ev": "bright"})", "/lighting/exposure_ev");
  expectBad(R"({"overrides": {"pot": 2}})", "/lighting/overrides/pot");
  std::ofstream(scene, std::ios::trunc) << R"({"version": 1})";
  auto none = readLightingSetup(scene);
  ASSERT_TRUE(bool(none));
  EXPECT_FALSE(none->has_value());
  EXPECT_FALSE(readLightingSetup(dir.file("missing.json")));
  EXPECT_FALSE(writeLightingSetup(dir.file("missing.json"), LightingSetup()));
}

}  // namespace
}  // namespace penumbra::editor
