// `penumbra-bake wavelet` and `penumbra-bake relight` on wavelet packs, end to end: a real mesh
// (teapot.obj) and map (pedestrian_overpass_1k.hdr), the report, CSV and EXR outputs, and the exit
// codes of bad inputs.
#include <ImfRgbaFile.h>
#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "run_process.h"
#include "test_data.h"

namespace penumbra {
namespace {

using test::runCommand;
using test::shellQuote;

std::string bake() { return shellQuote(PENUMBRA_BAKE); }

class WaveletCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = std::filesystem::temp_directory_path() /
          ("penumbra-wavelet-cli-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
  }
  void TearDown() override { std::filesystem::remove_all(dir); }
  std::string file(const std::string& name) const { return (dir / name).string(); }
  std::filesystem::path dir;
};

std::size_t countLines(const std::string& s) {
  std::size_t n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

TEST_F(WaveletCli, BakeReportRelightAndBadInputs) {
  PENUMBRA_REQUIRE_DATA(mesh, "meshes/teapot.obj");
  PENUMBRA_REQUIRE_DATA(sky, "envmaps/pedestrian_overpass_1k.hdr");
  const std::string pack = file("teapot.pnb"), report = file("r.json");
  auto r = runCommand(bake() + " wavelet " + shellQuote(mesh) + " --cube 8 --bits 7 -o " +
                      shellQuote(pack) + " --report " + shellQuote(report) + " --threads 2");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  // The progress line ends with the completed trace phase.
  const std::size_t progress = r.err.rfind("penumbra-bake wavelet: trace");
  ASSERT_NE(progress, std::string::npos) << r.err;
  EXPECT_NE(r.err.find("100.0%", progress), std::string::npos) << r.err;
  const nlohmann::json rep = nlohmann::json::parse(test::readWholeFile(report));
  EXPECT_EQ(rep["settings"]["bits"], 7);
  const std::size_t rows = rep["rows"].get<std::size_t>();
  EXPECT_EQ(rows, rep["objects"][0]["vertices"].get<std::size_t>());
  EXPECT_GT(rows, 3000u);  // 3,644 in the file, fewer after welding
  EXPECT_GT(rep["non_zeros"].get<double>(), 0);
  EXPECT_GT(rep["objects"][0]["sparsity"].get<double>(), 0.0);
  EXPECT_GT(rep["bake_seconds_per_row"].get<double>(), 0.0);
  EXPECT_GT(rep["faces_below_horizon"].get<double>(), 0.0);

  // All terms vs 50 area-selected terms: same rows, close colours.
  const std::string all = file("all.csv"), few = file("few.csv");
  r = runCommand(bake() + " relight " + shellQuote(pack) + " --env " + shellQuote(sky) + " -o " +
                 shellQuote(all));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  r = runCommand(bake() + " relight " + shellQuote(pack) + " --env " + shellQuote(sky) +
                 " --terms 50 --select unweighted -o " + shellQuote(few));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::string a = test::readWholeFile(all), f = test::readWholeFile(few);
  EXPECT_EQ(a.substr(0, a.find('\n')), "object,index,x,y,z,r,g,b");
  EXPECT_EQ(countLines(a), rows + 1);
  EXPECT_EQ(countLines(f), rows + 1);
  EXPECT_NE(a, f);
  // Brightness sanity: the mean red channel is positive and finite.
  std::istringstream in(a);
  std::string line;
  std::getline(in, line);
  double sum = 0;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> cols;
    std::stringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) cols.push_back(c);
    ASSERT_EQ(cols.size(), 8u);
    sum += std::stod(cols[5]);
    ++n;
  }
  EXPECT_TRUE(std::isfinite(sum) && sum / n > 0.01) << sum / n;

  // Bad inputs: usage errors are 1, corrupt packs 3.
  auto code = [&](const std::string& args) { return runCommand(bake() + " " + args).exitCode; };
  const std::string m = shellQuote(mesh), o = " -o " + shellQuote(file("x.pnb"));
  EXPECT_EQ(code("wavelet " + m + " --cube 12" + o), 1);
  EXPECT_EQ(code("wavelet " + m + " --cube 128" + o), 1);
  EXPECT_EQ(code("wavelet " + m + " --cube 8 --bits 5" + o), 1);
  EXPECT_EQ(code("wavelet " + m + " --cube 8 --bits 9" + o), 1);
  EXPECT_EQ(code("wavelet " + m + " --cube 8 --rays-per-texel 0" + o), 1);
  EXPECT_EQ(code("wavelet " + m + " --cube 8 --object nosuch" + o), 1);
  EXPECT_EQ(code("wavelet " + m + " --cube 8 --view 'eye=0,0,1;fov=40'" + o), 1);
  EXPECT_EQ(code("wavelet " + shellQuote(file("missing.obj")) + " --cube 8" + o), 2);
  EXPECT_FALSE(std::filesystem::exists(file("x.pnb")));
  const std::string env = " --env " + shellQuote(sky);
  EXPECT_EQ(code("relight " + shellQuote(pack) + env + " --terms 0"), 1);
  EXPECT_EQ(code("relight " + shellQuote(pack) + env + " --select best"), 1);
  EXPECT_EQ(code("relight " + shellQuote(pack) + env + " -o " + shellQuote(file("v.exr"))), 1);

  // SH packs keep working and refuse wavelet options.
  const std::string sh = file("sh.pnb");
  r = runCommand(bake() + " prt " + m + " --order 2 --rays 16 --quiet -o " + shellQuote(sh));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(code("relight " + shellQuote(sh) + env + " -o " + shellQuote(file("sh.csv"))), 0);
  r = runCommand(bake() + " relight " + shellQuote(sh) + env + " --terms 10");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("SH PRT pack"), std::string::npos) << r.err;

  // A truncated wavelet pack is invalid input naming the file.
  std::string bytes = test::readWholeFile(pack);
  bytes.resize(bytes.size() - 100);
  const std::string cut = file("cut.pnb");
  {
    std::ofstream out(cut, std::ios::binary);
    out << bytes;
  }
  r = runCommand(bake() + " relight " + shellQuote(cut) + env);
  EXPECT_EQ(r.exitCode, 3);
  EXPECT_NE(r.err.find("cut.pnb"), std::string::npos) << r.err;
}

TEST_F(WaveletCli, ViewPackToExr) {
  PENUMBRA_REQUIRE_DATA(mesh, "meshes/teapot.obj");
  PENUMBRA_REQUIRE_DATA(sky, "envmaps/pedestrian_overpass_1k.hdr");
  const std::string pack = file("view.pnb"), exr = file("view.exr"), csv = file("view.csv");
  auto r = runCommand(bake() + " wavelet " + shellQuote(mesh) +
                      " --cube 8 --view 'eye=0,2,9;target=0,1,0;fov=35;size=24x16' --ks 0.3 "
                      "--exponent 20 --quiet -o " +
                      shellQuote(pack));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  r = runCommand(bake() + " relight " + shellQuote(pack) + " --env " + shellQuote(sky) +
                 " --terms 100 -o " + shellQuote(exr));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  Imf::RgbaInputFile in(exr.c_str());
  const Imath::Box2i dw = in.dataWindow();
  EXPECT_EQ(dw.max.x - dw.min.x + 1, 24);
  EXPECT_EQ(dw.max.y - dw.min.y + 1, 16);
  r = runCommand(bake() + " relight " + shellQuote(pack) + " --env " + shellQuote(sky) + " -o " +
                 shellQuote(csv));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::string c = test::readWholeFile(csv);
  EXPECT_EQ(countLines(c), 1u + 24 * 16);
  EXPECT_NE(c.find("\nview,25,1,1,0,"), std::string::npos);  // pixel (1, 1), z = 0
}

}  // namespace
}  // namespace penumbra
