// Writing .pnb packs (layout: docs/PACK_FORMAT.md; reader: penumbra/runtime/pack.h).
//
// Collect objects and a metadata JSON document, then write(): the file is assembled in a fixed
// order (header, chunk table, META, STRS, OBJS, then per object VPOS VNRM INDX TRSF and the wavelet
// chunks WVLT WRUN WBLK WSCL WNZB WIDX WVAL WNRM WALB when present), every chunk
// 64-byte aligned with zeroed padding, no timestamps in the binary part, so identical input gives
// a byte-identical file. The output goes through writeFileAtomic: a failed write leaves the old
// pack in place.
#pragma once

#include <penumbra/bake/scene_mesh.h>
#include <penumbra/core/status.h>
#include <penumbra/core/wavelet_sparse.h>
#include <penumbra/runtime/pack.h>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace penumbra::bake {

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
};

// A pack object holding `mesh`'s name, world transform, albedo and geometry, without transfer: what
// every bake starts from before it adds its SH or wavelet data.
inline PackObject packObjectOf(const MeshObject& mesh) {
  PackObject o;
  o.name = mesh.name;
  o.worldFromObject = mesh.worldFromObject;
  o.albedo = mesh.albedo;
  o.positions = mesh.positions;
  o.normals = mesh.normals;
  o.indices = mesh.indices;
  return o;
}

class PackBuilder {
 public:
  // Validates the object (sizes, index range, finite values, names unique, float16 range: |T| <=
  // 65504) and takes it. Status::invalid naming the object and the problem otherwise.
  core::Status addObject(PackObject object);

  // A JSON object (settings, tool version, conventions, timings...). The writer sets its "pack" key
  // (format version and per-object counts) and stores it re-serialised, keys sorted.
  // Status::invalid when it is not a JSON object. Without a call the metadata is just the "pack"
  // key.
  core::Status setMetadataJson(const std::string& json);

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

  std::vector<Stored> objects_;
  std::string metadataSource_ = "{}";
};

}  // namespace penumbra::bake
