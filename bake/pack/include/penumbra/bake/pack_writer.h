// Writing .pnb packs (layout: docs/PACK_FORMAT.md; reader: penumbra/runtime/pack.h).
//
// Collect objects, an environment's lighting, a scene manifest and a metadata JSON document, then
// write(): the file is assembled in a fixed order (header, chunk table, META, STRS, OBJS, then per
// object VPOS VNRM INDX TRSF, the wavelet chunks WVLT WRUN WBLK WSCL WNZB WIDX WVAL WNRM WALB and
// the material chunks MATL VTEX IMGE when present (an image shared by several objects once, with
// the first), then ENVH ESHR ESHW EWIN ECUB, then SCNH SUNT SENV SOBJ SPRT), every chunk 64-byte
// aligned with zeroed padding, no timestamps in the binary part, so identical input gives a
// byte-identical file. The version is the oldest that holds the content: 1.0, 1.1 with wavelet
// transport, 1.2 with an environment or a scene, 1.3 with a surface material. The output goes
// through writeFileAtomic: a failed write leaves the old pack in place.
#pragma once

#include <penumbra/bake/pack_glossy.h>
#include <penumbra/bake/pack_triple.h>
#include <penumbra/bake/scene_mesh.h>
#include <penumbra/core/environment_lighting.h>
#include <penumbra/core/status.h>
#include <penumbra/core/wavelet_sparse.h>
#include <penumbra/runtime/pack.h>
#include <penumbra/runtime/reshade.h>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace penumbra::bake {

using runtime::SceneUnitKind;
using runtime::TransferStorage;
using runtime::WaveletRows;

// One baked object. Conventions as in penumbra/runtime/pack.h and bake/scene_mesh.h.
struct PackObject {
  std::string name;                    // unique in the pack, non-empty, no NUL byte
  glm::dmat4 worldFromObject{1.0};     // object → world (glTF frame)
  glm::vec3 albedo{0.8f};              // linear ρ per channel
  std::vector<glm::vec3> positions;    // object space; fewer than 2^32
  std::vector<glm::vec3> normals;      // object space, unit length, one per position
  std::vector<std::uint32_t> indices;  // triangle list, every index < positions.size()

  // SH transfer (optional: order 0 = none). order n in 1..8 gives n² coefficients; channels 1 or
  // 3; transfer holds positions.size() × n² × channels floats, value (v·n² + k)·channels + c.
  std::uint32_t transferOrder = 0;
  std::uint32_t transferChannels = 0;
  TransferStorage transferStorage = TransferStorage::kFloat32;  // kFloat16: rounded to nearest even
  bool albedoInTransfer = true;  // T already includes ρ/π (DESIGN.md); false: baked for ρ = 1
  std::vector<float> transfer;

  // All-frequency wavelet transport (optional, format 1.1): the light-major matrix as built by
  // core::WaveletTransportBuilder, written as WVLT + WRUN WBLK WSCL WNZB WIDX WVAL WNRM WALB.
  // Rows are the object's vertices (wavelet.rows = positions.size()) or the pixels of a fixed view
  // (waveletRows = kPixels, wavelet.rows = imageWidth·imageHeight; the object may then have no
  // vertices). Runs and non-zeros must each be below 2^32 (the chunk table's 32-bit counts).
  bool hasWavelet = false;
  core::WaveletTransport wavelet;
  WaveletRows waveletRows = WaveletRows::kVertices;
  std::uint32_t imageWidth = 0, imageHeight = 0;
  bool waveletDithered = false;

  // 1.3: the surface material (bake/scene_mesh.h). Written as MATL (+ VTEX + IMGE with a texture)
  // when it differs from the default (double-sided, opaque, factor 1, no transmission, no texture);
  // the alpha cutoff alone (meaningless for OPAQUE) does not count, and the reader then gives 0.5.
  // Alpha cutoff finite and >= 0, factor and transmission in [0, 1]; a texture at least 1×1 with
  // width·height·4 bytes. Objects sharing one texture (the same shared_ptr) share one IMGE.
  SurfaceMaterial material;
  std::vector<glm::vec2> texcoords;  // one per position when material.baseColorTexture is set
                                     // (finite, glTF's uv: v = 0 the image's top row), else empty

  // 1.5: glossy transfer matrices, whole or as clustered PCA (pack_glossy.h): GLSH + its arrays
  // after the object's other chunks.
  std::optional<PackGlossy> glossy;

  // 1.6: triple product visibility and the material's BRDF tables (pack_triple.h): TVIS + THFB
  // THSC THIX THVL after the object's other chunks, its material's TMAT + TLOBs (+ their arrays)
  // with the first object that names it.
  std::optional<PackTriple> triple;
};

// A pack object holding `mesh`'s name, world transform, albedo, geometry, material and texture
// coordinates, without transfer: what every bake starts from before it adds its SH or wavelet data.
inline PackObject packObjectOf(const MeshObject& mesh) {
  PackObject o;
  o.name = mesh.name;
  o.worldFromObject = mesh.worldFromObject;
  o.albedo = mesh.albedo;
  o.positions = mesh.positions;
  o.normals = mesh.normals;
  o.indices = mesh.indices;
  o.material = mesh.material;
  o.texcoords = mesh.texcoords;
  return o;
}

// ---- Scene manifest (format 1.2) ----------------------------------------------------------------
// The binary form of `penumbra-bake scene`'s manifest (docs/SCENE.md, docs/PACK_FORMAT.md "Scene
// manifest"); the reader hands it out as runtime::SceneManifestView. Names and ids are non-empty
// and have no NUL byte; the rules PackBuilder::setScene checks are listed there.
inline constexpr std::uint32_t kNoUnit = runtime::kNoSceneUnit;

// One bake unit: its own pack file in the scene directory.
struct PackSceneUnit {
  std::string id;  // unique, e.g. "wuson.interreflected"
  SceneUnitKind kind = SceneUnitKind::kMesh;
  std::string file;  // a plain file name: no '/' or '\', not "." or ".."
  // The unit file's header CRC: the u32 at offset 60 of that pack (runtime::PackView::headerCrc()).
  std::uint32_t headerCrc = 0;
};

struct PackSceneEnvironment {
  std::string name;        // unique
  std::string source;      // the map it was baked from
  std::uint32_t unit = 0;  // index into units, a kEnvironment unit
};

// A mesh part of an object (a glTF node with several primitives has several).
struct PackScenePart {
  std::string name;
  std::string packObject;           // its name in the object's unit packs
  glm::dmat4 worldFromObject{1.0};  // object → world of this object (an instance's own), finite
};

struct PackSceneObject {
  std::string name;  // unique
  bool hero = false;
  std::string instanceOf;  // another object's name (the prototype), or empty
  // World → bake directions, a proper rotation (RᵀR = I, det = 1 within 1e-6); identity unless an
  // instance. The runtime lights an instance with SH rotated by its transpose.
  glm::dmat3 bakedFromWorld{1.0};
  // Indices into units, or kNoUnit; at least one set. shUnit: kShadowed or kInterreflected;
  // waveletUnit: kWavelet, heroes only; meshUnit: kMesh.
  std::uint32_t shUnit = kNoUnit, waveletUnit = kNoUnit, meshUnit = kNoUnit;
  std::vector<PackScenePart> parts;  // at least one
};

struct PackSceneDesc {
  std::string name;
  std::uint64_t seed = 0;
  std::vector<PackSceneUnit> units;
  std::vector<PackSceneEnvironment> environments;
  std::vector<PackSceneObject> objects;
};

class PackBuilder {
 public:
  // Validates the object (sizes, index range, finite values, names unique, float16 range: |T| <=
  // 65504, the material's ranges and texture) and takes it. Status::invalid naming the object and
  // the problem otherwise.
  core::Status addObject(PackObject object);

  // A JSON object (settings, tool version, conventions, timings...). The writer sets its "pack" key
  // (format version and per-object counts) and stores it re-serialised, keys sorted.
  // Status::invalid when it is not a JSON object. Without a call the metadata is just the "pack"
  // key.
  core::Status setMetadataJson(const std::string& json);

  // Format 1.2: the pack's environment lighting (ENVH ESHR ESHW EWIN ECUB), as
  // core::computeEnvironmentLighting made it with name and source set. Validated as the reader
  // validates it (runtime::pack::validateEnvironment: core::validateEnvironmentLighting, non-empty
  // name and source, a window shape that is none, hann or lanczos, faces of S²·3 floats);
  // Status::invalid naming the environment otherwise. A second call replaces the first.
  core::Status setEnvironment(core::EnvironmentLighting lighting);

  // Format 1.2: the pack's scene manifest (SCNH SUNT SENV SOBJ SPRT); such a pack normally holds
  // no objects. Validated as the reader validates it (runtime::pack::validateScene):
  // Status::invalid naming the record otherwise. A second call replaces the first.
  core::Status setScene(PackSceneDesc scene);

  // Format 1.4: the pack's parameterized re-shading expression (runtime/reshade.h, bake/
  // reshade_bake.h), one row per vertex of every object in the order they are added. Checked by
  // runtime::validateReshade here and against the objects when the pack is written.
  core::Status setReshade(runtime::ReshadeData reshade);

  std::size_t objectCount() const { return objects_.size(); }

  // The whole pack in memory (for tests and tools that embed packs).
  core::Expected<std::string> serialize() const;
  // Writes the pack to `path` atomically, streaming (no second copy of the payload in memory).
  core::Status write(const std::string& path) const;

 private:
  struct Stored {
    PackObject object;
    std::vector<std::uint16_t> transferHalf;  // when stored as float16
  };
  core::Status stream(const std::function<core::Status(const void*, std::size_t)>& emit) const;

  struct StoredEnvironment {
    core::EnvironmentLighting lighting;  // without the cube's texels, which are in `cube`
    std::vector<float> cube;             // ECUB: the six faces one after the other
  };

  std::vector<Stored> objects_;
  std::optional<StoredEnvironment> environment_;
  std::optional<PackSceneDesc> scene_;
  std::optional<runtime::ReshadeData> reshade_;
  std::string metadataSource_ = "{}";
};

}  // namespace penumbra::bake
