// Round trip of .pnb packs through PackBuilder and PackView/PackFile, checked against independent
// references: the documented byte offsets read by hand, zlib's crc32 and Imath's half.
#include <penumbra/bake/pack_writer.h>
#include <penumbra/runtime/pack.h>

#include <Imath/half.h>
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <random>

#include <unistd.h>

#include "runtime/pack_layout.h"
#include "test_data.h"

namespace {

using penumbra::bake::PackBuilder;
using penumbra::bake::PackObject;
using penumbra::runtime::PackFile;
using penumbra::runtime::PackObjectInfo;
using penumbra::runtime::PackView;
using penumbra::runtime::TransferStorage;
namespace pk = penumbra::runtime::pack;

PackObject makeObject(const std::string& name, std::size_t nv, std::size_t nt, std::uint32_t order,
                      std::uint32_t channels, TransferStorage storage, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-2.f, 2.f);
  PackObject o;
  o.name = name;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      o.worldFromObject[c][r] = (c == r ? 1.0 : 0.0) + 0.001 * (seed + 4 * c + r);
  o.albedo = {0.1f * (seed % 7), 0.5f, 0.9f};
  for (std::size_t v = 0; v < nv; ++v) {
    o.positions.push_back({u(rng), u(rng), u(rng)});
    glm::vec3 n{u(rng), u(rng), u(rng) + 5.f};
    o.normals.push_back(n / std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z));
  }
  std::uniform_int_distribution<std::uint32_t> idx(0, static_cast<std::uint32_t>(nv - 1));
  for (std::size_t t = 0; t < 3 * nt; ++t) o.indices.push_back(idx(rng));
  o.transferOrder = order;
  o.transferChannels = channels;
  o.transferStorage = storage;
  const std::size_t n = nv * order * order * channels;
  for (std::size_t k = 0; k < n; ++k) {
    // Spread over many binades, including float16 subnormals.
    o.transfer.push_back(u(rng) * std::ldexp(1.f, static_cast<int>(k % 23) - 18));
  }
  return o;
}

std::vector<PackObject> sampleObjects() {
  std::vector<PackObject> v;
  v.push_back(makeObject("hero", 500, 800, 3, 3, TransferStorage::kFloat32, 1));
  v.push_back(makeObject("floor", 301, 400, 4, 1, TransferStorage::kFloat16, 2));
  v.back().albedoInTransfer = false;
  v.push_back(makeObject("prop/irradiance-only", 64, 90, 0, 0, TransferStorage::kFloat32, 3));
  v.push_back(makeObject("order8", 17, 20, 8, 3, TransferStorage::kFloat16, 4));
  v.push_back(makeObject("order1", 5, 1, 1, 1, TransferStorage::kFloat32, 5));
  return v;
}

std::string buildPack(const std::vector<PackObject>& objects) {
  PackBuilder b;
  for (const PackObject& o : objects) {
    penumbra::core::Status s = b.addObject(o);
    EXPECT_TRUE(s.isOk()) << s.message();
  }
  EXPECT_TRUE(
      b.setMetadataJson(R"({"tool": "penumbra-bake test", "settings": {"samples": 256}})").isOk());
  auto bytes = b.serialize();
  EXPECT_TRUE(bytes.hasValue()) << bytes.status().message();
  return bytes.hasValue() ? *bytes : std::string();
}

// A 64-byte-aligned copy, as an mmap'ed file would be.
struct AlignedBytes {
  explicit AlignedBytes(const std::string& s)
      : p(static_cast<unsigned char*>(::operator new[](s.size() + 64, std::align_val_t(64)))),
        n(s.size()) {
    std::memcpy(p, s.data(), s.size());
  }
  ~AlignedBytes() { ::operator delete[](p, std::align_val_t(64)); }
  unsigned char* p;
  std::size_t n;
};

std::uint32_t rd32(const std::string& s, std::size_t off) {
  std::uint32_t v;
  std::memcpy(&v, s.data() + off, 4);
  return v;
}
std::uint64_t rd64(const std::string& s, std::size_t off) {
  std::uint64_t v;
  std::memcpy(&v, s.data() + off, 8);
  return v;
}
std::uint32_t zlibCrc(const void* p, std::size_t n) {
  return static_cast<std::uint32_t>(
      ::crc32(::crc32(0L, Z_NULL, 0), static_cast<const Bytef*>(p), static_cast<uInt>(n)));
}

TEST(PackRoundTrip, MultiObjectValuesExact) {
  const std::vector<PackObject> objects = sampleObjects();
  const std::string bytes = buildPack(objects);
  AlignedBytes buf(bytes);
  auto view = PackView::parse(buf.p, buf.n, "roundtrip");
  ASSERT_TRUE(view.hasValue()) << view.status().message();
  EXPECT_EQ(view->versionMajor(), 1u);
  EXPECT_EQ(view->versionMinor(), 0u);
  ASSERT_EQ(view->objectCount(), objects.size());
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const PackObject& o = objects[i];
    SCOPED_TRACE(o.name);
    const PackObjectInfo& info = view->object(i);
    EXPECT_EQ(info.name, o.name);
    EXPECT_EQ(view->findObject(o.name), std::optional<std::size_t>(i));
    EXPECT_EQ(info.vertexCount, o.positions.size());
    EXPECT_EQ(info.triangleCount, o.indices.size() / 3);
    EXPECT_EQ(info.order, o.transferOrder);
    EXPECT_EQ(info.channels, o.transferChannels);
    EXPECT_EQ(info.hasTransfer(), o.transferOrder != 0);
    EXPECT_EQ(info.albedoInTransfer, o.albedoInTransfer);
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r)
        EXPECT_EQ(info.worldFromObject[4 * c + r], o.worldFromObject[c][r]);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(info.albedo[c], o.albedo[c]);

    auto pos = view->positions(i);
    auto nrm = view->normals(i);
    auto ind = view->indices(i);
    ASSERT_EQ(pos.size(), 3 * o.positions.size());
    ASSERT_EQ(nrm.size(), 3 * o.normals.size());
    ASSERT_EQ(ind.size(), o.indices.size());
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(pos.data()) % 64, 0u);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(ind.data()) % 64, 0u);
    for (std::size_t v = 0; v < o.positions.size(); ++v) {
      for (int c = 0; c < 3; ++c) {
        ASSERT_EQ(pos[3 * v + c], o.positions[v][c]);
        ASSERT_EQ(nrm[3 * v + c], o.normals[v][c]);
      }
    }
    for (std::size_t k = 0; k < o.indices.size(); ++k) ASSERT_EQ(ind[k], o.indices[k]);

    const std::size_t nt = o.transfer.size();
    ASSERT_EQ(info.transferValueCount(), nt);
    std::vector<float> t(nt);
    view->copyTransferFloat32(i, t.data(), t.size());
    if (o.transferStorage == TransferStorage::kFloat32 || o.transferOrder == 0) {
      EXPECT_TRUE(view->transferFloat16Bits(i).empty());
      ASSERT_EQ(view->transferFloat32(i).size(), nt);
      for (std::size_t k = 0; k < nt; ++k) {
        ASSERT_EQ(view->transferFloat32(i)[k], o.transfer[k]);
        ASSERT_EQ(t[k], o.transfer[k]);
      }
    } else {
      EXPECT_TRUE(view->transferFloat32(i).empty());
      auto bits = view->transferFloat16Bits(i);
      ASSERT_EQ(bits.size(), nt);
      for (std::size_t k = 0; k < nt; ++k) {
        // Nearest half: relative error <= 2^-11 for normals, absolute <= 2^-25 for subnormals.
        const float x = o.transfer[k];
        ASSERT_LE(std::fabs(t[k] - x), std::ldexp(std::fabs(x), -11) + std::ldexp(1.f, -25)) << k;
        ASSERT_EQ(bits[k], Imath::half(x).bits()) << k;
      }
    }
  }
  EXPECT_FALSE(view->findObject("missing").has_value());
  const std::string meta(view->metadataJson());
  EXPECT_NE(meta.find("\"tool\": \"penumbra-bake test\""), std::string::npos) << meta;
  EXPECT_NE(meta.find("\"format\": \"penumbra-pnb\""), std::string::npos) << meta;
  EXPECT_NE(meta.find("\"name\": \"prop/irradiance-only\""), std::string::npos) << meta;
}

TEST(PackRoundTrip, HalfToFloatMatchesImathForAllBitPatterns) {
  for (std::uint32_t b = 0; b < 65536; ++b) {
    Imath::half h;
    h.setBits(static_cast<std::uint16_t>(b));
    const float ref = static_cast<float>(h);
    const float got = pk::halfToFloat(static_cast<std::uint16_t>(b));
    if (std::isnan(ref)) {
      ASSERT_TRUE(std::isnan(got)) << b;
    } else {
      ASSERT_EQ(std::memcmp(&ref, &got, 4), 0) << "bits " << b << ": " << got << " vs " << ref;
    }
  }
}

TEST(PackRoundTrip, Crc32MatchesZlib) {
  std::mt19937 rng(7);
  std::vector<unsigned char> data(5000);
  for (auto& c : data) c = static_cast<unsigned char>(rng());
  for (std::size_t start : {0u, 1u, 3u, 7u}) {
    for (std::size_t len : {0u, 1u, 7u, 8u, 9u, 63u, 64u, 1000u, 4993u}) {
      ASSERT_EQ(pk::crc32(data.data() + start, len), zlibCrc(data.data() + start, len))
          << start << " " << len;
    }
  }
  // Continuation over pieces equals one pass.
  EXPECT_EQ(pk::crc32(data.data() + 100, 900, pk::crc32(data.data(), 100)),
            zlibCrc(data.data(), 1000));
  // The published check value of CRC-32/ISO-HDLC.
  EXPECT_EQ(pk::crc32("123456789", 9), 0xCBF43926u);
}

TEST(PackRoundTrip, LayoutMatchesTheDocumentedOffsets) {
  const std::string s = buildPack(sampleObjects());
  ASSERT_GE(s.size(), 64u);
  EXPECT_EQ(s.substr(0, 8), "PNMBRPAK");
  EXPECT_EQ(rd32(s, 8), 1u);
  EXPECT_EQ(rd32(s, 12), 0u);
  const std::uint32_t count = rd32(s, 16);
  const std::uint64_t table = rd64(s, 24);
  EXPECT_EQ(rd64(s, 32), s.size());
  EXPECT_EQ(rd32(s, 60), zlibCrc(s.data(), 60));
  for (std::size_t b = 44; b < 60; ++b) EXPECT_EQ(s[b], 0) << "reserved header byte " << b;
  EXPECT_EQ(rd32(s, 20), 0u);
  EXPECT_EQ(table % 64, 0u);
  ASSERT_LE(table + 32u * count, s.size());
  EXPECT_EQ(rd32(s, 40), zlibCrc(s.data() + table, 32u * count));
  // 5 objects: META STRS OBJS + 4 chunks each, one without TRSF.
  EXPECT_EQ(count, 3u + 4 * 4 + 3);
  std::vector<char> covered(s.size(), 0);
  std::fill(covered.begin(), covered.begin() + 64, 1);
  std::fill(covered.begin() + table, covered.begin() + table + 32 * count, 1);
  for (std::uint32_t i = 0; i < count; ++i) {
    const std::size_t e = table + 32 * i;
    const std::uint64_t off = rd64(s, e + 8), size = rd64(s, e + 16);
    EXPECT_EQ(off % 64, 0u) << "chunk " << i;
    ASSERT_LE(off + size, s.size());
    EXPECT_EQ(rd32(s, e + 24), zlibCrc(s.data() + off, size)) << "chunk " << i;
    for (std::uint64_t b = off; b < off + size; ++b) {
      ASSERT_FALSE(covered[b]) << "chunk " << i << " overlaps at " << b;
      covered[b] = 1;
    }
  }
  for (std::size_t b = 0; b < s.size(); ++b) {
    if (!covered[b]) {
      ASSERT_EQ(s[b], 0) << "padding byte " << b << " not zero";
    }
  }
  // The first object record (OBJS is chunk 2) by hand: vertex count at +8, order at +16, albedo at
  // +160.
  const std::uint64_t objs = rd64(s, table + 32 * 2 + 8);
  EXPECT_EQ(rd32(s, table + 32 * 2), pk::fourcc("OBJS"));
  EXPECT_EQ(rd32(s, objs + 8), 500u);
  EXPECT_EQ(rd32(s, objs + 12), 800u);
  EXPECT_EQ(rd32(s, objs + 16), 3u);
  EXPECT_EQ(rd32(s, objs + 20), 3u);
  float albedo1;
  std::memcpy(&albedo1, s.data() + objs + 164, 4);
  EXPECT_EQ(albedo1, 0.5f);
  EXPECT_EQ(rd32(s, objs + 256 + 24), 1u);                 // second object stores float16
  EXPECT_EQ(rd32(s, objs + 2 * 256 + 184), pk::kNoChunk);  // third has no transfer
}

// Deterministic packs (exact binary fractions only, no random distributions) whose bytes are
// pinned below: a 1.0 pack (float32 and float16 transfer, an object without transfer) and a 1.1
// pack (a hand-made quantized wavelet transport).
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

// Face size 1 (6 lights), 4 vertex rows, one run per light in block 0.
penumbra::core::WaveletTransport fixedWavelet() {
  penumbra::core::WaveletTransport t;
  t.faceSize = 1;
  t.rows = 4;
  t.quantized = true;
  t.bits = 8;
  t.lightRunBegin = {0, 1, 2, 3, 4, 5, 6};
  t.runBlock = {0, 0, 0, 0, 0, 0};
  t.runNnzBegin = {0, 1, 3, 4, 6, 8, 9};
  t.rowInBlock = {0, 1, 3, 2, 0, 3, 1, 2, 3};
  t.qvalue = {127, -5, 64, 1, -127, 33, 2, -2, 100};
  t.runScale = {0.5f, 0.25f, 0.125f, 1.0f, 2.0f, 0.0625f};
  t.columnNorm = {1.0f, 0.5f, 0.25f, 0.75f, 0.0f, 2.0f};
  t.albedo = {0.5f, 0.5f, 0.5f, 0.25f, 0.5f, 0.75f, 1.0f, 0.0f, 0.5f, 0.125f, 0.25f, 0.375f};
  return t;
}

std::string fixedPack(bool wavelet) {
  PackBuilder b;
  EXPECT_TRUE(b.addObject(fixedTetrahedron("mono", 2, 1, TransferStorage::kFloat32)).isOk());
  EXPECT_TRUE(b.addObject(fixedTetrahedron("rgb-half", 3, 3, TransferStorage::kFloat16)).isOk());
  PackObject mesh = fixedTetrahedron("mesh", 0, 0, TransferStorage::kFloat32);
  if (wavelet) {
    mesh.hasWavelet = true;
    mesh.wavelet = fixedWavelet();
  }
  EXPECT_TRUE(b.addObject(std::move(mesh)).isOk());
  EXPECT_TRUE(b.setMetadataJson(R"({"tool": "golden", "settings": {"order": 3}})").isOk());
  auto bytes = b.serialize();
  EXPECT_TRUE(bytes.hasValue()) << bytes.status().message();
  return bytes.hasValue() ? *bytes : std::string();
}

// The bytes of packs without 1.2 content are those the 1.1 writer produced (sizes and zlib CRC-32s
// recorded from it, commit e91aac1): adding chunk types changed no older file.
TEST(PackRoundTrip, PacksWithoutNewChunksAreByteIdenticalToEarlierWriters) {
  const std::string base = fixedPack(false), wavelet = fixedPack(true);
  EXPECT_EQ(rd32(base, 12), 0u);     // 1.0
  EXPECT_EQ(rd32(wavelet, 12), 1u);  // 1.1
  EXPECT_EQ(base.size(), 3184u);
  EXPECT_EQ(zlibCrc(base.data(), base.size()), 0x8c57ea04u);
  EXPECT_EQ(wavelet.size(), 4656u);
  EXPECT_EQ(zlibCrc(wavelet.data(), wavelet.size()), 0x039e60deu);
  for (const std::string* s : {&base, &wavelet}) {
    AlignedBytes buf(*s);
    auto view = PackView::parse(buf.p, buf.n, "golden");
    ASSERT_TRUE(view.hasValue()) << view.status().message();
    EXPECT_FALSE(view->hasEnvironment());
    EXPECT_EQ(view->scene(), nullptr);
    EXPECT_EQ(view->headerCrc(), rd32(*s, 60));
  }
}

std::string readFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

TEST(PackRoundTrip, ByteIdenticalWhenWrittenTwice) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("penumbra_pack_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string a = (dir / "a.pnb").string(), b = (dir / "b.pnb").string();
  {
    PackBuilder builder;
    for (PackObject& o : sampleObjects()) ASSERT_TRUE(builder.addObject(std::move(o)).isOk());
    ASSERT_TRUE(builder.setMetadataJson(R"({"k": 1})").isOk());
    ASSERT_TRUE(builder.write(a).isOk());
  }
  {
    PackBuilder builder;  // a fresh builder from the same input
    for (PackObject& o : sampleObjects()) ASSERT_TRUE(builder.addObject(std::move(o)).isOk());
    ASSERT_TRUE(builder.setMetadataJson(R"({"k": 1})").isOk());
    ASSERT_TRUE(builder.write(b).isOk());
    auto mem = builder.serialize();
    ASSERT_TRUE(mem.hasValue());
    EXPECT_EQ(*mem, readFile(b));
  }
  const std::string fa = readFile(a), fb = readFile(b);
  ASSERT_GT(fa.size(), 10000u);
  EXPECT_TRUE(fa == fb) << "two writes of the same input differ";

  auto file = PackFile::open(a);
  ASSERT_TRUE(file.hasValue()) << file.status().message();
  EXPECT_TRUE(file->isMapped());
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(file->view().positions(0).data()) % 64, 0u);
  PackFile moved = std::move(file).value();
  ASSERT_EQ(moved->objectCount(), 5u);
  EXPECT_EQ(moved->object(1).name, "floor");
  EXPECT_EQ(moved->positions(0)[0], sampleObjects()[0].positions[0].x);
  std::filesystem::remove_all(dir);
}

TEST(PackRoundTrip, OpenReportsIoAndEmptyFiles) {
  auto missing = PackFile::open("/nonexistent/dir/x.pnb");
  ASSERT_FALSE(missing.hasValue());
  EXPECT_EQ(missing.status().errorClass(), penumbra::core::ErrorClass::kIo);
  EXPECT_NE(missing.status().message().find("/nonexistent/dir/x.pnb"), std::string::npos);

  const auto path = std::filesystem::temp_directory_path() /
                    ("penumbra_empty_" + std::to_string(::getpid()) + ".pnb");
  { std::ofstream f(path); }
  auto empty = PackFile::open(path.string());
  ASSERT_FALSE(empty.hasValue());
  EXPECT_EQ(empty.status().errorClass(), penumbra::core::ErrorClass::kInvalidInput);
  EXPECT_NE(empty.status().message().find("shorter than the 64-byte header"), std::string::npos)
      << empty.status().message();
  std::filesystem::remove(path);
}

TEST(PackRoundTrip, EmptyPackIsValid) {
  PackBuilder b;
  auto bytes = b.serialize();
  ASSERT_TRUE(bytes.hasValue());
  AlignedBytes buf(*bytes);
  auto view = PackView::parse(buf.p, buf.n);
  ASSERT_TRUE(view.hasValue()) << view.status().message();
  EXPECT_EQ(view->objectCount(), 0u);
  EXPECT_NE(view->metadataJson().find("penumbra-pnb"), std::string::npos);
}

TEST(PackWriter, RejectsBadObjects) {
  auto expectInvalid = [](PackObject o, const std::string& needle) {
    PackBuilder b;
    penumbra::core::Status s = b.addObject(std::move(o));
    ASSERT_FALSE(s.isOk()) << needle;
    EXPECT_EQ(s.errorClass(), penumbra::core::ErrorClass::kInvalidInput);
    EXPECT_NE(s.message().find(needle), std::string::npos) << s.message();
  };
  PackObject base = makeObject("bad", 10, 5, 2, 3, TransferStorage::kFloat32, 9);
  {
    PackObject o = base;
    o.indices[4] = 10;
    expectInvalid(o, "index 10");
  }
  {
    PackObject o = base;
    o.normals.pop_back();
    expectInvalid(o, "normals");
  }
  {
    PackObject o = base;
    o.indices.pop_back();
    expectInvalid(o, "triangle list");
  }
  {
    PackObject o = base;
    o.transfer.pop_back();
    expectInvalid(o, "transfer values");
  }
  {
    PackObject o = base;
    o.transferOrder = 9;
    o.transfer.resize(10 * 81 * 3);
    expectInvalid(o, "order 9");
  }
  {
    PackObject o = base;
    o.transferChannels = 2;
    expectInvalid(o, "2 transfer channels");
  }
  {
    PackObject o = base;
    o.transfer[3] = NAN;
    expectInvalid(o, "not finite");
  }
  {
    PackObject o = base;
    o.positions[2].y = INFINITY;
    expectInvalid(o, "non-finite");
  }
  {
    PackObject o = base;
    o.transferStorage = TransferStorage::kFloat16;
    o.transfer[0] = 70000.f;
    expectInvalid(o, "float16");
  }
  {
    PackObject o = base;
    o.name.clear();
    expectInvalid(o, "empty name");
  }
  PackBuilder b;
  ASSERT_TRUE(b.addObject(base).isOk());
  EXPECT_FALSE(b.addObject(base).isOk());  // same name twice
  EXPECT_FALSE(b.setMetadataJson("[1, 2]").isOk());
  EXPECT_FALSE(b.setMetadataJson("{\"a\": ").isOk());
  // float16's largest finite value is accepted.
  PackObject h = base;
  h.name = "h";
  h.transferStorage = TransferStorage::kFloat16;
  h.transfer[0] = 65504.f;
  EXPECT_TRUE(b.addObject(h).isOk());
}

}  // namespace
