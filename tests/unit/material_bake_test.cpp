// glTF materials in the bake, on small files each test writes (tests/support/gltf_writer.h): a
// receiver's shadowed SH transfer under an occluding square, against the closed forms of an open
// sky (T₀ = ρ·Y₀₀, the unshadowed value) and of a fully covered one, for a single-sided shell seen
// from behind and from the front, MASK holes (factor and texture alpha), BLEND panes and
// KHR_materials_transmission (the transmitted fraction of the open-sky difference); a skinned bar
// against its skin applied by hand; a textured quad's per-vertex albedo against the linear mean of
// a checkerboard (not the decode of its mean code value), and its transfer baked for ρ = 1.
#include <penumbra/bake/import.h>
#include <penumbra/bake/prt_bake.h>

#include <gtest/gtest.h>

#include "gltf_writer.h"
#include "run_process.h"

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

namespace penumbra::test {
namespace {

using bake::ImportOptions;
using bake::importScene;
using bake::MeshObject;

constexpr double kY00 = 0.28209479177387814;  // 1/(2√π)

// The receiver: a 1 m square at y = 0 (3×3 vertices, its centre is vertex 4) of albedo 0.8 (no
// material: MeshObject's default).
GltfPrimitive receiver() { return gridQuad(1.0f, 0.0f, 2); }

// Shadowed transfer coefficient 0 of the receiver's centre, with the occluder `occluder` (material
// index set by the caller) 0.5 m above it, 40 m wide: it hides all but 1.4° of the horizon.
double centreDc(GltfWriter& w, const GltfPrimitive& occluder, bool* albedoInTransfer = nullptr) {
  const TempDir dir;
  w.node(w.mesh(receiver()));
  w.node(w.mesh(occluder));
  const std::string path = dir.file("scene.gltf");
  w.write(path);
  auto scene = importScene(path, ImportOptions{});
  EXPECT_TRUE(scene) << scene.status().message();
  if (!scene) return -1;
  bake::PrtSettings s;
  s.order = 2;
  s.rays = 8192;
  s.mode = bake::PrtMode::kShadowed;
  s.rgb = true;
  auto r = bake::bakePrt(scene->objects, s);
  EXPECT_TRUE(r) << r.status().message();
  if (!r) return -1;
  if (albedoInTransfer) *albedoInTransfer = r->objects[0].albedoInTransfer;
  return r->objects[0].transfer[4 * 4 * 3];  // vertex 4, coefficient 0, red
}

GltfPrimitive occluder(bool up, int material) {
  GltfPrimitive p = gridQuad(40.0f, 0.5f, 1, up);
  p.material = material;
  return p;
}

const double kOpen = 0.8 * kY00;  // ρ·Y₀₀: nothing above

// A fully double-sided opaque occluder leaves almost nothing.
double covered() {
  GltfWriter w;
  return centreDc(w, occluder(false, -1));
}

TEST(MaterialBake, OpaqueSquareCoversTheSky) {
  const double t = covered();
  EXPECT_GE(t, 0.0);
  EXPECT_LT(t, 0.01 * kOpen);
}

TEST(MaterialBake, SingleSidedShellPassesRaysFromBehindOnly) {
  {  // front faces up, away from the receiver: its rays arrive from behind and pass
    GltfWriter w;
    const int m = w.material({{"doubleSided", false}});
    EXPECT_NEAR(centreDc(w, occluder(true, m)), kOpen, 0.01 * kOpen);
  }
  {  // front faces down, towards the receiver: it occludes
    GltfWriter w;
    const int m = w.material({{"doubleSided", false}});
    EXPECT_LT(centreDc(w, occluder(false, m)), 0.01 * kOpen);
  }
  {  // double-sided (glTF's default is single-sided: say so) occludes either way
    GltfWriter w;
    const int m = w.material({{"doubleSided", true}});
    EXPECT_LT(centreDc(w, occluder(true, m)), 0.01 * kOpen);
  }
}

TEST(MaterialBake, MaskCutsHolesByFactorAndTextureAlpha) {
  {  // α = 0.3 < cutoff 0.5: a hole everywhere
    GltfWriter w;
    const int m = w.material({{"doubleSided", true},
                              {"alphaMode", "MASK"},
                              {"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, 1, 0.3}}}}});
    EXPECT_NEAR(centreDc(w, occluder(false, m)), kOpen, 0.01 * kOpen);
  }
  {  // α = 0.7 ≥ 0.5: solid
    GltfWriter w;
    const int m = w.material({{"doubleSided", true},
                              {"alphaMode", "MASK"},
                              {"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, 1, 0.7}}}}});
    EXPECT_LT(centreDc(w, occluder(false, m)), 0.01 * kOpen);
  }
  {  // a 2×1 texture, α 0 on its left half (x < 0 over the receiver), 1 on its right: by symmetry
     // exactly half of ∫ max(n·ω, 0) dω is open
    GltfWriter w;
    const int t = w.texture(2, 1, {255, 255, 255, 0, 255, 255, 255, 255});
    const int m = w.material({{"doubleSided", true},
                              {"alphaMode", "MASK"},
                              {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", t}}}}}});
    EXPECT_NEAR(centreDc(w, occluder(false, m)), 0.5 * kOpen, 0.02 * kOpen);
  }
}

TEST(MaterialBake, BlendAndTransmissionLetTheirFractionThrough) {
  const double t0 = covered();
  {  // BLEND, α = 0.25: 75% of the covered part of the sky comes through
    GltfWriter w;
    const int m = w.material({{"doubleSided", true},
                              {"alphaMode", "BLEND"},
                              {"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, 1, 0.25}}}}});
    EXPECT_NEAR(centreDc(w, occluder(false, m)), t0 + 0.75 * (kOpen - t0), 0.02 * kOpen);
  }
  {  // KHR_materials_transmission 0.6 on an opaque material
    GltfWriter w;
    w.doc["extensionsUsed"] = {"KHR_materials_transmission"};
    const int m = w.material(
        {{"doubleSided", true},
         {"extensions", {{"KHR_materials_transmission", {{"transmissionFactor", 0.6}}}}}});
    EXPECT_NEAR(centreDc(w, occluder(false, m)), t0 + 0.6 * (kOpen - t0), 0.02 * kOpen);
  }
}

// A bar of two joints: joint 1 (a child of joint 0, 1 m up) is turned 90° about +Z in the file's
// pose. Vertices weighted fully to joint 1 follow that turn about (0, 1, 0); vertices shared half
// and half move half way (linear blend skinning); inverse bind matrices undo the bind pose.
TEST(MaterialBake, SkinnedBarIsBakedInItsNodePose) {
  const TempDir dir;
  GltfWriter w;
  GltfPrimitive bar;
  bar.positions = {{0, 0, 0}, {0, 1, 0}, {0, 2, 0}, {0.1f, 2, 0}};
  bar.normals = {{1, 0, 0}, {1, 0, 0}, {1, 0, 0}, {1, 0, 0}};
  bar.indices = {0, 1, 3, 1, 2, 3};
  bar.joints = {{0, 0, 0, 0}, {0, 1, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}};
  bar.weights = {{1, 0, 0, 0}, {0.5f, 0.5f, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}};
  const int mesh = w.mesh(bar);
  // Inverse bind: joint 0 at the origin (identity), joint 1 at (0, 1, 0): translate by −1 in y.
  const glm::mat4 ib[2] = {glm::mat4(1.0f), glm::translate(glm::mat4(1.0f), glm::vec3(0, -1, 0))};
  const int ibAcc = w.accessor(ib, sizeof ib, 2, 5126, "MAT4");
  const double s = std::sqrt(0.5);
  const int j1 = w.node(-1, false, {{"translation", {0, 1, 0}}, {"rotation", {0, 0, s, s}}});
  const int j0 = w.node(-1, true, {{"children", {j1}}});
  w.doc["skins"] = {{{"joints", {j0, j1}}, {"inverseBindMatrices", ibAcc}}};
  // The mesh node's own transform is ignored for a skinned mesh (glTF 2.0 §3.7.3.3): give it one.
  w.node(mesh, true, {{"skin", 0}, {"translation", {100, 0, 0}}});
  w.write(dir.file("bar.gltf"));
  ImportOptions o;
  o.prepare = false;
  auto scene = importScene(dir.file("bar.gltf"), o);
  ASSERT_TRUE(scene) << scene.status().message();
  ASSERT_EQ(scene->objects.size(), 1u);
  const MeshObject& m = scene->objects[0];
  EXPECT_TRUE(m.skinned);
  EXPECT_EQ(m.worldFromObject, glm::dmat4(1.0));
  // Joint 1's world: T(0,1,0)·Rz(90°); its skin matrix: that times T(0,−1,0). (0,2,0) → (−1,1,0).
  auto near = [](const glm::vec3& a, const glm::vec3& b) { return glm::length(a - b) < 1e-5f; };
  EXPECT_TRUE(near(m.positions[0], {0, 0, 0}));
  EXPECT_TRUE(near(m.positions[1], {0, 1, 0}));  // its own point is fixed by both joints
  EXPECT_TRUE(near(m.positions[2], {-1, 1, 0})) << m.positions[2].x << "," << m.positions[2].y;
  EXPECT_TRUE(near(m.positions[3], {-1, 1.1f, 0}));
  EXPECT_TRUE(near(glm::normalize(m.normals[2]), {0, 1, 0}));  // +x turned 90° about +z
  EXPECT_TRUE(near(glm::normalize(m.normals[0]), {1, 0, 0}));
}

// A 64×64 one-texel black/white checkerboard: every vertex of a quad mapping it once averages
// hundreds of texels, whose linear mean is 0.5 — not 0.214, the decode of the mean code value
// 127.5. The factor multiplies it. A textured receiver's transfer is baked for ρ = 1.
TEST(MaterialBake, TexturedQuadAveragesInLinearLightAndKeepsAlbedoOutOfItsTransfer) {
  const TempDir dir;
  GltfWriter w;
  std::vector<std::uint8_t> checker;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const std::uint8_t v = (x + y) % 2 ? 255 : 0;
      checker.insert(checker.end(), {v, v, v, 255});
    }
  const int t = w.texture(64, 64, checker);
  GltfPrimitive q = gridQuad(1.0f, 0.0f, 2);
  q.material =
      w.material({{"pbrMetallicRoughness",
                   {{"baseColorTexture", {{"index", t}}}, {"baseColorFactor", {0.5, 1, 1, 1}}}}});
  w.node(w.mesh(q));
  w.write(dir.file("quad.gltf"));
  auto scene = importScene(dir.file("quad.gltf"), ImportOptions{});
  ASSERT_TRUE(scene) << scene.status().message();
  const MeshObject& m = scene->objects[0];
  EXPECT_EQ(m.albedo, glm::vec3(0.5f, 1.0f, 1.0f));
  ASSERT_EQ(m.vertexAlbedo.size(), m.positions.size());
  for (const glm::vec3& a : m.vertexAlbedo) {
    EXPECT_NEAR(a.r, 0.25, 2e-3);
    EXPECT_NEAR(a.g, 0.5, 2e-3);
    EXPECT_NEAR(a.b, 0.5, 2e-3);
  }
  bake::PrtSettings s;
  s.order = 2;
  s.rays = 4096;
  auto r = bake::bakePrt(scene->objects, s);
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_FALSE(r->objects[0].albedoInTransfer);
  EXPECT_NEAR(r->objects[0].transfer[4 * 4 * r->channels], kY00, 0.01 * kY00);  // ρ = 1
}

}  // namespace
}  // namespace penumbra::test
