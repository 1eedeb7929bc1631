// glTF materials as penumbra-render (the scene layer) draws them, on files the test writes, under a
// uniform environment of radiance 1 — irradiance π everywhere, so a diffuse surface's exit radiance
// is its ρ exactly (Ramamoorthi & Hanrahan 2001: a constant has only L₀₀): a textured quad shows
// each texel's linear colour times the factor per fragment; a single-sided quad is culled seen from
// behind and drawn seen from the front; MASK cuts the texture's transparent half out; BLEND lays
// α·ρ + (1 − α)·background over the grey behind it. Pixels are read from the linear EXR.
#include <penumbra/bake/exr_writer.h>

#include <ImfArray.h>
#include <ImfRgbaFile.h>
#include <gtest/gtest.h>

#include "gltf_writer.h"
#include "run_process.h"

#include <glm/geometric.hpp>

#include <cmath>

namespace penumbra::test {
namespace {

constexpr float kGrey = 0.18f;  // penumbra-render --background grey

struct Image {
  int w = 0, h = 0;
  std::vector<glm::vec3> px;
  glm::vec3 at(int x, int y) const { return px[std::size_t(y) * std::size_t(w) + std::size_t(x)]; }
};

Image readExr(const std::string& path) {
  Imf::RgbaInputFile in(path.c_str());
  const Imath::Box2i dw = in.dataWindow();
  Image img;
  img.w = dw.max.x - dw.min.x + 1;
  img.h = dw.max.y - dw.min.y + 1;
  Imf::Array2D<Imf::Rgba> px(img.h, img.w);
  in.setFrameBuffer(&px[0][0] - dw.min.x - dw.min.y * img.w, 1, img.w);
  in.readPixels(dw.min.y, dw.max.y);
  for (int y = 0; y < img.h; ++y)
    for (int x = 0; x < img.w; ++x) img.px.emplace_back(px[y][x].r, px[y][x].g, px[y][x].b);
  return img;
}

class MaterialRender : public ::testing::Test {
 protected:
  void SetUp() override {
    core::ImageRgb uniform(64, 32);
    std::fill(uniform.rgb.begin(), uniform.rgb.end(), 1.0f);
    ASSERT_TRUE(bake::writeExrRgb(env(), uniform));
  }
  std::string env() const { return dir_.file("uniform.exr"); }
  // The quad (a 2 m square in the z = 0 plane facing +z, UV (0,0) at its top left) seen from
  // z = 3 (or −3), 64×64 pixels, 40°: it covers the middle of the image.
  Image render(GltfWriter& w, bool fromBehind = false) {
    const std::string mesh = dir_.file("quad" + std::to_string(n_++) + ".gltf");
    w.write(mesh);
    const std::string exr = dir_.file("out.exr");
    const ProcessResult r = runCommand(
        shellQuote(PENUMBRA_RENDER_EXE) + " --mesh " + shellQuote(mesh) + " --env " +
        shellQuote(env()) + " --order 1 --window none --background grey --width 64 --height 64" +
        " --camera 'eye=0,0," + (fromBehind ? "-3" : "3") + ";target=0,0,0;fov=40' --exr " +
        shellQuote(exr));
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return readExr(exr);
  }
  static GltfPrimitive quad(int material) {
    GltfPrimitive p;
    p.positions = {{-1, 1, 0}, {1, 1, 0}, {1, -1, 0}, {-1, -1, 0}};
    p.normals.assign(4, glm::vec3(0, 0, 1));
    p.texcoords = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    p.indices = {0, 3, 2, 0, 2, 1};  // counter-clockwise seen from +z
    p.material = material;
    return p;
  }
  TempDir dir_;
  int n_ = 0;
};

void expectNear(const glm::vec3& got, const glm::vec3& want, float tol, const char* what) {
  EXPECT_LT(glm::length(got - want), tol)
      << what << ": got " << got.x << "," << got.y << "," << got.z << " want " << want.x << ","
      << want.y << "," << want.z;
}

TEST_F(MaterialRender, TexturedQuadShowsEachTexelTimesTheFactor) {
  GltfWriter w;
  // 16×16 in four flat 8×8 quadrants: red, green / blue, white (sRGB 255 is linear 1) — flat
  // around each pixel sampled, so bilinear filtering leaves the texel as it is; factor (0.5, 1, 1).
  std::vector<std::uint8_t> texels;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) {
      const int q = (y / 8) * 2 + x / 8;
      const std::uint8_t c[4][3] = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {255, 255, 255}};
      texels.insert(texels.end(), {c[q][0], c[q][1], c[q][2], 255});
    }
  const int t = w.texture(16, 16, texels);
  const int m =
      w.material({{"doubleSided", true},
                  {"pbrMetallicRoughness",
                   {{"baseColorTexture", {{"index", t}}}, {"baseColorFactor", {0.5, 1, 1, 1}}}}});
  w.node(w.mesh(quad(m)));
  const Image img = render(w);
  // Inside each quadrant (the quad spans pixels ~3..61): top left red, top right green, bottom
  // left blue, bottom right white.
  expectNear(img.at(18, 18), {0.5f, 0, 0}, 0.02f, "top left");
  expectNear(img.at(46, 18), {0, 1, 0}, 0.02f, "top right");
  expectNear(img.at(18, 46), {0, 0, 1}, 0.02f, "bottom left");
  expectNear(img.at(46, 46), {0.5f, 1, 1}, 0.02f, "bottom right");
  expectNear(img.at(2, 2), glm::vec3(kGrey), 1e-4f, "background");
}

TEST_F(MaterialRender, SingleSidedQuadIsCulledFromBehind) {
  for (bool doubleSided : {false, true}) {
    GltfWriter w;
    const int m = w.material({{"doubleSided", doubleSided}});
    w.node(w.mesh(quad(m)));
    const glm::vec3 front = render(w, false).at(32, 32);
    GltfWriter w2;
    const int m2 = w2.material({{"doubleSided", doubleSided}});
    w2.node(w2.mesh(quad(m2)));
    const glm::vec3 back = render(w2, true).at(32, 32);
    expectNear(front, glm::vec3(1.0f), 0.02f, "front");  // glTF's default base colour: 1
    if (doubleSided)
      EXPECT_GT(back.x, 2 * kGrey) << "double-sided: drawn from behind";
    else
      expectNear(back, glm::vec3(kGrey), 1e-4f, "single-sided from behind: culled");
  }
}

TEST_F(MaterialRender, MaskCutsOutAndBlendLaysOver) {
  {
    GltfWriter w;
    const int t = w.texture(2, 1, {255, 255, 255, 0, 255, 255, 255, 255});
    const int m = w.material({{"doubleSided", true},
                              {"alphaMode", "MASK"},
                              {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", t}}}}}});
    w.node(w.mesh(quad(m)));
    const Image img = render(w);
    expectNear(img.at(20, 32), glm::vec3(kGrey), 1e-4f, "masked-out half");
    expectNear(img.at(44, 32), glm::vec3(1.0f), 0.02f, "kept half");
  }
  {
    GltfWriter w;
    const int m = w.material({{"doubleSided", true},
                              {"alphaMode", "BLEND"},
                              {"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, 1, 0.25}}}}});
    w.node(w.mesh(quad(m)));
    expectNear(render(w).at(32, 32), glm::vec3(0.25f + 0.75f * kGrey), 0.01f, "blended");
  }
}

}  // namespace
}  // namespace penumbra::test
