// The validating .pnb reader's private parser (docs/PACK_FORMAT.md, "What the reader checks"). One
// PackParser walks one buffer through the stages in run(), each stage in its own file:
// pack_container.cpp (header, chunk table, overlaps, checksums, chunk binding), pack_objects.cpp
// (object table and contents), pack_wavelet.cpp (WVLT), pack_material.cpp (MATL, 1.3),
// pack_environment.cpp (ENVH), pack_scene.cpp (SCNH). Every offset, size and count is checked
// against the buffer before it is used, in 64-bit arithmetic that cannot overflow, so adversarial
// bytes (tests/fuzz/pack_reader_fuzz.cpp) yield an error, never an out-of-bounds read.
#pragma once

#include <penumbra/runtime/pack.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/pack_layout.h"

namespace penumbra::runtime {

// Does the parsing; a friend of PackView so it can fill the private object list.
class PackParser {
 public:
  PackParser(const unsigned char* data, std::size_t size, std::string_view label,
             const PackOptions& options)
      : d_(data), n_(size), label_(label), options_(options) {}

  core::Expected<PackView> run();

  // For messages: "0x1c2b3a4d", a fourcc with non-printable bytes escaped, bytes in quotes.
  static std::string hex32(std::uint32_t v);
  static std::string typeName(std::uint32_t type);
  static std::string quoteBytes(const unsigned char* p, std::size_t n);

 private:
  struct Chunk {
    std::uint32_t type = 0;
    std::uint32_t flags = 0;
    std::uint64_t offset = 0;
    std::uint64_t size = 0;
    std::uint32_t crc = 0;
    std::uint32_t count = 0;
    std::string owner;  // "object 'name'" once an object references it, for messages
    bool crcChecked = false;
    // Contents are scanned once per chunk even when many records share it (no quadratic blow-up).
    bool contentChecked = false;
    std::uint32_t maxIndex = 0;  // INDX: the largest index, once scanned

    pack::ElementType elementType() const {
      return static_cast<pack::ElementType>(flags & pack::kElementTypeMask);
    }
  };

  core::Status fail(const std::string& what) const {
    return core::Status::invalid("pack " + label_ + ": " + what);
  }
  // Callers have checked that [off, off + 4 or 8) lies in the buffer.
  std::uint32_t u32(std::uint64_t off) const {
    std::uint32_t v;
    std::memcpy(&v, d_ + off, 4);
    return v;
  }
  std::uint64_t u64(std::uint64_t off) const {
    std::uint64_t v;
    std::memcpy(&v, d_ + off, 8);
    return v;
  }
  std::string chunkLabel(std::size_t i) const;
  // The (u32 offset, u32 length) string at `field` (pack_layout.h kString*), inside STRS. Empty
  // strings are at offset 0 and refused when `required`. `who` and `what` name it in the message.
  core::Status readString(std::uint64_t field, bool required, const std::string& who,
                          const char* what, std::string_view& out) const;

  // pack_container.cpp
  core::Status parseHeader();
  core::Status parseChunkTable();
  core::Status checkOverlaps();
  core::Status verifyCrc(std::size_t i);
  core::Status bindChunk(std::uint32_t index, std::uint32_t expectedType, const std::string& owner,
                         std::size_t& chunkOut);
  // pack_objects.cpp
  core::Status parseObjects(PackView& view);
  core::Status checkContents(const PackView& view);
  // pack_wavelet.cpp
  core::Status parseWavelet(std::size_t object, std::uint32_t headerChunk, const std::string& owner,
                            PackView::Object& o);
  core::Status checkWaveletContents(std::size_t object, const PackView::Object& o,
                                    const std::string& owner);
  // pack_material.cpp
  core::Status parseMaterial(std::size_t object, std::uint32_t materialChunk,
                             const std::string& owner, PackView::Object& o);
  core::Status checkMaterialContents(std::size_t object, const PackView::Object& o,
                                     const std::string& owner);
  // pack_environment.cpp
  core::Status parseEnvironment(PackView& view);
  core::Status checkEnvironmentContents(const PackView& view);
  // pack_scene.cpp
  core::Status parseScene(PackView& view);
  // pack_reshade.cpp (after every CRC is verified)
  core::Status parseReshade(PackView& view);
  // pack_glossy.cpp (after every CRC is verified)
  core::Status parseGlossy(PackView& view);
  // pack_triple.cpp (after every CRC is verified)
  core::Status parseTriple(PackView& view);
  core::Status bindHaarRows(const std::string& who, std::uint64_t chunkField, int faceSize,
                            std::uint32_t rows, std::uint32_t valueType, std::uint32_t bits,
                            std::uint64_t nonZeros, core::HaarRowsView& out);

  const unsigned char* d_;
  std::size_t n_;
  std::string label_;
  PackOptions options_;

  std::uint32_t versionMajor_ = 0, versionMinor_ = 0;
  std::uint32_t chunkCount_ = 0;
  std::uint64_t tableOffset_ = 0;
  std::vector<Chunk> chunks_;
  std::vector<std::array<std::size_t, 4>> chunkOf_;  // per object: VPOS VNRM INDX TRSF chunk
  // Per object: WVLT + the arrays.
  std::vector<std::array<std::size_t, 1 + pack::kWaveletArrayCount>> waveletChunkOf_;
  // Per object: MATL VTEX IMGE, SIZE_MAX where absent.
  std::vector<std::array<std::size_t, 3>> materialChunkOf_;
  std::size_t objsChunk_ = 0, strsChunk_ = 0, metaChunk_ = SIZE_MAX;
  std::size_t envChunk_ = SIZE_MAX, sceneChunk_ = SIZE_MAX;  // ENVH, SCNH (at most one each)
  std::size_t reshadeChunk_ = SIZE_MAX;                      // RSHH (at most one)
};

}  // namespace penumbra::runtime
