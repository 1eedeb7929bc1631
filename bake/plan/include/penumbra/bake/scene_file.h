// Scene files: the JSON document (docs/SCENE.md, docs/scene.schema.json) that says which meshes
// make a scene, where they stand, which environment maps light it and which lighting effects each
// object needs. The planner (scene_plan.h) bakes exactly what a scene declares.
//
// Paths in the file are absolute or relative to the scene file's directory; the parsed scene holds
// them resolved (lexically normalised, not canonicalised: symbolic links are kept).
// Transforms follow glTF: a column-major 4×4 "matrix", or "translation" [x, y, z], "rotation" a
// unit quaternion [x, y, z, w] and "scale" [x, y, z] composed as T·R·S; the scene transform is
// applied on top of the mesh file's own node transforms (world = scene · node).
#pragma once

#include <penumbra/core/status.h>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace penumbra::bake {

// Per-vertex shadows need vertices where visibility changes: a receiver's edges whose end
// vertices' transfer differs by more than `tolerance` (relative L2 of the transfer vectors) are
// split at their midpoints and the new vertices baked, round after round, until no edge longer
// than minEdge × the receiver's bounding-box diagonal differs, or the object has `maxVertices`
// (docs/SCENE.md "Receiver refinement"). A hard shadow edge differs at any resolution: minEdge is
// the resolution it is resolved to. On by default for non-hero objects with ray-traced SH
// transfer; heroes keep their own mesh (their wavelet rows need it).
struct ReceiverRefinement {
  bool enabled = true;
  double tolerance = 0.15;     // (0, 1]
  int maxVertices = 16384;     // 8..4,000,000
  double minEdge = 1.0 / 128;  // (0, 1]
};

// Low-frequency SH PRT with visibility (Sloan et al. 2002, "shadowed").
struct ShadowedEffect {
  int order = 3;   // SH bands, 2..8
  int rays = 256;  // directions per vertex over the sphere, 16..65536
  ReceiverRefinement refine;
};

// Shadowed transfer plus up to `bounces` interreflection bounces; bouncing stops early once a
// bounce adds less than stopFraction of the energy gathered so far (scene_plan.h).
struct InterreflectedEffect {
  int order = 3;
  int rays = 256;
  int bounces = 3;             // 1..16, the most that are gathered
  double stopFraction = 0.01;  // (0, 1)
  ReceiverRefinement refine;
};

// All-frequency Haar wavelet transport (Ng et al. 2003), hero objects only.
struct AllFrequencyEffect {
  int cube = 32;  // cube face size N, a power of two in 8..64 (6·N² lights)
  int bits = 8;   // quantisation bits, 6..8
  // Jittered visibility rays per cube texel, 1..64. 4 is the knee of penumbra-bench accuracy's
  // wavelet_rays_per_texel curve (docs/ACCURACY.md: 6.0% at 1 ray, 3.8% at 4, 3.8% at 8, N = 32).
  int raysPerTexel = 4;
};

// Glossy PRT (Sloan, Kautz & Snyder 2002 §6): per-vertex transfer matrices baked with the object's
// shadowed or interreflected unit (its rays, its bounces as diffuse light arriving at the glossy
// receiver), compressed by clustered PCA (Sloan, Hall, Hart & Snyder 2003) unless clusters is 0.
// The runtime adds specular × the glossy term to the diffuse PRT term (docs/GLOSSY.md).
struct GlossyEffect {
  std::string brdf = "phong";  // "phong" (exponent) or "ggx" (roughness α, normal-incidence lobe)
  double exponent = 32;        // Phong, 0..100000
  double roughness = 0.3;      // GGX α, 0.02..1
  glm::vec3 specular{0.5f};    // linear RGB in [0, 1]
  int order = 0;               // 2..6 and at most the SH effect's order; 0: that order (max 6)
  int clusters = 64;           // K, 0..65536 (0: whole matrices, no compression)
  int vectors = 8;             // N, 0..64
  bool int16Weights = true;    // "weights": "int16" or "float32"
};

struct SceneEffects {
  // An object with none of the three below is lit by SH irradiance only (nothing per-vertex is
  // baked beyond its mesh).
  std::optional<ShadowedEffect> shadowed;
  std::optional<InterreflectedEffect> interreflected;
  std::optional<AllFrequencyEffect> allFrequency;
  std::optional<GlossyEffect> glossy;  // needs shadowed or interreflected
  bool irradianceOnly() const { return !shadowed && !interreflected && !allFrequency; }
};

struct SceneObject {
  std::string name;  // unique in the scene, [A-Za-z0-9_.-]+ (it names output files)
  std::string mesh;  // resolved path of the mesh file
  std::string meshAsWritten;
  std::optional<std::string> node;  // glTF node/object name (mesh parts named node or node#p)
  glm::dmat4 transform{1.0};        // scene transform, applied on top of the file's own
  std::optional<glm::vec3> albedo;  // linear ρ in [0, 1]; overrides the file's material
  bool hero = false;
  std::size_t subdivideTo = 0;  // subdivide until at least this many vertices (0: never)
  SceneEffects effects;
};

struct SceneEnvironment {
  std::string name;  // unique, [A-Za-z0-9_.-]+
  std::string path;  // resolved
  std::string pathAsWritten;
  std::string layout = "auto";  // env_loader.h layout names
  bool clampNegative = false;   // DWA-compressed maps carry slightly negative texels
  // "sh" instead of "map": `path` is SH lighting as Filament's cmgen writes it (sh.txt: radiance,
  // irradiance or pre-scaled; core/sh_convert.h parseCmgenSh), in Filament's world = glTF's frame.
  // layout and clamp_negative do not apply.
  bool cmgenSh = false;
};

struct SceneDesc {
  std::string file;  // the scene file as given
  std::string name;
  std::uint64_t seed = 1;  // seeds every direction set
  std::vector<SceneObject> objects;
  std::vector<SceneEnvironment> environments;
};

// Parses a scene document. `sceneFile` names the document in messages and anchors relative
// paths. Errors are Status::invalid with "<file>: <JSON pointer>: <problem>", e.g.
// "scene.json: /objects/2/effects/shadowed/order: must be an integer in 2..8". Unknown keys are
// errors too (a typo would otherwise silently bake something else). No exception escapes.
core::Expected<SceneDesc> parseScene(const std::string& text, const std::string& sceneFile);

// Reads and parses `path` (Status::io when it cannot be read).
core::Expected<SceneDesc> loadScene(const std::string& path);

}  // namespace penumbra::bake
