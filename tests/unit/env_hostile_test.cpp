// Hostile environment maps (docs/RELIABILITY.md, "hostile input"): headers that declare more than
// the file holds, devices and FIFOs given as maps or faces, luminance/chroma EXRs that loaded as
// grey, and the EXR writer's predictable temporary name.
#include <penumbra/bake/env_loader.h>
#include <penumbra/bake/exr_writer.h>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfRgbaFile.h>
#include <ImfTiledOutputFile.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "run_process.h"

namespace {

using namespace penumbra;
using core::ErrorClass;
namespace fs = std::filesystem;

void put(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}
std::string slurp(const std::string& path) { return test::readWholeFile(path); }

// "Fast": 2 s in an optimised build (measured: a few ms); AddressSanitizer builds on a loaded
// machine took 4–8 s for the same few-hundred-byte files, so they get a hang's bound instead.
#if defined(__SANITIZE_ADDRESS__)
constexpr double kFastSeconds = 30.0;
#else
constexpr double kFastSeconds = 2.0;
#endif

// Fails with `cls`, `words` and the file's name in the message, fast.
void expectFailure(const std::string& path, ErrorClass cls, const std::string& words) {
  const auto t0 = std::chrono::steady_clock::now();
  auto env = bake::loadEnvironment(path, {});
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_FALSE(env) << path << " loaded";
  EXPECT_EQ(env.status().errorClass(), cls) << env.status().message();
  EXPECT_NE(env.status().message().find(words), std::string::npos) << env.status().message();
  if (path.find("%s") == std::string::npos) {  // a pattern's message names the face file
    EXPECT_NE(env.status().message().find(fs::path(path).filename().string()), std::string::npos)
        << env.status().message();
  }
  EXPECT_LT(took, kFastSeconds) << path;
}

TEST(EnvHostile, ExrDeclaringHugeDataWindowWithoutPixels) {
  // A tiled 16384² image with one 16384² tile that was never written: the header and an offset
  // table of zeros, a few hundred bytes. Allocating its texels first cost 3 GB.
  test::TempDir dir;
  const std::string path = dir.file("no_pixels.exr");
  {
    Imf::Header h(16384, 16384);
    h.channels().insert("R", Imf::Channel(Imf::HALF));
    h.channels().insert("G", Imf::Channel(Imf::HALF));
    h.channels().insert("B", Imf::Channel(Imf::HALF));
    h.setTileDescription(Imf::TileDescription(16384, 16384, Imf::ONE_LEVEL));
    Imf::TiledOutputFile file(path.c_str(), h);
  }
  ASSERT_LT(fs::file_size(path), 1024u);
  expectFailure(path, ErrorClass::kInvalidInput, "truncated OpenEXR");
}

// Overwrites the value of header attribute `name` (of `type`) in an OpenEXR file's bytes.
void patchAttribute(std::string& exr, const std::string& name, const std::string& type,
                    const void* value, std::size_t size) {
  const std::string key = name + '\0' + type + '\0';
  const std::size_t at = exr.find(key);
  ASSERT_NE(at, std::string::npos) << name;
  std::memcpy(&exr[at + key.size() + 4], value, size);
}

TEST(EnvHostile, ExrTooShortForItsDeclaredPixels) {
  // A real 16×16 tiled ZIP EXR (one tile) whose data window and tile size are widened to 16384²:
  // its chunk table is still complete, but no codec expands a few hundred bytes that far.
  test::TempDir dir;
  const std::string path = dir.file("small.exr");
  {
    Imf::Header h(16, 16);
    h.compression() = Imf::ZIP_COMPRESSION;
    for (const char* c : {"R", "G", "B"}) h.channels().insert(c, Imf::Channel(Imf::HALF));
    h.setTileDescription(Imf::TileDescription(16, 16, Imf::ONE_LEVEL));
    Imf::TiledOutputFile file(path.c_str(), h);
    std::vector<half> px(16 * 16 * 3, half(1.0f));
    Imf::FrameBuffer fb;
    const char* names[3] = {"R", "G", "B"};
    for (int k = 0; k < 3; ++k)
      fb.insert(names[k], Imf::Slice(Imf::HALF, reinterpret_cast<char*>(px.data() + k),
                                     3 * sizeof(half), 3 * sizeof(half) * 16));
    file.setFrameBuffer(fb);
    file.writeTile(0, 0);
  }
  std::string exr = slurp(path);
  const std::int32_t window[4] = {0, 0, 16383, 16383};
  patchAttribute(exr, "dataWindow", "box2i", window, sizeof window);
  patchAttribute(exr, "displayWindow", "box2i", window, sizeof window);
  const std::uint32_t tile[2] = {16384, 16384};
  patchAttribute(exr, "tiles", "tiledesc", tile, sizeof tile);
  put(path, exr);
  ASSERT_LT(exr.size(), 2048u);
  expectFailure(path, ErrorClass::kInvalidInput, "cannot fit in");
}

TEST(EnvHostile, RadianceHeaderLargerThanTheFile) {
  test::TempDir dir;
  const std::string path = dir.file("claims.hdr");
  put(path, "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 8192 +X 16384\n" + std::string(4096, '\x02'));
  expectFailure(path, ErrorClass::kInvalidInput, "truncated Radiance");
}

TEST(EnvHostile, SpecialFilesAreRefusedBeforeOpening) {
  test::TempDir dir;
  fs::create_symlink("/dev/zero", dir.file("zero.hdr"));
  expectFailure(dir.file("zero.hdr"), ErrorClass::kIo, "character device");
  expectFailure("/dev/urandom", ErrorClass::kIo, "character device");
  ASSERT_EQ(::mkfifo(dir.file("fifo.exr").c_str(), 0600), 0);
  expectFailure(dir.file("fifo.exr"), ErrorClass::kIo, "FIFO");
  // A face directory whose px is a FIFO, and a %s pattern reaching a device.
  fs::create_directories(dir.file("faces"));
  ASSERT_EQ(::mkfifo(dir.file("faces/px.hdr").c_str(), 0600), 0);
  expectFailure(dir.file("faces"), ErrorClass::kIo, "FIFO");
  fs::create_directories(dir.file("pattern"));
  fs::create_symlink("/dev/zero", dir.file("pattern/px.exr"));
  expectFailure(dir.file("pattern/%s.exr"), ErrorClass::kIo, "px.exr: is a character device");
}

TEST(EnvHostile, LuminanceChromaExrKeepsItsColour) {
  // A saturated red map written as Y/RY/BY: reading Y alone loaded it grey.
  test::TempDir dir;
  const std::string path = dir.file("yc.exr");
  const int w = 16, h = 8;
  std::vector<Imf::Rgba> px(std::size_t(w * h), Imf::Rgba(4.0f, 0.25f, 0.25f, 1.0f));
  {
    Imf::RgbaOutputFile file(path.c_str(), w, h, Imf::WRITE_YC);
    file.setFrameBuffer(px.data(), 1, std::size_t(w));
    file.writePixels(h);
  }
  bake::EnvLoadStats stats;
  auto env = bake::loadEnvironment(path, {}, &stats);
  ASSERT_TRUE(env) << env.status().message();
  EXPECT_NE(stats.format.find("luminance/chroma"), std::string::npos) << stats.format;
  const glm::vec3 c = env->equirect.at(3, 2);
  // Chroma is subsampled and stored at reduced precision: the colour, not the exact value.
  EXPECT_GT(c.x, 3.0f) << c.x << " " << c.y << " " << c.z;
  EXPECT_LT(c.y, 0.6f);
  EXPECT_LT(c.z, 0.6f);
}

TEST(EnvHostile, ExrWriterLeavesNothingBesideItsOutputAndFollowsNoPlantedLink) {
  test::TempDir dir;
  const std::string out = dir.file("out.exr");
  // The old writer used "<out>.tmp.<pid>": a link planted under that name redirected the write.
  put(dir.file("victim"), "keep");
  fs::create_symlink(dir.file("victim"), out + ".tmp." + std::to_string(::getpid()));
  core::ImageRgb img(8, 4);
  for (float& v : img.rgb) v = 0.5f;
  ASSERT_TRUE(bake::writeExrRgb(out, img));
  EXPECT_EQ(slurp(dir.file("victim")), "keep");
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir.path())) names.push_back(e.path().filename());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"out.exr", "out.exr.tmp." + std::to_string(::getpid()),
                                             "victim"}));
  auto back = bake::loadEnvironment(out, {});
  ASSERT_TRUE(back) << back.status().message();
  EXPECT_EQ(back->equirect.at(1, 1), glm::vec3(0.5f));
}

}  // namespace
