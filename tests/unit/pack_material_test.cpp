// Format 1.3 chunks of the .pnb pack: surface materials (MATL), base-colour texture coordinates
// (VTEX) and images (IMGE). Exact round trips of a hand-made textured object (a 3×2 texture), the
// byte offsets of docs/PACK_FORMAT.md read by hand, an image shared by two objects written once,
// packs without materials unchanged (pinned bytes of the 1.0 writer), writer validation, one
// corrupt pack per reader check (bytes patched at the documented offsets, checksums re-fixed by
// zlib so that the check itself, not a CRC, has to catch it) and random mutations that must never
// crash.
#include <penumbra/bake/pack_writer.h>
#include <penumbra/bake/scene_mesh.h>
#include <penumbra/runtime/pack.h>

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "pack_bytes.h"

namespace {

namespace core = penumbra::core;
using penumbra::bake::AlphaMode;
using penumbra::bake::MeshObject;
using penumbra::bake::PackBuilder;
using penumbra::bake::PackObject;
using penumbra::bake::Texture;
using penumbra::runtime::PackAlphaMode;
using penumbra::runtime::PackImage;
using penumbra::runtime::PackMaterial;
using penumbra::runtime::PackObjectInfo;
using penumbra::runtime::PackOptions;
using penumbra::runtime::PackView;
using penumbra::runtime::TransferStorage;

constexpr std::uint32_t kNone = 0xFFFFFFFFu;
const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

using penumbra::test::tag;
using penumbra::test::zlibCrc;
using Bytes = penumbra::test::PackBytes;

// 64-byte aligned bytes that outlive the views parsed from them.
struct Aligned {
  explicit Aligned(const std::string& s) : storage(s.size() / 8 + 9) {
    p = reinterpret_cast<unsigned char*>(storage.data());
    p += (64 - reinterpret_cast<std::uintptr_t>(p) % 64) % 64;
    std::memcpy(p, s.data(), s.size());
    n = s.size();
  }
  std::vector<std::uint64_t> storage;
  unsigned char* p;
  std::size_t n;
};

core::Status parseStatus(const std::string& s, const PackOptions& opts = {}) {
  Aligned a(s);
  return PackView::parse(a.p, a.n, "t.pnb", opts).status();
}

#define EXPECT_REJECTED(bytes, needle)                                                   \
  do {                                                                                   \
    const core::Status st_ = parseStatus(bytes);                                         \
    EXPECT_FALSE(st_.isOk()) << "accepted, expected: " << (needle);                      \
    EXPECT_EQ(st_.errorClass(), core::ErrorClass::kInvalidInput) << st_.message();       \
    EXPECT_NE(st_.message().find(needle), std::string::npos) << st_.message();           \
    EXPECT_EQ(st_.message().rfind("pack t.pnb: ", 0), 0u) << st_.message();              \
    EXPECT_NE(st_.message().find("; file corrupt"), std::string::npos) << st_.message(); \
  } while (0)

// ---- Fixtures ---------------------------------------------------------------------------------

// 3×2 RGBA8, every byte distinct: texel (x, y) starts at 4·(3y + x).
std::shared_ptr<Texture> texture3x2(const std::string& name = "checker.png") {
  auto t = std::make_shared<Texture>();
  t->name = name;
  t->width = 3;
  t->height = 2;
  for (int k = 0; k < 24; ++k) t->srgba8.push_back(static_cast<std::uint8_t>(7 + 10 * k));
  return t;
}

// A unit quad in z = 0 (4 vertices, 2 triangles), no transfer.
PackObject quad(const std::string& name) {
  PackObject o;
  o.name = name;
  o.albedo = {0.25f, 0.5f, 0.75f};
  o.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  o.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  o.indices = {0, 1, 2, 0, 2, 3};
  return o;
}

// Every material field away from its default; texture coordinates outside [0, 1] too (REPEAT).
PackObject texturedQuad(const std::string& name, std::shared_ptr<const Texture> texture) {
  PackObject o = quad(name);
  o.albedoInTransfer = false;
  o.material.doubleSided = false;
  o.material.alphaMode = AlphaMode::kMask;
  o.material.alphaCutoff = 0.375f;
  o.material.baseColorFactor = {0.25f, 0.5f, 0.75f, 0.875f};
  o.material.transmission = 0.125f;
  o.material.baseColorTexture = std::move(texture);
  o.texcoords = {{0.0f, 0.0f}, {1.0f, 0.0f}, {1.25f, -0.5f}, {-2.0f, 3.75f}};
  return o;
}

// BLEND, double-sided, no texture.
PackObject blendQuad(const std::string& name) {
  PackObject o = quad(name);
  o.material.alphaMode = AlphaMode::kBlend;
  o.material.baseColorFactor = {1.0f, 1.0f, 1.0f, 0.5f};
  return o;
}

std::string serialize(const std::vector<PackObject>& objects) {
  PackBuilder b;
  for (const PackObject& o : objects) {
    const core::Status s = b.addObject(o);
    EXPECT_TRUE(s.isOk()) << s.message();
  }
  auto bytes = b.serialize();
  EXPECT_TRUE(bytes.hasValue()) << bytes.status().message();
  return bytes.hasValue() ? *bytes : std::string();
}

// Objects "tex" (VPOS VNRM INDX = chunks 3..5, MATL 6, VTEX 7, IMGE 8), "blend" (9..11, MATL 12)
// and "plain" (13..15, no material).
Bytes materialPack() {
  return {serialize({texturedQuad("tex", texture3x2()), blendQuad("blend"), quad("plain")})};
}

constexpr std::uint32_t kTexMatl = 6, kTexVtex = 7, kTexImge = 8, kBlendMatl = 12;

void expectMaterial(const PackMaterial& got, const penumbra::bake::SurfaceMaterial& want) {
  EXPECT_EQ(got.doubleSided, want.doubleSided);
  EXPECT_EQ(static_cast<int>(got.alphaMode), static_cast<int>(want.alphaMode));
  EXPECT_EQ(got.alphaCutoff, want.alphaCutoff);
  for (int c = 0; c < 4; ++c) EXPECT_EQ(got.baseColorFactor[c], want.baseColorFactor[c]) << c;
  EXPECT_EQ(got.transmission, want.transmission);
}

// ---- Round trips ------------------------------------------------------------------------------

TEST(PackMaterial, RoundTripEveryField) {
  const std::shared_ptr<Texture> texture = texture3x2();
  const PackObject tex = texturedQuad("tex", texture), blend = blendQuad("blend");
  const Bytes b{serialize({tex, blend, quad("plain")})};
  Aligned a(b.s);
  auto v = PackView::parse(a.p, a.n, "material.pnb");
  ASSERT_TRUE(v.hasValue()) << v.status().message();
  EXPECT_EQ(v->versionMajor(), 1u);
  EXPECT_EQ(v->versionMinor(), 3u);
  ASSERT_EQ(v->objectCount(), 3u);

  const PackObjectInfo& t = v->object(0);
  EXPECT_EQ(t.name, "tex");
  EXPECT_FALSE(t.albedoInTransfer);
  EXPECT_EQ(t.albedo[1], 0.5f);
  expectMaterial(t.material, tex.material);
  EXPECT_EQ(t.material.alphaMode, PackAlphaMode::kMask);
  ASSERT_TRUE(t.hasTexture);
  const auto uv = v->texcoords(0);
  ASSERT_EQ(uv.size(), 8u);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(uv[2 * k], tex.texcoords[k].x) << k;
    EXPECT_EQ(uv[2 * k + 1], tex.texcoords[k].y) << k;
  }
  const PackImage image = v->baseColorImage(0);
  EXPECT_EQ(image.width, 3u);
  EXPECT_EQ(image.height, 2u);
  ASSERT_EQ(image.srgba8.size(), 24u);
  for (std::size_t k = 0; k < 24; ++k) EXPECT_EQ(image.srgba8[k], texture->srgba8[k]) << k;
  // Texel (x = 2, y = 1): row 1 (the bottom row of a 2-row image), alpha last.
  EXPECT_EQ(image.srgba8[4 * (3 * 1 + 2) + 3], texture->srgba8[23]);
  // Texels start 16 bytes into a 64-byte aligned chunk.
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(image.srgba8.data()) % 16, 0u);

  const PackObjectInfo& bl = v->object(1);
  expectMaterial(bl.material, blend.material);
  EXPECT_EQ(bl.material.alphaMode, PackAlphaMode::kBlend);
  EXPECT_FALSE(bl.hasTexture);
  EXPECT_TRUE(v->texcoords(1).empty());
  EXPECT_EQ(v->baseColorImage(1).width, 0u);
  EXPECT_TRUE(v->baseColorImage(1).srgba8.empty());

  const PackObjectInfo& p = v->object(2);
  const PackMaterial defaults;
  EXPECT_TRUE(p.material.doubleSided);
  EXPECT_EQ(p.material.alphaMode, PackAlphaMode::kOpaque);
  EXPECT_EQ(p.material.alphaCutoff, defaults.alphaCutoff);
  for (int c = 0; c < 4; ++c) EXPECT_EQ(p.material.baseColorFactor[c], 1.0f);
  EXPECT_EQ(p.material.transmission, 0.0f);
  EXPECT_FALSE(p.hasTexture);
  EXPECT_TRUE(v->texcoords(2).empty());

  const std::string_view meta = v->metadataJson();
  EXPECT_NE(meta.find("\"version\": \"1.3\""), std::string::npos) << meta;
  EXPECT_NE(meta.find("\"alphaMode\": \"MASK\""), std::string::npos) << meta;
  EXPECT_NE(meta.find("\"alphaMode\": \"BLEND\""), std::string::npos) << meta;
  EXPECT_NE(meta.find("\"imageChunk\": 8"), std::string::npos) << meta;
}

TEST(PackMaterial, PackObjectOfCopiesMaterialAndTexcoords) {
  MeshObject m;
  m.name = "mesh";
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  m.indices = {0, 1, 2};
  m.material.doubleSided = false;
  m.material.alphaMode = AlphaMode::kBlend;
  m.material.baseColorFactor = {0.5f, 0.25f, 0.125f, 0.75f};
  m.material.transmission = 0.5f;
  m.material.baseColorTexture = texture3x2();
  m.texcoords = {{0, 0}, {1, 0}, {0, 1}};
  const PackObject o = penumbra::bake::packObjectOf(m);
  EXPECT_EQ(o.material.baseColorTexture, m.material.baseColorTexture);
  EXPECT_EQ(o.texcoords, m.texcoords);
  const Bytes b{serialize({o})};
  Aligned a(b.s);
  auto v = PackView::parse(a.p, a.n);
  ASSERT_TRUE(v.hasValue()) << v.status().message();
  expectMaterial(v->object(0).material, m.material);
  EXPECT_TRUE(v->object(0).hasTexture);
  EXPECT_EQ(v->texcoords(0)[5], 1.0f);
}

TEST(PackMaterial, LayoutMatchesTheDocumentedOffsets) {
  const Bytes b = materialPack();
  EXPECT_EQ(b.u32(12), 3u);  // minor version
  ASSERT_EQ(b.count(), 16u);
  const char* order[16] = {"META", "STRS", "OBJS", "VPOS", "VNRM", "INDX", "MATL", "VTEX",
                           "IMGE", "VPOS", "VNRM", "INDX", "MATL", "VPOS", "VNRM", "INDX"};
  for (std::uint32_t i = 0; i < 16; ++i) EXPECT_EQ(b.s.substr(b.entry(i), 4), order[i]) << i;
  // Object records: flag bit 2 and the MATL index at +192, the rest of the record zero.
  EXPECT_EQ(b.u32(b.record(0) + 28) & 4u, 4u);
  EXPECT_EQ(b.u32(b.record(0) + 192), kTexMatl);
  EXPECT_EQ(b.u32(b.record(1) + 28) & 4u, 4u);
  EXPECT_EQ(b.u32(b.record(1) + 192), kBlendMatl);
  EXPECT_EQ(b.u32(b.record(2) + 28) & 4u, 0u);
  EXPECT_EQ(b.u32(b.record(2) + 192), 0u);
  for (std::uint32_t o = 0; o < 3; ++o) {
    for (std::size_t k = 196; k < 256; ++k) EXPECT_EQ(b.s[b.record(o) + k], 0) << o << " " << k;
  }
  // MATL of "tex": bytes, count 1, 64 bytes.
  EXPECT_EQ(b.u32(b.entry(kTexMatl) + 4), 0u);
  EXPECT_EQ(b.size(kTexMatl), 64u);
  EXPECT_EQ(b.u32(b.entry(kTexMatl) + 28), 1u);
  const std::size_t m = b.payload(kTexMatl);
  EXPECT_EQ(b.u32(m + 0), 1u);  // layout version
  EXPECT_EQ(b.u32(m + 4), 0u);  // flags: single-sided
  EXPECT_EQ(b.u32(m + 8), 1u);  // MASK
  EXPECT_EQ(b.f32(m + 12), 0.375f);
  EXPECT_EQ(b.f32(m + 16), 0.25f);
  EXPECT_EQ(b.f32(m + 20), 0.5f);
  EXPECT_EQ(b.f32(m + 24), 0.75f);
  EXPECT_EQ(b.f32(m + 28), 0.875f);
  EXPECT_EQ(b.f32(m + 32), 0.125f);
  EXPECT_EQ(b.u32(m + 36), kTexVtex);
  EXPECT_EQ(b.u32(m + 40), kTexImge);
  for (std::size_t k = 44; k < 64; ++k) EXPECT_EQ(b.s[m + k], 0) << "reserved byte " << k;
  // MATL of "blend": double-sided, BLEND, the default cutoff, no texture.
  const std::size_t n = b.payload(kBlendMatl);
  EXPECT_EQ(b.u32(n + 4), 1u);
  EXPECT_EQ(b.u32(n + 8), 2u);
  EXPECT_EQ(b.f32(n + 12), 0.5f);
  EXPECT_EQ(b.f32(n + 28), 0.5f);
  EXPECT_EQ(b.f32(n + 32), 0.0f);
  EXPECT_EQ(b.u32(n + 36), kNone);
  EXPECT_EQ(b.u32(n + 40), kNone);
  // VTEX: float32, count 4 vertices, 8 bytes each, u v per vertex.
  EXPECT_EQ(b.u32(b.entry(kTexVtex) + 4), 1u);
  EXPECT_EQ(b.u32(b.entry(kTexVtex) + 28), 4u);
  EXPECT_EQ(b.size(kTexVtex), 32u);
  EXPECT_EQ(b.f32(b.payload(kTexVtex) + 8 * 2 + 0), 1.25f);
  EXPECT_EQ(b.f32(b.payload(kTexVtex) + 8 * 3 + 4), 3.75f);
  // IMGE: bytes, count 1, 16-byte header (width, height, format 0, reserved 0) + 3·2·4 texels.
  EXPECT_EQ(b.u32(b.entry(kTexImge) + 4), 0u);
  EXPECT_EQ(b.u32(b.entry(kTexImge) + 28), 1u);
  EXPECT_EQ(b.size(kTexImge), 16u + 24u);
  const std::size_t g = b.payload(kTexImge);
  EXPECT_EQ(b.u32(g + 0), 3u);
  EXPECT_EQ(b.u32(g + 4), 2u);
  EXPECT_EQ(b.u32(g + 8), 0u);
  EXPECT_EQ(b.u32(g + 12), 0u);
  const std::shared_ptr<Texture> t = texture3x2();
  EXPECT_EQ(b.s.substr(g + 16, 24), std::string(t->srgba8.begin(), t->srgba8.end()));
  Bytes fixed = b;
  fixed.fixCrcs();
  EXPECT_EQ(fixed.s, b.s) << "the IMGE checksum covers its header and texels";
}

TEST(PackMaterial, SharedImageIsWrittenOnce) {
  const std::shared_ptr<Texture> shared = texture3x2();
  PackObject a = texturedQuad("a", shared);
  PackObject b = texturedQuad("b", shared);
  b.texcoords[0] = {0.5f, 0.5f};
  PackObject c = texturedQuad("c", texture3x2("copy.png"));  // same texels, another Texture
  const Bytes one{serialize({a, b})};
  EXPECT_EQ(one.chunksOf(tag("IMGE")), 1u);
  EXPECT_EQ(one.chunksOf(tag("VTEX")), 2u);
  EXPECT_EQ(one.chunksOf(tag("MATL")), 2u);
  const std::size_t ma = one.payload(one.u32(one.record(0) + 192));
  const std::size_t mb = one.payload(one.u32(one.record(1) + 192));
  EXPECT_EQ(one.u32(ma + 40), one.u32(mb + 40));
  EXPECT_NE(one.u32(ma + 36), one.u32(mb + 36));
  {
    Aligned buf(one.s);
    auto v = PackView::parse(buf.p, buf.n);
    ASSERT_TRUE(v.hasValue()) << v.status().message();
    EXPECT_EQ(v->baseColorImage(0).srgba8.data(), v->baseColorImage(1).srgba8.data());
    EXPECT_EQ(v->texcoords(1)[0], 0.5f);
    EXPECT_EQ(v->texcoords(0)[0], 0.0f);
  }
  const Bytes two{serialize({a, c, b})};
  EXPECT_EQ(two.chunksOf(tag("IMGE")), 2u);
  {
    Aligned buf(two.s);
    auto v = PackView::parse(buf.p, buf.n);
    ASSERT_TRUE(v.hasValue()) << v.status().message();
    EXPECT_NE(v->baseColorImage(0).srgba8.data(), v->baseColorImage(1).srgba8.data());
    EXPECT_EQ(v->baseColorImage(0).srgba8.data(), v->baseColorImage(2).srgba8.data());
  }
  // The reader also takes two records sharing one VTEX (instancing: the counts agree).
  Bytes inst = one;
  inst.set32(mb + 36, inst.u32(ma + 36));
  inst.fixCrcs();
  Aligned buf(inst.s);
  auto v = PackView::parse(buf.p, buf.n);
  ASSERT_TRUE(v.hasValue()) << v.status().message();
  EXPECT_EQ(v->texcoords(0).data(), v->texcoords(1).data());
}

// As pack_roundtrip_test's fixed pack, whose bytes the 1.0 writer produced (3184 bytes, zlib CRC
// 0x8c57ea04), now with default materials, one with a changed alpha cutoff (meaningless when
// opaque): nothing of 1.3 may appear.
PackObject fixedTetrahedron(const std::string& name, std::uint32_t order, std::uint32_t channels,
                            TransferStorage storage) {
  PackObject o;
  o.name = name;
  o.worldFromObject[3] = glm::dvec4(0.5, -1.25, 2.0, 1.0);
  o.albedo = {0.75f, 0.5f, 0.25f};
  o.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  o.normals = {{-0.5f, -0.5f, -0.5f}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  o.indices = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  o.transferOrder = order;
  o.transferChannels = channels;
  o.transferStorage = storage;
  o.transfer.resize(order ? o.positions.size() * order * order * channels : 0);
  for (std::size_t i = 0; i < o.transfer.size(); ++i) {
    o.transfer[i] = static_cast<float>(i % 37) / 64.0f - 0.25f;
  }
  return o;
}

TEST(PackMaterial, PacksWithoutMaterialsAreByteIdenticalToEarlierWriters) {
  PackBuilder b;
  PackObject mono = fixedTetrahedron("mono", 2, 1, TransferStorage::kFloat32);
  mono.material.alphaCutoff = 0.25f;
  ASSERT_TRUE(b.addObject(mono).isOk());
  ASSERT_TRUE(b.addObject(fixedTetrahedron("rgb-half", 3, 3, TransferStorage::kFloat16)).isOk());
  PackObject mesh = fixedTetrahedron("mesh", 0, 0, TransferStorage::kFloat32);
  mesh.material = penumbra::bake::SurfaceMaterial{};
  ASSERT_TRUE(b.addObject(mesh).isOk());
  ASSERT_TRUE(b.setMetadataJson(R"({"tool": "golden", "settings": {"order": 3}})").isOk());
  const auto bytes = b.serialize();
  ASSERT_TRUE(bytes.hasValue()) << bytes.status().message();
  const Bytes p{*bytes};
  EXPECT_EQ(p.u32(12), 0u);  // still 1.0
  EXPECT_EQ(p.s.size(), 3184u);
  EXPECT_EQ(zlibCrc(p.s.data(), p.s.size()), 0x8c57ea04u);
  EXPECT_EQ(p.chunksOf(tag("MATL")), 0u);
  Aligned a(p.s);
  auto v = PackView::parse(a.p, a.n);
  ASSERT_TRUE(v.hasValue()) << v.status().message();
  EXPECT_EQ(v->object(0).material.alphaCutoff, 0.5f);  // not written: the reader's default
  EXPECT_FALSE(v->object(0).hasTexture);
}

// ---- Writer validation ------------------------------------------------------------------------

TEST(PackMaterial, WriterValidates) {
  const auto expectInvalid = [](const PackObject& o, const std::string& needle) {
    PackBuilder b;
    const core::Status s = b.addObject(o);
    ASSERT_FALSE(s.isOk()) << needle;
    EXPECT_EQ(s.errorClass(), core::ErrorClass::kInvalidInput);
    EXPECT_NE(s.message().find("pack object 'tex'"), std::string::npos) << s.message();
    EXPECT_NE(s.message().find(needle), std::string::npos) << s.message();
  };
  const PackObject good = texturedQuad("tex", texture3x2());
  {
    PackObject o = good;
    o.material.baseColorFactor[1] = 1.5f;
    expectInvalid(o, "'s material has baseColorFactor[1] 1.500000, outside [0, 1]");
  }
  {
    PackObject o = good;
    o.material.baseColorFactor[3] = kNaN;
    expectInvalid(o, "baseColorFactor[3]");
  }
  {
    PackObject o = good;
    o.material.transmission = -0.25f;
    expectInvalid(o, "has transmission -0.250000, outside [0, 1]");
  }
  {
    PackObject o = good;
    o.material.alphaCutoff = -1.0f;
    expectInvalid(o, "has alpha cutoff -1.000000, expected finite and >= 0");
  }
  {
    PackObject o = good;
    o.material.alphaCutoff = kInf;
    expectInvalid(o, "has alpha cutoff inf");
  }
  {
    auto t = texture3x2();
    t->height = 0;
    t->srgba8.clear();
    expectInvalid(texturedQuad("tex", t), "base-colour texture 'checker.png' is 3x0 texels");
  }
  {
    auto t = texture3x2();
    t->srgba8.pop_back();
    expectInvalid(texturedQuad("tex", t), "holds 23 bytes for 3x2 RGBA8 texels (expected 24)");
  }
  {
    PackObject o = good;
    o.texcoords.pop_back();
    expectInvalid(o, "3 texture coordinates for 4 positions");
  }
  {
    PackObject o = good;
    o.texcoords[2].y = kNaN;
    expectInvalid(o, "texture coordinate of vertex 2 is not finite");
  }
  {
    PackObject o = good;
    o.material.baseColorTexture.reset();
    expectInvalid(o, "4 texture coordinates without a base-colour texture");
  }
  // The boundaries are accepted.
  PackObject edge = good;
  edge.material.baseColorFactor = {0.0f, 1.0f, 0.0f, 1.0f};
  edge.material.transmission = 1.0f;
  edge.material.alphaCutoff = 0.0f;
  PackBuilder b;
  EXPECT_TRUE(b.addObject(edge).isOk());
}

// ---- Corrupt packs ----------------------------------------------------------------------------

TEST(PackMaterialCorrupt, IntactPackParses) {
  const Bytes b = materialPack();
  EXPECT_TRUE(parseStatus(b.s).isOk()) << parseStatus(b.s).message();
  ASSERT_EQ(b.u32(b.entry(kTexMatl)), tag("MATL"));
  ASSERT_EQ(b.u32(b.entry(kTexVtex)), tag("VTEX"));
  ASSERT_EQ(b.u32(b.entry(kTexImge)), tag("IMGE"));
  ASSERT_EQ(b.u32(b.entry(kBlendMatl)), tag("MATL"));
}

TEST(PackMaterialCorrupt, ObjectRecord) {
  const Bytes good = materialPack();
  const auto patched = [&](std::uint32_t object, std::size_t off, std::uint32_t v) {
    Bytes b = good;
    b.set32(b.record(object) + off, v);
    b.fixCrcs();
    return b.s;
  };
  EXPECT_REJECTED(patched(0, 192, 99), "object 'tex' refers to chunk 99 for its MATL but the pack");
  EXPECT_REJECTED(patched(0, 192, 3),
                  "object 'tex' refers to chunk 3 for its MATL but that chunk "
                  "is VPOS");
  EXPECT_REJECTED(patched(2, 192, kBlendMatl),
                  "object 'plain' names chunk 12 for a material but its record's material flag is "
                  "clear");
  EXPECT_REJECTED(patched(0, 28, good.u32(good.record(0) + 28) & ~4u),
                  "object 'tex' names chunk 6 for a material but its record's material flag");
  // Without its flag and word an object just has no material (what a 1.2 reader sees).
  const Bytes cleared{patched(0, 28, good.u32(good.record(0) + 28) & ~4u)};
  Bytes none = cleared;
  none.set32(none.record(0) + 192, 0);
  none.fixCrcs();
  Aligned a(none.s);
  auto v = PackView::parse(a.p, a.n);
  ASSERT_TRUE(v.hasValue()) << v.status().message();
  EXPECT_FALSE(v->object(0).hasTexture);
  EXPECT_TRUE(v->object(0).material.doubleSided);
}

TEST(PackMaterialCorrupt, MaterialRecord) {
  const Bytes good = materialPack();
  const std::size_t m = good.payload(kTexMatl);
  const auto patched = [&](std::size_t off, std::uint32_t v) {
    Bytes b = good;
    b.set32(m + off, v);
    b.fixCrcs();
    return b.s;
  };
  const auto patchedF = [&](std::size_t off, float v) {
    Bytes b = good;
    b.setF32(m + off, v);
    b.fixCrcs();
    return b.s;
  };
  EXPECT_REJECTED(patched(0, 2), "object 'tex''s material has layout version 2, expected 1");
  EXPECT_REJECTED(patched(4, 3), "object 'tex''s material has flags 0x00000003 (only bit 0");
  EXPECT_REJECTED(patched(4, 0x80000000u), "has flags 0x80000000");
  EXPECT_REJECTED(patched(8, 3),
                  "object 'tex''s material has alpha mode 3, expected 0 (OPAQUE), 1 (MASK) or 2 "
                  "(BLEND)");
  EXPECT_REJECTED(patchedF(12, -1.0f), "has alpha cutoff -1.000000, expected finite and >= 0");
  EXPECT_REJECTED(patchedF(12, kNaN), "has alpha cutoff nan");
  EXPECT_REJECTED(patchedF(12, kInf), "has alpha cutoff inf");
  EXPECT_REJECTED(patchedF(16 + 8, 1.5f), "has baseColorFactor[2] 1.500000, outside [0, 1]");
  EXPECT_REJECTED(patchedF(16 + 0, -0.5f), "has baseColorFactor[0] -0.500000");
  EXPECT_REJECTED(patchedF(16 + 12, kNaN), "has baseColorFactor[3] nan");
  EXPECT_REJECTED(patchedF(32, 2.0f), "has transmission 2.000000, outside [0, 1]");
  EXPECT_REJECTED(patchedF(32, -kInf), "has transmission -inf");
  EXPECT_REJECTED(patched(36, kNone),
                  "object 'tex''s material names an IMGE chunk without a VTEX (a texture needs "
                  "both)");
  EXPECT_REJECTED(patched(40, kNone), "names a VTEX chunk without an IMGE");
  EXPECT_REJECTED(patched(36, 99),
                  "object 'tex' refers to chunk 99 for its VTEX but the pack has "
                  "16 chunks");
  EXPECT_REJECTED(patched(36, kTexImge), "for its VTEX but that chunk is IMGE");
  EXPECT_REJECTED(patched(40, kTexVtex), "for its IMGE but that chunk is VTEX");
  EXPECT_REJECTED(patched(40, kBlendMatl), "for its IMGE but that chunk is MATL");
  for (std::size_t off : {44, 52, 60}) {
    EXPECT_REJECTED(patched(off, 1), "object 'tex''s material has non-zero reserved bytes");
  }
  // The untextured record: a texture index appearing alone.
  Bytes b = good;
  b.set32(b.payload(kBlendMatl) + 36, kTexVtex);
  b.fixCrcs();
  EXPECT_REJECTED(b.s, "object 'blend''s material names a VTEX chunk without an IMGE");
}

TEST(PackMaterialCorrupt, ChunkTableEntries) {
  const Bytes good = materialPack();
  const auto entry = [&](std::uint32_t chunk, std::size_t off, std::uint32_t v) {
    Bytes b = good;
    b.set32(b.entry(chunk) + off, v);
    b.fixCrcs();
    return b.s;
  };
  EXPECT_REJECTED(entry(kTexMatl, 4, 1), "chunk 6 (MATL) has element type 1, expected 0 (bytes)");
  EXPECT_REJECTED(entry(kTexMatl, 28, 2),
                  "chunk 6 (MATL) holds 64 bytes, count 2 (expected one 64-byte record)");
  {
    Bytes b = good;  // 60 bytes: the cut-off reserved word becomes (zero) padding
    b.set64(b.entry(kTexMatl) + 16, 60);
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "chunk 6 (MATL) holds 60 bytes, count 1");
  }
  EXPECT_REJECTED(entry(kTexVtex, 4, 0), "chunk 7 (VTEX) has element type 0, expected 1 (float32)");
  EXPECT_REJECTED(entry(kTexVtex, 28, 5),
                  "chunk 7 (VTEX) holds 32 bytes for 5 elements of 8 bytes");
  // 8·count wraps to 32 in 32 bits, not in 64.
  EXPECT_REJECTED(entry(kTexVtex, 28, 0x20000004u), "holds 32 bytes for 536870916 elements");
  {
    Bytes b = good;  // a consistent VTEX of 3 vertices for a 4-vertex object
    b.set32(b.entry(kTexVtex) + 28, 3);
    b.set64(b.entry(kTexVtex) + 16, 24);
    std::memset(&b.s[b.payload(kTexVtex) + 24], 0, 8);
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "object 'tex' has 4 vertices but its VTEX chunk holds 3");
  }
  EXPECT_REJECTED(entry(kTexImge, 4, 3), "chunk 8 (IMGE) has element type 3, expected 0 (bytes)");
  EXPECT_REJECTED(entry(kTexImge, 28, 0),
                  "chunk 8 (IMGE) holds 40 bytes, count 0 (expected one image of at least a "
                  "16-byte header)");
  {
    Bytes b = good;
    b.set64(b.entry(kTexImge) + 16, 12);
    std::memset(&b.s[b.payload(kTexImge) + 12], 0, 28);
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "chunk 8 (IMGE) holds 12 bytes, count 1");
  }
}

TEST(PackMaterialCorrupt, ImageHeaderAndSize) {
  const Bytes good = materialPack();
  const std::size_t g = good.payload(kTexImge);
  const auto header = [&](std::uint32_t w, std::uint32_t h, std::uint32_t format,
                          std::uint32_t reserved) {
    Bytes b = good;
    b.set32(g + 0, w);
    b.set32(g + 4, h);
    b.set32(g + 8, format);
    b.set32(g + 12, reserved);
    b.fixCrcs();
    return b.s;
  };
  EXPECT_REJECTED(header(0, 2, 0, 0),
                  "object 'tex''s material's image is 0x2 texels (expected at least 1x1)");
  EXPECT_REJECTED(header(3, 0, 0, 0), "image is 3x0 texels (expected at least 1x1)");
  EXPECT_REJECTED(header(3, 2, 1, 0),
                  "object 'tex''s material's image has format 1, expected 0 (RGBA8, sRGB colour, "
                  "linear alpha)");
  EXPECT_REJECTED(header(3, 2, 0, 7), "image has a non-zero reserved header word");
  EXPECT_REJECTED(header(4, 2, 0, 0),
                  "image is 4x2 texels but its IMGE chunk holds 40 bytes (expected 16 + width × "
                  "height × 4)");
  EXPECT_REJECTED(header(1, 1, 0, 0), "image is 1x1 texels but its IMGE chunk holds 40 bytes");
  // 16 + 4·2·(2^29 + 3) = 40 in 32-bit arithmetic.
  EXPECT_REJECTED(header(2, 536870915u, 0, 0), "image is 2x536870915 texels but its IMGE chunk");
  {
    // 16 + 4·2^31·2^31 = 16 in 64-bit arithmetic: a header-only IMGE must still be refused.
    Bytes b{header(0x80000000u, 0x80000000u, 0, 0)};
    b.set64(b.entry(kTexImge) + 16, 16);
    std::memset(&b.s[g + 16], 0, 24);
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "image is 2147483648x2147483648 texels but its IMGE chunk holds 16 bytes");
  }
  // The same 6 texels as 2×3 or 6×1 are a valid (if differently shaped) image.
  EXPECT_TRUE(parseStatus(header(2, 3, 0, 0)).isOk());
  EXPECT_TRUE(parseStatus(header(6, 1, 0, 0)).isOk());
}

TEST(PackMaterialCorrupt, TexcoordsAndChecksums) {
  const Bytes good = materialPack();
  {
    Bytes b = good;
    b.setF32(b.payload(kTexVtex) + 8 * 1 + 4, kNaN);
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "object 'tex': texture coordinate of vertex 1 is not finite");
    b.setF32(b.payload(kTexVtex) + 8 * 1 + 4, 0.0f);
    b.setF32(b.payload(kTexVtex) + 8 * 3, -kInf);
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "texture coordinate of vertex 3 is not finite");
  }
  for (std::uint32_t chunk : {kTexMatl, kTexVtex, kTexImge}) {
    Bytes b = good;
    b.s[b.payload(chunk) + 17] ^= 0x01;
    const std::string label = "chunk " + std::to_string(chunk) + " (" +
                              b.s.substr(b.entry(chunk), 4) + " of object 'tex') has checksum 0x";
    EXPECT_REJECTED(b.s, label);
  }
  // Without payload checksums a changed texel is a valid image.
  Bytes b = good;
  b.s[b.payload(kTexImge) + 20] ^= 0x40;
  PackOptions noCrc;
  noCrc.verifyPayloadChecksums = false;
  EXPECT_TRUE(parseStatus(b.s, noCrc).isOk());
}

// Reads everything an accepted view hands out, as a game would.
std::size_t touch(const PackView& v) {
  std::size_t sum = 0;
  for (std::size_t i = 0; i < v.objectCount(); ++i) {
    const PackObjectInfo& o = v.object(i);
    sum += static_cast<std::size_t>(o.material.alphaMode) + o.material.doubleSided;
    for (float x : v.texcoords(i)) sum += std::isfinite(x) ? 1 : 1000;
    const PackImage image = v.baseColorImage(i);
    if (o.hasTexture) {
      EXPECT_EQ(image.srgba8.size(), std::size_t{image.width} * image.height * 4);
      EXPECT_EQ(v.texcoords(i).size(), 2 * std::size_t{o.vertexCount});
    }
    for (std::uint8_t c : image.srgba8) sum += c;
  }
  return sum;
}

TEST(PackMaterialCorrupt, RandomMutationsNeverCrash) {
  const std::string real = materialPack().s;
  {
    Aligned a(real);
    auto v = PackView::parse(a.p, a.n);
    ASSERT_TRUE(v.hasValue()) << v.status().message();
    EXPECT_GT(touch(*v), 0u);
  }
  // Mutations aimed at the 1.3 bytes (records' words at 188..196, MATL, VTEX, IMGE) half the time.
  const Bytes ref{real};
  const std::size_t targets[] = {ref.record(0) + 188,   ref.record(2) + 188,
                                 ref.payload(kTexMatl), ref.payload(kBlendMatl),
                                 ref.payload(kTexVtex), ref.payload(kTexImge)};
  std::mt19937_64 rng(13);
  int flipped = 0, flippedAccepted = 0, fixed = 0, fixedAccepted = 0;
  for (int it = 0; it < 3000; ++it) {
    Bytes b{real};
    const int flips = 1 + static_cast<int>(rng() % 3);
    for (int k = 0; k < flips; ++k) {
      const std::size_t at =
          rng() % 2 ? (targets[rng() % 6] + rng() % 64) % b.s.size() : rng() % b.s.size();
      switch (rng() % 3) {
        case 0:
          b.s[at] ^= static_cast<char>(1 + rng() % 255);
          break;
        case 1:
          if (at + 4 <= b.s.size())
            b.set32(at & ~std::size_t{3}, static_cast<std::uint32_t>(rng() % 20));
          break;
        default:
          if (at + 4 <= b.s.size()) b.set32(at & ~std::size_t{3}, 0xFFFFFFFFu - rng() % 3);
          break;
      }
    }
    if (b.s == real) continue;
    ++flipped;
    flippedAccepted += parseStatus(b.s).isOk();
    b.fixCrcs();
    ++fixed;
    Aligned a(b.s);
    auto v = PackView::parse(a.p, a.n, "sweep");
    if (v.hasValue()) {
      ++fixedAccepted;
      touch(*v);
    } else {
      EXPECT_NE(v.status().message().find("pack sweep: "), std::string::npos);
    }
  }
  std::printf("1.3 sweep: %d flipped (%d accepted), %d with checksums fixed (%d accepted)\n",
              flipped, flippedAccepted, fixed, fixedAccepted);
  EXPECT_EQ(flippedAccepted, 0);
  EXPECT_LT(fixedAccepted, fixed);
}

}  // namespace
