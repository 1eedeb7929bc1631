// The material stage of the .pnb reader (docs/PACK_FORMAT.md, "Surface materials (1.3)"): an
// object's MATL record (glTF 2.0 §3.9 materials, KHR_materials_transmission) bound to its VTEX
// texture coordinates and IMGE base-colour image, then the coordinates scanned once per chunk; and
// pack::validateMaterial, the value rules the writer runs too (pack_validate.h).
#include <cmath>
#include <cstring>

#include "runtime/pack_parser.h"
#include "runtime/pack_validate.h"

namespace penumbra::runtime {

static_assert(static_cast<std::uint32_t>(PackAlphaMode::kOpaque) == 0 &&
              static_cast<std::uint32_t>(PackAlphaMode::kMask) == 1 &&
              static_cast<std::uint32_t>(PackAlphaMode::kBlend) == pack::kMaxAlphaMode);

core::Status PackParser::parseMaterial(std::size_t object, std::uint32_t materialChunk,
                                       const std::string& owner, PackView::Object& o) {
  std::size_t mc = 0;
  if (core::Status s = bindChunk(materialChunk, pack::kChunkMaterial, owner, mc); !s) return s;
  // The record's and the image header's checksums before their fields, so a flipped byte reads as
  // corruption (each CRC is computed once, however many objects share the chunk).
  if (core::Status s = verifyCrc(mc); !s) return s;
  const std::uint64_t h = chunks_[mc].offset;
  const std::string who = owner + "'s material";
  const std::uint32_t layout = u32(h + pack::kMatlLayout);
  if (layout != pack::kMatlLayoutVersion) {
    return fail(who + " has layout version " + std::to_string(layout) + ", expected " +
                std::to_string(pack::kMatlLayoutVersion) + "; file corrupt");
  }
  const std::uint32_t flags = u32(h + pack::kMatlFlags);
  if ((flags & ~pack::kMatlFlagsKnown) != 0) {
    return fail(who + " has flags " + hex32(flags) + " (only bit 0, double-sided, is defined)" +
                "; file corrupt");
  }
  PackMaterial& m = o.info.material;
  m.doubleSided = (flags & pack::kMatlFlagDoubleSided) != 0;
  m.alphaMode = static_cast<PackAlphaMode>(u32(h + pack::kMatlAlphaMode));  // validated below
  std::memcpy(&m.alphaCutoff, d_ + h + pack::kMatlAlphaCutoff, 4);
  std::memcpy(m.baseColorFactor, d_ + h + pack::kMatlBaseColorFactor, sizeof m.baseColorFactor);
  std::memcpy(&m.transmission, d_ + h + pack::kMatlTransmission, 4);
  if (core::Status s = pack::validateMaterial(m); !s) {
    return fail(who + " " + s.message() + "; file corrupt");
  }
  for (std::size_t k = pack::kMatlReserved; k < pack::kMatlSize; ++k) {
    if (d_[h + k] != 0) return fail(who + " has non-zero reserved bytes; file corrupt");
  }
  materialChunkOf_[object][0] = mc;

  const std::uint32_t vtex = u32(h + pack::kMatlTexcoordsChunk);
  const std::uint32_t imge = u32(h + pack::kMatlImageChunk);
  if ((vtex == pack::kNoChunk) != (imge == pack::kNoChunk)) {
    return fail(who + " names " + (vtex == pack::kNoChunk ? "an IMGE" : "a VTEX") +
                " chunk without " + (vtex == pack::kNoChunk ? "a VTEX" : "an IMGE") +
                " (a texture needs both); file corrupt");
  }
  if (vtex == pack::kNoChunk) return core::Status::ok();

  std::size_t tc = 0;
  if (core::Status s = bindChunk(vtex, pack::kChunkTexcoords, owner, tc); !s) return s;
  if (chunks_[tc].count != o.info.vertexCount) {
    return fail(owner + " has " + std::to_string(o.info.vertexCount) + " vertices but its VTEX " +
                "chunk holds " + std::to_string(chunks_[tc].count) + "; file corrupt");
  }
  std::size_t ic = 0;
  if (core::Status s = bindChunk(imge, pack::kChunkImage, owner, ic); !s) return s;
  if (core::Status s = verifyCrc(ic); !s) return s;
  const Chunk& image = chunks_[ic];  // at least kImgeHeaderSize bytes (parseChunkTable)
  const std::uint64_t g = image.offset;
  const std::uint32_t width = u32(g + pack::kImgeWidth), height = u32(g + pack::kImgeHeight);
  const std::uint32_t format = u32(g + pack::kImgeFormat);
  if (width == 0 || height == 0) {
    return fail(who + "'s image is " + std::to_string(width) + "x" + std::to_string(height) +
                " texels (expected at least 1x1); file corrupt");
  }
  if (format != pack::kImageFormatSrgba8) {
    return fail(who + "'s image has format " + std::to_string(format) +
                ", expected 0 (RGBA8, sRGB colour, linear alpha); file corrupt");
  }
  if (u32(g + pack::kImgeReserved) != 0) {
    return fail(who + "'s image has a non-zero reserved header word; file corrupt");
  }
  // w·h < 2^64; comparing texel counts rather than 16 + 4·w·h bytes cannot wrap around.
  const std::uint64_t texels = std::uint64_t{width} * height;
  const std::uint64_t bytes = image.size - pack::kImgeHeaderSize;
  if (bytes % pack::kImageTexelBytes != 0 || bytes / pack::kImageTexelBytes != texels) {
    return fail(who + "'s image is " + std::to_string(width) + "x" + std::to_string(height) +
                " texels but its IMGE chunk holds " + std::to_string(image.size) +
                " bytes (expected 16 + width × height × 4); file corrupt");
  }
  o.texcoords = reinterpret_cast<const float*>(d_ + chunks_[tc].offset);
  o.image.width = width;
  o.image.height = height;
  o.image.srgba8 = Span<std::uint8_t>(d_ + g + pack::kImgeTexels, static_cast<std::size_t>(bytes));
  materialChunkOf_[object][1] = tc;
  materialChunkOf_[object][2] = ic;
  o.info.hasTexture = true;
  return core::Status::ok();
}

core::Status PackParser::checkMaterialContents(std::size_t object, const PackView::Object& o,
                                               const std::string& owner) {
  Chunk& vtex = chunks_[materialChunkOf_[object][1]];
  if (vtex.contentChecked) return core::Status::ok();
  const std::size_t n = std::size_t{o.info.vertexCount} * 2;
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(o.texcoords[k])) {
      return fail(owner + ": texture coordinate of vertex " + std::to_string(k / 2) +
                  " is not finite; file corrupt");
    }
  }
  vtex.contentChecked = true;
  return core::Status::ok();
}

namespace pack {

core::Status validateMaterial(const PackMaterial& m) {
  const auto unit = [](float v) { return v >= 0.0f && v <= 1.0f; };  // false for NaN
  const auto mode = static_cast<std::uint32_t>(m.alphaMode);
  if (mode > kMaxAlphaMode) {
    return core::Status::invalid("has alpha mode " + std::to_string(mode) +
                                 ", expected 0 (OPAQUE), 1 (MASK) or 2 (BLEND)");
  }
  if (!std::isfinite(m.alphaCutoff) || m.alphaCutoff < 0.0f) {
    return core::Status::invalid("has alpha cutoff " + std::to_string(m.alphaCutoff) +
                                 ", expected finite and >= 0");
  }
  for (int c = 0; c < 4; ++c) {
    if (!unit(m.baseColorFactor[c])) {
      return core::Status::invalid("has baseColorFactor[" + std::to_string(c) + "] " +
                                   std::to_string(m.baseColorFactor[c]) + ", outside [0, 1]");
    }
  }
  if (!unit(m.transmission)) {
    return core::Status::invalid("has transmission " + std::to_string(m.transmission) +
                                 ", outside [0, 1]");
  }
  return core::Status::ok();
}

}  // namespace pack

}  // namespace penumbra::runtime
