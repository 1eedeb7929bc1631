// Streamed per-vertex colours (StreamedColorMesh + VertexColorShading), both strategies: after N
// frames of different colours drawn back to back with no readback in between, the pixels equal the
// LAST frame's colours (a stale region or an overwritten in-flight buffer would show an older one).
#include "gl_test_context.h"

#include <penumbra/gl/framebuffer.h>
#include <penumbra/gl/streamed_color_mesh.h>
#include <penumbra/gl/vertex_color_shading.h>

#include <epoxy/gl.h>

#include <cmath>
#include <string>
#include <vector>

namespace penumbra {
namespace {

constexpr int kW = 16, kH = 12;

// One quad per pixel (4 vertices of one colour), in NDC.
struct PixelQuads {
  std::vector<glm::vec3> positions;
  std::vector<std::uint32_t> indices;
};

PixelQuads pixelQuads() {
  PixelQuads q;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const float x0 = 2.0f * x / kW - 1, x1 = 2.0f * (x + 1) / kW - 1;
      const float y0 = 1 - 2.0f * y / kH, y1 = 1 - 2.0f * (y + 1) / kH;
      const auto b = std::uint32_t(q.positions.size());
      q.positions.insert(q.positions.end(), {{x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0}});
      q.indices.insert(q.indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
    }
  return q;
}

// Frame f's colour of pixel p: distinct per frame and pixel, exactly representable.
glm::vec3 colorOf(int frame, int pixel) {
  return {float(frame) + 0.125f * float(pixel % 8), float(pixel) / 256.0f, float(frame * 7 % 5)};
}

std::vector<float> frameColors(int frame) {
  std::vector<float> rgb;
  for (int p = 0; p < kW * kH; ++p) {
    const glm::vec3 c = colorOf(frame, p);
    for (int k = 0; k < 4; ++k) rgb.insert(rgb.end(), {c.x, c.y, c.z});
  }
  return rgb;
}

class StreamedColorTest : public test::GlDrawTest,
                          public ::testing::WithParamInterface<gl::StreamMode> {};

TEST_P(StreamedColorTest, LastFrameWinsAfterManyFrames) {
  const PixelQuads q = pixelQuads();
  auto mesh = gl::StreamedColorMesh::create(q.positions, q.indices, GetParam());
  if (GetParam() == gl::StreamMode::kPersistent && !mesh &&
      !(epoxy_gl_version() >= 44 || epoxy_has_gl_extension("GL_ARB_buffer_storage"))) {
    EXPECT_EQ(mesh.status().exitCode(), 3);
    GTEST_SKIP() << "no buffer storage on this context: " << mesh.status().message();
  }
  ASSERT_TRUE(mesh) << mesh.status().message();
  std::printf("[ stream ] requested %s, using %s\n", gl::streamModeName(GetParam()),
              gl::streamModeName(mesh->mode()));
  EXPECT_NE(mesh->mode(), gl::StreamMode::kAuto);
  auto shading = gl::VertexColorShading::create();
  ASSERT_TRUE(shading) << shading.status().message();
  auto fb = gl::Framebuffer::create(kW, kH);
  ASSERT_TRUE(fb);

  EXPECT_FALSE(mesh->updateColors(nullptr, 5));  // wrong count: invalid, nothing read

  // 11 frames: wraps the three persistent regions several times; two draws per frame.
  for (int frames : {1, 2, 11}) {
    for (int f = 0; f < frames; ++f) {
      const std::vector<float> rgb = frameColors(frames * 100 + f);
      ASSERT_TRUE(mesh->updateColors(rgb.data(), rgb.size()));
      fb->clear(glm::vec4(-1.0f));
      shading->draw(*mesh, glm::dmat4(1.0));
      shading->draw(*mesh, glm::dmat4(1.0));
    }
    const gl::RgbaImage img = fb->readColor();
    int wrong = 0;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        const glm::vec3 want = colorOf(frames * 100 + frames - 1, y * kW + x);
        for (int c = 0; c < 3; ++c)
          if (std::fabs(img.at(x, y)[c] - want[c]) > 1e-5f * (1 + std::fabs(want[c]))) ++wrong;
      }
    EXPECT_EQ(wrong, 0) << frames << " frames: pixels not showing the last frame's colours";
  }

  // Each frame read back too (forces completion every frame): every frame's own colours.
  for (int f = 0; f < 7; ++f) {
    const std::vector<float> rgb = frameColors(5000 + f);
    ASSERT_TRUE(mesh->updateColors(rgb.data(), rgb.size()));
    fb->clear(glm::vec4(-1.0f));
    shading->draw(*mesh, glm::dmat4(1.0));
    const gl::RgbaImage img = fb->readColor();
    const glm::vec3 want = colorOf(5000 + f, 37);
    EXPECT_FLOAT_EQ(img.at(37 % kW, 37 / kW)[0], want.x) << "frame " << f;
    EXPECT_FLOAT_EQ(img.at(37 % kW, 37 / kW)[1], want.y) << "frame " << f;
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, StreamedColorTest,
                         ::testing::Values(gl::StreamMode::kOrphan, gl::StreamMode::kPersistent,
                                           gl::StreamMode::kAuto),
                         [](const auto& info) {
                           return std::string(gl::streamModeName(info.param));
                         });

}  // namespace
}  // namespace penumbra
