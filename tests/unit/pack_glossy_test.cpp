// Format 1.5 glossy transfer in the .pnb pack (GLSH + GMTX, or GCLU GBAS GWGT GWSC): exact round
// trips of whole matrices and of clustered PCA (float32 and int16 weights), the runtime's
// per-cluster projection against the dense product of the reconstructed matrices, byte-identical
// packs from bakes at 1, 2 and 8 threads, writer validation, one corrupt pack per reader check
// (fields patched at the documented offsets, checksums re-fixed with zlib so the check itself has
// to catch it) and random mutations that must never crash.
#include <penumbra/bake/cpca.h>
#include <penumbra/bake/glossy_bake.h>
#include <penumbra/bake/pack_writer.h>
#include <penumbra/runtime/glossy_transfer.h>
#include <penumbra/runtime/pack.h>

#include "pack_bytes.h"
#include "test_meshes.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace penumbra {
namespace {

using bake::PackBuilder;
using bake::PackGlossy;
using bake::PackObject;
using runtime::GlossyStorage;
using runtime::GlossyTransferView;
using runtime::GlossyWeightType;
using runtime::PackView;

using test::tag;
using Bytes = test::PackBytes;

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

// A ball over a ground plane, shadowed (or interreflected) order-3 glossy matrices.
std::vector<bake::MeshObject> ballScene() {
  bake::MeshObject ball = bake::test::icosphere(1, 0.5f, false, "ball");
  for (glm::vec3& p : ball.positions) p.z += 0.7f;
  return {ball, bake::test::plane(6, 2.0f, 0.0f, 1.0f, "ground")};
}

runtime::GlossyMaterial phong() {
  runtime::GlossyMaterial m;
  m.lobe = core::LobeKind::kPhong;
  m.parameter = 12.0f;
  m.specular[0] = 0.9f;
  m.specular[1] = 0.7f;
  m.specular[2] = 0.5f;
  return m;
}

// The pack of the scene's ball with its glossy transfer whole (clusters 0) or compressed.
std::string packOf(const std::vector<bake::MeshObject>& scene, const bake::GlossyResult& r,
                   int clusters, int vectors, bake::CpcaWeights weights, int threads = 0) {
  PackBuilder b;
  for (std::size_t o = 0; o < scene.size(); ++o) {
    PackObject p = bake::packObjectOf(scene[o]);
    if (o == 0) {
      if (clusters == 0) {
        p.glossy = bake::packGlossyMatrices(r, 0, phong());
      } else {
        bake::CpcaSettings cs;
        cs.clusters = clusters;
        cs.vectors = vectors;
        cs.weights = weights;
        cs.threads = threads;
        const std::vector<float>& m = r.objects[0].matrices;
        const std::size_t d = std::size_t(r.order * r.order * r.order * r.order * r.channels);
        auto c = bake::compressCpca(m.data(), m.size() / d, d, cs);
        EXPECT_TRUE(c) << c.status().message();
        p.glossy = bake::packGlossyCpca(r, std::move(*c), phong());
      }
    }
    EXPECT_TRUE(b.addObject(std::move(p)));
  }
  auto bytes = b.serialize();
  EXPECT_TRUE(bytes) << bytes.status().message();
  return *bytes;
}

const bake::GlossyResult& shadowedBall() {
  static bake::GlossyResult r = [] {
    bake::GlossySettings s;
    s.order = 3;
    s.rays = 128;
    s.bakeObjects = {1, 0};
    return std::move(*bake::bakeGlossy(ballScene(), s));
  }();
  return r;
}

TEST(PackGlossy, WholeMatricesRoundTripExactly) {
  const std::string bytes = packOf(ballScene(), shadowedBall(), 0, 0, bake::CpcaWeights::kInt16);
  Aligned a(bytes);
  auto v = PackView::parse(a.p, a.n, "t.pnb");
  ASSERT_TRUE(v) << v.status().message();
  EXPECT_EQ(v->versionMinor(), 5u);
  EXPECT_NE(v->metadataJson().find("\"glossy\""), std::string_view::npos);
  ASSERT_NE(v->glossy(0), nullptr);
  EXPECT_EQ(v->glossy(1), nullptr);
  const GlossyTransferView& g = *v->glossy(0);
  EXPECT_EQ(g.order, 3);
  EXPECT_EQ(g.channels, 1);
  EXPECT_EQ(g.storage, GlossyStorage::kMatrices);
  EXPECT_EQ(g.mode, runtime::GlossyTransferMode::kShadowed);
  EXPECT_EQ(g.material.parameter, 12.0f);
  EXPECT_EQ(g.material.specular[2], 0.5f);
  const std::vector<float>& m = shadowedBall().objects[0].matrices;
  ASSERT_EQ(std::size_t(g.vertices) * g.dimension(), m.size());
  EXPECT_EQ(std::memcmp(g.matrices, m.data(), m.size() * 4), 0);
  // A pack without glossy transfer keeps its older minor version.
  PackBuilder plain;
  ASSERT_TRUE(plain.addObject(bake::packObjectOf(ballScene()[1])));
  auto pb = plain.serialize();
  Aligned pa(*pb);
  EXPECT_LT(PackView::parse(pa.p, pa.n, "p.pnb")->versionMinor(), 5u);
}

TEST(PackGlossy, ClusteredProjectionEqualsTheDenseProductOfTheReconstruction) {
  for (bake::CpcaWeights w : {bake::CpcaWeights::kFloat32, bake::CpcaWeights::kInt16}) {
    const std::string bytes = packOf(ballScene(), shadowedBall(), 6, 4, w);
    Aligned a(bytes);
    auto v = PackView::parse(a.p, a.n, "t.pnb");
    ASSERT_TRUE(v) << v.status().message();
    const GlossyTransferView& g = *v->glossy(0);
    ASSERT_EQ(g.storage, GlossyStorage::kCpca);
    EXPECT_EQ(g.clusters, 6u);
    EXPECT_EQ(g.vectors, 4u);
    EXPECT_EQ(g.weightType, w == bake::CpcaWeights::kInt16 ? GlossyWeightType::kInt16
                                                           : GlossyWeightType::kFloat32);
    EXPECT_GT(g.compressionError, 0.0f);
    std::vector<glm::vec3> light(9);
    for (int i = 0; i < 9; ++i)
      light[i] = glm::vec3(1.0f / (1 + i), 0.5f - 0.1f * i, 0.2f * (i % 3));
    std::vector<glm::vec3> projected(std::size_t(g.clusters) * (g.vectors + 1) * 9);
    runtime::projectGlossyLighting(g, light.data(), projected.data());
    std::vector<float> mhat(g.dimension());
    std::vector<glm::vec3> t(9), ref(9);
    double worst = 0;
    for (std::uint32_t vtx = 0; vtx < g.vertices; ++vtx) {
      runtime::glossyTransferredRadiance(g, vtx, light.data(), projected.data(), t.data());
      // Dense reference: M̂_v = B_c,0 + Σ w B_c,k+1, then M̂_v·L in double.
      const float* rows = g.basis + std::size_t(g.clusterOf[vtx]) * (g.vectors + 1) * 81;
      for (int e = 0; e < 81; ++e) {
        double x = rows[e];
        for (std::uint32_t k = 0; k < g.vectors; ++k)
          x += double(g.weight(vtx, k)) * rows[(k + 1) * 81 + e];
        mhat[std::size_t(e)] = float(x);
      }
      for (int i = 0; i < 9; ++i) {
        glm::dvec3 s(0.0);
        for (int j = 0; j < 9; ++j)
          s += double(mhat[std::size_t(i * 9 + j)]) * glm::dvec3(light[j]);
        for (int c = 0; c < 3; ++c) worst = std::max(worst, std::fabs(s[c] - t[i][c]));
      }
    }
    EXPECT_LT(worst, 2e-6);
  }
}

TEST(PackGlossy, PacksAreByteIdenticalAtAnyThreadCount) {
  std::vector<std::string> packs;
  for (int threads : {1, 2, 8}) {
    bake::GlossySettings s;
    s.order = 3;
    s.rays = 64;
    s.mode = bake::PrtMode::kInterreflected;
    s.bounces = 2;
    s.threads = threads;
    auto r = bake::bakeGlossy(ballScene(), s);
    ASSERT_TRUE(r);
    packs.push_back(packOf(ballScene(), *r, 8, 3, bake::CpcaWeights::kInt16, threads));
  }
  EXPECT_EQ(packs[1], packs[0]);
  EXPECT_EQ(packs[2], packs[0]);
}

TEST(PackGlossy, WriterRefusesWhatTheReaderWould) {
  const auto refused = [](PackGlossy g, const std::string& needle) {
    PackObject p = bake::packObjectOf(ballScene()[0]);
    p.glossy = std::move(g);
    PackBuilder b;
    const core::Status s = b.addObject(std::move(p));
    EXPECT_FALSE(s.isOk()) << needle;
    EXPECT_NE(s.message().find(needle), std::string::npos) << s.message();
  };
  const PackGlossy good = bake::packGlossyMatrices(shadowedBall(), 0, phong());
  PackGlossy g = good;
  g.matrices.pop_back();
  refused(g, "matrix values");
  g = good;
  g.matrices[5] = std::numeric_limits<float>::quiet_NaN();
  refused(g, "non-finite");
  g = good;
  g.material.specular[1] = 1.5f;
  refused(g, "specular[1]");
  g = good;
  g.material.lobe = core::LobeKind::kGgx;
  g.material.parameter = 0.0f;
  refused(g, "GGX roughness");
  g = good;
  g.order = 7;
  refused(g, "order 7");
  bake::CpcaSettings cs;
  cs.clusters = 3;
  cs.vectors = 2;
  const std::vector<float>& m = shadowedBall().objects[0].matrices;
  const PackGlossy cp = bake::packGlossyCpca(
      shadowedBall(), *bake::compressCpca(m.data(), m.size() / 81, 81, cs), phong());
  g = cp;
  g.clusterOf[2] = 3;
  refused(g, "cluster 3 of 3");
  g = cp;
  g.qweights[0] = -32768;
  refused(g, "-32768");
  g = cp;
  g.weightScale.pop_back();
  refused(g, "inconsistent sizes");
}

#define EXPECT_REJECTED(bytes, needle)                                             \
  do {                                                                             \
    Aligned a_(bytes);                                                             \
    const core::Status st_ = PackView::parse(a_.p, a_.n, "t.pnb").status();        \
    EXPECT_FALSE(st_.isOk()) << "accepted, expected: " << (needle);                \
    EXPECT_EQ(st_.errorClass(), core::ErrorClass::kInvalidInput) << st_.message(); \
    EXPECT_NE(st_.message().find(needle), std::string::npos) << st_.message();     \
  } while (0)

TEST(PackGlossy, CorruptChunksAreRejected) {
  Bytes base{packOf(ballScene(), shadowedBall(), 4, 3, bake::CpcaWeights::kInt16)};
  const std::uint32_t glsh = base.find(tag("GLSH"));
  ASSERT_NE(glsh, 0xFFFFFFFFu);
  const std::size_t h = base.payload(glsh);
  const auto patched = [&](std::size_t off, std::uint32_t value) {
    Bytes b = base;
    b.set32(h + off, value);
    b.fixCrcs();
    return b.s;
  };
  EXPECT_REJECTED(patched(0, 2), "layout version 2");
  EXPECT_REJECTED(patched(4, 9), "names object 9");
  EXPECT_REJECTED(patched(8, 7), "order 7");
  EXPECT_REJECTED(patched(12, 2), "2 channels");
  EXPECT_REJECTED(patched(16, 2), "storage 2");
  EXPECT_REJECTED(patched(20, base.u32(h + 20) + 1), "vertices, the object has");
  EXPECT_REJECTED(patched(24, 0), "0 clusters");
  EXPECT_REJECTED(patched(28, 65), "65 vectors");
  EXPECT_REJECTED(patched(28, 2), "GBAS chunk holds");  // sizes no longer match
  EXPECT_REJECTED(patched(32, 0), "GWGT chunk holds");  // float32 weights expected
  EXPECT_REJECTED(patched(36, 3), "mode 3");
  EXPECT_REJECTED(patched(40, 2), "lobe 2");
  EXPECT_REJECTED(patched(100, 1), "reserved");
  // Slots: a wrong chunk type, an unused slot naming a chunk, an index past the table.
  EXPECT_REJECTED(patched(64 + 4, 3), "for its GCLU but that chunk is");
  EXPECT_REJECTED(patched(64, 3), "does not use");
  EXPECT_REJECTED(patched(64 + 8, 100000), "refers to chunk 100000");
  {
    Bytes b = base;
    b.setF32(h + 44, std::numeric_limits<float>::quiet_NaN());
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "lobe parameter");
    b = base;
    b.setF32(h + 52, 2.0f);
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "specular[1]");
    b = base;
    b.setF32(h + 60, -1.0f);
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "compression error");
  }
  {
    Bytes b = base;  // a cluster index out of range
    b.set32(b.payload(b.find(tag("GCLU"))) + 8, 4);
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "is in cluster 4 of 4");
    b = base;  // a non-finite basis value
    b.setF32(b.payload(b.find(tag("GBAS"))) + 40, std::numeric_limits<float>::infinity());
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "basis value 10 is not finite");
    b = base;  // without re-fixing the checksum, the CRC catches a flipped basis byte
    b.s[b.payload(b.find(tag("GBAS"))) + 17] ^= 0x40;
    EXPECT_REJECTED(b.s, "checksum");
  }
}

TEST(PackGlossy, RandomMutationsNeverCrash) {
  const std::string base = packOf(ballScene(), shadowedBall(), 4, 3, bake::CpcaWeights::kInt16);
  Bytes clean{base};
  const std::size_t from = clean.payload(clean.find(tag("GLSH")));
  std::mt19937 rng(3);
  std::uniform_int_distribution<std::size_t> at(from, base.size() - 1);
  std::size_t accepted = 0;
  for (int k = 0; k < 300; ++k) {
    Bytes b{base};
    for (int f = 0; f < 3; ++f) b.s[at(rng)] ^= char(1 << (rng() % 8));
    b.fixCrcs();
    Aligned a(b.s);
    auto v = PackView::parse(a.p, a.n, "m.pnb");
    if (v && v->glossy(0)) {
      ++accepted;  // what passes must be usable: project and reconstruct every vertex
      const GlossyTransferView& g = *v->glossy(0);
      std::vector<glm::vec3> light(g.coefficients(), glm::vec3(1.0f)), t(g.coefficients());
      std::vector<glm::vec3> p(std::size_t(g.clusters) * (g.vectors + 1) * g.coefficients());
      runtime::projectGlossyLighting(g, light.data(), p.data());
      for (std::uint32_t vtx = 0; vtx < g.vertices; ++vtx)
        runtime::glossyTransferredRadiance(g, vtx, light.data(), p.data(), t.data());
    }
  }
  EXPECT_GT(accepted, 0u);  // mutations in the weights and basis values are valid packs
}

}  // namespace
}  // namespace penumbra
