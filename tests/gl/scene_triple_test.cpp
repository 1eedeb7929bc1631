// The scene layer's triple product path (scene.h, DrawnPath::kTriple; Ng, Ramamoorthi & Hanrahan
// 2004) on a small pack baked here (two plates, the upper shadowing the lower, and a plate
// without triple data): the drawn colours equal, byte for byte, a TripleRelighter built from the
// same pack with the lighting wavelets of runtime::LightingSpectrum, the same eye and K; a glossy
// (Lambert + GGX) plate's colours follow the eye while a Lambert-only one's do not; turning the
// sky changes them; the override is refused where there is no triple data; `auto` picks the path.
#include <penumbra/bake/pack_writer.h>
#include <penumbra/bake/wavelet_bake.h>
#include <penumbra/core/brdf_table.h>
#include <penumbra/core/environment_lighting.h>
#include <penumbra/core/rotation.h>
#include <penumbra/core/wavelet_cube.h>
#include <penumbra/gl/framebuffer.h>
#include <penumbra/runtime/baked_scene.h>
#include <penumbra/runtime/lighting_spectrum.h>
#include <penumbra/runtime/pack.h>
#include <penumbra/runtime/triple_relight.h>
#include <penumbra/scene/scene.h>

#include <glm/geometric.hpp>

#include "gl_test_context.h"
#include "quad_scenes.h"

#include <cstring>
#include <memory>
#include <string>
#include <vector>

using namespace penumbra;

namespace {

constexpr int kFace = 8;
constexpr std::size_t kTerms = 120;

std::shared_ptr<bake::PackTripleMaterial> material(bool glossy) {
  auto m = std::make_shared<bake::PackTripleMaterial>();
  m->layout.faceSize = kFace;
  m->layout.normalFaceSize = 2;
  m->layout.viewFaceSize = 4;
  core::BrdfLobe lambert;
  lambert.tint = glm::vec3(0.7f, 0.5f, 0.3f);
  core::BrdfLobe ggx;
  ggx.model = core::BrdfModel::kGgx;
  ggx.roughness = 0.2f;
  core::HaarRowsOptions o;
  o.maxTerms = 80;
  m->lobes.push_back(std::move(*core::buildBrdfTable(lambert, m->layout, o)));
  if (glossy) m->lobes.push_back(std::move(*core::buildBrdfTable(ggx, m->layout, o)));
  return m;
}

bake::MeshObject plate(const std::string& name, glm::vec3 origin, float size, int cells) {
  bake::MeshObject m;
  m.name = name;
  test::appendQuad(m, origin, glm::vec3(size, 0, 0), glm::vec3(0, 0, -size), cells);
  return m;
}

// "glossy" (Lambert + GGX) below a small "matte" (Lambert only) blocker; "plain" has no triple
// data.
std::string triplePack() {
  const std::vector<bake::MeshObject> meshes = {
      plate("glossy", glm::vec3(-1, 0, 1), 2.0f, 6),
      plate("matte", glm::vec3(-0.3f, 0.6f, 0.3f), 0.6f, 2)};
  bake::WaveletBakeSettings s;
  s.cubeSize = kFace;
  s.maxTermsPerRow = 200;
  auto vis = bake::bakeTripleVisibility(meshes, s);
  EXPECT_TRUE(vis) << vis.status().message();
  bake::PackBuilder b;
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    bake::PackObject o = bake::packObjectOf(meshes[i]);
    o.triple = bake::PackTriple{std::move((*vis)[i].visibility), material(i == 0)};
    EXPECT_TRUE(b.addObject(std::move(o)));
  }
  EXPECT_TRUE(b.addObject(bake::packObjectOf(plate("plain", glm::vec3(2, 0, 1), 1.0f, 1))));
  auto bytes = b.serialize();
  EXPECT_TRUE(bytes) << bytes.status().message();
  return *bytes;
}

// A small, very bright sun over a dim gradient (sharp shadows and highlights).
core::EnvironmentLighting sunSky() {
  const int n = 16;
  core::EnvironmentMap env;
  env.kind = core::EnvironmentMap::Kind::kCube;
  const glm::dvec3 sun = glm::normalize(glm::dvec3(0.5, 0.8, 0.3));
  for (int f = 0; f < 6; ++f) {
    env.faces[f] = core::ImageRgb(n, n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const glm::dvec3 d = core::cubeTexelDirection(static_cast<core::CubeFace>(f), n, i, j);
        const double sky = 0.3 + 0.2 * d.y + 0.1 * d.x, s = glm::dot(d, sun) > 0.96 ? 60.0 : 0.0;
        env.faces[f].set(i, j, glm::vec3(float(sky + s), float(0.9 * sky + s), float(1.1 * sky)));
      }
  }
  core::EnvironmentLightingSettings ls;
  ls.order = 3;
  ls.cubeFaceSize = n;
  auto l = core::computeEnvironmentLighting(env, ls);
  EXPECT_TRUE(l) << l.status().message();
  l->name = "sun";
  return std::move(*l);
}

// What the scene should draw for pack object `i`: a relighter of our own on the same pack.
std::vector<float> reference(const runtime::PackView& v, std::size_t i,
                             const core::EnvironmentLighting& sky, const glm::dmat3& rotation,
                             const glm::vec3& eye) {
  const runtime::PackView::TripleView* t = v.triple(i);
  EXPECT_NE(t, nullptr);
  const runtime::Span<float> pos = v.positions(i), nrm = v.normals(i);
  std::vector<glm::vec3> p, n;
  for (std::size_t k = 0; k + 2 < pos.size(); k += 3) {
    p.emplace_back(pos[k], pos[k + 1], pos[k + 2]);
    n.emplace_back(nrm[k], nrm[k + 1], nrm[k + 2]);
  }
  runtime::TripleRelighter r(t->visibility, t->material, p, n, &core::serialJobSystem());
  runtime::LightingSpectrumOptions po;
  po.waveletFaceSize = kFace;
  auto spectrum = runtime::LightingSpectrum::compute(sky, rotation, po);
  EXPECT_TRUE(spectrum);
  EXPECT_TRUE(r.setLightingWavelets(spectrum->wavelets()));
  runtime::TripleRelightOptions o;
  o.terms = kTerms;
  std::vector<float> out(std::size_t(t->visibility.rows) * 3);
  r.relight(o, eye, out.data());
  return out;
}

bool sameBytes(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

class SceneTriple : public test::GlTest {
 protected:
  // The scene's GL objects go before the context does.
  void TearDown() override {
    scene_.reset();
    GlTest::TearDown();
  }
  void open() {
    bytes_ = triplePack();
    auto file = runtime::PackFile::fromMemory(bytes_.data(), bytes_.size(), "triple.pnb");
    ASSERT_TRUE(file) << file.status().message();
    auto baked = runtime::BakedScene::fromPack(std::move(*file));
    ASSERT_TRUE(baked) << baked.status().message();
    scene::SceneOptions so;
    so.jobs = &core::serialJobSystem();
    auto created = scene::Scene::create(std::move(*baked), so);
    ASSERT_TRUE(created) << created.status().message();
    scene_ = std::move(*created);
    ASSERT_TRUE(scene_->addEnvironment(sky_));
    ASSERT_TRUE(scene_->setEnvironment("sun"));
    auto view = runtime::PackView::parse(bytes_.data(), bytes_.size(), "triple.pnb");
    ASSERT_TRUE(view) << view.status().message();
    view_.emplace(std::move(*view));
    for (const char* name : {"glossy", "matte", "plain"}) {
      const auto i = scene_->findDrawable(name);
      ASSERT_TRUE(i) << name;
      index_.push_back(*i);
    }
  }
  void look(const glm::dvec3& eye) {
    scene::Camera c;
    c.eye = eye;
    c.target = {0, 0, 0};
    scene_->setCamera(c, 128, 96);
  }
  std::vector<float> colours(std::size_t i) {
    const std::vector<float>* got = scene_->waveletColors(i);
    EXPECT_NE(got, nullptr);
    return got ? *got : std::vector<float>();
  }

  core::EnvironmentLighting sky_ = sunSky();
  std::string bytes_;
  std::unique_ptr<scene::Scene> scene_;
  std::optional<runtime::PackView> view_;
  std::vector<std::size_t> index_;  // glossy, matte, plain
};

}  // namespace

TEST_F(SceneTriple, DrawsThePublicRelightersColoursAndFollowsEyeAndSky) {
  if (!context_) return;
  open();
  ASSERT_TRUE(scene_);
  scene::Scene& s = *scene_;
  EXPECT_EQ(s.drawable(index_[0]).tripleFaceSize, kFace);
  EXPECT_EQ(s.drawable(index_[2]).tripleFaceSize, 0);
  scene::PathOverride triple;
  triple.mode = scene::PathOverride::Mode::kTriple;
  triple.terms = kTerms;
  ASSERT_TRUE(s.setPathOverride(index_[0], triple));
  ASSERT_TRUE(s.setPathOverride(index_[1], triple));
  // (4) Refused without triple data, and for no terms.
  EXPECT_FALSE(s.setPathOverride(index_[2], triple));
  scene::PathOverride none = triple;
  none.terms = 0;
  EXPECT_FALSE(s.setPathOverride(index_[0], none));

  auto fb = gl::Framebuffer::create(128, 96);
  ASSERT_TRUE(fb) << fb.status().message();
  struct Frame {
    glm::dvec3 eye;
    double degrees;
  };
  const Frame frames[] = {
      {{0.3, 3.0, 2.5}, 0.0}, {{-2.8, 1.2, -1.5}, 0.0}, {{-2.8, 1.2, -1.5}, 70.0}};
  std::vector<float> glossy[3], matte[3];
  for (int f = 0; f < 3; ++f) {
    const glm::dmat3 rotation = core::rotationAboutY(frames[f].degrees);
    ASSERT_TRUE(s.setEnvironmentRotation(rotation));
    look(frames[f].eye);
    ASSERT_TRUE(s.update());
    fb->bind();
    fb->clear(glm::vec4(0, 0, 0, 1));
    s.draw();
    for (std::size_t k = 0; k < 2; ++k) {
      EXPECT_EQ(s.drawable(index_[k]).path, scene::DrawnPath::kTriple);
      EXPECT_EQ(s.drawable(index_[k]).terms, kTerms);
      EXPECT_EQ(std::string(scene::drawnPathName(s.drawable(index_[k]).path)), "triple");
    }
    glossy[f] = colours(index_[0]);
    matte[f] = colours(index_[1]);
    // (1) Byte for byte the public relighter's, on the scene's pack object.
    const glm::vec3 eye(frames[f].eye);
    EXPECT_TRUE(sameBytes(glossy[f], reference(*view_, 0, sky_, rotation, eye))) << "frame " << f;
    EXPECT_TRUE(sameBytes(matte[f], reference(*view_, 1, sky_, rotation, eye))) << "frame " << f;
    std::vector<glm::vec3> radiance;
    ASSERT_TRUE(s.vertexRadiance(index_[0], &radiance));
    ASSERT_EQ(radiance.size() * 3, glossy[f].size());
    EXPECT_EQ(radiance[5], glm::vec3(glossy[f][15], glossy[f][16], glossy[f][17]));
    double sum = 0;
    for (float v : glossy[f]) sum += v;
    EXPECT_GT(sum, 0.0);
    const gl::RgbaImage image = fb->readColor();
    std::size_t lit = 0;
    for (std::size_t p = 0; p < image.rgba.size(); p += 4) lit += image.rgba[p] > 0.0f;
    EXPECT_GT(lit, 200u) << "the plates cover part of the view";
  }
  // (2) The eye moved: the glossy highlights follow it; the Lambert plate has one view slot.
  EXPECT_FALSE(sameBytes(glossy[0], glossy[1]));
  EXPECT_TRUE(sameBytes(matte[0], matte[1]));
  // (3) The sky turned: both change (shadow and light directions).
  EXPECT_FALSE(sameBytes(glossy[1], glossy[2]));
  EXPECT_FALSE(sameBytes(matte[1], matte[2]));
  // The same frame again relights nothing and keeps the colours.
  ASSERT_TRUE(s.update());
  EXPECT_TRUE(sameBytes(colours(index_[0]), glossy[2]));
}

TEST_F(SceneTriple, AutoChoosesTheTriplePath) {
  if (!context_) return;
  open();
  ASSERT_TRUE(scene_);
  scene::Scene& s = *scene_;
  look({0.3, 3.0, 2.5});
  ASSERT_TRUE(s.update());
  const scene::DrawableInfo& d = s.drawable(index_[0]);
  EXPECT_EQ(d.path, scene::DrawnPath::kTriple) << d.decision.reason;
  EXPECT_GE(d.terms, 1u);
  EXPECT_EQ(d.decision.path, runtime::LightingPath::kTriple);
  EXPECT_EQ(s.drawable(index_[2]).path, scene::DrawnPath::kIrradiance);
  ASSERT_NE(s.spectrum(kFace), nullptr);
  // With the all-frequency effects off the triple plates fall back to irradiance.
  scene::SceneEffects e;
  e.allFrequency = false;
  s.setEffects(e);
  ASSERT_TRUE(s.update());
  EXPECT_EQ(s.drawable(index_[0]).path, scene::DrawnPath::kIrradiance);
}
