// The .pnb pack file: baked objects (mesh + SH transfer, wavelet transport, surface material (1.3))
// that the runtime relights, environment lighting and scene manifests (1.2). Byte layout in
// docs/PACK_FORMAT.md (named offsets: runtime/src/runtime/pack_layout.h, private to the reader and
// the writer); bake/pack (penumbra::bake::PackBuilder) writes it, this header reads it.
//
// Reading validates everything before handing out a pointer: magic, version (the major must match,
// a newer minor is accepted), sizes, header and chunk-table checksums, every chunk inside the file,
// 64-byte aligned and non-overlapping, payload CRC-32s, counts consistent between the object table
// and the chunks, every index < vertex count, names inside the string chunk, SH order in 1..8,
// finite floats, the surface materials (1.3) and images, and the environment and scene records
// (docs/PACK_FORMAT.md). Any failure is a Status::invalid (bad bytes) or Status::io (cannot read
// the file) whose message names the pack and what is wrong. No exceptions; adversarial bytes never
// make the reader touch memory outside the buffer.
//
// Conventions of the data handed out (the writer's contract):
// - Positions and normals are object space, x y z per vertex; worldFromObject maps object to world
//   (glTF frame: right-handed, +Y up, metres). Normals are unit length.
// - Indices: triangle list, 3 per triangle, counter-clockwise front faces as imported.
// - Transfer: exit radiance B_c = sum_k L_{k,c} T_{k,c} (DESIGN.md units: T includes ρ/π, the
//   cosine and visibility) with real orthonormal SH, index k = l(l+1)+m, Condon–Shortley phase
//   included. Value of vertex v, coefficient k, channel c is at (v·order² + k)·channels + c. With
//   albedoInTransfer false, T was baked for ρ = 1 and the caller multiplies B by `albedo` (the
//   natural choice for one channel and a coloured albedo).
// - Material (1.3, glTF 2.0 §3.9): see PackMaterial and PackImage. With a texture, ρ per fragment
//   is albedo × the texture's decoded (linear) rgb at the interpolated texcoords: albedo already
//   is baseColorFactor.rgb, and such objects are baked with albedoInTransfer false (T for ρ = 1).
//   α = baseColorFactor.a × the texture's alpha (× 1 without one).
// - Everything is little-endian; this reader only runs on little-endian hosts.
#pragma once

#include <penumbra/core/environment_lighting.h>
#include <penumbra/core/status.h>
#include <penumbra/core/wavelet_sparse.h>
#include <penumbra/runtime/glossy_transfer.h>
#include <penumbra/runtime/reshade.h>
#include <penumbra/runtime/triple_relight.h>

#include <cassert>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace penumbra::runtime {

enum class TransferStorage : std::uint32_t { kFloat32 = 0, kFloat16 = 1 };

// What the rows of a wavelet transport are: the object's vertices (geometry relighting) or the
// pixels of a fixed view, row y·width + x, row 0 at the top (image relighting, Ng 2003).
enum class WaveletRows : std::uint32_t { kVertices = 0, kPixels = 1 };

// The WVLT header of an object (validated). The matrix is core::WaveletTransport's layout.
struct PackWaveletInfo {
  std::uint32_t faceSize = 0;  // N: lights = 6·N²
  std::uint32_t rows = 0;      // = vertexCount (kVertices) or width·height (kPixels)
  WaveletRows rowKind = WaveletRows::kVertices;
  std::uint32_t width = 0, height = 0;  // kPixels only
  bool quantized = true;                // int8 values × per-run scale; false: float32 values
  std::uint32_t bits = 8;               // 6..8 when quantized, 0 otherwise
  bool dithered = false;
  std::uint64_t lights = 0, runs = 0, nonZeros = 0;
};

// A read-only view of `size()` elements owned by someone else (the pack's buffer).
template <typename T>
class Span {
 public:
  Span() = default;
  Span(const T* data, std::size_t size) : data_(data), size_(size) {}
  const T* data() const { return data_; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  const T* begin() const { return data_; }
  const T* end() const { return data_ + size_; }
  const T& operator[](std::size_t i) const {
    assert(i < size_ && "runtime::Span::operator[]: index out of range");
    return data_[i];
  }

 private:
  const T* data_ = nullptr;
  std::size_t size_ = 0;
};

// 1.3: how a surface is drawn (glTF 2.0 §3.9.4 alpha coverage). The numbers are the file's.
enum class PackAlphaMode : std::uint32_t {
  kOpaque = 0,  // α ignored
  kMask = 1,    // α < alphaCutoff is a hole (discarded), else opaque
  kBlend = 2,   // α blends the surface over what lies behind it
};

// 1.3: the surface material the bake honoured (bake::SurfaceMaterial), validated on parse.
struct PackMaterial {
  bool doubleSided = true;  // false: cull back faces (counter-clockwise front faces)
  PackAlphaMode alphaMode = PackAlphaMode::kOpaque;
  float alphaCutoff = 0.5f;  // kMask only; finite, >= 0
  // glTF's baseColorFactor, linear RGBA, each in [0, 1]; its alpha times the texture's is α.
  float baseColorFactor[4] = {1, 1, 1, 1};
  // KHR_materials_transmission's factor in [0, 1]: the fraction of light that passes through a
  // thin-walled surface where it is not cut out (no refraction).
  float transmission = 0.0f;
};

// 1.3: a base-colour image, RGBA8 with r g b sRGB-encoded and a linear, row 0 the top row (glTF's
// v = 0): texel (x, y) is srgba8[4·(y·width + x) + c]. Sampled with glTF's default REPEAT wrap.
struct PackImage {
  std::uint32_t width = 0, height = 0;  // >= 1 each when present
  Span<std::uint8_t> srgba8;            // width·height·4 bytes in the pack's buffer
};

struct PackObjectInfo {
  std::string_view name;  // unique within the pack; points into the pack's buffer
  std::uint32_t vertexCount = 0;
  std::uint32_t triangleCount = 0;
  std::uint32_t order = 0;     // SH order n (n² coefficients), 1..8; 0 = no transfer
  std::uint32_t channels = 0;  // 1 or 3; 0 = no transfer
  TransferStorage storage = TransferStorage::kFloat32;
  bool albedoInTransfer = false;  // see the header comment
  // Column-major (glm::dmat4 memory order: element [4·column + row]).
  double worldFromObject[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  float albedo[3] = {0, 0, 0};  // linear diffuse reflectance ρ per channel

  bool hasWavelet = false;  // 1.1: see PackView::wavelet()

  PackMaterial material;    // 1.3: the default unless the object has a MATL
  bool hasTexture = false;  // 1.3: VTEX + IMGE present, see PackView::texcoords()

  bool hasTransfer() const { return order != 0; }
  // order² × channels: the values per vertex.
  std::size_t transferRowSize() const { return std::size_t{order} * order * channels; }
  std::size_t transferValueCount() const { return transferRowSize() * vertexCount; }
};

// ---- 1.2: the scene manifest --------------------------------------------------------------------
// The binary form of a `penumbra-bake scene` manifest (docs/SCENE.md): the bake units (one pack
// file each, in the same directory), the environments, the objects and their mesh parts. Strings
// are views into the pack's buffer; indices are into the view's vectors.

// What a bake unit's file holds.
enum class SceneUnitKind : std::uint32_t {
  kEnvironment = 0,     // an environment's lighting
  kMesh = 1,            // meshes alone (irradiance-only objects)
  kShadowed = 2,        // SH PRT transfer with shadows
  kInterreflected = 3,  // SH PRT transfer with shadows and interreflections
  kWavelet = 4,         // all-frequency wavelet transport (heroes)
};
inline constexpr std::uint32_t kNoSceneUnit = 0xFFFFFFFFu;  // an object without that unit

struct SceneUnitRecord {
  std::string_view id;  // unique, non-empty, e.g. "wuson.interreflected"
  SceneUnitKind kind = SceneUnitKind::kMesh;
  std::string_view file;  // a plain file name (no directory) in the scene's directory
  // The unit file's header CRC (PackView::headerCrc(): the u32 at offset 60, which covers the chunk
  // table and so every payload CRC): identifies the file without hashing it.
  std::uint32_t headerCrc = 0;
};

struct SceneEnvironmentRecord {
  std::string_view name;    // unique, non-empty
  std::string_view source;  // the map it was baked from, non-empty
  std::uint32_t unit = 0;   // index of its kEnvironment unit
};

struct ScenePartRecord {
  std::string_view name;        // non-empty
  std::string_view packObject;  // its name in the object's unit packs, non-empty
  // Object → world of this object (an instance's own), column-major (glm::dmat4), finite.
  double worldFromObject[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
};

struct SceneObjectRecord {
  std::string_view name;        // unique, non-empty
  std::string_view instanceOf;  // the prototype object's name; empty unless an instance
  bool hero = false;
  // World directions → the bake's (a proper rotation, column-major glm::dmat3): light an instance
  // with radiance SH rotated by its transpose. Identity for objects with their own bake.
  double bakedFromWorld[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  // Indices into units, or kNoSceneUnit; at least one is set. shUnit is kShadowed or
  // kInterreflected, waveletUnit kWavelet (heroes only), meshUnit kMesh.
  std::uint32_t shUnit = kNoSceneUnit, waveletUnit = kNoSceneUnit, meshUnit = kNoSceneUnit;
  // parts[firstPart, firstPart + partCount), partCount >= 1; the objects' ranges follow each other
  // in order and cover every part once.
  std::uint32_t firstPart = 0, partCount = 0;
};

struct SceneManifestView {
  std::string_view name;  // the scene's name (may be empty)
  std::uint64_t seed = 0;
  std::vector<SceneUnitRecord> units;
  std::vector<SceneEnvironmentRecord> environments;
  std::vector<SceneObjectRecord> objects;
  std::vector<ScenePartRecord> parts;
};

struct PackOptions {
  // Payload CRC-32s cost one pass over the file. The structure (bounds, counts, indices, finite
  // values) is always checked, so skipping them never makes reading unsafe, only blind to bit rot.
  bool verifyPayloadChecksums = true;
};

// A validated pack over bytes the caller keeps alive (and unchanged) while the view is used.
class PackView {
 public:
  // Validates `size` bytes at `data`, which must be 4-byte aligned (64 recommended: every array
  // is then 64-byte aligned). `label` names the pack in error messages (usually its path).
  static core::Expected<PackView> parse(const void* data, std::size_t size,
                                        std::string_view label = "(memory)",
                                        const PackOptions& options = {});

  std::uint32_t versionMajor() const { return versionMajor_; }
  std::uint32_t versionMinor() const { return versionMinor_; }
  std::size_t sizeBytes() const { return size_; }

  std::size_t objectCount() const { return objects_.size(); }
  const PackObjectInfo& object(std::size_t i) const {
    assert(i < objects_.size() && "PackView::object(): index out of range");
    return objects_[i].info;
  }
  std::optional<std::size_t> findObject(std::string_view name) const;

  // 3 × vertexCount floats each (x y z per vertex), 64-byte aligned when the buffer is.
  Span<float> positions(std::size_t i) const;
  Span<float> normals(std::size_t i) const;
  // 3 × triangleCount indices, each < vertexCount.
  Span<std::uint32_t> indices(std::size_t i) const;
  // The transfer as stored: transferFloat32() is empty unless storage is kFloat32,
  // transferFloat16Bits() (IEEE binary16 bit patterns) empty unless kFloat16.
  Span<float> transferFloat32(std::size_t i) const;
  Span<std::uint16_t> transferFloat16Bits(std::size_t i) const;
  // The transfer as float whatever the storage, into `out`, which must hold exactly
  // object(i).transferValueCount() floats.
  void copyTransferFloat32(std::size_t i, float* out, std::size_t outCount) const;

  // 1.3: the base-colour texture's coordinates, u v per vertex (2 × vertexCount floats, finite;
  // KHR_texture_transform already applied; v = 0 is the image's top row), and its image (several
  // objects may share one). Both empty unless object(i).hasTexture.
  Span<float> texcoords(std::size_t i) const;
  PackImage baseColorImage(std::size_t i) const;

  // The object's wavelet transport header, or null when it has none.
  const PackWaveletInfo* wavelet(std::size_t i) const {
    return at(i).info.hasWavelet ? &at(i).wavelet : nullptr;
  }
  // Zero-copy views of its arrays in the pack's buffer (64-byte aligned), in the meaning of
  // core::WaveletTransport's members: every index, offset and count was validated on parse (runs
  // of a light in increasing block order, in-block rows increasing and inside the block, offsets
  // monotone and ending at the array sizes). All empty when the object has no wavelet transport.
  struct WaveletArrays {
    Span<std::uint64_t> lightRunBegin;  // lights + 1
    Span<std::uint32_t> runBlock;       // runs
    Span<float> runScale;               // runs (quantized), else empty
    Span<std::uint64_t> runNnzBegin;    // runs + 1
    Span<std::uint8_t> rowInBlock;      // non-zeros
    Span<std::int8_t> qvalue;           // non-zeros (quantized), else empty
    Span<float> fvalue;                 // non-zeros (float), else empty
    Span<float> columnNorm;             // lights
    Span<float> albedo;                 // rows × 3
  };
  WaveletArrays waveletArrays(std::size_t i) const;
  // The transport as core::WaveletTransport (a copy of the arrays: runtime::WaveletRelighter
  // takes that type), ready for the relighter. Empty transport when the object has none.
  core::WaveletTransport copyWaveletTransport(std::size_t i) const;

  // The META chunk: UTF-8 JSON written by the bake (settings, versions, counts, timings). Empty
  // when the pack has none. Not parsed here.
  std::string_view metadataJson() const { return metadata_; }

  // The header's CRC-32 (the u32 at offset 60). It covers the chunk table, which holds every
  // payload's CRC, so it identifies the file's contents (SceneUnitRecord::headerCrc).
  std::uint32_t headerCrc() const { return headerCrc_; }

  // 1.2: the pack's environment lighting (ENVH chunks), validated on parse like everything else and
  // by core::validateEnvironmentLighting. environment() builds a copy (the cube is 6·S² RGB
  // texels); an empty EnvironmentLighting when the pack has none. environmentName() is the same
  // name without the copy (a view into the buffer; empty when none). The cube's `source` is set to
  // `source`.
  bool hasEnvironment() const { return environment_.has_value(); }
  std::string_view environmentName() const {
    return environment_ ? environment_->name : std::string_view();
  }
  core::EnvironmentLighting environment() const;

  // 1.2: the scene manifest (SCNH chunks), or null when the pack has none.
  const SceneManifestView* scene() const { return scene_ ? &*scene_ : nullptr; }

  // 1.4: the parameterized re-shading expression (RSHH chunks; runtime/reshade.h) read in place,
  // or null when the pack has none. Validated on parse: validateReshade, one row per vertex of
  // every object in order, each editable object in range and at most once.
  const ReshadeView* reshade() const { return reshade_ ? &*reshade_ : nullptr; }

  // 1.5: object i's glossy transfer (GLSH chunks; runtime/glossy_transfer.h) read in place, or
  // null when it has none. Validated on parse: sizes against the header, finite values, cluster
  // indices in range, pack::validateGlossy.
  const GlossyTransferView* glossy(std::size_t i) const {
    return i < glossy_.size() && glossy_[i] ? &glossy_[i] : nullptr;
  }

  // 1.6: object i's triple product data (TVIS, its TMAT and TLOBs; runtime/triple_relight.h) read
  // in place, or null when it has none. Validated on parse: every Haar-rows array against its
  // header (sizes, offsets increasing, in-face indices increasing and below N², int8 values
  // non-zero within ±Q, scales finite and > 0 on non-empty faces, float values finite), lobes by
  // core::validateBrdfLobe, layouts by core::validateBrdfTableLayout, entries = slots, the
  // visibility's face size = its material's.
  struct TripleView {
    core::HaarRowsView visibility;
    TripleMaterialView material;
  };
  const TripleView* triple(std::size_t i) const {
    return i < triple_.size() && triple_[i].visibility.faceSize > 0 ? &triple_[i] : nullptr;
  }

 private:
  struct Object {
    PackObjectInfo info;
    const float* positions = nullptr;
    const float* normals = nullptr;
    const std::uint32_t* indices = nullptr;
    const void* transfer = nullptr;
    const float* texcoords = nullptr;  // VTEX payload (hasTexture)
    PackImage image;                   // IMGE texels (hasTexture)
    PackWaveletInfo wavelet;
    const unsigned char* wv[8] = {};  // WRUN WBLK WSCL WNZB WIDX WVAL WNRM WALB payloads
  };
  const Object& at(std::size_t i) const {
    assert(i < objects_.size() && "PackView: object index out of range");
    return objects_[i];
  }
  // The ENVH fields, with the arrays left in the buffer until environment() copies them.
  struct Environment {
    std::string_view name, source;
    int order = 0;
    core::ShWindow mode = core::ShWindow::kNone, shape = core::ShWindow::kNone;
    double width = 0, minIrradiance = 0, totalEnergy = 0;
    int faceSize = 0;
    const unsigned char* radiance = nullptr;  // ESHR, EWIN, ESHW, ECUB payloads
    const unsigned char* factors = nullptr;
    const unsigned char* windowed = nullptr;
    const unsigned char* cube = nullptr;
  };
  friend class PackParser;

  std::vector<Object> objects_;
  std::string_view metadata_;
  std::optional<Environment> environment_;
  std::optional<SceneManifestView> scene_;
  std::optional<ReshadeView> reshade_;
  std::vector<GlossyTransferView> glossy_;  // one per object; order 0 where none
  std::vector<TripleView> triple_;          // one per object; face size 0 where none
  std::uint32_t headerCrc_ = 0;
  std::uint32_t versionMajor_ = 0;
  std::uint32_t versionMinor_ = 0;
  std::size_t size_ = 0;
};

// A pack file opened from disk: memory-mapped read-only (or, where mapping fails, read into a
// 64-byte-aligned buffer) and validated. Move-only; views and spans stay valid while it lives.
class PackFile {
 public:
  static core::Expected<PackFile> open(const std::string& path, const PackOptions& options = {});
  // A pack held in memory (e.g. built by bake::PackBuilder::serialize): the bytes are copied into
  // an aligned buffer the PackFile owns, then validated like a file. `label` names it in errors
  // and is its path().
  static core::Expected<PackFile> fromMemory(const void* data, std::size_t size, std::string label,
                                             const PackOptions& options = {});

  PackFile(PackFile&& other) noexcept;
  PackFile& operator=(PackFile&& other) noexcept;
  PackFile(const PackFile&) = delete;
  PackFile& operator=(const PackFile&) = delete;
  ~PackFile();

  const PackView& view() const { return view_; }
  const PackView* operator->() const { return &view_; }
  const std::string& path() const { return path_; }
  bool isMapped() const;

 private:
  struct Storage;
  PackFile(std::unique_ptr<Storage> storage, PackView view, std::string path);

  std::unique_ptr<Storage> storage_;
  PackView view_;
  std::string path_;
};

}  // namespace penumbra::runtime
