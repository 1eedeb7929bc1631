// Format 1.6 triple product data in the .pnb pack (TVIS + TMAT + TLOB, each with THFB THSC THIX
// THVL): exact round trips (the relit colours from the mapped pack equal those from memory byte for
// byte), a material shared by two objects stored once, byte-identical packs from bakes at 1, 2 and
// 8 threads, writer validation, one corrupt pack per reader check (fields patched at the
// documented offsets, checksums re-fixed with zlib so the check itself has to catch it) and random
// mutations that must never crash.
#include <penumbra/bake/pack_writer.h>
#include <penumbra/bake/wavelet_bake.h>
#include <penumbra/core/brdf_table.h>
#include <penumbra/core/haar_rows.h>
#include <penumbra/runtime/pack.h>
#include <penumbra/runtime/triple_relight.h>

#include <gtest/gtest.h>
#include <zlib.h>

#include <cstring>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "pack_bytes.h"
#include "quad_scenes.h"

namespace penumbra {
namespace {

using test::tag;
using Bytes = test::PackBytes;

bake::MeshObject plate(const std::string& name, float y, int cells) {
  bake::MeshObject m;
  m.name = name;
  test::appendQuad(m, glm::vec3(-1, y, 1), glm::vec3(2, 0, 0), glm::vec3(0, 0, -2), cells);
  return m;
}

std::shared_ptr<bake::PackTripleMaterial> material(int n, bool quantize,
                                                   core::JobSystem* jobs = nullptr) {
  auto m = std::make_shared<bake::PackTripleMaterial>();
  m->layout.faceSize = n;
  m->layout.normalFaceSize = 2;
  m->layout.viewFaceSize = 2;
  core::BrdfLobe lambert;
  lambert.tint = glm::vec3(0.7f, 0.5f, 0.3f);
  core::BrdfLobe ggx;
  ggx.model = core::BrdfModel::kGgx;
  ggx.roughness = 0.35f;
  core::HaarRowsOptions o;
  o.quantize = quantize;
  o.maxTerms = 60;
  for (const core::BrdfLobe& l : {lambert, ggx})
    m->lobes.push_back(std::move(*core::buildBrdfTable(l, m->layout, o, jobs)));
  return m;
}

// Two plates, the lower shadowed by the upper; both get visibility, sharing one material.
std::string triplePack(int n, bool quantize, int threads = 0) {
  const std::vector<bake::MeshObject> scene = {plate("low", 0, 4), plate("high", 0.5f, 2)};
  bake::WaveletBakeSettings s;
  s.cubeSize = n;
  s.bits = quantize ? 8 : 0;
  s.threads = threads;
  s.maxTermsPerRow = 150;
  auto vis = bake::bakeTripleVisibility(scene, s);
  EXPECT_TRUE(vis) << vis.status().message();
  const auto m =
      material(n, quantize, threads == 1 ? &core::serialJobSystem() : &core::defaultJobSystem());
  bake::PackBuilder b;
  for (std::size_t i = 0; i < scene.size(); ++i) {
    bake::PackObject o = bake::packObjectOf(scene[i]);
    o.triple = bake::PackTriple{std::move((*vis)[i].visibility), m};
    EXPECT_TRUE(b.addObject(std::move(o)));
  }
  bake::PackObject plain = bake::packObjectOf(plate("plain", -1, 1));
  EXPECT_TRUE(b.addObject(std::move(plain)));
  auto bytes = b.serialize();
  EXPECT_TRUE(bytes) << bytes.status().message();
  return *bytes;
}

core::Expected<runtime::PackView> parse(const std::string& s) {
  return runtime::PackView::parse(s.data(), s.size(), "test.pnb");
}

TEST(PackTriple, RoundTripRelightsByteForByte) {
  for (bool quantize : {true, false}) {
    const int n = 8;
    const std::string bytes = triplePack(n, quantize);
    auto view = parse(bytes);
    ASSERT_TRUE(view) << view.status().message();
    EXPECT_EQ(view->versionMinor(), 6u);
    ASSERT_NE(view->triple(0), nullptr);
    ASSERT_NE(view->triple(1), nullptr);
    EXPECT_EQ(view->triple(2), nullptr);
    EXPECT_EQ(view->triple(3), nullptr);
    const runtime::PackView::TripleView& t = *view->triple(0);
    EXPECT_EQ(t.visibility.rows, 25u);
    EXPECT_EQ(t.visibility.quantized, quantize);
    ASSERT_EQ(t.material.lobes.size(), 2u);
    EXPECT_EQ(t.material.lobes[1].model, core::BrdfModel::kGgx);
    EXPECT_FLOAT_EQ(t.material.lobes[1].roughness, 0.35f);
    EXPECT_EQ(t.material.lobes[0].tint, glm::vec3(0.7f, 0.5f, 0.3f));
    // One TMAT and two TLOBs for the two objects.
    Bytes b{bytes};
    EXPECT_EQ(b.findAll(tag("TMAT")).size(), 1u);
    EXPECT_EQ(b.findAll(tag("TLOB")).size(), 2u);
    EXPECT_EQ(b.findAll(tag("TVIS")).size(), 2u);
    // The same bake in memory, relit with the pack's arrays and with the originals.
    const std::vector<bake::MeshObject> scene = {plate("low", 0, 4), plate("high", 0.5f, 2)};
    bake::WaveletBakeSettings s;
    s.cubeSize = n;
    s.bits = quantize ? 8 : 0;
    s.maxTermsPerRow = 150;
    auto vis = bake::bakeTripleVisibility(scene, s);
    ASSERT_TRUE(vis);
    const auto m = material(n, quantize);
    runtime::TripleRelighter fromPack(t.visibility, t.material, scene[0].positions,
                                      scene[0].normals);
    runtime::TripleRelighter fromMemory(core::viewOf((*vis)[0].visibility),
                                        runtime::tripleMaterialOf(m->lobes), scene[0].positions,
                                        scene[0].normals);
    core::CubeWaveletsRgb sky;
    sky.n = n;
    for (std::size_t j = 0; j < core::cubeWaveletCount(n); ++j) {
      sky.r.push_back(float(j % 7) - 2.0f);
      sky.g.push_back(float(j % 5));
      sky.b.push_back(1.0f / float(1 + j));
    }
    ASSERT_TRUE(fromPack.setLightingWavelets(sky) && fromMemory.setLightingWavelets(sky));
    std::vector<float> a(75), c(75);
    runtime::TripleRelightOptions o;
    o.terms = 80;
    fromPack.relight(o, glm::vec3(0, 2, 3), a.data());
    fromMemory.relight(o, glm::vec3(0, 2, 3), c.data());
    EXPECT_EQ(std::memcmp(a.data(), c.data(), a.size() * 4), 0);
    double sum = 0;
    for (float x : a) sum += std::abs(x);
    EXPECT_GT(sum, 0.0);
  }
}

TEST(PackTriple, PacksAreByteIdenticalAtAnyThreadCount) {
  const std::string one = triplePack(16, true, 1);
  EXPECT_EQ(triplePack(16, true, 2), one);
  EXPECT_EQ(triplePack(16, true, 8), one);
}

TEST(PackTriple, WriterRefusesWhatTheReaderWould) {
  const int n = 8;
  const auto m = material(n, true);
  const bake::MeshObject mesh = plate("p", 0, 2);
  auto withVisibility = [&](core::HaarRows rows, std::shared_ptr<bake::PackTripleMaterial> mat) {
    bake::PackObject o = bake::packObjectOf(mesh);
    o.triple = bake::PackTriple{std::move(rows), std::move(mat)};
    bake::PackBuilder b;
    return b.addObject(std::move(o));
  };
  auto rows = [&](std::uint32_t count, int face) {
    core::HaarRowsBuilder rb(face, core::HaarRowsOptions{});
    std::vector<float> dense(core::cubeWaveletCount(face), 0.0f);
    dense[0] = 1.0f;
    for (std::uint32_t r = 0; r < count; ++r) rb.addHaarRow(dense.data());
    return std::move(*rb.build());
  };
  EXPECT_TRUE(withVisibility(rows(9, n), m));
  EXPECT_NE(withVisibility(rows(8, n), m).message().find("has 8 rows, expected 9"),
            std::string::npos);
  EXPECT_NE(withVisibility(rows(9, 4), m).message().find("4-texel cube"), std::string::npos);
  EXPECT_NE(withVisibility(rows(9, n), nullptr).message().find("no material"), std::string::npos);
  auto badLobe = std::make_shared<bake::PackTripleMaterial>(*m);
  badLobe->lobes[1].lobe.roughness = 2.0f;
  EXPECT_NE(withVisibility(rows(9, n), badLobe).message().find("roughness"), std::string::npos);
  auto badRows = std::make_shared<bake::PackTripleMaterial>(*m);
  badRows->lobes[0].rows.qvalue[0] = 0;
  EXPECT_NE(withVisibility(rows(9, n), badRows).message().find("outside"), std::string::npos);
  core::HaarRows scale = rows(9, n);
  scale.faceScale[0] = -1.0f;
  EXPECT_NE(withVisibility(scale, m).message().find("scale"), std::string::npos);
}

struct Corruption {
  const char* what;
  const char* expect;  // in the reader's message
  std::function<void(Bytes&)> edit;
};

TEST(PackTriple, CorruptChunksAreRejected) {
  const std::string good = triplePack(8, true);
  ASSERT_TRUE(parse(good));
  Bytes g{good};
  const std::size_t tvis = g.payload(g.findAll(tag("TVIS"))[0]);
  const std::size_t tmat = g.payload(g.findAll(tag("TMAT"))[0]);
  const std::size_t tlob = g.payload(g.findAll(tag("TLOB"))[1]);
  const std::uint32_t thix = g.u32(tvis + 40 + 8), thvl = g.u32(tvis + 40 + 12),
                      thsc = g.u32(tvis + 40 + 4);
  const std::vector<Corruption> cases = {
      {"TVIS layout", "layout version", [&](Bytes& b) { b.set32(tvis + 0, 2); }},
      {"TVIS object", "names object 9", [&](Bytes& b) { b.set32(tvis + 4, 9); }},
      {"TVIS face size", "not a power of two", [&](Bytes& b) { b.set32(tvis + 8, 12); }},
      {"TVIS rows", "rows but the object has", [&](Bytes& b) { b.set32(tvis + 12, 24); }},
      {"TVIS value type", "value type 3", [&](Bytes& b) { b.set32(tvis + 16, 3); }},
      {"TVIS bits", "bits for int8", [&](Bytes& b) { b.set32(tvis + 20, 9); }},
      {"TVIS material", "for its TMAT", [&](Bytes& b) { b.set32(tvis + 24, 0); }},
      {"TVIS reserved", "reserved", [&](Bytes& b) { b.s[tvis + 60] = 1; }},
      {"TVIS non-zeros", "THIX chunk holds",
       [&](Bytes& b) { b.set32(tvis + 32, b.u32(tvis + 32) + 1); }},
      {"THIX order", "in-face index",
       [&](Bytes& b) {
         const std::size_t p = b.payload(thix);
         std::uint16_t x = 0, y = 0;
         std::memcpy(&x, &b.s[p], 2);
         std::memcpy(&y, &b.s[p + 2], 2);
         std::memcpy(&b.s[p], &y, 2);
         std::memcpy(&b.s[p + 2], &x, 2);
       }},
      {"THIX range", "in-face index",
       [&](Bytes& b) {
         const std::uint16_t big = 64;
         std::memcpy(&b.s[b.payload(thix)], &big, 2);
       }},
      {"THVL zero", "or zero", [&](Bytes& b) { b.s[b.payload(thvl)] = 0; }},
      {"THVL range", "outside", [&](Bytes& b) { b.s[b.payload(thvl)] = char(-128); }},
      {"THSC negative", "has scale", [&](Bytes& b) { b.setF32(b.payload(thsc), -1.0f); }},
      {"THSC element type", "THSC chunk holds", [&](Bytes& b) { b.set32(b.entry(thsc) + 4, 3); }},
      {"TMAT lobe count", "lobes, expected 1..4", [&](Bytes& b) { b.set32(tmat + 16, 0); }},
      {"TMAT unused slot", "beyond its", [&](Bytes& b) { b.set32(tmat + 20 + 12, 5); }},
      {"TMAT layout", "normal resolution", [&](Bytes& b) { b.set32(tmat + 8, 0); }},
      {"TMAT face size", "material's tables", [&](Bytes& b) { b.set32(tmat + 4, 16); }},
      {"TLOB model", "model 7", [&](Bytes& b) { b.set32(tlob + 0, 7); }},
      {"TLOB roughness", "roughness", [&](Bytes& b) { b.setF32(tlob + 8, 0.0f); }},
      {"TLOB tint", "tint", [&](Bytes& b) { b.setF32(tlob + 16, 1.5f); }},
      {"TLOB entries", "entries, its layout", [&](Bytes& b) { b.set32(tlob + 36, 3); }},
      {"TVIS twice", "given twice",
       [&](Bytes& b) { b.set32(b.payload(b.findAll(tag("TVIS"))[1]) + 4, 0); }},
  };
  for (const Corruption& c : cases) {
    Bytes b{good};
    c.edit(b);
    b.fixCrcs();
    auto v = parse(b.s);
    ASSERT_FALSE(v) << c.what << ": accepted";
    EXPECT_NE(v.status().message().find(c.expect), std::string::npos)
        << c.what << ": " << v.status().message();
    EXPECT_NE(v.status().message().find("test.pnb"), std::string::npos) << c.what;
  }
  // A flipped byte without fixing the checksums is caught by the CRC.
  Bytes b{good};
  b.s[b.payload(thvl) + 3] ^= 0x40;
  EXPECT_NE(parse(b.s).status().message().find("checksum"), std::string::npos);
}

TEST(PackTriple, RandomMutationsNeverCrash) {
  const std::string good = triplePack(8, true);
  Bytes g{good};
  const std::size_t tvis = g.payload(g.findAll(tag("TVIS"))[0]);
  std::mt19937 rng(5);
  int rejected = 0;
  for (int k = 0; k < 400; ++k) {
    Bytes b{good};
    // Mostly inside the triple chunks, where the new checks are.
    const std::size_t start = k % 2 ? tvis : 64;
    for (int f = 0; f < 1 + int(rng() % 4); ++f)
      b.s[start + rng() % (b.s.size() - start)] = char(rng());
    b.fixCrcs();
    auto v = parse(b.s);
    if (!v) {
      ++rejected;
      continue;
    }
    // Accepted: the views must be safe to walk.
    for (std::size_t i = 0; i < v->objectCount(); ++i)
      if (const auto* t = v->triple(i)) {
        std::vector<float> dense(core::cubeWaveletCount(t->visibility.faceSize));
        for (std::uint32_t r = 0; r < t->visibility.rows; ++r)
          t->visibility.expandRow(r, dense.data());
      }
  }
  EXPECT_GT(rejected, 100);
}

}  // namespace
}  // namespace penumbra
