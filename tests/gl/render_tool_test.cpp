// penumbra-render end to end: exit codes by failure class, and the rendered linear radiance at a
// pixel whose surface normal is known, against the CPU irradiance pipeline.
#include <penumbra/bake/env_loader.h>
#include <penumbra/bake/pack_writer.h>
#include <penumbra/core/sh.h>
#include <penumbra/core/sh_irradiance.h>
#include <penumbra/core/sh_projection.h>

#include <ImfArray.h>
#include <ImfRgbaFile.h>
#include <gtest/gtest.h>

#include "gl_test_context.h"
#include "test_data.h"

#include <sys/wait.h>
#include <cstdlib>
#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>
#include <string>
#include <vector>

namespace penumbra {
namespace {

int runRender(const std::string& args) {
  const std::string cmd = std::string(PENUMBRA_RENDER_EXE) + " " + args + " 2>/dev/null >/dev/null";
  const int raw = std::system(cmd.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

std::string tmpPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("penumbra_render_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

TEST(RenderTool, ExitCodes) {
  PENUMBRA_REQUIRE_DATA(env, "envmaps/royal_esplanade_1k.hdr");
  EXPECT_EQ(runRender(""), 1);  // --mesh and --env are required
  EXPECT_EQ(runRender("--mesh builtin:sphere --env " + env + " --order 9 -o x.png"), 1);
  EXPECT_EQ(runRender("--mesh builtin:sphere --env " + env), 1);  // nothing to write
  EXPECT_EQ(runRender("--mesh builtin:sphere --env " + env + " --camera 'eye=1,2' -o x.png"), 1);
  EXPECT_EQ(runRender("--mesh builtin:sphere --env /nonexistent/map.hdr -o x.png"), 2);
  EXPECT_EQ(runRender("--mesh /nonexistent/mesh.ply --env " + env + " -o x.png"), 2);
  EXPECT_EQ(runRender("--mesh builtin:sphere --env " + env + " -o /nonexistent/dir/out.png"), 2);
  // Not an HDR file: invalid input.
  EXPECT_EQ(runRender("--mesh builtin:sphere --env " + std::string(PENUMBRA_SOURCE_DIR) +
                      "/CMakeLists.txt -o x.png"),
            3);
}

TEST(RenderTool, CentrePixelMatchesCpuIrradiance) {
  PENUMBRA_REQUIRE_DATA(env, "envmaps/pedestrian_overpass_1k.hdr");
  if (!gl::HeadlessContext::create()) {
    if (test::ciRequiresGl()) FAIL() << "CI=true but no OpenGL context";
    GTEST_SKIP() << "no OpenGL context";
  }
  const std::string png = tmpPath("c.png"), exr = tmpPath("c.exr");
  for (const char* shading : {"fragment", "vertex"}) {
    // The unit sphere seen from +Z: the centre pixel's ray meets it at the vertex (0, 0, 1),
    // normal +Z. --rotate-y 90 moves the environment: E is read at Rᵀ(0,0,1) = (−1, 0, 0).
    ASSERT_EQ(runRender("--mesh builtin:sphere --env " + env + " --shading " + shading +
                        " --albedo 0.5,0.25,1 --rotate-y 90 --width 65 --height 65 "
                        "--camera 'eye=0,0,5;target=0,0,0;fov=30' -o " +
                        png + " --exr " + exr),
              0)
        << shading;
    EXPECT_TRUE(std::filesystem::exists(png));
    Imf::RgbaInputFile in(exr.c_str());
    const Imath::Box2i dw = in.dataWindow();
    const int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
    ASSERT_EQ(w, 65);
    ASSERT_EQ(h, 65);
    Imf::Array2D<Imf::Rgba> px(h, w);
    in.setFrameBuffer(&px[0][0] - dw.min.x - dw.min.y * w, 1, w);
    in.readPixels(dw.min.y, dw.max.y);

    auto map = bake::loadEnvironment(env, {bake::EnvLayout::kAuto, false, true});
    ASSERT_TRUE(map) << map.status().message();
    const auto radiance = core::projectEnvironment(*map, 3);
    const auto choice = core::chooseShWindow(core::ShWindow::kAuto, 3, radiance);
    const auto e = core::irradianceFromRadiance(3, radiance, choice.factors);
    const glm::dvec3 ref = glm::dvec3(0.5, 0.25, 1.0) / 3.14159265358979323846 *
                           core::evaluateIrradiance(3, e, glm::dvec3(-1, 0, 0));
    const Imf::Rgba& c = px[32][32];
    // EXR stores half? writeExrRgb writes float32; RgbaInputFile converts to half: 1e-3 relative.
    EXPECT_NEAR(float(c.r), ref.x, 2e-3 * std::abs(ref.x) + 1e-4) << shading;
    EXPECT_NEAR(float(c.g), ref.y, 2e-3 * std::abs(ref.y) + 1e-4) << shading;
    EXPECT_NEAR(float(c.b), ref.z, 2e-3 * std::abs(ref.z) + 1e-4) << shading;
    std::printf("[ gl ] render %s centre (%g %g %g) vs CPU (%g %g %g)\n", shading, float(c.r),
                float(c.g), float(c.b), ref.x, ref.y, ref.z);
  }
  std::filesystem::remove(png);
  std::filesystem::remove(exr);
}

// A UV sphere (radius r) whose vertex (s = segments/2, ring rings/2) has object normal (−1, 0, 0).
bake::PackObject packSphere(const std::string& name, float radius, int order, int channels,
                            const glm::dmat4& worldFromObject, const glm::vec3& albedo) {
  constexpr int kRings = 48, kSegments = 96;
  const double pi = 3.14159265358979323846;
  bake::PackObject o;
  o.name = name;
  o.worldFromObject = worldFromObject;
  o.albedo = albedo;
  o.albedoInTransfer = channels == 3;
  o.transferOrder = std::uint32_t(order);
  o.transferChannels = std::uint32_t(channels);
  const double band[] = {pi, 2 * pi / 3, pi / 4, 0, -pi / 24};  // A_l, Ramamoorthi–Hanrahan
  const glm::dmat3 rot(worldFromObject);
  std::vector<double> y(std::size_t(core::shCount(order)));
  for (int r = 0; r <= kRings; ++r)
    for (int s = 0; s <= kSegments; ++s) {
      const double theta = pi * r / kRings, phi = 2 * pi * s / kSegments;
      const glm::dvec3 n(std::sin(theta) * std::cos(phi), std::cos(theta),
                         -std::sin(theta) * std::sin(phi));
      o.positions.push_back(glm::vec3(n * double(radius)));
      o.normals.push_back(glm::vec3(n));
      // Unshadowed diffuse transfer in WORLD directions: T_lm = (ρ/π) A_l Y_lm(R n).
      core::shEvaluate(order, glm::normalize(rot * n), y.data());
      for (int k = 0; k < core::shCount(order); ++k)
        for (int c = 0; c < channels; ++c)
          o.transfer.push_back(float(band[core::shBand(k)] / pi * y[std::size_t(k)] *
                                     (channels == 3 ? albedo[c] : 1.0)));
    }
  const auto row = std::uint32_t(kSegments + 1);
  for (int r = 0; r < kRings; ++r)
    for (int s = 0; s < kSegments; ++s) {
      const std::uint32_t a = std::uint32_t(r) * row + std::uint32_t(s), b = a + row;
      o.indices.insert(o.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
    }
  return o;
}

TEST(RenderTool, PackExitCodes) {
  PENUMBRA_REQUIRE_DATA(env, "envmaps/royal_esplanade_1k.hdr");
  EXPECT_EQ(runRender("--pack /nonexistent/p.pnb --env " + env + " -o x.png"), 2);
  EXPECT_EQ(runRender("--pack p.pnb --mesh builtin:sphere --env " + env + " -o x.png"), 1);
  EXPECT_EQ(runRender("--pack p.pnb --albedo 1,1,1 --env " + env + " -o x.png"), 1);
  EXPECT_EQ(runRender("--pack " + std::string(PENUMBRA_SOURCE_DIR) + "/CMakeLists.txt --env " +
                      env + " -o x.png"),
            3);
}

// End to end: a pack of unshadowed diffuse spheres (transfer A_l Y_lm(n)/π, so B = ρ/π·E(n)) at a
// rotated and translated pose, rendered with --pack; the pixel that sees the vertex with world
// normal +Z equals the CPU irradiance of the rotated map.
TEST(RenderTool, PackCentrePixelMatchesCpuIrradiance) {
  PENUMBRA_REQUIRE_DATA(env, "envmaps/pedestrian_overpass_1k.hdr");
  if (!gl::HeadlessContext::create()) {
    if (test::ciRequiresGl()) FAIL() << "CI=true but no OpenGL context";
    GTEST_SKIP() << "no OpenGL context";
  }
  const glm::vec3 rho(0.5f, 0.25f, 1.0f);
  // Object rotated +90° about Y: its normal (−1, 0, 0) points along world +Z, at (1, 0.5, 1).
  const glm::dmat4 pose = glm::rotate(glm::translate(glm::dmat4(1.0), glm::dvec3(1, 0.5, 0)),
                                      glm::radians(90.0), glm::dvec3(0, 1, 0));
  bake::PackBuilder builder;
  ASSERT_TRUE(builder.addObject(packSphere("mono", 1.0f, 5, 1, pose, rho)));
  ASSERT_TRUE(builder.addObject(
      packSphere("rgb", 0.5f, 2, 3, glm::translate(glm::dmat4(1.0), glm::dvec3(-2, 0, -3)), rho)));
  const std::string pack = tmpPath("p.pnb"), exr = tmpPath("p.exr"), png = tmpPath("p.png");
  ASSERT_TRUE(builder.write(pack));
  ASSERT_EQ(runRender("--pack " + pack + " --env " + env +
                      " --window none --rotate-y 90 --width 65 --height 65 "
                      "--camera 'eye=1,0.5,5;target=1,0.5,0;fov=30' -o " +
                      png + " --exr " + exr),
            0);
  EXPECT_TRUE(std::filesystem::exists(png));
  Imf::RgbaInputFile in(exr.c_str());
  const Imath::Box2i dw = in.dataWindow();
  const int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
  ASSERT_EQ(w, 65);
  ASSERT_EQ(h, 65);
  Imf::Array2D<Imf::Rgba> px(h, w);
  in.setFrameBuffer(&px[0][0] - dw.min.x - dw.min.y * w, 1, w);
  in.readPixels(dw.min.y, dw.max.y);

  auto map = bake::loadEnvironment(env, {bake::EnvLayout::kAuto, false, true});
  ASSERT_TRUE(map) << map.status().message();
  const auto radiance = core::projectEnvironment(*map, 5);  // the pack's highest order
  const auto e = core::irradianceFromRadiance(5, radiance, std::vector<double>(5, 1.0));
  // --rotate-y 90 moves the map: E is read at Rᵀ(0,0,1) = (−1, 0, 0).
  const glm::dvec3 ref = glm::dvec3(rho) / 3.14159265358979323846 *
                         core::evaluateIrradiance(5, e, glm::dvec3(-1, 0, 0));
  const Imf::Rgba& c = px[32][32];
  EXPECT_NEAR(float(c.r), ref.x, 2e-3 * std::abs(ref.x) + 1e-4);
  EXPECT_NEAR(float(c.g), ref.y, 2e-3 * std::abs(ref.y) + 1e-4);
  EXPECT_NEAR(float(c.b), ref.z, 2e-3 * std::abs(ref.z) + 1e-4);
  std::printf("[ gl ] render --pack centre (%g %g %g) vs CPU (%g %g %g)\n", float(c.r), float(c.g),
              float(c.b), ref.x, ref.y, ref.z);
  std::filesystem::remove(pack);
  std::filesystem::remove(png);
  std::filesystem::remove(exr);
}

}  // namespace
}  // namespace penumbra
