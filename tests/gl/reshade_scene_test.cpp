// Material edits in the scene layer (Scene::setEditableAlbedo, runtime/reshade.h) drawn on the GPU:
// a room baked once with a re-shading expression, one box's albedo edited, drawn — against the
// same room re-baked with that albedo by bakePrt (interreflected, same rays) and drawn. Pixels
// agree to float rounding; the edit changes the image far more than that.
#include <penumbra/bake/pack_writer.h>
#include <penumbra/bake/prt_bake.h>
#include <penumbra/bake/reshade_bake.h>
#include <penumbra/gl/framebuffer.h>
#include <penumbra/scene/scene.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "gl_test_context.h"
#include "quad_scenes.h"
#include "run_process.h"

namespace penumbra::test {
namespace {

constexpr int kSize = 96;

bake::PrtSettings settings() {
  bake::PrtSettings s;
  s.order = 3;
  s.mode = bake::PrtMode::kInterreflected;
  s.bounces = 2;
  s.rays = 64;
  s.rgb = true;
  return s;
}

std::string writePack(const std::vector<bake::MeshObject>& objects,
                      const std::vector<std::vector<float>>& transfer,
                      const runtime::ReshadeData* reshade, const std::string& path) {
  bake::PackBuilder b;
  for (std::size_t o = 0; o < objects.size(); ++o) {
    bake::PackObject p = bake::packObjectOf(objects[o]);
    p.transferOrder = 3;
    p.transferChannels = 3;
    p.transfer = transfer[o];
    EXPECT_TRUE(b.addObject(std::move(p)));
  }
  if (reshade) {
    EXPECT_TRUE(b.setReshade(*reshade));
  }
  EXPECT_TRUE(b.write(path));
  return path;
}

gl::RgbaImage render(const std::string& pack, std::size_t editDrawable, const glm::vec3* rho) {
  auto scene = scene::Scene::open(pack);
  EXPECT_TRUE(scene) << scene.status().message();
  if (!scene) return {};
  if (rho) {
    runtime::ReshadeUpdateStats st;
    EXPECT_TRUE((*scene)->setEditableAlbedo(editDrawable, *rho, &st));
    EXPECT_GT(st.rowsEvaluated, 0u);
  }
  std::vector<glm::dvec3> sky(9, glm::dvec3(0.0));
  sky[0] = glm::dvec3(1.2, 1.1, 1.0);
  sky[1] = glm::dvec3(-0.6, -0.5, -0.4);  // brighter from +Y (Y_1,-1 = -0.49 y)
  sky[3] = glm::dvec3(-0.3, -0.2, -0.1);  // and from +X
  EXPECT_TRUE((*scene)->setEnvironmentSh(3, sky));
  scene::PathOverride sh;
  sh.mode = scene::PathOverride::Mode::kSh;
  for (std::size_t d = 0; d < (*scene)->drawableCount(); ++d)
    EXPECT_TRUE((*scene)->setPathOverride(d, sh));
  scene::Camera cam;
  cam.eye = {4, 4, 6};
  cam.target = {0, 0.5, 0};
  (*scene)->setCamera(cam, kSize, kSize);
  EXPECT_TRUE((*scene)->update());
  auto fb = gl::Framebuffer::create(kSize, kSize);
  EXPECT_TRUE(fb);
  fb->bind();
  fb->clear(glm::vec4(0, 0, 0, 1));
  (*scene)->draw();
  return fb->readColor();
}

class ReshadeSceneTest : public GlDrawTest {};

TEST_F(ReshadeSceneTest, EditedAlbedoDrawsAsAFullRebake) {
  std::vector<bake::MeshObject> objects = boxRoom(2, 4, false);
  bake::ReshadeSettings rs;
  rs.prt = settings();
  rs.editable = {2};  // box0
  auto baked = bake::bakeReshade(objects, rs);
  ASSERT_TRUE(baked) << baked.status().message();
  runtime::ReshadeEvaluator eval(runtime::viewOf(baked->data));
  std::vector<std::vector<float>> initial(objects.size());
  for (std::size_t o = 0; o < objects.size(); ++o)
    initial[o].assign(
        eval.transfer().begin() + std::ptrdiff_t(baked->data.objectRowBegin[o] * 27),
        eval.transfer().begin() + std::ptrdiff_t(baked->data.objectRowBegin[o + 1] * 27));
  TempDir dir;
  const std::string editable = writePack(objects, initial, &baked->data, dir.file("room.pnb"));

  const glm::vec3 rho(0.95f, 0.1f, 0.05f);
  std::vector<bake::MeshObject> edited = objects;
  edited[2].albedo = rho;
  auto rebake = bake::bakePrt(edited, settings());
  ASSERT_TRUE(rebake) << rebake.status().message();
  std::vector<std::vector<float>> rebaked;
  for (auto& o : rebake->objects) rebaked.push_back(o.transfer);
  const std::string reference = writePack(edited, rebaked, nullptr, dir.file("rebaked.pnb"));

  auto scene = scene::Scene::open(editable);
  ASSERT_TRUE(scene);
  const std::vector<scene::EditableAlbedo> list = (*scene)->editableAlbedos();
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].name, "box0");
  EXPECT_FLOAT_EQ(list[0].albedo.x, objects[2].albedo.x);
  EXPECT_FALSE((*scene)->setEditableAlbedo(0, rho));  // the floor is not editable
  EXPECT_FALSE((*scene)->setEditableAlbedo(list[0].drawable, glm::vec3(2.0f)));
  const std::size_t box = list[0].drawable;
  scene->reset();

  const gl::RgbaImage before = render(editable, box, nullptr);
  const gl::RgbaImage after = render(editable, box, &rho);
  const gl::RgbaImage ref = render(reference, box, nullptr);
  ASSERT_EQ(after.rgba.size(), ref.rgba.size());
  double maxDiff = 0, maxEdit = 0, maxValue = 0;
  for (std::size_t k = 0; k < ref.rgba.size(); ++k) {
    if (k % 4 == 3) continue;
    maxDiff = std::max(maxDiff, double(std::abs(after.rgba[k] - ref.rgba[k])));
    maxEdit = std::max(maxEdit, double(std::abs(before.rgba[k] - ref.rgba[k])));
    maxValue = std::max(maxValue, double(ref.rgba[k]));
  }
  std::printf(
      "edited vs re-baked: max pixel difference %.3g; before the edit %.3g; max value %.3g\n",
      maxDiff, maxEdit, maxValue);
  EXPECT_LT(maxDiff, 1e-5 * maxValue + 1e-6);
  EXPECT_GT(maxEdit, 0.05 * maxValue);
}

}  // namespace
}  // namespace penumbra::test
