// Scene planner pieces: JSON-pointer schema errors, the convexity and separation rules (checked
// against Embree: a convex isolated object's rays must all miss), FNV-1a published vectors.
#include <penumbra/bake/content_hash.h>
#include <penumbra/bake/import.h>
#include <penumbra/bake/prt_bake.h>
#include <penumbra/bake/scene_file.h>
#include <penumbra/bake/scene_geometry.h>
#include <penumbra/bake/scene_plan.h>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "test_data.h"

#include <cmath>

namespace penumbra::bake {
namespace {

const char* kCube = "/usr/share/assimp/models/OFF/Cube.off";

std::string sceneWith(const std::string& objectJson) {
  return R"({"version": 1, "environments": [{"map": "m.exr"}], "objects": [)" + objectJson + "]}";
}

std::string errorOf(const std::string& text) {
  auto r = parseScene(text, "scene.json");
  EXPECT_FALSE(r.hasValue());
  if (r) return "";
  EXPECT_EQ(r.status().errorClass(), core::ErrorClass::kInvalidInput);
  return r.status().message();
}

TEST(SceneFile, ParsesEffectsTransformsAndResolvesPaths) {
  auto r = parseScene(
      R"({"version": 1, "seed": 7, "environments": [{"name": "sky", "map": "maps/sky.exr"}],
          "objects": [{"name": "a", "mesh": "m/a.ply", "hero": true, "albedo": [0.1, 0.2, 0.3],
                       "transform": {"translation": [1, 2, 3], "rotation": [0, 0.7071067811865476, 0, 0.7071067811865476], "scale": [2, 2, 2]},
                       "effects": {"shadowed": {"order": 4}, "interreflected": {"bounces": 2, "stop_fraction": 0.05},
                                   "all-frequency": {"cube": 16, "bits": 7}}},
                      {"name": "b", "mesh": "/abs/b.gltf", "node": "wheel"}]})",
      "/scenes/x/scene.json");
  ASSERT_TRUE(r.hasValue()) << r.status().message();
  EXPECT_EQ(r->seed, 7u);
  EXPECT_EQ(r->environments[0].path, "/scenes/x/maps/sky.exr");
  const SceneObject& a = r->objects[0];
  EXPECT_EQ(a.mesh, "/scenes/x/m/a.ply");
  EXPECT_EQ(a.effects.shadowed->order, 4);
  EXPECT_EQ(a.effects.shadowed->rays, 256);
  EXPECT_EQ(a.effects.interreflected->bounces, 2);
  EXPECT_DOUBLE_EQ(a.effects.interreflected->stopFraction, 0.05);
  EXPECT_EQ(a.effects.allFrequency->cube, 16);
  EXPECT_EQ(a.effects.allFrequency->bits, 7);
  // T·R·S of (1,0,0): scale 2 → (2,0,0), +90° about Y → (0,0,−2), + (1,2,3) → (1,2,1).
  const glm::dvec4 p = a.transform * glm::dvec4(1, 0, 0, 1);
  EXPECT_NEAR(p.x, 1, 1e-12);
  EXPECT_NEAR(p.y, 2, 1e-12);
  EXPECT_NEAR(p.z, 1, 1e-12);
  EXPECT_TRUE(r->objects[1].effects.irradianceOnly());
  EXPECT_EQ(*r->objects[1].node, "wheel");
}

TEST(SceneFile, ErrorsNameTheKeyAsAJsonPointer) {
  const std::string ok = R"({"name": "a", "mesh": "a.ply"})";
  EXPECT_EQ(
      errorOf(sceneWith(
          ok +
          R"(, {"name": "b", "mesh": "b.ply"}, {"name": "c", "mesh": "c.ply", "effects": {"shadowed": {"order": 9}}})")),
      "scene.json: /objects/2/effects/shadowed/order: must be an integer in 2..8");
  EXPECT_EQ(errorOf(sceneWith(
                R"({"name": "a", "mesh": "a.ply", "effects": {"shadowed": {"order": 3.5}}})")),
            "scene.json: /objects/0/effects/shadowed/order: must be an integer in 2..8");
  EXPECT_EQ(errorOf(sceneWith(R"({"name": "a"})")), "scene.json: /objects/0/mesh: is required");
  EXPECT_EQ(errorOf(sceneWith(R"({"name": "a", "mesh": "a.ply", "efects": {}})")).substr(0, 47),
            "scene.json: /objects/0/efects: unknown key (exp");
  EXPECT_EQ(
      errorOf(sceneWith(R"({"name": "a", "mesh": "a.ply", "effects": {"all-frequency": true}})")),
      "scene.json: /objects/0/effects/all-frequency: is for hero objects only (set \"hero\": "
      "true on this object)");
  EXPECT_EQ(
      errorOf(sceneWith(
          R"({"name": "a", "mesh": "a.ply", "hero": true, "effects": {"all-frequency": {"cube": 24}}})")),
      "scene.json: /objects/0/effects/all-frequency/cube: must be a power of two in 8..64");
  EXPECT_EQ(
      errorOf(sceneWith(
          R"({"name": "a", "mesh": "a.ply", "effects": {"interreflected": {"stop_fraction": 1.5}}})")),
      "scene.json: /objects/0/effects/interreflected/stop_fraction: must be a number in (0, 1)");
  EXPECT_EQ(
      errorOf(
          sceneWith(R"({"name": "a", "mesh": "a.ply", "transform": {"rotation": [0, 0, 0, 2]}})"))
          .substr(0, 71),
      "scene.json: /objects/0/transform/rotation: must be a unit quaternion [x");
  EXPECT_EQ(errorOf(sceneWith(R"({"name": "a", "mesh": "a.ply", "albedo": [0.5, 1.2, 0]})")),
            "scene.json: /objects/0/albedo/1: must lie in [0, 1] (linear albedo)");
  EXPECT_EQ(errorOf(sceneWith(ok + ", " + ok)),
            "scene.json: /objects/1/name: 'a' is already used by another object");
  EXPECT_EQ(
      errorOf(
          sceneWith(
              R"({"name": "a", "mesh": "a.ply", "effects": {"irradiance": {}, "shadowed": {}}})"))
          .substr(0, 75),
      "scene.json: /objects/0/effects/irradiance: means irradiance only: it cannot");
  EXPECT_EQ(errorOf(R"({"version": 1, "objects": [{"name": "a", "mesh": "a.ply"}]})"),
            "scene.json: /environments: is required (at least one map)");
  EXPECT_EQ(errorOf(R"({"version": 2, "environments": [{"map": "m"}], "objects": []})"),
            "scene.json: /version: must be an integer in 1..1");
  EXPECT_EQ(errorOf(sceneWith(R"({"name": "a/b", "mesh": "a.ply"})")).substr(0, 44),
            "scene.json: /objects/0/name: must use only l");
  EXPECT_EQ(errorOf("{\"version\": 1,").substr(0, 37), "scene.json: not valid JSON at byte 15");
}

WorldGeometry importWorld(const std::string& path, const glm::dmat4& t = glm::dmat4(1.0)) {
  auto s = importScene(path, {});
  EXPECT_TRUE(s.hasValue()) << s.status().message();
  if (!s) return {};
  for (MeshObject& m : s->objects) m.worldFromObject = t * m.worldFromObject;
  return worldGeometryOf(s->objects);
}

MeshObject icosphere(int subdivisions) {
  MeshObject m;
  m.name = "sphere";
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<glm::dvec3> p = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                               {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                               {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::uint32_t> f = {0, 11, 5, 0, 5,  1,  0,  1,  7,  0,  7, 10, 0, 10, 11,
                                  1, 5,  9, 5, 11, 4,  11, 10, 2,  10, 7, 6,  7, 1,  8,
                                  3, 9,  4, 3, 4,  2,  3,  2,  6,  3,  6, 8,  3, 8,  9,
                                  4, 9,  5, 2, 4,  11, 6,  2,  10, 8,  6, 7,  9, 8,  1};
  for (int s = 0; s < subdivisions; ++s) {
    std::vector<std::uint32_t> g;
    for (std::size_t i = 0; i < f.size(); i += 3) {
      std::uint32_t a = f[i], b = f[i + 1], c = f[i + 2];
      auto mid = [&](std::uint32_t x, std::uint32_t y) {
        p.push_back((p[x] + p[y]) * 0.5);
        return std::uint32_t(p.size() - 1);
      };
      const std::uint32_t ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
      g.insert(g.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
    }
    f = g;
  }
  for (glm::dvec3& q : p) {
    q = glm::normalize(q);
    m.positions.push_back(glm::vec3(q));
    m.normals.push_back(glm::vec3(q));
  }
  m.indices = f;
  return m;
}

TEST(SceneGeometry, ConvexityOfCubeSphereTeapotBunny) {
  EXPECT_TRUE(testConvexity(importWorld(kCube)).convex);
  const MeshObject sphere = icosphere(3);
  EXPECT_TRUE(testConvexity(worldGeometryOf({sphere})).convex);
  PENUMBRA_REQUIRE_DATA(teapot, "meshes/teapot.obj");
  PENUMBRA_REQUIRE_DATA(bunny, "meshes/bun_zipper.ply");
  const ConvexityResult t = testConvexity(importWorld(teapot));
  EXPECT_FALSE(t.convex);
  EXPECT_GT(t.worstExcess, 1e-5) << t.reason;  // the first violation found, above tolerance
  EXPECT_FALSE(testConvexity(importWorld(bunny)).convex);
  // A cube with one corner pushed towards the centre is concave there.
  MeshObject dented = icosphere(1);
  dented.positions[0] *= 0.5f;
  EXPECT_FALSE(testConvexity(worldGeometryOf({dented})).convex);
}

TEST(SceneGeometry, TouchingCubesAreNotSeparatedApartOnesAre) {
  const WorldGeometry a = importWorld(kCube);
  const WorldGeometry touching = importWorld(kCube, glm::translate(glm::dmat4(1.0), {1, 0, 0}));
  const WorldGeometry overlapping =
      importWorld(kCube, glm::translate(glm::dmat4(1.0), {0.5, 0.5, 0}));
  const WorldGeometry apart = importWorld(kCube, glm::translate(glm::dmat4(1.0), {1.2, 0, 0}));
  EXPECT_FALSE(separated(a, true, touching, true));
  EXPECT_FALSE(separated(a, true, overlapping, true));
  EXPECT_TRUE(separated(a, true, apart, true));
  // Boxes overlap (diagonal neighbour turned 45°) but a face plane separates them.
  const glm::dmat4 turned =
      glm::rotate(glm::translate(glm::dmat4(1.0), {1.05, 1.05, 0}), M_PI / 4, glm::dvec3(0, 0, 1));
  const WorldGeometry diag = importWorld(kCube, turned);
  EXPECT_FALSE(a.hi.x < diag.lo.x || a.hi.y < diag.lo.y);
  EXPECT_TRUE(separated(a, true, diag, true));
  EXPECT_FALSE(separated(a, false, diag, false));  // without convexity only the boxes count
}

// Independent check of the skip rule: Embree traces the shadowed bake of a convex isolated object
// and every ray must miss; a non-convex one (teapot) and two touching cubes must have hits.
TEST(SceneGeometry, EmbreeAgreesConvexIsolatedObjectsCannotOcclude) {
  PrtSettings s;
  s.mode = PrtMode::kShadowed;
  s.rays = 64;
  s.threads = 2;
  PrtStats st;
  ASSERT_TRUE(bakePrt({icosphere(3)}, s, &st).hasValue());
  EXPECT_GT(st.raysCast, 10000u);
  EXPECT_EQ(st.raysOccluded, 0u);
  auto cube = importScene(kCube, {});
  ASSERT_TRUE(cube.hasValue());
  ASSERT_TRUE(bakePrt(cube->objects, s, &st).hasValue());
  EXPECT_EQ(st.raysOccluded, 0u);
  std::vector<MeshObject> two = {cube->objects[0], cube->objects[0]};
  two[1].name = "other";
  two[1].worldFromObject = glm::translate(glm::dmat4(1.0), {1, 0, 0});
  ASSERT_TRUE(bakePrt(two, s, &st).hasValue());
  EXPECT_GT(st.raysOccluded, 0u);
  PENUMBRA_REQUIRE_DATA(teapot, "meshes/teapot.obj");
  auto tp = importScene(teapot, {});
  ASSERT_TRUE(tp.hasValue());
  ASSERT_TRUE(bakePrt(tp->objects, s, &st).hasValue());
  EXPECT_GT(st.raysOccluded, st.raysCast / 100);
}

TEST(ScenePlan, InstancesShareOnlyUnderASimilarity) {
  auto scene = parseScene(
      R"({"version": 1, "environments": [{"map": "m.exr"}], "objects": [
         {"name": "a", "mesh": "/usr/share/assimp/models/OFF/Cube.off", "effects": {"shadowed": {}}},
         {"name": "b", "mesh": "/usr/share/assimp/models/OFF/Cube.off", "effects": {"shadowed": {}},
          "transform": {"translation": [5, 0, 0], "rotation": [0, 0.7071067811865476, 0, 0.7071067811865476], "scale": [2, 2, 2]}},
         {"name": "c", "mesh": "/usr/share/assimp/models/OFF/Cube.off", "effects": {"shadowed": {}},
          "transform": {"translation": [-5, 0, 0], "scale": [1, 2, 1]}}]})",
      "s.json");
  ASSERT_TRUE(scene.hasValue()) << scene.status().message();
  std::vector<LoadedObject> loaded(3);
  for (int i = 0; i < 3; ++i) {
    auto imp = importScene(kCube, {});
    ASSERT_TRUE(imp.hasValue());
    loaded[std::size_t(i)].parts = imp->objects;
    loaded[std::size_t(i)].parts[0].worldFromObject = scene->objects[std::size_t(i)].transform;
    loaded[std::size_t(i)].world = worldGeometryOf(loaded[std::size_t(i)].parts);
  }
  const ScenePlan plan = planScene(*scene, loaded);
  EXPECT_EQ(plan.objects[1].instanceOf, 0u);
  EXPECT_EQ(plan.objects[2].instanceOf, PlannedUnit::kNone);  // non-uniform scale
  // bakedFromWorld = Rᵀ for R = +90° about Y: world +X (R·(0,0,1)) maps back to baked +Z.
  const glm::dvec3 d = plan.objects[1].bakedFromWorld * glm::dvec3(1, 0, 0);
  EXPECT_NEAR(d.z, 1, 1e-9);
  ASSERT_EQ(plan.units.size(), 2u);
  EXPECT_EQ(plan.units[0].id, "a.shadowed");
  EXPECT_TRUE(plan.units[0].analytic);
  ASSERT_EQ(plan.units[0].instances.size(), 1u);
  EXPECT_EQ(plan.units[1].id, "c.shadowed");
}

TEST(ContentHash, MatchesPublishedFnv1aVectors) {
  EXPECT_EQ(ContentHash().value(), 0xcbf29ce484222325ull);
  EXPECT_EQ(ContentHash().bytes("a", 1).value(), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(ContentHash().bytes("foobar", 6).value(), 0x85944171f73967e8ull);
  EXPECT_NE(ContentHash().field("ab").field("c").value(),
            ContentHash().field("a").field("bc").value());
  EXPECT_EQ(hashHex(0xaf63dc4c8601ec8cull), "af63dc4c8601ec8c");
}

// The editor's "lighting" object (docs/SCENE.md): validated with the rest of the file, never
// baked; every override form the editor writes is accepted and anything else names its key.
TEST(SceneFile, LightingSetupIsValidatedNamingTheKey) {
  const std::string objects = R"({"version": 1, "environments": [{"name": "sky", "map": "m.exr"}],
      "objects": [{"name": "pot", "mesh": "a.ply"}, {"name": "hero", "mesh": "b.ply"}])";
  auto ok = parseScene(objects + R"(, "lighting": {"environment": "sky", "rotation_y_deg": 30,
      "exposure_ev": -1, "tone": "reinhard", "overrides": {"pot": "sh 3", "hero": "triple 200",
      "pot/part1": "auto"}}})",
                       "scene.json");
  EXPECT_TRUE(ok) << ok.status().message();
  EXPECT_EQ(errorOf(objects + R"(, "lighting": {"overrides": {"hero": "glossy 3"}}})"),
            "scene.json: /lighting/overrides/hero: must be \"default\", \"auto\", \"sh N\", "
            "\"wavelet K\" or \"triple K\"");
  EXPECT_EQ(
      errorOf(objects + R"(, "lighting": {"overrides": {"hero": "triple 0"}}})").substr(0, 36),
      "scene.json: /lighting/overrides/hero");
  EXPECT_EQ(errorOf(objects + R"(, "lighting": {"overrides": {"nobody": "auto"}}})"),
            "scene.json: /lighting/overrides/nobody: no object named 'nobody'");
  EXPECT_EQ(errorOf(objects + R"(, "lighting": {"environment": "sky", "map": "x.exr"}})"),
            "scene.json: /lighting: give \"environment\" or \"map\", not both");
  EXPECT_EQ(errorOf(objects + R"(, "lighting": {"tone": "filmic"}})"),
            "scene.json: /lighting/tone: must be aces, reinhard or clamp");
}

}  // namespace
}  // namespace penumbra::bake
