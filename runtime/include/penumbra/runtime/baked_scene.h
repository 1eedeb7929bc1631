// A scene baked by `penumbra-bake scene` (docs/SCENE.md), opened for the runtime: the binary
// manifest scene_manifest.pnb (docs/PACK_FORMAT.md, `SCNH`), every pack it names (runtime/pack.h)
// and every environment's lighting (env.<name>.pnb: core::EnvironmentLighting). Or a single pack,
// whose objects become the scene. Everything is validated once in open(); afterwards the scene is
// immutable and may be read from any thread. No exceptions, no JSON: what a game links.
//
// Per object: its world transform per part, the pack objects that carry its SH PRT transfer
// (unit "shadowed" or "interreflected"), its wavelet transport (unit "wavelet", heroes only) and/or
// its mesh alone (unit "mesh": irradiance only), the hero flag and the lighting rotation.
//
// Lighting rotation: an instance shares its prototype's bake (same pack object), baked in the
// prototype's orientation. bakedFromWorld (a proper rotation) takes world directions to the
// bake's: light the instance with radiance SH rotated by it, i.e. pass worldFromBake() (its
// transpose) to Lighting::inObjectFrame. Identity for objects with their own bake.
//
// Transforms: worldFromObject maps the pack object's object-space vertices to this object's world
// (glTF frame: right-handed, +Y up, metres); for an instance it is the instance's own transform,
// not the prototype's that the pack records.
//
// Identity of files: the manifest records each unit's pack header CRC (which covers its chunk
// table, which covers every payload CRC); a pack whose header CRC differs is from another bake
// and is refused. Nothing is hashed on open: the packs are mapped, and their chunk CRCs are
// checked once by PackFile::open.
#pragma once

#include <penumbra/core/environment_lighting.h>
#include <penumbra/core/status.h>
#include <penumbra/runtime/pack.h>
#include <penumbra/runtime/prt_scene.h>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace penumbra::runtime {

inline constexpr std::size_t kNoPackObject = std::numeric_limits<std::size_t>::max();

// One environment of the scene: the lighting the bake computed from its map
// (core::computeEnvironmentLighting, core/environment_lighting.h).
struct BakedEnvironment {
  std::string name;
  std::string source;  // the map it was baked from (file name, as the manifest records it)
  std::string file;    // the env.<name>.pnb read, a path inside the scene directory
  core::EnvironmentLighting lighting;
};

enum class ShEffect { kNone, kShadowed, kInterreflected };
const char* shEffectName(ShEffect e);  // "none", "shadowed", "interreflected"

// One of an object's bake units: the unit id and its opened pack (null when the object has none).
struct BakedUnit {
  std::string id;  // e.g. "wuson.interreflected"
  const PackFile* pack = nullptr;
  explicit operator bool() const { return pack != nullptr; }
};

// A mesh part of an object (a glTF node with several primitives has several).
struct BakedPart {
  std::string name;
  std::string packObject;  // its name in the object's packs
  glm::dmat4 worldFromObject{1.0};
  // Index of the pack object in each unit's pack, or kNoPackObject when the object lacks that unit.
  std::size_t sh = kNoPackObject;       // has SH transfer (PackObjectInfo::hasTransfer)
  std::size_t wavelet = kNoPackObject;  // has wavelet transport (PackView::wavelet non-null)
  std::size_t mesh = kNoPackObject;     // mesh only
  // World-space bounding box of its vertices (screen size for PathChooser, culling).
  glm::dvec3 worldMin{0.0}, worldMax{0.0};
};

struct BakedObject {
  std::string name;
  bool hero = false;
  std::string instanceOf;  // the prototype's name, empty unless an instance
  glm::dmat3 bakedFromWorld{1.0};
  glm::dmat3 worldFromBake() const { return glm::transpose(bakedFromWorld); }
  ShEffect shEffect = ShEffect::kNone;
  BakedUnit sh;       // SH PRT transfer, shEffect says which
  BakedUnit wavelet;  // all-frequency wavelet transport (heroes only)
  BakedUnit mesh;     // irradiance only
  // >= 1. An object with both SH and wavelet units has the same vertices and triangles in both
  // packs (checked), so one mesh serves both paths.
  std::vector<BakedPart> parts;

  bool hasSh() const { return bool(sh); }
  bool hasWavelet() const { return bool(wavelet); }
  bool meshOnly() const { return !sh && !wavelet; }
};

struct BakedSceneOptions {
  PackOptions pack;  // passed to PackFile::open
  // Compare each pack's header CRC with the one the manifest recorded: a pack from another bake
  // is then an error instead of silently wrong lighting.
  bool verifyHeaderCrcs = true;
};

class BakedScene {
 public:
  // `path`: the bake's OUT_DIR, its scene_manifest.pnb, or a single .pnb pack (each object with
  // SH transfer, vertex-row wavelet transport or only a mesh becomes an object of one part; one
  // with wavelet transport is a hero; an environment chunk in it becomes its environment).
  // Status::io when a file cannot be read; Status::invalid for a bad manifest or pack (the pack
  // reader's checks), a pack object missing from its pack or of the wrong kind, an SH and a
  // wavelet pack disagreeing on a part's mesh, or a header CRC that differs from the manifest's.
  // Every message names the file.
  static core::Expected<BakedScene> open(const std::string& path,
                                         const BakedSceneOptions& options = {});
  // A scene of the pack `file` alone (as open() does for a .pnb without a scene manifest).
  static core::Expected<BakedScene> fromPack(PackFile file);
  // An environment pack (env.<name>.pnb, or any pack with an `ENVH` chunk).
  static core::Expected<BakedEnvironment> loadEnvironment(const std::string& path,
                                                          const PackOptions& options = {});

  BakedScene(BakedScene&&) noexcept = default;
  BakedScene& operator=(BakedScene&&) noexcept = default;
  BakedScene(const BakedScene&) = delete;
  BakedScene& operator=(const BakedScene&) = delete;
  ~BakedScene();

  const std::string& name() const { return name_; }            // the scene's name
  const std::string& directory() const { return directory_; }  // OUT_DIR
  const std::string& manifestPath() const { return manifest_; }

  // World bounding box of every part of every object.
  const glm::dvec3& worldMin() const { return worldMin_; }
  const glm::dvec3& worldMax() const { return worldMax_; }

  std::size_t objectCount() const { return objects_.size(); }
  const std::vector<BakedObject>& objects() const { return objects_; }
  const BakedObject& object(std::size_t i) const { return objects_[i]; }
  std::optional<std::size_t> findObject(std::string_view name) const;

  std::size_t environmentCount() const { return environments_.size(); }
  const BakedEnvironment& environment(std::size_t i) const { return environments_[i]; }
  std::optional<std::size_t> findEnvironment(std::string_view name) const;

  // The pack and object index holding a part's mesh: its SH pack, else its wavelet, else its
  // mesh pack (every unit of a part has the same vertices and triangles, checked on open).
  const PackView& meshPack(const BakedObject& object, const BakedPart& part,
                           std::size_t* index) const;
  // A part's mesh and SH transfer as a PrtObject (prt_scene.h): a copy, for CPU references and
  // tools (the scene layer reads the pack in place instead).
  PrtObject partData(const BakedObject& object, const BakedPart& part) const;

  // The packs opened, one per PRT / wavelet / mesh unit, in the manifest's unit order.
  std::size_t packCount() const { return packs_.size(); }
  const PackFile& pack(std::size_t i) const { return *packs_[i]; }

 private:
  BakedScene() = default;
  friend class BakedSceneLoader;

  std::string name_, directory_, manifest_;
  std::vector<std::unique_ptr<PackFile>> packs_;  // stable addresses for BakedUnit::pack
  std::vector<BakedObject> objects_;
  std::vector<BakedEnvironment> environments_;
  glm::dvec3 worldMin_{0.0}, worldMax_{0.0};
};

}  // namespace penumbra::runtime
