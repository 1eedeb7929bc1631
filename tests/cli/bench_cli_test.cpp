// `penumbra-bench accuracy` end to end: --quick writes one CSV per knob with the documented
// columns, a PNG per CSV (matplotlib) and summary.md; --scene is refused until the planner lands;
// exit codes.
#include "run_process.h"
#include "test_data.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

namespace {

using namespace penumbra::test;
namespace fs = std::filesystem;

const std::string kBench = PENUMBRA_BENCH;

fs::path freshDir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("penumbra-bench-" + std::to_string(getpid()) + "-" + name);
  fs::remove_all(d);
  return d;
}

TEST(BenchCli, QuickRunWritesCsvPlotsAndSummary) {
  PENUMBRA_REQUIRE_DATA(data, "envmaps/spot1Lux.hdr");
  const fs::path out = freshDir("quick");
  const auto r = runCommand(shellQuote(kBench) + " accuracy --quick --vertices 150 --out " +
                            shellQuote(out.string()));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const char* files[] = {"sh_order",      "sh_window",    "prt_rays",     "prt_bounces",
                         "wavelet_terms", "wavelet_bits", "wavelet_cube", "ng2003_sh_vs_wavelet"};
  for (const char* f : files) {
    const std::string csv = readWholeFile((out / (std::string(f) + ".csv")).string());
    std::stringstream ss(csv);
    std::string header, line;
    std::getline(ss, header);
    EXPECT_EQ(header,
              "knob,value,error_vertex_rel_l2,error_image_rel_l2,bake_s,frame_ms,"
              "negative_vertex_frac,vertices,map,mesh,reference")
        << f;
    int lines = 0;
    while (std::getline(ss, line)) {
      ++lines;
      int commas = 0;
      for (char c : line) commas += c == ',';
      EXPECT_EQ(commas, 10) << f << ": " << line;
      std::stringstream fs(line);
      std::string knob, value, ev, ei, bake, frame;
      std::getline(fs, knob, ',');
      std::getline(fs, value, ',');
      std::getline(fs, ev, ',');
      std::getline(fs, ei, ',');
      std::getline(fs, bake, ',');
      std::getline(fs, frame, ',');
      EXPECT_GE(std::stod(ev), 0.0) << line;
      EXPECT_GT(std::stod(bake), 0.0) << line;
      EXPECT_GT(std::stod(frame), 0.0) << line;
      EXPECT_LT(std::stod(bake), 60.0) << "bake_s is seconds: " << line;
    }
    EXPECT_GE(lines, 3) << f;
    const fs::path png = out / (std::string(f) + ".png");
    ASSERT_TRUE(fs::exists(png)) << png;
    EXPECT_EQ(readWholeFile(png.string()).substr(1, 3), "PNG");
  }
  const std::string md = readWholeFile((out / "summary.md").string());
  EXPECT_NE(md.find("cheapest within 5%"), std::string::npos);
  fs::remove_all(out);
}

TEST(BenchCli, SceneIsRefusedUntilThePlannerLands) {
  const auto r = runCommand(shellQuote(kBench) + " accuracy --scene x.json --out " +
                            shellQuote(freshDir("scene").string()));
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("not supported yet"), std::string::npos) << r.err;
}

TEST(BenchCli, UsageAndIoErrors) {
  EXPECT_EQ(runCommand(shellQuote(kBench)).exitCode, 1);
  EXPECT_EQ(runCommand(shellQuote(kBench) + " accuracy --bogus").exitCode, 1);
  const auto r = runCommand(shellQuote(kBench) +
                            " accuracy --quick --vertices 50 --no-plots --out /proc/no/such");
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("/proc/no/such"), std::string::npos) << r.err;
}

}  // namespace
