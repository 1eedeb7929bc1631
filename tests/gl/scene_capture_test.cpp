// A game's captured sky through the scene layer (Scene::setEnvironmentCube + update): the hero's
// colours equal, byte for byte, a WaveletRelighter given the same lighting by the public routines
// (core::computeEnvironmentLighting at the scene's order, runtime::LightingSpectrum's wavelets)
// and selecting its own top-K (core::selectWaveletTerms): the scene takes its K-set from the
// spectrum's term order instead of selecting again, and this says the two are the same set. The
// lighting is a real map (pedestrian_overpass, the 69,000:1 sun) turned each frame.
#include <penumbra/bake/env_loader.h>
#include <penumbra/bake/pack_writer.h>
#include <penumbra/core/environment_lighting.h>
#include <penumbra/core/rotation.h>
#include <penumbra/core/wavelet_cube.h>
#include <penumbra/gl/framebuffer.h>
#include <penumbra/gl/wavelet_compute.h>
#include <penumbra/runtime/baked_scene.h>
#include <penumbra/runtime/lighting_spectrum.h>
#include <penumbra/runtime/pack.h>
#include <penumbra/runtime/wavelet_relight.h>
#include <penumbra/scene/scene.h>

#include <glm/geometric.hpp>

#include "gl_test_context.h"
#include "test_data.h"

#include <cmath>
#include <cstring>
#include <memory>

using namespace penumbra;

namespace {

constexpr int kFace = 16;

// A 4×4-vertex hero with unshadowed ρ/π·max(n·ω, 0)·ΔΩ rows (normals fanned over +Y).
core::WaveletTransport heroTransport(bake::PackObject* o) {
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      o->positions.emplace_back(float(i), 0.0f, float(j));
      o->normals.push_back(glm::normalize(glm::vec3(0.4f * (i - 1.5f), 1.0f, 0.4f * (j - 1.5f))));
    }
  for (std::uint32_t j = 0; j < 3; ++j)
    for (std::uint32_t i = 0; i < 3; ++i) {
      const std::uint32_t a = j * 4 + i;
      o->indices.insert(o->indices.end(), {a, a + 4, a + 1, a + 1, a + 4, a + 5});
    }
  core::WaveletTransportBuilder b(kFace, core::WaveletBuildOptions{});
  std::vector<float> row(core::cubeWaveletCount(kFace));
  for (const glm::vec3& n : o->normals) {
    for (int f = 0; f < 6; ++f)
      for (int y = 0; y < kFace; ++y)
        for (int x = 0; x < kFace; ++x)
          row[(std::size_t(f) * kFace + y) * kFace + x] =
              float(std::max(0.0, glm::dot(glm::dvec3(n), core::cubeTexelDirection(
                                                              core::CubeFace(f), kFace, x, y))) *
                    core::cubeTexelSolidAngle(kFace, x, y) / 3.14159265358979323846);
    b.addTexelRow(row.data());
  }
  return std::move(b.build().value());
}

class SceneCapture : public test::GlTest {};

}  // namespace

TEST_F(SceneCapture, CapturedCubeRelightsAsThePublicRoutines) {
  if (!context_) return;
  PENUMBRA_REQUIRE_DATA(path, "envmaps/pedestrian_overpass_1k.hdr");
  auto eq = bake::loadEnvironment(path, {});
  ASSERT_TRUE(eq) << eq.status().message();
  const core::EnvironmentMap sky = core::equirectToCube(*eq, 64, 2);

  bake::PackObject o;
  o.name = "hero";
  const core::WaveletTransport transport = heroTransport(&o);
  o.hasWavelet = true;
  o.wavelet = transport;
  bake::PackBuilder pack;
  ASSERT_TRUE(pack.addObject(std::move(o)));
  auto bytes = pack.serialize();
  ASSERT_TRUE(bytes);
  auto file = runtime::PackFile::fromMemory(bytes->data(), bytes->size(), "hero.pnb");
  ASSERT_TRUE(file) << file.status().message();
  auto baked = runtime::BakedScene::fromPack(std::move(*file));
  ASSERT_TRUE(baked) << baked.status().message();
  scene::SceneOptions so;
  so.jobs = &core::serialJobSystem();
  auto created = scene::Scene::create(std::move(*baked), so);
  ASSERT_TRUE(created) << created.status().message();
  scene::Scene& s = **created;
  scene::PathOverride wavelet;
  wavelet.mode = scene::PathOverride::Mode::kWavelet;
  wavelet.terms = 40;
  ASSERT_TRUE(s.setPathOverride(0, wavelet));

  runtime::WaveletRelighter reference(transport, 1);
  for (double degrees : {0.0, 33.0, 171.0}) {
    const core::EnvironmentMap cube = core::lightingCube(sky, 32, core::rotationAboutY(degrees));
    ASSERT_TRUE(s.setEnvironmentCube(cube));
    ASSERT_TRUE(s.update());
    const std::vector<float>* got = s.waveletColors(0);
    ASSERT_NE(got, nullptr);
    EXPECT_EQ(s.drawable(0).terms, 40u);

    core::EnvironmentLightingSettings ls;
    ls.order = s.lightingOrder();
    ls.radianceOrder = ls.order;
    ls.cubeFaceSize = 32;
    auto lighting = core::computeEnvironmentLighting(cube, ls);
    ASSERT_TRUE(lighting);
    runtime::LightingSpectrumOptions po;
    po.waveletFaceSize = kFace;
    auto spectrum = runtime::LightingSpectrum::compute(*lighting, glm::dmat3(1.0), po);
    ASSERT_TRUE(spectrum);
    ASSERT_TRUE(reference.setLightingWavelets(spectrum->wavelets()));
    runtime::WaveletRelightOptions ro;
    ro.terms = 40;
    std::vector<float> want(std::size_t(transport.rows) * 3);
    reference.relight(ro, want.data());
    ASSERT_EQ(got->size(), want.size());
    EXPECT_EQ(std::memcmp(got->data(), want.data(), want.size() * sizeof(float)), 0)
        << "at " << degrees << " degrees";
    double sum = 0;
    for (float v : want) sum += v;
    EXPECT_GT(sum, 0.0);
  }
}

// SceneOptions::gpuWavelets: the hero relit by the compute shader (gl/wavelet_compute.h) and its
// colours handed to the draw by a GPU copy. Against the CPU relighter of a second scene (an
// independent implementation of the same sum): the colours read back and the drawn pixels are
// the same bytes, frame after frame, and the chooser's cost model names the GPU.
TEST_F(SceneCapture, GpuWaveletsDrawTheCpuRelightersColours) {
  if (!context_) return;
  if (!gl::waveletComputeAvailable()) {
    // llvmpipe offers OpenGL 4.5: under CI a context without compute shaders is a failure.
    if (test::ciRequiresGl()) FAIL() << "no compute shaders in this context";
    GTEST_SKIP() << "no compute shaders in this context";
  }
  PENUMBRA_REQUIRE_DATA(path, "envmaps/pedestrian_overpass_1k.hdr");
  auto eq = bake::loadEnvironment(path, {});
  ASSERT_TRUE(eq) << eq.status().message();
  const core::EnvironmentMap sky = core::equirectToCube(*eq, 64, 2);

  bake::PackObject o;
  o.name = "hero";
  const core::WaveletTransport transport = heroTransport(&o);
  o.hasWavelet = true;
  o.wavelet = transport;
  bake::PackBuilder pack;
  ASSERT_TRUE(pack.addObject(std::move(o)));
  auto bytes = pack.serialize();
  ASSERT_TRUE(bytes);
  std::unique_ptr<scene::Scene> scenes[2];
  for (int gpu = 0; gpu < 2; ++gpu) {
    auto file = runtime::PackFile::fromMemory(bytes->data(), bytes->size(), "hero.pnb");
    ASSERT_TRUE(file) << file.status().message();
    auto baked = runtime::BakedScene::fromPack(std::move(*file));
    ASSERT_TRUE(baked) << baked.status().message();
    scene::SceneOptions so;
    so.jobs = &core::serialJobSystem();
    so.gpuWavelets = gpu == 1;
    auto created = scene::Scene::create(std::move(*baked), so);
    ASSERT_TRUE(created) << created.status().message();
    scenes[gpu] = std::move(*created);
    scene::PathOverride wavelet;
    wavelet.mode = scene::PathOverride::Mode::kWavelet;
    wavelet.terms = 60;
    ASSERT_TRUE(scenes[gpu]->setPathOverride(0, wavelet));
  }
  EXPECT_FALSE(scenes[0]->drawable(0).waveletOnGpu);
  EXPECT_TRUE(scenes[1]->drawable(0).waveletOnGpu);
  EXPECT_EQ(scenes[0]->chooserConfig().waveletDevice, runtime::WaveletProductDevice::kCpu);
  EXPECT_EQ(scenes[1]->chooserConfig().waveletDevice, runtime::WaveletProductDevice::kGpu);

  auto fb = gl::Framebuffer::create(96, 64);
  ASSERT_TRUE(fb) << fb.status().message();
  scene::Camera camera;
  camera.eye = {1.5, 4.0, 5.5};
  camera.target = {1.5, 0.0, 1.5};
  for (double degrees : {0.0, 90.0, 250.0}) {
    const core::EnvironmentMap cube = core::lightingCube(sky, 32, core::rotationAboutY(degrees));
    gl::RgbaImage image[2];
    std::vector<float> colours[2];
    for (int gpu = 0; gpu < 2; ++gpu) {
      scene::Scene& s = *scenes[gpu];
      ASSERT_TRUE(s.setEnvironmentCube(cube));
      s.setCamera(camera, 96, 64);
      ASSERT_TRUE(s.update());
      fb->bind();
      fb->clear(glm::vec4(0, 0, 0, 1));
      s.draw();
      image[gpu] = fb->readColor();
      const std::vector<float>* got = s.waveletColors(0);
      ASSERT_NE(got, nullptr);
      colours[gpu] = *got;
    }
    ASSERT_EQ(colours[0].size(), colours[1].size());
    EXPECT_EQ(std::memcmp(colours[0].data(), colours[1].data(), colours[0].size() * sizeof(float)),
              0)
        << "at " << degrees << " degrees";
    ASSERT_EQ(image[0].rgba.size(), image[1].rgba.size());
    EXPECT_EQ(image[0].rgba, image[1].rgba) << "at " << degrees << " degrees";
    std::size_t lit = 0;
    for (std::size_t p = 0; p < image[1].rgba.size(); p += 4) lit += image[1].rgba[p] > 0.0f;
    EXPECT_GT(lit, 200u) << "the hero covers part of the view";
  }
}
