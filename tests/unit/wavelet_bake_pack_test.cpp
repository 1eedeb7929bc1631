// The 1.1 wavelet chunks of the .pnb pack: exact round trip of core::WaveletTransport, zero-copy
// arrays, 64-byte alignment, and one corrupt-pack case per structural check of the reader (with
// the CRCs recomputed so the structure check, not the checksum, has to catch it).
#include <penumbra/bake/pack_writer.h>
#include <penumbra/core/wavelet_sparse.h>
#include <penumbra/runtime/pack.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "runtime/pack_layout.h"

namespace penumbra {
namespace {

namespace pk = runtime::pack;

core::WaveletTransport randomTransport(int n, std::size_t rows, bool quantize, unsigned seed) {
  const std::size_t lights = 6 * std::size_t(n) * n;
  std::vector<float> m(rows * lights, 0.0f), albedo(rows * 3);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (float& x : m)
    if (u(rng) < 0.3f) x = u(rng);
  for (float& a : albedo) a = u(rng);
  core::WaveletBuildOptions o;
  o.quantize = quantize;
  auto t = core::buildWaveletTransport(m.data(), rows, n, o, albedo.data());
  EXPECT_TRUE(t);
  return *t;
}

std::string packWith(const core::WaveletTransport& t, bool pixels = false) {
  bake::PackBuilder b;
  bake::PackObject o;
  o.name = "hero";
  if (pixels) {
    o.waveletRows = bake::WaveletRows::kPixels;
    o.imageWidth = 10;
    o.imageHeight = t.rows / 10;
  } else {
    for (std::uint32_t v = 0; v < t.rows; ++v) {
      o.positions.emplace_back(float(v), 0.0f, 0.0f);
      o.normals.emplace_back(0.0f, 1.0f, 0.0f);
    }
  }
  o.hasWavelet = true;
  o.wavelet = t;
  core::Status s = b.addObject(std::move(o));
  EXPECT_TRUE(s) << s.message();
  auto bytes = b.serialize();
  EXPECT_TRUE(bytes);
  return *bytes;
}

std::uint32_t rd32(const std::string& b, std::size_t off) {
  std::uint32_t v;
  std::memcpy(&v, b.data() + off, 4);
  return v;
}
std::uint64_t rd64(const std::string& b, std::size_t off) {
  std::uint64_t v;
  std::memcpy(&v, b.data() + off, 8);
  return v;
}
void wr32(std::string& b, std::size_t off, std::uint32_t v) { std::memcpy(&b[off], &v, 4); }
void wr64(std::string& b, std::size_t off, std::uint64_t v) { std::memcpy(&b[off], &v, 8); }

// Table entry offset of the first chunk of `type`.
std::size_t entryOf(const std::string& b, std::uint32_t type) {
  const std::uint32_t count = rd32(b, 16);
  const std::uint64_t table = rd64(b, 24);
  for (std::uint32_t i = 0; i < count; ++i)
    if (rd32(b, table + 32 * i) == type) return table + 32 * i;
  ADD_FAILURE() << "no chunk of that type";
  return 0;
}
std::size_t payloadOf(const std::string& b, std::uint32_t type) {
  return static_cast<std::size_t>(rd64(b, entryOf(b, type) + 8));
}

// Recomputes every payload CRC, the table CRC and the header CRC.
void fixChecksums(std::string& b) {
  const std::uint32_t count = rd32(b, 16);
  const std::uint64_t table = rd64(b, 24);
  for (std::uint32_t i = 0; i < count; ++i) {
    const std::size_t e = table + 32 * i;
    wr32(b, e + 24, pk::crc32(b.data() + rd64(b, e + 8), rd64(b, e + 16)));
  }
  wr32(b, 40, pk::crc32(b.data() + table, 32 * count));
  wr32(b, 60, pk::crc32(b.data(), 60));
}

void expectRejected(std::string b, const std::string& fragment, bool fix = true) {
  if (fix) fixChecksums(b);
  auto v = runtime::PackView::parse(b.data(), b.size(), "bad.pnb");
  ASSERT_FALSE(v) << "accepted; expected: " << fragment;
  EXPECT_EQ(v.status().exitCode(), 3);
  EXPECT_NE(v.status().message().find(fragment), std::string::npos) << v.status().message();
  EXPECT_NE(v.status().message().find("bad.pnb"), std::string::npos);
}

TEST(WaveletPack, RoundTripExactAndAligned) {
  for (bool q : {true, false}) {
    const core::WaveletTransport t = randomTransport(4, 600, q, 1);
    const std::string bytes = packWith(t);
    auto v = runtime::PackView::parse(bytes.data(), bytes.size(), "t.pnb");
    ASSERT_TRUE(v) << v.status().message();
    EXPECT_EQ(v->versionMinor(), 1u);
    const runtime::PackWaveletInfo* w = v->wavelet(0);
    ASSERT_NE(w, nullptr);
    EXPECT_EQ(w->faceSize, 4u);
    EXPECT_EQ(w->rows, 600u);
    EXPECT_EQ(w->quantized, q);
    EXPECT_EQ(w->bits, q ? 8u : 0u);
    EXPECT_EQ(w->nonZeros, t.nonZeros());
    const core::WaveletTransport c = v->copyWaveletTransport(0);
    EXPECT_EQ(c.lightRunBegin, t.lightRunBegin);
    EXPECT_EQ(c.runBlock, t.runBlock);
    EXPECT_EQ(c.runScale, t.runScale);
    EXPECT_EQ(c.runNnzBegin, t.runNnzBegin);
    EXPECT_EQ(c.rowInBlock, t.rowInBlock);
    EXPECT_EQ(c.qvalue, t.qvalue);
    EXPECT_EQ(c.fvalue, t.fvalue);
    EXPECT_EQ(c.columnNorm, t.columnNorm);
    EXPECT_EQ(c.albedo, t.albedo);
    // Zero-copy: the arrays point into the buffer, 64-byte aligned relative to its start.
    const auto a = v->waveletArrays(0);
    const char* base = bytes.data();
    for (const void* p : {static_cast<const void*>(a.lightRunBegin.data()),
                          static_cast<const void*>(a.rowInBlock.data()),
                          static_cast<const void*>(a.columnNorm.data())}) {
      const std::ptrdiff_t off = static_cast<const char*>(p) - base;
      EXPECT_TRUE(off > 0 && std::size_t(off) < bytes.size());
      EXPECT_EQ(off % 64, 0);
    }
  }
  // A pack without wavelet objects stays a 1.0 file.
  bake::PackBuilder b;
  bake::PackObject o;
  o.name = "plain";
  EXPECT_TRUE(b.addObject(o));
  auto bytes = b.serialize();
  ASSERT_TRUE(bytes);
  EXPECT_EQ(rd32(*bytes, 12), 0u);
}

TEST(WaveletPack, PixelRows) {
  const core::WaveletTransport t = randomTransport(2, 30, true, 2);
  const std::string bytes = packWith(t, true);
  auto v = runtime::PackView::parse(bytes.data(), bytes.size(), "t.pnb");
  ASSERT_TRUE(v) << v.status().message();
  EXPECT_EQ(v->object(0).vertexCount, 0u);
  EXPECT_EQ(v->wavelet(0)->rowKind, runtime::WaveletRows::kPixels);
  EXPECT_EQ(v->wavelet(0)->width, 10u);
  EXPECT_EQ(v->wavelet(0)->height, 3u);
}

TEST(WaveletPack, WriterRefusesInconsistentTransport) {
  core::WaveletTransport t = randomTransport(2, 30, true, 3);
  t.rowInBlock.back() = 255;  // beyond the 30-row block
  bake::PackBuilder b;
  bake::PackObject o;
  o.name = "x";
  o.waveletRows = bake::WaveletRows::kPixels;
  o.imageWidth = 30;
  o.imageHeight = 1;
  o.hasWavelet = true;
  o.wavelet = t;
  core::Status s = b.addObject(o);
  EXPECT_FALSE(s);
  EXPECT_NE(s.message().find("in-block row"), std::string::npos) << s.message();
}

class WaveletPackCorrupt : public ::testing::Test {
 protected:
  void SetUp() override {
    t = randomTransport(4, 600, true, 5);
    good = packWith(t);
    ASSERT_TRUE(runtime::PackView::parse(good.data(), good.size(), "ok"));
    h = payloadOf(good, pk::kChunkWavelet);
  }
  core::WaveletTransport t;
  std::string good;
  std::size_t h = 0;
};

TEST_F(WaveletPackCorrupt, HeaderFields) {
  std::string b = good;
  wr32(b, h + 4, 3);
  expectRejected(b, "face size 3, not a power of two");
  b = good;
  wr32(b, h + 8, 599);
  expectRejected(b, "599 vertex rows but the object has 600 vertices");
  b = good;
  wr32(b, h + 12, 7);
  expectRejected(b, "row kind 7");
  b = good;
  wr32(b, h + 28, 9);
  expectRejected(b, "9 bits");
  b = good;
  wr32(b, h + 36, 128);
  expectRejected(b, "blocks of 128 rows");
  b = good;
  wr64(b, h + 56, rd64(b, h + 56) + 1);
  expectRejected(b, "WIDX chunk holds");
  b = good;
  wr32(b, h + 64 + 4 * 4, rd32(b, h + 64));  // WIDX slot names the WRUN chunk
  expectRejected(b, "but that chunk is WRUN");
  b = good;
  wr32(b, h + 64 + 4 * 5, 100000);
  expectRejected(b, "refers to chunk 100000");
  b = good;
  b[h + 100] = 1;
  expectRejected(b, "non-zero reserved header bytes");
}

TEST_F(WaveletPackCorrupt, RunStructure) {
  std::string b = good;
  const std::size_t lrb = payloadOf(b, pk::kChunkWaveletRuns);
  wr64(b, lrb + 8 * t.lights(), t.runs() - 1);
  expectRejected(b, "light run table starts at 0 and ends at");
  b = good;
  wr64(b, lrb + 8 * 5, t.runs() + 5);
  expectRejected(b, "not increasing");
  b = good;
  const std::size_t blk = payloadOf(b, pk::kChunkWaveletBlocks);
  wr32(b, blk, 3);  // 600 rows = 3 blocks: index 3 is out of range
  expectRejected(b, "is for block 3 (3 blocks");
  b = good;
  const std::size_t nzb = payloadOf(b, pk::kChunkWaveletNnz);
  wr64(b, nzb + 8, rd64(b, nzb + 8) + 300);
  expectRejected(b, "spans non-zeros");
  b = good;
  const std::size_t idx = payloadOf(b, pk::kChunkWaveletIndices);
  ASSERT_GE(t.runNnzBegin[1], 2u);
  b[idx + 1] = b[idx];  // not increasing within run 0
  expectRejected(b, "in-block row");
  b = good;
  const std::size_t last = idx + t.nonZeros() - 1;
  b[last] = char(200);  // last block holds 600 − 512 = 88 rows
  expectRejected(b, "block of 88 rows");
}

TEST_F(WaveletPackCorrupt, ValuesScalesNormsAlbedo) {
  std::string b = good;
  const std::size_t val = payloadOf(b, pk::kChunkWaveletValues);
  b[val + 3] = char(-128);
  expectRejected(b, "outside ±127");
  b = good;
  b[val + 3] = 0;
  expectRejected(b, "or zero");
  b = good;
  const float nan = std::nanf("");
  std::memcpy(&b[payloadOf(b, pk::kChunkWaveletScales) + 4], &nan, 4);
  expectRejected(b, "scale");
  b = good;
  const float neg = -1.0f;
  std::memcpy(&b[payloadOf(b, pk::kChunkWaveletNorms) + 8], &neg, 4);
  expectRejected(b, "column norm 2");
  b = good;
  std::memcpy(&b[payloadOf(b, pk::kChunkWaveletAlbedo) + 12], &nan, 4);
  expectRejected(b, "albedo of row 1");
  b = good;
  const std::size_t e = entryOf(b, pk::kChunkWaveletValues);
  wr32(b, e + 4, static_cast<std::uint32_t>(pk::ElementType::kUint32));
  expectRejected(b, "element type 3");
  // A flipped value byte with the stale CRC is a checksum error naming the chunk and object.
  b = good;
  b[val + 7] = char(b[val + 7] ^ 0x01);
  expectRejected(b, "(WVAL of object 'hero') has checksum", false);
}

}  // namespace
}  // namespace penumbra
