// Format 1.2 chunks of the .pnb pack: environment lighting (ENVH ESHR ESHW EWIN ECUB) and the scene
// manifest (SCNH SUNT SENV SOBJ SPRT). Exact round trips of hand-made values, the byte offsets of
// docs/PACK_FORMAT.md read by hand, one corrupt pack per reader check (bytes patched at the
// documented offsets, checksums re-fixed by zlib so that the check itself, not a CRC, has to catch
// it) and random mutations that must never crash.
#include <penumbra/bake/pack_writer.h>
#include <penumbra/core/environment_lighting.h>
#include <penumbra/runtime/pack.h>

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "pack_bytes.h"

namespace {

namespace core = penumbra::core;
using penumbra::bake::PackBuilder;
using penumbra::bake::PackObject;
using penumbra::bake::PackSceneDesc;
using penumbra::bake::PackSceneObject;
using penumbra::runtime::PackOptions;
using penumbra::runtime::PackView;
using penumbra::runtime::SceneManifestView;
using penumbra::runtime::SceneUnitKind;

using penumbra::test::tag;
using penumbra::test::zlibCrc;

// The shared byte editor (pack_bytes.h) and what these tests read besides: a chunk by type (a
// failure when there is none) and STRS text.
struct Bytes : penumbra::test::PackBytes {
  std::uint32_t chunk(std::uint32_t t) const {
    const std::uint32_t i = find(t);
    if (i != 0xFFFFFFFFu) return i;
    ADD_FAILURE() << "no chunk of that type";
    return 0;
  }
  std::size_t payloadOf(std::uint32_t t) const { return payload(chunk(t)); }
  // STRS text of the (offset, length) string field at `off`.
  std::string text(std::size_t off) const {
    return s.substr(payloadOf(tag("STRS")) + u32(off), u32(off + 4));
  }
};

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

// ---- Environment lighting ---------------------------------------------------------------------

int band(int i) { return static_cast<int>(std::sqrt(static_cast<double>(i))); }

// Order 3, cube faces 2×2, every value a distinct binary fraction; windowed = radiance × factor.
core::EnvironmentLighting sampleLighting() {
  core::EnvironmentLighting l;
  l.name = "sunrise";
  l.source = "sunrise.exr";
  l.order = 3;
  for (int i = 0; i < 64; ++i) {
    l.radiance.push_back({1.0 + i / 8.0, 0.5 - (i % 4) / 16.0, std::ldexp(1.0, -(i % 7))});
  }
  l.window.mode = core::ShWindow::kAuto;
  l.window.shape = core::ShWindow::kHann;
  l.window.width = 3.75;
  l.window.factors = {1.0, 0.75, 0.375};
  l.window.minIrradiance = 0.015625;
  for (int i = 0; i < 9; ++i) l.windowed.push_back(l.radiance[i] * l.window.factors[band(i)]);
  l.totalEnergy = 12.5;
  l.cube.kind = core::EnvironmentMap::Kind::kCube;
  l.cube.source = l.source;
  for (int f = 0; f < 6; ++f) {
    l.cube.faces[f] = core::ImageRgb(2, 2);
    for (std::size_t k = 0; k < 12; ++k) l.cube.faces[f].rgb[k] = f + 0.125f * k;
  }
  return l;
}

Bytes environmentPack(bool withObject = false) {
  PackBuilder b;
  if (withObject) {
    PackObject o;
    o.name = "tri";
    o.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    o.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    o.indices = {0, 1, 2};
    EXPECT_TRUE(b.addObject(o).isOk());
  }
  const core::Status s = b.setEnvironment(sampleLighting());
  EXPECT_TRUE(s.isOk()) << s.message();
  auto bytes = b.serialize();
  EXPECT_TRUE(bytes.hasValue()) << bytes.status().message();
  return {bytes.hasValue() ? *bytes : std::string()};
}

void expectSameLighting(const core::EnvironmentLighting& got,
                        const core::EnvironmentLighting& want) {
  EXPECT_EQ(got.name, want.name);
  EXPECT_EQ(got.source, want.source);
  EXPECT_EQ(got.order, want.order);
  ASSERT_EQ(got.radiance.size(), want.radiance.size());
  for (std::size_t i = 0; i < want.radiance.size(); ++i)
    EXPECT_EQ(got.radiance[i], want.radiance[i]);
  ASSERT_EQ(got.windowed.size(), want.windowed.size());
  for (std::size_t i = 0; i < want.windowed.size(); ++i)
    EXPECT_EQ(got.windowed[i], want.windowed[i]);
  EXPECT_EQ(got.window.mode, want.window.mode);
  EXPECT_EQ(got.window.shape, want.window.shape);
  EXPECT_EQ(got.window.width, want.window.width);
  EXPECT_EQ(got.window.factors, want.window.factors);
  EXPECT_EQ(got.window.minIrradiance, want.window.minIrradiance);
  EXPECT_EQ(got.totalEnergy, want.totalEnergy);
  EXPECT_EQ(got.cube.kind, core::EnvironmentMap::Kind::kCube);
  EXPECT_EQ(got.cube.source, want.source);
  EXPECT_EQ(got.cubeFaceSize(), want.cubeFaceSize());
  for (int f = 0; f < 6; ++f) {
    EXPECT_EQ(got.cube.faces[f].width, want.cube.faces[f].width);
    EXPECT_EQ(got.cube.faces[f].height, want.cube.faces[f].height);
    EXPECT_EQ(got.cube.faces[f].rgb, want.cube.faces[f].rgb) << "face " << f;
  }
}

TEST(PackEnvironment, RoundTripExact) {
  for (bool withObject : {false, true}) {
    SCOPED_TRACE(withObject ? "with an object" : "alone");
    const Bytes b = environmentPack(withObject);
    Aligned a(b.s);
    auto v = PackView::parse(a.p, a.n, "env.pnb");
    ASSERT_TRUE(v.hasValue()) << v.status().message();
    EXPECT_EQ(v->versionMajor(), 1u);
    EXPECT_EQ(v->versionMinor(), 2u);
    EXPECT_EQ(v->objectCount(), withObject ? 1u : 0u);
    EXPECT_EQ(v->scene(), nullptr);
    ASSERT_TRUE(v->hasEnvironment());
    EXPECT_EQ(v->environmentName(), "sunrise");
    expectSameLighting(v->environment(), sampleLighting());
    EXPECT_TRUE(core::validateEnvironmentLighting(v->environment()).isOk());
    EXPECT_NE(v->metadataJson().find("\"version\": \"1.2\""), std::string::npos);
    EXPECT_NE(v->metadataJson().find("\"environment\""), std::string::npos);
    EXPECT_EQ(v->headerCrc(), b.u32(60));
  }
}

TEST(PackEnvironment, LayoutMatchesTheDocumentedOffsets) {
  const Bytes b = environmentPack();
  EXPECT_EQ(b.u32(12), 2u);  // minor version
  const std::uint32_t envh = b.chunk(tag("ENVH"));
  EXPECT_EQ(b.u32(b.entry(envh) + 4), 0u);     // bytes
  EXPECT_EQ(b.u64(b.entry(envh) + 16), 128u);  // size
  EXPECT_EQ(b.u32(b.entry(envh) + 28), 1u);    // count
  const std::size_t h = b.payload(envh);
  EXPECT_EQ(h % 64, 0u);
  EXPECT_EQ(b.u32(h + 0), 1u);  // layout version
  EXPECT_EQ(b.text(h + 4), "sunrise");
  EXPECT_EQ(b.text(h + 12), "sunrise.exr");
  EXPECT_EQ(b.u32(h + 20), 3u);  // order
  EXPECT_EQ(b.u32(h + 24), 8u);  // radiance order
  EXPECT_EQ(b.u32(h + 28), 3u);  // mode kAuto
  EXPECT_EQ(b.u32(h + 32), 1u);  // shape kHann
  EXPECT_EQ(b.u32(h + 36), 2u);  // S
  EXPECT_EQ(b.f64(h + 40), 3.75);
  EXPECT_EQ(b.f64(h + 48), 0.015625);
  EXPECT_EQ(b.f64(h + 56), 12.5);
  for (std::size_t k = 80; k < 128; ++k) EXPECT_EQ(b.s[h + k], 0) << "reserved byte " << k;
  const char* types[4] = {"ESHR", "ESHW", "EWIN", "ECUB"};
  const std::uint32_t elements[4] = {6, 6, 6, 1}, counts[4] = {64, 9, 3, 24};
  const std::uint64_t sizes[4] = {64 * 24, 9 * 24, 3 * 8, 24 * 12};
  for (int k = 0; k < 4; ++k) {
    const std::uint32_t c = b.u32(h + 64 + 4 * k);
    ASSERT_LT(c, b.count());
    EXPECT_EQ(b.s.substr(b.entry(c), 4), types[k]);
    EXPECT_EQ(b.u32(b.entry(c) + 4), elements[k]) << types[k];
    EXPECT_EQ(b.u64(b.entry(c) + 16), sizes[k]) << types[k];
    EXPECT_EQ(b.u32(b.entry(c) + 28), counts[k]) << types[k];
  }
  const core::EnvironmentLighting l = sampleLighting();
  const std::size_t shr = b.payload(b.u32(h + 64)), shw = b.payload(b.u32(h + 68));
  const std::size_t win = b.payload(b.u32(h + 72)), cub = b.payload(b.u32(h + 76));
  EXPECT_EQ(b.f64(shr + 24 * 5 + 8), l.radiance[5].y);  // coefficient 5, green
  EXPECT_EQ(b.f64(shw + 24 * 8 + 16), l.windowed[8].z);
  EXPECT_EQ(b.f64(win + 8 * 2), 0.375);
  // Face-major, row-major, RGB: face 3, texel (x 1, y 1) = texel 3, blue.
  EXPECT_EQ(b.f32(cub + 4 * ((3 * 4 + 3) * 3 + 2)), l.cube.faces[3].rgb[3 * 3 + 2]);
}

TEST(PackEnvironment, WriterValidatesAndReplaces) {
  const auto expectInvalid = [](core::EnvironmentLighting l, const std::string& needle) {
    PackBuilder b;
    const core::Status s = b.setEnvironment(std::move(l));
    ASSERT_FALSE(s.isOk()) << needle;
    EXPECT_EQ(s.errorClass(), core::ErrorClass::kInvalidInput);
    EXPECT_NE(s.message().find(needle), std::string::npos) << s.message();
  };
  {
    core::EnvironmentLighting l = sampleLighting();
    l.windowed[4].x += 0.5;
    expectInvalid(l, "windowed coefficient 4");
  }
  {
    core::EnvironmentLighting l = sampleLighting();
    l.name.clear();
    expectInvalid(l, "empty name");
  }
  {
    core::EnvironmentLighting l = sampleLighting();
    l.source.clear();
    expectInvalid(l, "source is empty");
  }
  {
    core::EnvironmentLighting l = sampleLighting();
    l.window.shape = core::ShWindow::kAuto;
    expectInvalid(l, "is not a window");
  }
  {
    core::EnvironmentLighting l = sampleLighting();
    l.cube.faces[4].rgb.pop_back();
    expectInvalid(l, "cube faces are not 2×2 RGB images");
  }
  {
    core::EnvironmentLighting l = sampleLighting();
    l.totalEnergy = -1;
    expectInvalid(l, "total energy");
  }
  {
    core::EnvironmentLighting l = sampleLighting();
    l.order = 0;
    expectInvalid(l, "SH order 0");
  }
  // A second call replaces the first.
  PackBuilder b;
  core::EnvironmentLighting other = sampleLighting();
  other.name = "first";
  ASSERT_TRUE(b.setEnvironment(other).isOk());
  ASSERT_TRUE(b.setEnvironment(sampleLighting()).isOk());
  const auto bytes = b.serialize();
  ASSERT_TRUE(bytes.hasValue());
  EXPECT_EQ(*bytes, environmentPack().s);
}

TEST(PackEnvironmentCorrupt, Header) {
  const Bytes good = environmentPack();
  const std::size_t h = good.payloadOf(tag("ENVH"));
  const auto patched = [&](std::size_t off, std::uint32_t v) {
    Bytes b = good;
    b.set32(h + off, v);
    b.fixCrcs();
    return b.s;
  };
  EXPECT_REJECTED(patched(0, 2), "the environment lighting has layout version 2, expected 1");
  EXPECT_REJECTED(patched(4, 1000),
                  "the environment lighting has its name at bytes 1000+7, outside the 18-byte "
                  "string chunk");
  EXPECT_REJECTED(patched(8, 0), "the environment lighting has its name at bytes 0+0");
  EXPECT_REJECTED(patched(16, 12), "environment 'sunrise' has its source at bytes 7+12");
  EXPECT_REJECTED(patched(20, 9), "environment 'sunrise' has SH order 9, outside 1..8");
  EXPECT_REJECTED(patched(20, 4),
                  "environment 'sunrise': its ESHW chunk holds 9 elements, "
                  "expected 16");
  EXPECT_REJECTED(patched(24, 7), "radiance SH of order 7, expected 8");
  EXPECT_REJECTED(patched(32, 3), "window mode 3 and shape 3");
  EXPECT_REJECTED(patched(28, 4), "window mode 4 and shape 1");
  EXPECT_REJECTED(patched(36, 3), "cube face size 3, not a power of two in 1..1024");
  EXPECT_REJECTED(patched(36, 2048), "cube face size 2048");
  EXPECT_REJECTED(patched(36, 4), "its ECUB chunk holds 24 elements, expected 96");
  EXPECT_REJECTED(patched(64 + 12, 99), "environment 'sunrise' refers to chunk 99 for its ECUB");
  EXPECT_REJECTED(patched(64 + 12, good.u32(h + 64)), "for its ECUB but that chunk is ESHR");
  EXPECT_REJECTED(patched(100, 1), "environment 'sunrise' has non-zero reserved header bytes");
  {
    Bytes b = good;
    b.setF64(h + 56, -1.0);
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "has total energy -1.000000, expected finite and >= 0");
    b.setF64(h + 56, std::numeric_limits<double>::infinity());
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "has total energy inf");
  }
  {
    Bytes b = good;
    b.setF64(h + 40, std::nan(""));
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "window width or minimum irradiance that is not finite");
  }
}

TEST(PackEnvironmentCorrupt, ArraysAndCounts) {
  const Bytes good = environmentPack();
  const std::uint32_t shr = good.chunk(tag("ESHR")), shw = good.chunk(tag("ESHW"));
  const std::uint32_t win = good.chunk(tag("EWIN")), cub = good.chunk(tag("ECUB"));
  {
    Bytes b = good;
    b.setF64(b.payload(shr) + 24 * 5 + 8, std::nan(""));
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "environment 'sunrise': radiance coefficient 5 is not finite");
  }
  {
    Bytes b = good;
    b.setF64(b.payload(shw) + 24 * 2, -std::numeric_limits<double>::infinity());
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "windowed coefficient 2 is not finite");
  }
  {
    Bytes b = good;
    b.setF64(b.payload(win) + 16, 1.5);
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "window factor of band 2 is 1.500000, outside [0, 1]");
  }
  {
    Bytes b = good;
    b.setF32(b.payload(cub) + 4 * ((2 * 4 + 1) * 3 + 0), std::numeric_limits<float>::infinity());
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "environment 'sunrise': cube texel 1 of face 2 is not finite");
  }
  {
    // Finite but inconsistent: what only core::validateEnvironmentLighting sees.
    Bytes b = good;
    b.setF64(b.payload(shw) + 24 * 4, b.f64(b.payload(shw) + 24 * 4) * 1.01);
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "environment 'sunrise': windowed coefficient 4 is not radiance × window");
  }
  {
    // A truncated ECUB with a consistent size (the last texel cut off): the count no longer
    // matches 6·S².
    Bytes b = good;
    b.set32(b.entry(cub) + 28, 23);
    b.set64(b.entry(cub) + 16, 23 * 12);
    std::memset(&b.s[b.payload(cub) + 23 * 12], 0, 12);
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "environment 'sunrise': its ECUB chunk holds 23 elements, expected 24");
  }
  {
    Bytes b = good;
    b.set32(b.entry(cub) + 28, 23);  // size still 24 texels
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "holds 288 bytes for 23 elements of 12 bytes");
  }
  {
    Bytes b = good;
    b.set32(b.entry(shr) + 28, 0x40000000u + 64);  // 24·count wraps in 32 bits, not in 64
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "elements of 24 bytes");
  }
  {
    Bytes b = good;
    b.set32(b.entry(win) + 4, 1);  // float32 where float64 is required
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "(EWIN) has element type 1, expected 6 (float64)");
  }
  {
    Bytes b = good;
    b.s[b.payload(cub) + 5] ^= 0x20;  // no CRC fix: the checksum names the chunk and its owner
    EXPECT_REJECTED(b.s, "(ECUB of environment 'sunrise') has checksum");
  }
  {
    Bytes b = good;  // a header chunk of the other kind's size
    const std::uint32_t envh = b.chunk(tag("ENVH"));
    b.set32(b.entry(envh) + 0, tag("SCNH"));
    b.set32(b.entry(envh) + 4, 0);
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "(SCNH) holds 128 bytes, count 1 (expected one 64-byte header)");
  }
}

// ---- Scene manifest ---------------------------------------------------------------------------

glm::dmat3 rotationY(double radians) {
  const double c = std::cos(radians), s = std::sin(radians);
  glm::dmat3 m(1.0);
  m[0][0] = c;
  m[0][2] = -s;
  m[2][0] = s;
  m[2][2] = c;
  return m;
}

// Units 0 env.sky, 1 teapot.interreflected, 2 teapot.wavelet, 3 floor.mesh, 4 box.shadowed;
// objects teapot (hero, SH + wavelet), teapot-2 (instance of teapot, turned), floor (two mesh
// parts), box (SH); parts 0 teapot, 1 teapot-2, 2 floor/0, 3 floor/1, 4 box.
PackSceneDesc sampleScene() {
  using penumbra::bake::PackScenePart;
  PackSceneDesc d;
  d.name = "demo";
  d.seed = 0x123456789ABCDEF0ull;
  d.units = {{"env.sky", SceneUnitKind::kEnvironment, "env.sky.pnb", 0x11111111u},
             {"teapot.interreflected", SceneUnitKind::kInterreflected, "teapot.interreflected.pnb",
              0x22222222u},
             {"teapot.wavelet", SceneUnitKind::kWavelet, "teapot.wavelet.pnb", 0x33333333u},
             {"floor.mesh", SceneUnitKind::kMesh, "floor.mesh.pnb", 0x44444444u},
             {"box.shadowed", SceneUnitKind::kShadowed, "box.shadowed.pnb", 0x55555555u}};
  d.environments = {{"sky", "maps/sky.hdr", 0}};
  const auto part = [](const char* name, const char* packObject, double x) {
    PackScenePart p;
    p.name = name;
    p.packObject = packObject;
    p.worldFromObject[3] = glm::dvec4(x, 0.5, -x, 1.0);
    p.worldFromObject[0][0] = 2.0;
    return p;
  };
  PackSceneObject teapot;
  teapot.name = "teapot";
  teapot.hero = true;
  teapot.shUnit = 1;
  teapot.waveletUnit = 2;
  teapot.parts = {part("teapot", "teapot", 1.0)};
  PackSceneObject instance;
  instance.name = "teapot-2";
  instance.instanceOf = "teapot";
  instance.bakedFromWorld = rotationY(0.5);
  instance.shUnit = 1;
  instance.parts = {part("teapot-2", "teapot", 3.0)};
  PackSceneObject floor;
  floor.name = "floor";
  floor.meshUnit = 3;
  floor.parts = {part("floor/0", "floor/0", 0.0), part("floor/1", "floor/1", 0.25)};
  PackSceneObject box;
  box.name = "box";
  box.shUnit = 4;
  box.parts = {part("box", "box", -2.0)};
  d.objects = {teapot, instance, floor, box};
  return d;
}

Bytes scenePack(const PackSceneDesc& d = sampleScene()) {
  PackBuilder b;
  const core::Status s = b.setScene(d);
  EXPECT_TRUE(s.isOk()) << s.message();
  auto bytes = b.serialize();
  EXPECT_TRUE(bytes.hasValue()) << bytes.status().message();
  return {bytes.hasValue() ? *bytes : std::string()};
}

TEST(PackScene, RoundTripEveryField) {
  const PackSceneDesc d = sampleScene();
  const Bytes b = scenePack(d);
  Aligned a(b.s);
  auto v = PackView::parse(a.p, a.n, "scene.pnb");
  ASSERT_TRUE(v.hasValue()) << v.status().message();
  EXPECT_EQ(v->versionMinor(), 2u);
  EXPECT_EQ(v->objectCount(), 0u);
  EXPECT_FALSE(v->hasEnvironment());
  EXPECT_EQ(v->environmentName(), "");
  EXPECT_EQ(v->environment().order, 0);
  EXPECT_EQ(v->headerCrc(), b.u32(60));
  const SceneManifestView* m = v->scene();
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->name, "demo");
  EXPECT_EQ(m->seed, 0x123456789ABCDEF0ull);
  ASSERT_EQ(m->units.size(), d.units.size());
  for (std::size_t i = 0; i < d.units.size(); ++i) {
    EXPECT_EQ(m->units[i].id, d.units[i].id);
    EXPECT_EQ(m->units[i].kind, d.units[i].kind);
    EXPECT_EQ(m->units[i].file, d.units[i].file);
    EXPECT_EQ(m->units[i].headerCrc, d.units[i].headerCrc);
  }
  ASSERT_EQ(m->environments.size(), 1u);
  EXPECT_EQ(m->environments[0].name, "sky");
  EXPECT_EQ(m->environments[0].source, "maps/sky.hdr");
  EXPECT_EQ(m->environments[0].unit, 0u);
  ASSERT_EQ(m->objects.size(), d.objects.size());
  ASSERT_EQ(m->parts.size(), 5u);
  std::uint32_t part = 0;
  for (std::size_t i = 0; i < d.objects.size(); ++i) {
    const PackSceneObject& want = d.objects[i];
    const penumbra::runtime::SceneObjectRecord& got = m->objects[i];
    SCOPED_TRACE(want.name);
    EXPECT_EQ(got.name, want.name);
    EXPECT_EQ(got.instanceOf, want.instanceOf);
    EXPECT_EQ(got.hero, want.hero);
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r)
        EXPECT_EQ(got.bakedFromWorld[3 * c + r], want.bakedFromWorld[c][r]);
    EXPECT_EQ(got.shUnit, want.shUnit);
    EXPECT_EQ(got.waveletUnit, want.waveletUnit);
    EXPECT_EQ(got.meshUnit, want.meshUnit);
    EXPECT_EQ(got.firstPart, part);
    ASSERT_EQ(got.partCount, want.parts.size());
    for (std::size_t k = 0; k < want.parts.size(); ++k) {
      const penumbra::runtime::ScenePartRecord& p = m->parts[part + k];
      EXPECT_EQ(p.name, want.parts[k].name);
      EXPECT_EQ(p.packObject, want.parts[k].packObject);
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
          EXPECT_EQ(p.worldFromObject[4 * c + r], want.parts[k].worldFromObject[c][r]);
    }
    part += got.partCount;
  }
  EXPECT_EQ(m->objects[2].shUnit, penumbra::runtime::kNoSceneUnit);
  // Views into the buffer: zero copy.
  const auto* begin = reinterpret_cast<const char*>(a.p);
  EXPECT_TRUE(m->units[1].id.data() >= begin && m->units[1].id.data() < begin + a.n);
  EXPECT_NE(v->metadataJson().find("\"scene\""), std::string::npos);
}

TEST(PackScene, LayoutMatchesTheDocumentedOffsets) {
  const Bytes b = scenePack();
  const std::size_t h = b.payloadOf(tag("SCNH"));
  EXPECT_EQ(b.u64(b.entry(b.chunk(tag("SCNH"))) + 16), 64u);
  EXPECT_EQ(b.u32(h + 0), 1u);
  EXPECT_EQ(b.text(h + 4), "demo");
  EXPECT_EQ(b.u32(h + 12), 5u);  // units
  EXPECT_EQ(b.u64(h + 16), 0x123456789ABCDEF0ull);
  EXPECT_EQ(b.u32(h + 24), 1u);  // environments
  EXPECT_EQ(b.u32(h + 28), 4u);  // objects
  EXPECT_EQ(b.u32(h + 32), 5u);  // parts
  const char* types[4] = {"SUNT", "SENV", "SOBJ", "SPRT"};
  const std::uint64_t records[4] = {24, 24, 128, 144}, counts[4] = {5, 1, 4, 5};
  for (int k = 0; k < 4; ++k) {
    const std::uint32_t c = b.u32(h + 36 + 4 * k);
    EXPECT_EQ(b.s.substr(b.entry(c), 4), types[k]);
    EXPECT_EQ(b.u32(b.entry(c) + 4), 0u);
    EXPECT_EQ(b.u32(b.entry(c) + 28), counts[k]);
    EXPECT_EQ(b.u64(b.entry(c) + 16), counts[k] * records[k]);
  }
  for (std::size_t k = 52; k < 64; ++k) EXPECT_EQ(b.s[h + k], 0);
  const std::size_t unit = b.payloadOf(tag("SUNT")) + 24 * 2;
  EXPECT_EQ(b.text(unit + 0), "teapot.wavelet");
  EXPECT_EQ(b.u32(unit + 8), 4u);
  EXPECT_EQ(b.text(unit + 12), "teapot.wavelet.pnb");
  EXPECT_EQ(b.u32(unit + 20), 0x33333333u);
  const std::size_t env = b.payloadOf(tag("SENV"));
  EXPECT_EQ(b.text(env + 0), "sky");
  EXPECT_EQ(b.text(env + 8), "maps/sky.hdr");
  EXPECT_EQ(b.u32(env + 16), 0u);
  const std::size_t obj = b.payloadOf(tag("SOBJ")) + 128 * 1;  // teapot-2
  EXPECT_EQ(b.text(obj + 0), "teapot-2");
  EXPECT_EQ(b.u32(obj + 8), 0u);  // not a hero
  EXPECT_EQ(b.text(obj + 12), "teapot");
  EXPECT_EQ(b.u32(obj + 20), 1u);
  EXPECT_EQ(b.u32(obj + 24), 0xFFFFFFFFu);
  EXPECT_EQ(b.u32(obj + 28), 0xFFFFFFFFu);
  EXPECT_EQ(b.u32(obj + 32), 1u);                      // first part
  EXPECT_EQ(b.u32(obj + 36), 1u);                      // part count
  EXPECT_EQ(b.f64(obj + 40 + 8 * 2), -std::sin(0.5));  // column 0, row 2
  EXPECT_EQ(b.u32(b.payloadOf(tag("SOBJ")) + 8), 1u);  // teapot is a hero
  const std::size_t floor1 = b.payloadOf(tag("SPRT")) + 144 * 3;
  EXPECT_EQ(b.text(floor1 + 0), "floor/1");
  EXPECT_EQ(b.text(floor1 + 8), "floor/1");
  EXPECT_EQ(b.f64(floor1 + 16 + 8 * 12), 0.25);  // column 3, row 0
  EXPECT_EQ(b.f64(floor1 + 16 + 8 * 0), 2.0);
  // Each string once in STRS, however many records name it ("teapot" names an object, a part, a
  // pack object and a prototype).
  const std::size_t strs = b.payloadOf(tag("STRS"));
  const std::string all = b.s.substr(strs, b.u64(b.entry(b.chunk(tag("STRS"))) + 16));
  EXPECT_EQ(all.find("teapot.wavelet.pnb"), all.rfind("teapot.wavelet.pnb"));
}

TEST(PackScene, WriterValidates) {
  const auto expectInvalid = [](PackSceneDesc d, const std::string& needle) {
    PackBuilder b;
    const core::Status s = b.setScene(std::move(d));
    ASSERT_FALSE(s.isOk()) << needle;
    EXPECT_EQ(s.errorClass(), core::ErrorClass::kInvalidInput);
    EXPECT_NE(s.message().find(needle), std::string::npos) << s.message();
  };
  {
    PackSceneDesc d = sampleScene();
    d.units[3].id = "env.sky";
    expectInvalid(d, "two scene units have the id 'env.sky'");
  }
  {
    PackSceneDesc d = sampleScene();
    d.units[0].file = "../env.sky.pnb";
    expectInvalid(d, "not a plain file name");
  }
  {
    PackSceneDesc d = sampleScene();
    d.objects[3].shUnit = 3;
    expectInvalid(d, "scene object 'box' has SH unit 'floor.mesh', a mesh unit");
  }
  {
    PackSceneDesc d = sampleScene();
    d.objects[0].hero = false;
    expectInvalid(d, "scene object 'teapot' has a wavelet unit but is not a hero");
  }
  {
    PackSceneDesc d = sampleScene();
    d.objects[1].bakedFromWorld[0][0] = -d.objects[1].bakedFromWorld[0][0];  // now a reflection
    d.objects[1].bakedFromWorld[0][2] = -d.objects[1].bakedFromWorld[0][2];
    expectInvalid(d, "scene object 'teapot-2' has a bakedFromWorld that is not a proper rotation");
  }
  {
    PackSceneDesc d = sampleScene();
    d.objects[2].parts.clear();
    expectInvalid(d, "scene object 'floor' has parts 2+0");
  }
  {
    PackSceneDesc d = sampleScene();
    d.objects[1].instanceOf = "kettle";
    expectInvalid(d, "is an instance of 'kettle', which is no other object");
  }
  {
    PackSceneDesc d = sampleScene();
    d.environments[0].unit = 7;
    expectInvalid(d, "scene environment 'sky' has its unit 7, out of range (5 units)");
  }
  {
    PackSceneDesc d = sampleScene();
    d.objects[3].parts[0].packObject = std::string("b\0x", 3);
    expectInvalid(d, "has a NUL byte in its pack object name");
  }
  // An empty manifest is a valid one (the scene layer decides what it needs).
  PackBuilder b;
  EXPECT_TRUE(b.setScene({}).isOk());
  const auto bytes = b.serialize();
  ASSERT_TRUE(bytes.hasValue());
  EXPECT_TRUE(parseStatus(*bytes).isOk()) << parseStatus(*bytes).message();
}

struct SceneOffsets {
  std::size_t header, units, environments, objects, parts;
  explicit SceneOffsets(const Bytes& b)
      : header(b.payloadOf(tag("SCNH"))),
        units(b.payloadOf(tag("SUNT"))),
        environments(b.payloadOf(tag("SENV"))),
        objects(b.payloadOf(tag("SOBJ"))),
        parts(b.payloadOf(tag("SPRT"))) {}
  std::size_t unit(int i) const { return units + 24 * i; }
  std::size_t object(int i) const { return objects + 128 * i; }
  std::size_t part(int i) const { return parts + 144 * i; }
};

TEST(PackSceneCorrupt, StringsIdsAndKinds) {
  const Bytes good = scenePack();
  const SceneOffsets at(good);
  const std::uint32_t strsSize = good.u32(good.entry(good.chunk(tag("STRS"))) + 28);
  const auto patched = [&](std::size_t off, std::uint32_t v) {
    Bytes b = good;
    b.set32(off, v);
    b.fixCrcs();
    return b.s;
  };
  EXPECT_REJECTED(patched(at.unit(0) + 0, strsSize),
                  "scene unit 0 has its id at bytes " + std::to_string(strsSize) + "+7, outside");
  EXPECT_REJECTED(patched(at.part(2) + 12, 0xFFFFFFFFu),
                  "scene part 2 has its pack object name at bytes");
  EXPECT_REJECTED(patched(at.header + 8, 0xFFFFFFFFu), "the scene manifest has its name at bytes");
  EXPECT_REJECTED(patched(at.object(1) + 16, 0), "scene object 1 has an empty prototype name at");
  EXPECT_REJECTED(patched(at.object(1) + 4, 0), "scene object 1 has an empty name at offset");
  {
    Bytes b = good;  // empty strings where a name is required
    b.set32(at.object(1) + 0, 0);
    b.set32(at.object(1) + 4, 0);
    b.set32(at.unit(1) + 12, 0);
    b.set32(at.unit(1) + 16, 0);
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "scene unit 'teapot.interreflected' has an empty file name");
    b.set32(at.unit(1) + 12, good.u32(at.unit(1) + 12));
    b.set32(at.unit(1) + 16, good.u32(at.unit(1) + 16));
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "scene object 1 has an empty name");
  }
  // Unit 3's id pointed at unit 0's: a duplicate.
  {
    Bytes b = good;
    b.set32(at.unit(3) + 0, good.u32(at.unit(0) + 0));
    b.set32(at.unit(3) + 4, good.u32(at.unit(0) + 4));
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "two scene units have the id 'env.sky'");
  }
  {
    Bytes b = good;
    b.set32(at.object(3) + 0, good.u32(at.object(2) + 0));
    b.set32(at.object(3) + 4, good.u32(at.object(2) + 4));
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "two scene objects are named 'floor'");
  }
  {
    Bytes b = good;  // unit file "maps/sky.hdr", the environment's source: has a '/'
    b.set32(at.unit(0) + 12, good.u32(at.environments + 8));
    b.set32(at.unit(0) + 16, good.u32(at.environments + 12));
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "scene unit 'env.sky' names the file 'maps/sky.hdr', not a plain file");
  }
  {
    Bytes b = good;  // unit file "." (the '.' of "teapot.wavelet")
    b.set32(at.unit(0) + 12, good.u32(at.unit(2) + 0) + 6);
    b.set32(at.unit(0) + 16, 1);
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "names the file '.', not a plain file name");
  }
  EXPECT_REJECTED(patched(at.unit(4) + 8, 7),
                  "scene unit 'box.shadowed' has kind 7, expected 0..4");
  EXPECT_REJECTED(patched(at.unit(1) + 8, 1),  // teapot.interreflected claims to be a mesh unit
                  "scene object 'teapot' has SH unit 'teapot.interreflected', a mesh unit, "
                  "expected a shadowed or interreflected unit");
  EXPECT_REJECTED(patched(at.environments + 16, 3),
                  "scene environment 'sky' has its unit 'floor.mesh', a mesh unit, expected an "
                  "environment unit");
  EXPECT_REJECTED(patched(at.object(0) + 24, 4),
                  "scene object 'teapot' has wavelet unit 'box.shadowed', a shadowed unit, "
                  "expected a wavelet unit");
  EXPECT_REJECTED(patched(at.object(2) + 28, 0),
                  "scene object 'floor' has mesh unit 'env.sky', an environment unit");
}

TEST(PackSceneCorrupt, IndicesPartsRotationsAndCounts) {
  const Bytes good = scenePack();
  const SceneOffsets at(good);
  const auto patched = [&](std::size_t off, std::uint32_t v) {
    Bytes b = good;
    b.set32(off, v);
    b.fixCrcs();
    return b.s;
  };
  EXPECT_REJECTED(patched(at.object(2) + 28, 99),
                  "scene object 'floor' has mesh unit 99, out of range (5 units)");
  EXPECT_REJECTED(patched(at.object(3) + 20, 5), "has SH unit 5, out of range (5 units)");
  EXPECT_REJECTED(patched(at.environments + 16, 0xFFFFFFFFu),
                  "scene environment 'sky' has its unit 4294967295, out of range");
  EXPECT_REJECTED(patched(at.object(3) + 20, 0xFFFFFFFFu), "scene object 'box' names no unit");
  EXPECT_REJECTED(patched(at.object(0) + 8, 0), "'teapot' has a wavelet unit but is not a hero");
  {
    Bytes b = good;  // floor keeps one part, box takes the next: part 4 belongs to no object
    b.set32(at.object(2) + 36, 1);
    b.set32(at.object(3) + 32, 3);
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "the scene objects' parts cover 4 of 5 parts");
  }
  EXPECT_REJECTED(patched(at.object(2) + 36, 1),  // a gap
                  "scene object 'box' has parts 4+1, expected a non-empty range starting at 3");
  EXPECT_REJECTED(patched(at.object(2) + 36, 0),
                  "scene object 'floor' has parts 2+0, expected a "
                  "non-empty range starting at 2");
  EXPECT_REJECTED(patched(at.object(2) + 36, 3),  // an overlap
                  "scene object 'box' has parts 4+1, expected a non-empty range starting at 5");
  EXPECT_REJECTED(patched(at.object(1) + 32, 0), "scene object 'teapot-2' has parts 0+1");
  EXPECT_REJECTED(patched(at.object(3) + 32, 0xFFFFFFFFu), "has parts 4294967295+1");
  EXPECT_REJECTED(patched(at.object(3) + 36, 0xFFFFFFFFu), "has parts 4+4294967295");
  {
    // teapot-2 becomes "an instance of teapot-2", itself.
    Bytes b = good;
    b.set32(at.object(1) + 12, good.u32(at.object(1) + 0));
    b.set32(at.object(1) + 16, good.u32(at.object(1) + 4));
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "scene object 'teapot-2' is an instance of 'teapot-2', which is no other");
  }
  {
    Bytes b = good;
    b.setF64(at.object(1) + 40, 2.0 * good.f64(at.object(1) + 40));  // a scaled column
    b.fixCrcs();
    EXPECT_REJECTED(b.s,
                    "scene object 'teapot-2' has a bakedFromWorld that is not a proper rotation");
  }
  {
    Bytes b = good;  // the identity with its last column negated: orthonormal, det −1
    b.setF64(at.object(3) + 40 + 8 * 8, -1.0);
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "scene object 'box' has a bakedFromWorld that is not a proper rotation");
  }
  {
    Bytes b = good;
    b.setF64(at.object(3) + 40 + 8 * 4, std::nan(""));
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "scene object 'box' has a bakedFromWorld that is not a proper rotation");
  }
  {
    Bytes b = good;
    b.setF64(at.part(3) + 16 + 8 * 13, std::numeric_limits<double>::infinity());
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "scene part 'floor/1' has a world transform that is not finite");
  }
  EXPECT_REJECTED(patched(at.header + 12, 4),
                  "the scene manifest lists 4 units but its SUNT chunk holds 5 records");
  EXPECT_REJECTED(patched(at.header + 32, 6),
                  "the scene manifest lists 6 parts but its SPRT chunk holds 5 records");
  {
    Bytes b = good;
    const std::uint32_t sunt = b.chunk(tag("SUNT"));
    b.set32(b.entry(sunt) + 28, 6);
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "(SUNT) holds 120 bytes for 6 records of 24 bytes");
    b.set32(b.entry(sunt) + 28, 0x20000005u);  // 24·count wraps to 120 in 32 bits
    b.fixCrcs();
    EXPECT_REJECTED(b.s, "records of 24 bytes");
  }
  EXPECT_REJECTED(patched(at.header + 0, 2), "the scene manifest has layout version 2, expected 1");
  EXPECT_REJECTED(patched(at.header + 36 + 8, 99),
                  "the scene manifest refers to chunk 99 for its SOBJ but the pack has");
  EXPECT_REJECTED(patched(at.header + 36, good.u32(at.header + 40)),
                  "for its SUNT but that chunk is SENV");
  EXPECT_REJECTED(patched(at.header + 56, 1), "the scene manifest has non-zero reserved header");
  EXPECT_REJECTED(patched(at.object(2) + 120, 1), "scene object 2 has non-zero reserved bytes");
  EXPECT_REJECTED(patched(at.environments + 20, 1), "scene environment 0 has non-zero reserved");
  {
    Bytes b = good;
    b.s[at.part(1) + 20] ^= 0x01;  // no CRC fix: the table's checksum catches it first
    EXPECT_REJECTED(b.s, "(SPRT of the scene manifest) has checksum");
  }
  // Unknown object flag bits are ignored (a newer minor's), like object-record flags.
  EXPECT_TRUE(parseStatus(patched(at.object(0) + 8, 0x80000001u)).isOk());
}

// Everything a view hands out, read once, so ASan sees any out-of-bounds view.
std::size_t touch(const PackView& v) {
  std::size_t sum = v.environmentName().size();
  if (v.hasEnvironment()) {
    const core::EnvironmentLighting l = v.environment();
    for (const core::ImageRgb& f : l.cube.faces) sum += f.rgb.size();
    sum += l.radiance.size() + l.windowed.size() + l.window.factors.size() + l.name.size();
  }
  if (const SceneManifestView* m = v.scene()) {
    for (const auto& u : m->units) sum += u.id.size() + u.file.size() + u.id.back() + u.file[0];
    for (const auto& e : m->environments) sum += e.name.back() + e.source.back() + e.unit;
    for (const auto& o : m->objects) {
      sum += o.name.back() + o.instanceOf.size() + m->parts[o.firstPart + o.partCount - 1].name[0];
    }
    for (const auto& p : m->parts) sum += p.name.back() + p.packObject.back();
  }
  return sum;
}

TEST(PackSceneCorrupt, RandomMutationsNeverCrash) {
  PackBuilder builder;
  ASSERT_TRUE(builder.setEnvironment(sampleLighting()).isOk());
  ASSERT_TRUE(builder.setScene(sampleScene()).isOk());
  const auto real = builder.serialize();
  ASSERT_TRUE(real.hasValue());
  {
    Aligned a(*real);
    auto v = PackView::parse(a.p, a.n);
    ASSERT_TRUE(v.hasValue()) << v.status().message();
    EXPECT_GT(touch(*v), 0u);
  }
  std::mt19937_64 rng(12);
  int flipped = 0, flippedAccepted = 0, fixed = 0, fixedAccepted = 0;
  for (int it = 0; it < 3000; ++it) {
    Bytes b{*real};
    const int flips = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < flips; ++k) {
      const std::size_t at = rng() % b.s.size();
      switch (rng() % 3) {
        case 0:
          b.s[at] ^= static_cast<char>(1 + rng() % 255);
          break;
        case 1:
          if (at + 4 <= b.s.size())
            b.set32(at & ~std::size_t{3}, static_cast<std::uint32_t>(rng()));
          break;
        default:
          if (at + 4 <= b.s.size()) b.set32(at & ~std::size_t{3}, 0xFFFFFFFFu - rng() % 3);
          break;
      }
    }
    if (b.s == *real) continue;
    // Unfixed: every byte is under a checksum or the zero-padding rule.
    ++flipped;
    flippedAccepted += parseStatus(b.s).isOk();
    // Fixed: what stands between the bytes and memory is the reader's structure checks.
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
  std::printf("1.2 sweep: %d flipped (%d accepted), %d with checksums fixed (%d accepted)\n",
              flipped, flippedAccepted, fixed, fixedAccepted);
  EXPECT_EQ(flippedAccepted, 0);
  EXPECT_LT(fixedAccepted, fixed);
}

}  // namespace
