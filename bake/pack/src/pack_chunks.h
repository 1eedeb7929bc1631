// The pack writer's private pieces (docs/PACK_FORMAT.md): a chunk as it will be laid out, the
// little-endian field writers, the 1.2 string table, the builders of the environment and scene
// chunks (pack_environment_scene.cpp) that PackBuilder::stream() appends after the objects', and
// the 1.3 material chunks (pack_material.cpp) it appends after each object's own.
#pragma once

#include <penumbra/bake/pack_writer.h>
#include <penumbra/core/environment_lighting.h>

#include <nlohmann/json.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <deque>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/pack_layout.h"

namespace penumbra::bake::pack_chunks {

// One chunk: its table entry, and the payload bytes owned by the caller until the pack is emitted.
// The payload is `prefix` (prefixSize bytes, e.g. an image's header) followed by `data`, so a
// header needs no copy of the array behind it.
struct ChunkSpec {
  std::uint32_t type;
  runtime::pack::ElementType element;
  std::uint32_t count;
  const void* data;
  std::size_t size;
  const void* prefix = nullptr;
  std::size_t prefixSize = 0;
  std::uint64_t offset = 0;
  std::uint32_t crc = 0;

  std::uint64_t payloadSize() const { return std::uint64_t{prefixSize} + size; }
};

inline void put32(std::string& s, std::size_t off, std::uint32_t v) { std::memcpy(&s[off], &v, 4); }
inline void put64(std::string& s, std::size_t off, std::uint64_t v) { std::memcpy(&s[off], &v, 8); }

// The strings of the 1.2 records, appended to STRS after the object names, each distinct text
// stored once however many records name it (in first-use order, so the bytes are deterministic).
class StringTable {
 public:
  explicit StringTable(std::string& strs) : strs_(strs) {}
  // Writes the (offset, length) string field at `field` of `record`; empty text is (0, 0).
  void put(std::string& record, std::size_t field, std::string_view text);

 private:
  std::string& strs_;
  std::map<std::string, std::uint32_t, std::less<>> offsets_;
};

// Appends ENVH ESHR ESHW EWIN ECUB for `lighting` (validated; its texels face after face in
// `cube`), the header's bytes kept in `header`. Returns the environment's META summary.
nlohmann::json appendEnvironment(const core::EnvironmentLighting& lighting,
                                 const std::vector<float>& cube, StringTable& strings,
                                 std::string& header, std::vector<ChunkSpec>& chunks);

// Appends SCNH SUNT SENV SOBJ SPRT for `scene` (validated), their bytes kept in `storage`. Returns
// the scene's META summary.
nlohmann::json appendScene(const PackSceneDesc& scene, StringTable& strings,
                           std::array<std::string, 5>& storage, std::vector<ChunkSpec>& chunks);

// ---- 1.3: surface materials (pack_material.cpp) ------------------------------------------------

// Whether `m` is written as MATL: anything but the default material (double-sided, opaque, factor
// 1, no transmission, no texture; the cutoff of an opaque material does not count).
bool writesMaterial(const SurfaceMaterial& m);

// The material part of PackBuilder::addObject: the reader's value rules (validateMaterial), the
// texture's size and the texture coordinates. `who` names the object.
core::Status checkMaterial(const PackObject& o, const std::string& who);

// What the MATL and IMGE chunks of a pack point into while it is emitted (a deque, so appending
// never moves them), and the chunk index of each image already written.
struct MaterialStorage {
  std::deque<std::string> records;       // MATL payloads
  std::deque<std::string> imageHeaders;  // IMGE headers, the texels follow from the Texture
  std::map<const Texture*, std::uint32_t> images;
};

// Appends MATL for `o` (checked; writesMaterial true), with a texture its VTEX and, unless an
// earlier object wrote the same image, its IMGE. Returns the material's META summary.
nlohmann::json appendMaterial(const PackObject& o, MaterialStorage& storage,
                              std::vector<ChunkSpec>& chunks);

// ---- 1.4: the parameterized re-shading expression (pack_reshade.cpp) ---------------------------

// What the reader checks of it: runtime::validateReshade, one row per vertex of every object
// (`vertices` per object), at least one editable object, each in range and once, 32-bit counts.
core::Status checkReshade(const runtime::ReshadeData& data,
                          const std::vector<std::uint64_t>& vertices);

// Appends RSHH (its bytes kept in `header`) and its nine arrays (pointing into `data`). Returns
// the expression's META summary.
nlohmann::json appendReshade(const runtime::ReshadeData& data, std::string& header,
                             std::vector<ChunkSpec>& chunks);

// ---- 1.5: glossy transfer (pack_glossy.cpp) ----------------------------------------------------

// The glossy part of PackBuilder::addObject (nothing when o.glossy is empty): sizes against the
// object's vertices, finite values, cluster indices, then runtime::pack::validateGlossy.
core::Status checkGlossy(const PackObject& o, const std::string& who);

// Appends GLSH for object `index` (its bytes kept in `headers`) and its arrays (pointing into
// o.glossy). Returns the glossy transfer's META summary.
nlohmann::json appendGlossy(const PackObject& o, std::size_t index,
                            std::deque<std::string>& headers, std::vector<ChunkSpec>& chunks);

// ---- 1.6: triple product (pack_triple.cpp) ------------------------------------------------------

// The triple part of PackBuilder::addObject (nothing when o.triple is empty): the visibility's
// rows against the vertices, the material's layout and lobes (core::validateBrdfTableLayout,
// core::validateBrdfLobe), entries = slots, face sizes equal, and every Haar-rows array as the
// reader checks it.
core::Status checkTriple(const PackObject& o, const std::string& who);

// What the TVIS and TMAT/TLOB chunks point into while a pack is emitted, and each material's TMAT
// chunk index once written.
struct TripleStorage {
  std::deque<std::string> headers;
  std::map<const PackTripleMaterial*, std::uint32_t> materials;
};

// Appends TVIS for object `index` and its arrays, and before it its material's TMAT + TLOBs +
// arrays unless an earlier object wrote them. Returns the META summary.
nlohmann::json appendTriple(const PackObject& o, std::size_t index, TripleStorage& storage,
                            std::vector<ChunkSpec>& chunks);

}  // namespace penumbra::bake::pack_chunks
