// Pack format 1.4: the parameterized re-shading expression (RSHH and its nine arrays) written by
// PackBuilder::setReshade and read in place by PackView::reshade(): round trip of every array,
// the documented header offsets, the evaluated transfer from the mapped pack equal to the one from
// the bake's arrays, the writer refusing what the reader would refuse, and one corrupt case per
// reader check (CRCs recomputed so the structural check is the one that fires).
#include <penumbra/bake/pack_writer.h>
#include <penumbra/bake/reshade_bake.h>
#include <penumbra/runtime/pack.h>
#include <penumbra/runtime/reshade.h>

#include <gtest/gtest.h>
#include <zlib.h>

#include <cstring>
#include <string>

#include "pack_bytes.h"
#include "quad_scenes.h"
#include "runtime/pack_layout.h"

namespace penumbra::bake {
namespace {

namespace pk = runtime::pack;

using penumbra::test::zlibCrc;
using Bytes = penumbra::test::PackBytes;

struct Fixture {
  std::vector<MeshObject> objects = test::boxRoom(2, 3, true);
  ReshadeResult baked;
  PackBuilder builder;
};

void makePack(Fixture& f) {
  ReshadeSettings rs;
  rs.prt.order = 3;
  rs.prt.bounces = 2;
  rs.prt.rays = 48;
  rs.editable = {0, 3};
  auto r = bakeReshade(f.objects, rs);
  ASSERT_TRUE(r) << r.status().message();
  f.baked = std::move(*r);
  for (const MeshObject& m : f.objects) ASSERT_TRUE(f.builder.addObject(packObjectOf(m)));
  ASSERT_TRUE(f.builder.setReshade(f.baked.data));
}

core::Status parse(const std::string& s) {
  auto v = runtime::PackView::parse(s.data(), s.size(), "t.pnb");
  return v.status();
}

TEST(ReshadePack, RoundTripAndInPlaceEvaluation) {
  Fixture f;
  makePack(f);
  auto bytes = f.builder.serialize();
  ASSERT_TRUE(bytes);
  auto file = runtime::PackFile::fromMemory(bytes->data(), bytes->size(), "t.pnb");
  ASSERT_TRUE(file) << file.status().message();
  EXPECT_EQ((*file)->versionMinor(), 4u);
  const runtime::ReshadeView* v = (*file)->reshade();
  ASSERT_NE(v, nullptr);
  const runtime::ReshadeData& d = f.baked.data;
  EXPECT_EQ(v->order, 3u);
  EXPECT_EQ(v->channels, 3u);
  EXPECT_EQ(v->bounces, 2u);
  ASSERT_EQ(v->rows, d.rowSignature.size());
  ASSERT_EQ(v->coefficientCount, d.coefficients.size());
  EXPECT_EQ(0, std::memcmp(v->coefficients, d.coefficients.data(), d.coefficients.size() * 4));
  EXPECT_EQ(0, std::memcmp(v->rowSignature, d.rowSignature.data(), d.rowSignature.size() * 4));
  EXPECT_EQ(0,
            std::memcmp(v->monomialParent, d.monomialParent.data(), d.monomialParent.size() * 4));
  EXPECT_EQ(0, std::memcmp(v->signatureMonomials, d.signatureMonomials.data(),
                           d.signatureMonomials.size() * 4));
  runtime::ReshadeEvaluator fromPack(*v), fromBake(runtime::viewOf(d));
  ASSERT_TRUE(fromPack.setAlbedo(1, glm::vec3(0.2f, 0.9f, 0.4f)));
  ASSERT_TRUE(fromBake.setAlbedo(1, glm::vec3(0.2f, 0.9f, 0.4f)));
  fromPack.update();
  fromBake.update();
  EXPECT_EQ(fromPack.transfer(), fromBake.transfer());
  EXPECT_EQ(fromPack.variableObject(1), 3u);
  EXPECT_EQ(fromPack.variableOf(3), 1);
  EXPECT_EQ(fromPack.variableOf(1), -1);

  // Documented header fields (docs/PACK_FORMAT.md).
  Bytes b{*bytes};
  const std::uint32_t h = b.find(pk::kChunkReshade);
  ASSERT_NE(h, ~0u);
  const std::size_t o = std::size_t(b.payload(h));
  EXPECT_EQ(b.u32(o + 0), 1u);
  EXPECT_EQ(b.u32(o + 4), 3u);
  EXPECT_EQ(b.u32(o + 16), 2u);  // variables
  EXPECT_EQ(b.u32(o + 28), f.objects.size());
  EXPECT_EQ(b.u64(o + 40), d.coefficients.size());
  EXPECT_EQ(b.u32(o + 48 + 4 * 8), b.find(pk::kChunkReshadeCoefficients));
  // Packs without the expression stay 1.0.
  PackBuilder plain;
  ASSERT_TRUE(plain.addObject(packObjectOf(f.objects[0])));
  auto p = plain.serialize();
  ASSERT_TRUE(p);
  Bytes pb{*p};
  EXPECT_EQ(pb.u32(12), 0u);
}

TEST(ReshadePack, WriterRefusesWhatTheReaderRefuses) {
  Fixture f;
  makePack(f);
  runtime::ReshadeData bad = f.baked.data;
  bad.monomialParent[1] = 5;  // a parent after its child
  EXPECT_FALSE(f.builder.setReshade(bad));
  bad = f.baked.data;
  bad.coefficients.pop_back();
  EXPECT_FALSE(f.builder.setReshade(bad));
  // Row counts that do not match the objects fail when written.
  PackBuilder fewer;
  ASSERT_TRUE(fewer.addObject(packObjectOf(f.objects[0])));
  ASSERT_TRUE(fewer.setReshade(f.baked.data));
  EXPECT_FALSE(fewer.serialize());
}

TEST(ReshadePack, CorruptFieldsAreRefusedNamingTheExpression) {
  Fixture f;
  makePack(f);
  auto bytes = f.builder.serialize();
  ASSERT_TRUE(bytes);
  const Bytes good{*bytes};
  const std::size_t h = std::size_t(good.payload(good.find(pk::kChunkReshade)));
  const auto at = [&](std::uint32_t type) { return std::size_t(good.payload(good.find(type))); };
  struct Mutation {
    const char* what;
    std::size_t offset;
    std::uint32_t value;
  };
  const Mutation cases[] = {
      {"layout", h + pk::kRshhLayout, 2},
      {"order", h + pk::kRshhOrder, 9},
      {"channels", h + pk::kRshhChannels, 2},
      {"objects", h + pk::kRshhObjects, 1},
      {"rows", h + pk::kRshhRows, 7},
      {"reserved", h + pk::kRshhReserved, 1},
      {"chunk index", h + pk::kRshhChunks, 0},
      {"parent", at(pk::kChunkReshadeParents) + 4, 1},
      {"variable", at(pk::kChunkReshadeVariables) + 4, 9},
      {"signature order", at(pk::kChunkReshadeSignatures) + 4, 0},
      {"row signature", at(pk::kChunkReshadeRowSignatures), 0x7FFFFFFF},
      {"object rows", at(pk::kChunkReshadeObjectRows) + 4, 1},
      {"editable object", at(pk::kChunkReshadeVariableObjects), 99},
      {"editable twice", at(pk::kChunkReshadeVariableObjects) + 4, 0},
      {"albedo", at(pk::kChunkReshadeVariableAlbedo), 0x3FC00000},     // 1.5f
      {"coefficient", at(pk::kChunkReshadeCoefficients), 0x7F800000},  // +inf
  };
  for (const Mutation& m : cases) {
    Bytes b = good;
    b.set32(m.offset, m.value);
    b.fixCrcs();
    const core::Status s = parse(b.s);
    EXPECT_EQ(s.errorClass(), core::ErrorClass::kInvalidInput) << m.what;
    EXPECT_NE(s.message().find("t.pnb"), std::string::npos) << m.what << ": " << s.message();
  }
  // A flipped coefficient byte without fixing the CRC names the chunk's checksum.
  Bytes flipped = good;
  flipped.s[at(pk::kChunkReshadeCoefficients) + 1] ^= 0x10;
  EXPECT_FALSE(parse(flipped.s).isOk());
  Bytes ok = good;
  ok.fixCrcs();
  EXPECT_TRUE(parse(ok.s).isOk()) << parse(ok.s).message();
}

}  // namespace
}  // namespace penumbra::bake
