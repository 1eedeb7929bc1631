// The 1.3 chunks of the .pnb writer (docs/PACK_FORMAT.md, "Surface materials (1.3)"): an object's
// glTF 2.0 §3.9 material (KHR_materials_transmission's factor included) as MATL, its base-colour
// texture coordinates as VTEX and the image as IMGE, written once however many objects share it.
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "pack_chunks.h"
#include "runtime/pack_validate.h"

namespace penumbra::bake::pack_chunks {

namespace pk = runtime::pack;
static_assert(sizeof(glm::vec2) == pk::kTexcoordBytes, "glm::vec2 must be two packed floats");

namespace {

runtime::PackAlphaMode packAlphaMode(AlphaMode m) {
  switch (m) {
    case AlphaMode::kMask:
      return runtime::PackAlphaMode::kMask;
    case AlphaMode::kBlend:
      return runtime::PackAlphaMode::kBlend;
    case AlphaMode::kOpaque:
      break;
  }
  return runtime::PackAlphaMode::kOpaque;
}

// The material as the reader will decode it.
runtime::PackMaterial packMaterialOf(const SurfaceMaterial& m) {
  runtime::PackMaterial p;
  p.doubleSided = m.doubleSided;
  p.alphaMode = packAlphaMode(m.alphaMode);
  p.alphaCutoff = m.alphaCutoff;
  for (int c = 0; c < 4; ++c) p.baseColorFactor[c] = m.baseColorFactor[c];
  p.transmission = m.transmission;
  return p;
}

void putFloat(std::string& s, std::size_t off, float v) { std::memcpy(&s[off], &v, 4); }

}  // namespace

bool writesMaterial(const SurfaceMaterial& m) {
  return !m.doubleSided || m.alphaMode != AlphaMode::kOpaque ||
         m.baseColorFactor != glm::vec4(1.0f) || m.transmission != 0.0f ||
         m.baseColorTexture != nullptr;
}

core::Status checkMaterial(const PackObject& o, const std::string& who) {
  const SurfaceMaterial& m = o.material;
  if (core::Status s = pk::validateMaterial(packMaterialOf(m)); !s) {
    return core::Status::invalid(who + "'s material " + s.message());
  }
  const Texture* t = m.baseColorTexture.get();
  if (!t) {
    if (!o.texcoords.empty()) {
      return core::Status::invalid(who + ": " + std::to_string(o.texcoords.size()) +
                                   " texture coordinates without a base-colour texture");
    }
    return core::Status::ok();
  }
  const std::string image = "base-colour texture '" + t->name + "'";
  if (t->width < 1 || t->height < 1) {
    return core::Status::invalid(who + ": " + image + " is " + std::to_string(t->width) + "x" +
                                 std::to_string(t->height) + " texels, expected at least 1x1");
  }
  const std::uint64_t bytes = std::uint64_t(t->width) * std::uint64_t(t->height) *
                              pk::kImageTexelBytes;  // < 2^64: int × int × 4
  if (t->srgba8.size() != bytes) {
    return core::Status::invalid(who + ": " + image + " holds " + std::to_string(t->srgba8.size()) +
                                 " bytes for " + std::to_string(t->width) + "x" +
                                 std::to_string(t->height) + " RGBA8 texels (expected " +
                                 std::to_string(bytes) + ")");
  }
  if (o.texcoords.size() != o.positions.size()) {
    return core::Status::invalid(who + ": " + std::to_string(o.texcoords.size()) +
                                 " texture coordinates for " + std::to_string(o.positions.size()) +
                                 " positions");
  }
  for (std::size_t v = 0; v < o.texcoords.size(); ++v) {
    if (!std::isfinite(o.texcoords[v].x) || !std::isfinite(o.texcoords[v].y)) {
      return core::Status::invalid(who + ": texture coordinate of vertex " + std::to_string(v) +
                                   " is not finite");
    }
  }
  return core::Status::ok();
}

nlohmann::json appendMaterial(const PackObject& o, MaterialStorage& storage,
                              std::vector<ChunkSpec>& chunks) {
  const SurfaceMaterial& m = o.material;
  const runtime::PackMaterial p = packMaterialOf(m);
  std::string& r = storage.records.emplace_back(pk::kMatlSize, '\0');
  put32(r, pk::kMatlLayout, pk::kMatlLayoutVersion);
  put32(r, pk::kMatlFlags, p.doubleSided ? pk::kMatlFlagDoubleSided : 0u);
  put32(r, pk::kMatlAlphaMode, static_cast<std::uint32_t>(p.alphaMode));
  putFloat(r, pk::kMatlAlphaCutoff, p.alphaCutoff);
  for (int c = 0; c < 4; ++c) putFloat(r, pk::kMatlBaseColorFactor + 4 * c, p.baseColorFactor[c]);
  putFloat(r, pk::kMatlTransmission, p.transmission);
  put32(r, pk::kMatlTexcoordsChunk, pk::kNoChunk);
  put32(r, pk::kMatlImageChunk, pk::kNoChunk);
  chunks.push_back({pk::kChunkMaterial, pk::ElementType::kBytes, 1, r.data(), r.size()});
  nlohmann::json json = {
      {"doubleSided", p.doubleSided},
      {"alphaMode", alphaModeName(m.alphaMode)},
      {"alphaCutoff", p.alphaCutoff},
      {"baseColorFactor",
       {p.baseColorFactor[0], p.baseColorFactor[1], p.baseColorFactor[2], p.baseColorFactor[3]}},
      {"transmission", p.transmission}};
  const Texture* t = m.baseColorTexture.get();
  if (!t) return json;

  put32(r, pk::kMatlTexcoordsChunk, static_cast<std::uint32_t>(chunks.size()));
  chunks.push_back({pk::kChunkTexcoords, pk::ElementType::kFloat32,
                    static_cast<std::uint32_t>(o.texcoords.size()), o.texcoords.data(),
                    o.texcoords.size() * sizeof(glm::vec2)});
  auto [it, added] = storage.images.emplace(t, static_cast<std::uint32_t>(chunks.size()));
  if (added) {
    std::string& h = storage.imageHeaders.emplace_back(pk::kImgeHeaderSize, '\0');
    put32(h, pk::kImgeWidth, static_cast<std::uint32_t>(t->width));
    put32(h, pk::kImgeHeight, static_cast<std::uint32_t>(t->height));
    put32(h, pk::kImgeFormat, pk::kImageFormatSrgba8);
    put32(h, pk::kImgeReserved, 0);
    chunks.push_back({pk::kChunkImage, pk::ElementType::kBytes, 1, t->srgba8.data(),
                      t->srgba8.size(), h.data(), h.size()});
  }
  put32(r, pk::kMatlImageChunk, it->second);
  json["texture"] = {{"width", t->width}, {"height", t->height}, {"imageChunk", it->second}};
  return json;
}

}  // namespace penumbra::bake::pack_chunks
