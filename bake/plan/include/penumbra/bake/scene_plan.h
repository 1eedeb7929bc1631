// The scene planner: from a parsed scene and its imported meshes, the list of bake units that
// compute exactly what the scene declares, and for every object what is skipped and why.
//
// Rules (docs/SCENE.md states them for users):
//  - Interaction: objects a and b may shadow each other unless separated() (scene_geometry.h):
//    a gap between their world bounding boxes, or a face plane of a convex one with the other
//    entirely outside. Components of the "not separated" graph are baked as one ray scene; objects
//    in different components do not shadow each other in the bake (like per-object PRT in Sloan et
//    al. 2002, whose neighbours' shadows are a run-time matter).
//  - Isolated = alone in its component. Convex (testConvexity) and isolated → no ray can hit
//    anything: "shadowed" is the analytic unshadowed transfer (0 rays) and "interreflected" gathers
//    no bounce (there is no surface to bounce from).
//  - Instances: isolated objects with the same mesh file, node, albedo, subdivision and effects
//    (none all-frequency), whose linear parts differ by a similarity (A_j·A_p⁻¹ = c·R, c > 0, R a
//    proper rotation, within 1e-6), share the first one's (the prototype's) bake. Transfer is
//    scale-invariant under distant light, so only R matters: the instance is lit with the lighting
//    rotated by bakedFromWorld = Rᵀ (ω_baked = Rᵀ·ω_world).
//  - Effects group per component by their settings: one unit per (component, effect, settings).
//    Irradiance-only objects get a mesh-only unit and still occlude the others of their component.
#pragma once

#include <penumbra/bake/prt_bake.h>
#include <penumbra/bake/scene_file.h>
#include <penumbra/bake/scene_geometry.h>
#include <penumbra/bake/scene_mesh.h>

#include <glm/mat3x3.hpp>

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace penumbra::bake {

// One scene object after import: its mesh parts with world transforms (scene · node) and their
// union in world space.
struct LoadedObject {
  std::vector<MeshObject> parts;
  std::vector<MeshPrepStats> prep;
  WorldGeometry world;
  std::vector<std::string> inputFiles;  // every file its import reads (mesh, .gltf buffers)
};

// Makes LoadedObject::world from the parts (positions by worldFromObject, normals by its
// inverse transpose).
WorldGeometry worldGeometryOf(const std::vector<MeshObject>& parts);

enum class UnitKind { kMesh, kShadowed, kInterreflected, kWavelet };
const char* unitKindName(UnitKind kind);  // "mesh", "shadowed", "interreflected", "wavelet"

struct PlannedUnit {
  static constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  std::string id;  // "<first target>.<kind>": names its output file
  UnitKind kind = UnitKind::kMesh;
  std::vector<std::size_t> targets;    // objects whose data it stores (scene order)
  std::vector<std::size_t> scene;      // every object of its ray scene (its component)
  std::vector<std::size_t> instances;  // objects served by targets[0]'s data
  // kShadowed / kInterreflected: order, rays; analytic = convex and isolated (no rays at all).
  int order = 0;
  int rays = 0;
  bool analytic = false;
  int maxBounces = 0;
  double stopFraction = 0;
  ReceiverRefinement refine;   // kShadowed / kInterreflected; off for heroes and analytic units
  AllFrequencyEffect wavelet;  // kWavelet
  bool glossy = false;  // kShadowed / kInterreflected: a target has the glossy effect (baked whole,
                        // never in vertex blocks)
};

struct ObjectPlan {
  bool convex = false;
  std::string convexReason;
  bool isolated = false;
  std::string isolationReason;  // "alone in its component" or "not separated from <name>"
  std::size_t component = 0;
  std::size_t instanceOf = PlannedUnit::kNone;  // prototype object, or kNone
  glm::dmat3 bakedFromWorld{1.0};               // lighting rotation for instances
};

struct ScenePlan {
  std::vector<ObjectPlan> objects;  // scene order
  std::vector<PlannedUnit> units;   // deterministic order: by first target, then kind
};

ScenePlan planScene(const SceneDesc& scene, const std::vector<LoadedObject>& loaded);

}  // namespace penumbra::bake
