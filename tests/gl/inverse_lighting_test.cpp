// Inverse lighting end to end on real data, with photos rendered by penumbra-render itself: the
// Stanford bunny (convex transfer: no self-shadowing) under the royal esplanade map recovered by
// `penumbra-bake inverse-lighting` and compared with the map's SH computed here by brute-force
// quadrature (closed-form basis, exact texel solid angles, long double); and ratio relighting of
// the teapot (shadowed transfer) from that map to Blender's courtyard against the direct render
// under the courtyard.
#include <penumbra/bake/env_loader.h>
#include <penumbra/bake/hdr_image.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "gl_test_context.h"
#include "run_process.h"
#include "test_data.h"

#include <array>
#include <cmath>
#include <string>

namespace penumbra {
namespace {

using test::runCommand;
using test::shellQuote;

const std::string kBunnyCamera = "eye=-0.017,0.16,0.38;target=-0.017,0.11,0;fov=35";
const std::string kTeapotCamera = "eye=0.2,3.5,9;target=0.2,1.5,0;fov=45";

std::string bake() { return shellQuote(PENUMBRA_BAKE); }
std::string render() { return shellQuote(PENUMBRA_RENDER_EXE); }

#define PENUMBRA_REQUIRE_GL()                                            \
  if (!gl::HeadlessContext::create()) {                                  \
    if (test::ciRequiresGl()) FAIL() << "CI=true but no OpenGL context"; \
    GTEST_SKIP() << "no OpenGL context";                                 \
  }

// Order-3 SH of a three.js-mapped equirect map: Σ L(texel)·Y_i(ω)·ΔΩ with the closed-form basis
// of docs/CONVENTIONS.md and ΔΩ = (2π/W)(sin e_top − sin e_bottom), in long double.
std::array<std::array<long double, 3>, 9> quadratureSh(const core::EnvironmentMap& m) {
  std::array<std::array<long double, 3>, 9> c{};
  const int w = m.equirect.width, h = m.equirect.height;
  const long double pi = 3.141592653589793238462643383279502884L;
  for (int j = 0; j < h; ++j) {
    const long double eTop = pi * (0.5L - (long double)j / h),
                      eBot = pi * (0.5L - (long double)(j + 1) / h),
                      e = pi * (0.5L - (j + 0.5L) / h);
    const long double dOmega = (2 * pi / w) * (std::sin(eTop) - std::sin(eBot));
    for (int i = 0; i < w; ++i) {
      const long double a = 2 * pi * ((i + 0.5L) / w - 0.5L);
      const long double x = std::cos(e) * std::cos(a), y = std::sin(e),
                        z = std::cos(e) * std::sin(a);
      const long double basis[9] = {0.28209479177387814L,
                                    -0.48860251190291992L * y,
                                    0.48860251190291992L * z,
                                    -0.48860251190291992L * x,
                                    1.0925484305920792L * x * y,
                                    -1.0925484305920792L * y * z,
                                    0.31539156525252005L * (3 * z * z - 1),
                                    -1.0925484305920792L * x * z,
                                    0.54627421529603959L * (x * x - y * y)};
      const glm::vec3 l = m.equirect.at(i, j);
      for (int k = 0; k < 9; ++k)
        for (int ch = 0; ch < 3; ++ch)
          c[std::size_t(k)][std::size_t(ch)] += l[ch] * basis[k] * dOmega;
    }
  }
  return c;
}

nlohmann::json readJson(const std::string& path) {
  return nlohmann::json::parse(test::readWholeFile(path));
}

TEST(InverseLighting, NoiseFreeConvexRecoveryMatchesTheMapsQuadrature) {
  PENUMBRA_REQUIRE_DATA(mesh, "meshes/bun_zipper.ply");
  PENUMBRA_REQUIRE_DATA(map, "envmaps/royal_esplanade_1k.hdr");
  PENUMBRA_REQUIRE_GL();
  test::TempDir dir;
  const std::string pack = dir.file("bunny.pnb"), photo = dir.file("photo.exr"),
                    sh = dir.file("sh.json"), report = dir.file("report.json");
  auto r = runCommand(bake() + " prt " + shellQuote(mesh) +
                      " --mode unshadowed --order 3 --quiet -o " + shellQuote(pack));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  r = runCommand(render() + " --pack " + shellQuote(pack) + " --env " + shellQuote(map) +
                 " --window none --background grey --camera " + shellQuote(kBunnyCamera) +
                 " --width 160 --height 120 --exr " + shellQuote(photo));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  r = runCommand(bake() + " inverse-lighting " + shellQuote(mesh) + " --photo " +
                 shellQuote(photo) + " --camera " + shellQuote(kBunnyCamera) +
                 " --transfer unshadowed --order 3 --quiet -o " + shellQuote(sh) + " --report " +
                 shellQuote(report));
  ASSERT_EQ(r.exitCode, 0) << r.err;

  auto env = bake::loadEnvironment(map, {});
  ASSERT_TRUE(env) << env.status().message();
  const auto truth = quadratureSh(*env);
  const nlohmann::json got = readJson(sh);
  ASSERT_EQ(got["order"], 3);
  long double err = 0, norm = 0, worst = 0;
  for (std::size_t k = 0; k < 9; ++k)
    for (std::size_t c = 0; c < 3; ++c) {
      const long double d = got["radiance_sh"][k][c].get<double>() - truth[k][c];
      err += d * d;
      norm += truth[k][c] * truth[k][c];
      worst = std::max(worst, std::fabs(d) / std::fabs(truth[0][c]));
    }
  // The stated tolerance (docs/INVERSE_LIGHTING.md): 0.5% relative L2 over the 27 values, and no
  // coefficient off by more than 0.5% of its channel's L00.
  EXPECT_LT(double(std::sqrt(err / norm)), 5e-3);
  EXPECT_LT(double(worst), 5e-3);
  const nlohmann::json rep = readJson(report);
  EXPECT_GT(rep["pixels"]["used"].get<int>(), 3000);
  EXPECT_LT(rep["channels"][0]["relative_residual"].get<double>(), 1e-3);
}

TEST(InverseLighting, RatioRelightingReproducesTheDirectRender) {
  PENUMBRA_REQUIRE_DATA(mesh, "meshes/teapot.obj");
  PENUMBRA_REQUIRE_DATA(oldMap, "envmaps/royal_esplanade_1k.hdr");
  PENUMBRA_REQUIRE_DATA(newMap, "envmaps/blender_courtyard.exr");
  PENUMBRA_REQUIRE_GL();
  test::TempDir dir;
  const std::string pack = dir.file("teapot.pnb"), photo = dir.file("photo.exr"),
                    sh = dir.file("recovered.json"), relit = dir.file("relit.exr"),
                    png = dir.file("relit.png"), direct = dir.file("direct.exr");
  const std::string view = " --camera " + shellQuote(kTeapotCamera) + " --width 128 --height 96";
  auto r =
      runCommand(bake() + " prt " + shellQuote(mesh) + " --order 3 --quiet -o " + shellQuote(pack));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  r = runCommand(render() + " --pack " + shellQuote(pack) + " --env " + shellQuote(oldMap) +
                 " --window none --background grey" + view + " --exr " + shellQuote(photo));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  r = runCommand(bake() + " inverse-lighting " + shellQuote(mesh) + " --photo " +
                 shellQuote(photo) + " --camera " + shellQuote(kTeapotCamera) +
                 " --order 3 --quiet -o " + shellQuote(sh));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  r = runCommand(render() + " --pack " + shellQuote(pack) + " --env " + shellQuote(newMap) +
                 " --window none --camera " + shellQuote(kTeapotCamera) + " --ratio-photo " +
                 shellQuote(photo) + " --ratio-lighting " + shellQuote(sh) + " --exr " +
                 shellQuote(relit) + " -o " + shellQuote(png));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("ratio relighting"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(png));
  r = runCommand(render() + " --pack " + shellQuote(pack) + " --env " + shellQuote(newMap) +
                 " --window none --background grey" + view + " --exr " + shellQuote(direct));
  ASSERT_EQ(r.exitCode, 0) << r.err;

  auto a = bake::loadHdrImage(relit), b = bake::loadHdrImage(direct), p = bake::loadHdrImage(photo);
  ASSERT_TRUE(a && b && p);
  ASSERT_EQ(a->width, b->width);
  // Model pixels: where the direct render is not the grey background.
  long double err = 0, norm = 0;
  std::size_t model = 0;
  for (std::size_t i = 0; i < b->texels(); ++i) {
    const float* d = &b->rgb[i * 3];
    const bool onModel = std::fabs(d[0] - 0.18f) > 1e-6f || std::fabs(d[1] - 0.18f) > 1e-6f ||
                         std::fabs(d[2] - 0.18f) > 1e-6f;
    if (!onModel) {
      for (int c = 0; c < 3; ++c) EXPECT_EQ(a->rgb[i * 3 + c], p->rgb[i * 3 + c]);  // backdrop kept
      continue;
    }
    ++model;
    for (int c = 0; c < 3; ++c) {
      const long double e = a->rgb[i * 3 + c] - d[c];
      err += e * e;
      norm += (long double)d[c] * d[c];
    }
  }
  EXPECT_GT(model, 1000u);  // the teapot covers about a sixth of the 128 × 96 image (1945 pixels)
  // The stated tolerance (docs/INVERSE_LIGHTING.md): 1% relative L2 over the model's pixels.
  EXPECT_LT(double(std::sqrt(err / norm)), 1e-2);
}

}  // namespace
}  // namespace penumbra
