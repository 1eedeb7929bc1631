// Bad and hostile input through every command: truncated files of every format, wrong magic,
// NaN/Inf texels, degenerate-only meshes, absurd sizes, directories instead of files, unwritable
// outputs and bad option values; and the hostile-input classes of docs/RELIABILITY.md §3 — headers
// that claim more than the file holds, JSON and node-graph bombs, devices and FIFOs as inputs,
// values that crashed, silent wrong answers, documented ranges that hung, output paths that
// replaced what they named, reads outside a confinement root.
//
// Each case asserts the exit-code class (1 usage, 2 I/O, 3 invalid input, 4 internal), that stderr
// is exactly one line holding a given part of the message (or is empty where a case says so),
// that stdout stays empty on failure, that the command ends within 20 s and — through
// setrlimit(RLIMIT_DATA) in the child and its peak RSS — within 1 GiB (every input here is under
// 1 MB but one, the 1.1 MB instance bomb), and that the case's own output directory holds nothing
// afterwards but what a successful command wrote there.
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <ImfTiledOutputFile.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "run_process.h"
#include "test_data.h"

namespace {

using namespace penumbra::test;
namespace fs = std::filesystem;

struct Case {
  const char* name;
  const char* args;  // after the program; {name} is replaced by the fixture file of that name
  int exitCode;
  const char* message;  // must appear in the one stderr line; "" : stderr must be empty
  bool render = false;  // penumbra-render instead of penumbra-bake
};

// Sanitizers reserve terabytes of shadow memory (no data limit possible) and run slower.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

constexpr double kSeconds = kSanitized ? 60.0 : 20.0;
constexpr rlim_t kMemoryBytes = rlim_t(1) << 30;

struct Limited {
  int exitCode = -1;
  std::string out, err;
  double seconds = 0;
  long maxRssKb = 0;
  bool timedOut = false;
};

// Runs `command` (a shell command line, quoted with shellQuote) as its own process group with
// RLIMIT_DATA = 1 GiB (setrlimit in the child, before exec), stdin from /dev/null, stdout and
// stderr to files under `scratch`; kills the group after kSeconds.
Limited runLimited(const std::string& command, const std::string& scratch) {
  const std::string outPath = scratch + "/run.stdout.txt", errPath = scratch + "/run.stderr.txt";
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    if (!kSanitized) {
      const rlimit limit{kMemoryBytes, kMemoryBytes};
      setrlimit(RLIMIT_DATA, &limit);
    }
    const int in = open("/dev/null", O_RDONLY);
    const int out = open(outPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = open(errPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || out < 0 || err < 0) _exit(126);
    dup2(in, 0);
    dup2(out, 1);
    dup2(err, 2);
    const std::string line = "exec " + command;
    execl("/bin/sh", "sh", "-c", line.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  Limited r;
  int status = 0;
  rusage usage{};
  for (;;) {
    const pid_t done = wait4(pid, &status, WNOHANG, &usage);
    if (done == pid) break;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (r.seconds > kSeconds) {
      r.timedOut = true;
      kill(-pid, SIGKILL);
      wait4(pid, &status, 0, &usage);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.maxRssKb = usage.ru_maxrss;
  r.out = readWholeFile(outPath);
  r.err = readWholeFile(errPath);
  std::filesystem::remove(outPath);
  std::filesystem::remove(errPath);
  return r;
}

std::set<std::string> entriesOf(const std::filesystem::path& dir) {
  std::set<std::string> names;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    names.insert(e.path().filename().string());
  return names;
}

std::string slurp(const std::string& p) { return readWholeFile(p); }
void spit(const std::string& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

void writeFloatExr(const std::string& path, int w, int h, const std::vector<float>& rgb) {
  Imf::Header header(w, h);
  for (const char* c : {"R", "G", "B"}) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
  Imf::OutputFile file(path.c_str(), header);
  Imf::FrameBuffer fb;
  const char* names[3] = {"R", "G", "B"};
  for (int k = 0; k < 3; ++k)
    fb.insert(names[k], Imf::Slice(Imf::FLOAT, (char*)(rgb.data() + k), 3 * sizeof(float),
                                   3 * sizeof(float) * w));
  file.setFrameBuffer(fb);
  file.writePixels(h);
}

// Fixture files, made once.
class BadInput : public ::testing::TestWithParam<Case> {
 public:
  // Under ctest the fixtures are made once per run, by the cli_bad_input_fixtures test
  // (FIXTURES_SETUP, PENUMBRA_BAD_INPUT_MAKE=1) in PENUMBRA_BAD_INPUT_DIR, and every case's
  // process reads their index there: making them (a bake among them) in each case's process was
  // 5 s a case under ASan, 800 s of CI. Without the variable (the binary run by hand) they are
  // made in a temporary directory, as before.
  static void SetUpTestSuite() {
    const char* shared = std::getenv("PENUMBRA_BAD_INPUT_DIR");
    const char* make = std::getenv("PENUMBRA_BAD_INPUT_MAKE");
    if (shared && !(make && std::string(make) == "1")) {
      root_ = shared;
      std::ifstream index(root_ / "index.txt");
      ASSERT_TRUE(index) << root_ << "/index.txt is missing: run the cli_bad_input_fixtures test";
      for (std::string line; std::getline(index, line);) {
        const std::size_t tab = line.find('\t');
        ASSERT_NE(tab, std::string::npos) << line;
        (*files_)[line.substr(0, tab)] = line.substr(tab + 1);
      }
      return;
    }
    if (shared) {
      root_ = shared;
      fs::remove_all(root_);
      fs::create_directories(root_);
    } else {
      tmp_ = new TempDir;
      root_ = tmp_->path();
    }
    makeFixtures();
    if (shared && !HasFatalFailure()) {
      std::ofstream index(root_ / "index.txt.tmp");
      for (const auto& [key, path] : *files_) index << key << '\t' << path << '\n';
      index.close();
      ASSERT_TRUE(index) << "cannot write " << root_ << "/index.txt";
      fs::rename(root_ / "index.txt.tmp", root_ / "index.txt");
    }
  }
  static std::string at(const std::string& name) { return (root_ / name).string(); }

  static void makeFixtures() {
    auto& f = *files_;
    auto put = [&](const std::string& key, const std::string& name, const std::string& bytes) {
      f[key] = at(name);
      spit(f[key], bytes);
    };
    const std::string data = std::string(PENUMBRA_DATA_DIR) + "/";
    const std::string hdr = slurp(data + "envmaps/royal_esplanade_1k.hdr");
    const std::string exr = slurp(data + "envmaps/blender_courtyard.exr");
    const std::string tiled = slurp(data + "envmaps/StageEnvLatLong.exr");
    const std::string glb = slurp(data + "meshes/suzi_draco.glb");
    const std::string gltf = slurp(data + "meshes/2CylinderEngine_draco/2CylinderEngine.gltf");
    ASSERT_FALSE(hdr.empty() || exr.empty() || tiled.empty() || glb.empty() || gltf.empty())
        << "test data missing under " << data;
    f["hdr"] = data + "envmaps/royal_esplanade_1k.hdr";
    // Found by penumbra_fuzz_env_load: an attribute declaring a huge size (slow under ASan).
    f["exr_huge_attribute"] =
        std::string(PENUMBRA_SOURCE_DIR) + "/tests/fuzz/regressions/exr_huge_opaque_attribute.exr";
    f["exr_slow_attribute"] =
        std::string(PENUMBRA_SOURCE_DIR) + "/tests/fuzz/regressions/exr_opaque_attribute_slow.exr";
    f["teapot"] = data + "meshes/teapot.obj";
    put("hdr_third", "third.hdr", hdr.substr(0, hdr.size() / 3));
    put("hdr_header_cut", "header_cut.hdr", hdr.substr(0, 30));
    put("hdr_no_pixels", "no_pixels.hdr", hdr.substr(0, hdr.find("+X 1024\n") + 8));
    put("hdr_absurd", "absurd.hdr",
        "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 100000 +X 200000\n" + std::string(64, '\x02'));
    put("hdr_zero", "zero.hdr", "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 0 +X 0\n");
    put("hdr_flipped", "flipped.hdr", "#?RADIANCE\n\n+Y 4 -X 8\n" + std::string(128, '\x01'));
    put("exr_half", "half.exr", exr.substr(0, exr.size() / 2));
    put("exr_tiled_cut", "tiled_cut.exr", tiled.substr(0, tiled.size() / 3));
    put("exr_header_cut", "exr_header_cut.exr", exr.substr(0, 16));
    put("png", "image.png", "\x89PNG\r\n\x1a\n" + std::string(100, '\0'));
    put("garbage", "garbage.exr", std::string(4096, 'x'));
    put("empty", "empty.hdr", "");
    {
      std::vector<float> rgb(64 * 32 * 3, 0.5f);
      rgb[7] = std::numeric_limits<float>::quiet_NaN();
      rgb[300] = std::numeric_limits<float>::infinity();
      f["exr_nan"] = at("nan.exr");
      writeFloatExr(f["exr_nan"], 64, 32, rgb);
      f["exr_square"] = at("square.exr");
      writeFloatExr(f["exr_square"], 8, 8, std::vector<float>(8 * 8 * 3, 1.0f));
    }
    put("glb_third", "suzi_third.glb", glb.substr(0, glb.size() / 3));
    put("glb_header_cut", "suzi_cut.glb", glb.substr(0, 10));
    put("glb_text", "text.glb", "this is not a GLB file\n");
    put("gltf_cut", "cut.gltf", gltf.substr(0, gltf.size() / 2));
    put("gltf_nobin", "nobin.gltf", gltf);  // its .bin is not beside it
    put("gltf_empty_obj", "empty.gltf", "{}");
    put("obj_degenerate", "flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nf 1 2 3\nf 2 3 4\n");
    put("obj_nan", "nan.obj", "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n");
    put("obj_no_faces", "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
    put("ply_cut", "cut.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n");
    put("ply_absurd", "absurd.ply",
        "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
        "property float y\nproperty float z\nelement face 1\nproperty list uchar int "
        "vertex_indices\nend_header\n");
    put("stl_cut", "cut.stl", std::string(80, ' ') + std::string("\x10\x00\x00\x00", 4));
    put("unknown_ext", "mesh.xyz", "v 0 0 0\n");
    put("pnb_garbage", "garbage.pnb", std::string(4096, '\x07'));
    put("pnb_empty", "empty.pnb", "");
    put("not_a_dir", "plain_file", "x");
    put("scene_cut", "cut_scene.json", "{\"name\": \"x\",");
    put("scene_typo", "typo_scene.json", "{\"name\": \"x\", \"objectz\": []}");
    put("scene_not_object", "array_scene.json", "[1, 2, 3]");
    fs::create_directories(at("empty_dir"));
    f["empty_dir"] = at("empty_dir");
    f["dir_as_mesh"] = at("empty_dir");
    makeHostileFixtures(put, data);
    // A real pack, and truncated copies of it.
    f["pack"] = at("teapot.pnb");
    const ProcessResult baked =
        runCommand(std::string(PENUMBRA_BAKE) + " prt " + shellQuote(f["teapot"]) +
                   " --mode unshadowed --quiet -o " + shellQuote(f["pack"]));
    ASSERT_EQ(baked.exitCode, 0) << baked.err;
    const std::string pack = slurp(f["pack"]);
    put("pnb_third", "third.pnb", pack.substr(0, pack.size() / 3));
    put("pnb_header", "header.pnb", pack.substr(0, 40));
    std::string flipped = pack;
    flipped[flipped.size() / 2] ^= 0x5a;
    put("pnb_flipped", "flipped.pnb", flipped);
  }
  static void TearDownTestSuite() {
    delete tmp_;  // a shared directory is the cleanup test's (FIXTURES_CLEANUP)
    tmp_ = nullptr;
  }

  // The hostile-input fixtures (docs/RELIABILITY.md §3), each named after what it does.
  template <typename Put>
  static void makeHostileFixtures(const Put& put, const std::string& data) {
    auto& f = *files_;
    const auto path = [&](const std::string& key, const std::string& name) {
      return f[key] = at(name);
    };
    // ---- headers that claim more than the file holds ----
    const std::string plyHead =
        "ply\nformat binary_little_endian 1.0\nelement vertex %V\nproperty float x\n"
        "property float y\nproperty float z\nelement face 1\nproperty list %L vertex_indices\n"
        "end_header\n";
    const auto ply = [&](const std::string& vertices, const std::string& list) {
      std::string h = plyHead;
      h.replace(h.find("%V"), 2, vertices);
      h.replace(h.find("%L"), 2, list);
      const float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
      return h + std::string(reinterpret_cast<const char*>(xyz), sizeof xyz);
    };
    {
      // 2^62 + 1 vertices: the count × 12 bytes wraps to 12 in 64 bits; 261 bytes in all.
      std::string b = ply("4611686018427387905", "uchar int");
      b.push_back(3);
      b += std::string(12, '\0');
      put("ply_count_wraps", "count_wraps.ply", b);
      for (const auto& [key, n] : {std::pair<std::string, std::int32_t>{"ply_list_minus5", -5},
                                   {"ply_list_2g", std::numeric_limits<std::int32_t>::max()}}) {
        std::string c = ply("3", "int int");
        c.append(reinterpret_cast<const char*>(&n), 4);
        c += std::string(12, '\0');
        put(key, key + ".ply", c);
      }
    }
    put("off_3e8_faces", "claims_faces.off", "OFF\n3 300000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    put("off_2e9_polygon", "huge_polygon.off",
        "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2000000000 0 1 2\n");
    put("gltf_accessor_2g", "accessor_2g.gltf",
        triangleGltf(R"({"mesh":0})", "[0]", R"("count":2147483648)"));
    put("gltf_accessor_1m", "accessor_1m.gltf",
        triangleGltf(R"({"mesh":0})", "[0]", R"("count":1000000)"));
    {
      const std::string p = path("exr_no_pixels", "no_pixels.exr");
      Imf::Header h(16384, 16384);
      for (const char* c : {"R", "G", "B"}) h.channels().insert(c, Imf::Channel(Imf::HALF));
      h.setTileDescription(Imf::TileDescription(16384, 16384, Imf::ONE_LEVEL));
      Imf::TiledOutputFile file(p.c_str(), h);  // no tile written: an offset table of zeros
    }
    put("hdr_claims", "claims.hdr",
        "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 8192 +X 16384\n" + std::string(4096, '\x02'));
    // ---- stack and graph bombs ----
    {
      std::string deep = triangleGltf(R"({"mesh":0})", "[0]", "");
      deep.pop_back();
      put("gltf_nested_extras", "nested_extras.gltf",
          deep + ",\"extras\":" + std::string(30000, '[') + std::string(30000, ']') + "}");
      std::string nodes = R"({"mesh":0})";
      for (int i = 0; i < 40; ++i)
        nodes += ",{\"children\":[" + std::to_string(i) + "," + std::to_string(i) + "]}";
      put("gltf_dag", "dag.gltf", triangleGltf(nodes, "[40]", ""));
      std::string many, roots;
      for (int i = 0; i <= 100000; ++i) {
        many += std::string(i ? "," : "") + R"({"mesh":0})";
        roots += std::string(i ? "," : "") + std::to_string(i);
      }
      put("gltf_instances", "instances.gltf", triangleGltf(many, "[" + roots + "]", ""));
    }
    // ---- devices, FIFOs, directories ----
    for (const auto& [key, name] :
         std::vector<std::pair<std::string, std::string>>{{"fifo_hdr", "fifo.hdr"},
                                                          {"fifo_obj", "fifo.obj"},
                                                          {"fifo_scene", "fifo_scene.json"},
                                                          {"fifo_pnb", "fifo.pnb"},
                                                          {"fifo_bin", "fifo.bin"}}) {
      ASSERT_EQ(mkfifo(path(key, name).c_str(), 0600), 0) << name;
    }
    fs::create_symlink("/dev/zero", path("zero_hdr", "link_to_dev_zero.hdr"));
    fs::create_symlink("/dev/zero", path("zero_bin", "zero.bin"));
    fs::create_directories(path("faces_fifo", "faces_fifo"));
    ASSERT_EQ(mkfifo(at("faces_fifo/px.hdr").c_str(), 0600), 0);
    put("gltf_buffer_zero", "buffer_zero.gltf",
        triangleGltf(R"({"mesh":0})", "[0]", "", R"("uri":"zero.bin")"));
    put("gltf_buffer_fifo", "buffer_fifo.gltf",
        triangleGltf(R"({"mesh":0})", "[0]", "", R"("uri":"fifo.bin")"));
    // ---- silent wrong answers ----
    put("gltf_scale0", "scale0.gltf", triangleGltf(R"({"mesh":0,"scale":[0,0,0]})", "[0]", ""));
    put("gltf_zero_matrix", "zero_matrix.gltf",
        triangleGltf(R"({"mesh":0,"matrix":[0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0]})", "[0]", ""));
    fs::copy_file(data + "meshes/teapot.obj", path("teapot_copy", "teapot_copy.obj"));
    const std::string map = data + "envmaps/royal_esplanade_1k.hdr";
    put("scene_scale_tiny", "scale_tiny_scene.json",
        R"({"version":1,"environments":[{"map":")" + map +
            R"("}],"objects":[{"name":"t","mesh":"teapot_copy.obj","transform":{"scale":)"
            R"([1e-300,1e-300,1e-300]},"effects":{"shadowed":{"rays":16}}}]})");
    {
      std::vector<float> rgb(64 * 32 * 3, 3.0e38f);
      f["exr_flt_max"] = at("flt_max.exr");
      writeFloatExr(f["exr_flt_max"], 64, 32, rgb);
    }
    put("hdr_rgbe_max", "rgbe_max.hdr",
        "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 4 +X 8\n" + std::string(128, '\xff'));
    put("obj_dropped", "dropped.obj",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 3 4\nf 1 2 99\nf 2 3 4\n");
    // ---- a documented range that hung: a 512-triangle grid subdivided to 10^6 vertices ----
    {
      std::string grid;
      const int n = 16;
      for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i)
          grid += "v " + std::to_string(double(i) / n) + " " + std::to_string(double(j) / n) + " " +
                  std::to_string(0.3 * i / n + 0.2 * j / n) + "\n";
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const int a = j * (n + 1) + i + 1, b = a + 1, c = a + n + 2, d = a + n + 1;
          grid += "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) +
                  "\nf " + std::to_string(a) + " " + std::to_string(c) + " " + std::to_string(d) +
                  "\n";
        }
      put("grid", "grid.obj", grid);
      put("scene_grid", "grid_scene.json",
          R"({"version":1,"environments":[{"map":")" + map +
              R"("}],"objects":[{"name":"grid","mesh":"grid.obj","subdivide_to":1000000}]})");
    }
    // ---- reads outside a confinement root ----
    fs::create_directories(path("confined", "confined"));
    put("confined_gltf", "confined/up.gltf",
        triangleGltf(R"({"mesh":0})", "[0]", "", R"("uri":"../shared.bin")"));
    {
      const float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
      put("shared_bin", "shared.bin", std::string(reinterpret_cast<const char*>(xyz), 36));
    }
    put("confined_scene", "confined/scene.json",
        R"({"version":1,"environments":[{"map":")" + map +
            R"("}],"objects":[{"name":"t","mesh":"../teapot_copy.obj"}]})");
  }

  // One triangle in glTF JSON: nodes and roots as given, extra accessor members, and the buffer's
  // uri (default: the positions in a data URI).
  static std::string triangleGltf(const std::string& nodes, const std::string& roots,
                                  const std::string& accessorExtra,
                                  const std::string& bufferUri = "") {
    const std::string uri =
        bufferUri.empty() ? std::string(R"("uri":"data:application/octet-stream;base64,)"
                                        R"(AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA")")
                          : bufferUri;
    const std::string count = accessorExtra.empty() ? R"("count":3)" : accessorExtra;
    return R"({"asset":{"version":"2.0"},"buffers":[{"byteLength":36,)" + uri +
           R"(}],"bufferViews":[{"buffer":0,"byteLength":36}],"accessors":[{"bufferView":0,)"
           R"("componentType":5126,)" +
           count +
           R"(,"type":"VEC3"}],"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],)"
           R"("nodes":[)" +
           nodes + R"(],"scenes":[{"nodes":)" + roots + R"(}],"scene":0})";
  }

  // {out}, {out2}, {nodir} live in the case's own directory (its leftovers are checked).
  static std::string expand(std::string args, const std::string& caseDir) {
    for (std::size_t open; (open = args.find('{')) != std::string::npos;) {
      const std::size_t close = args.find('}', open);
      const std::string key = args.substr(open + 1, close - open - 1);
      std::string value;
      if (key == "out" || key == "out2")
        value = caseDir + "/" + key;
      else if (key == "casedir")
        value = caseDir;
      else if (key == "nodir")
        value = caseDir + "/no/such/dir/out";
      else if (key == "under_file")
        value = at("plain_file/out");
      else if (key == "missing")
        value = at("missing-file");
      else {
        EXPECT_TRUE(files_->count(key)) << "no fixture " << key;
        value = (*files_)[key];
      }
      args.replace(open, close - open + 1, shellQuote(value));
    }
    return args;
  }

  static TempDir* tmp_;
  static fs::path root_;
  static std::map<std::string, std::string>* files_;
};
TempDir* BadInput::tmp_ = nullptr;
fs::path BadInput::root_;
std::map<std::string, std::string>* BadInput::files_ = new std::map<std::string, std::string>;

TEST_P(BadInput, ExitCodeAndOneLineMessage) {
  const Case& c = GetParam();
#ifndef PENUMBRA_RENDER
  if (c.render) GTEST_SKIP() << "penumbra-render is not built in this configuration";
  const char* program = PENUMBRA_BAKE;
#else
  const char* program = c.render ? PENUMBRA_RENDER : PENUMBRA_BAKE;
#endif
  const std::string caseDir = at(std::string("cases/") + c.name);
  fs::remove_all(caseDir);  // a shared fixture directory may hold an earlier run's
  fs::create_directories(caseDir);
  const std::string cmd = shellQuote(program) + " " + expand(c.args, caseDir);
  // The captured stdout/stderr of this case only (cases run in parallel on shared fixtures).
  const std::string runDir = at(std::string("runs/") + c.name);
  fs::create_directories(runDir);
  const Limited r = runLimited(cmd, runDir);
  EXPECT_FALSE(r.timedOut) << cmd << ": killed after " << kSeconds << " s";
  EXPECT_EQ(r.exitCode, c.exitCode) << cmd << "\nstderr: " << r.err;
  if (std::string(c.message).empty()) {
    EXPECT_TRUE(r.err.empty()) << cmd << "\nstderr: " << r.err;
  } else {
    // One line: the message and its newline, nothing else (no stack trace, no sanitizer report).
    ASSERT_FALSE(r.err.empty()) << cmd;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line:\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos)
        << "expected '" << c.message << "' in: " << r.err;
  }
  EXPECT_TRUE(r.out.empty() || c.exitCode == 0) << "stdout on failure: " << r.out.substr(0, 200);
  // Bad input is rejected quickly (the truncated-.hdr hang spun for minutes), in bounded memory.
  EXPECT_LT(r.seconds, kSeconds) << cmd;
  if (!kSanitized) {
    EXPECT_LT(r.maxRssKb, long(kMemoryBytes / 1024)) << cmd;
  }
  // Nothing beside the output: no temporary, no partial file; a failure writes nothing at all.
  // (A scene bake's output is a directory that keeps the units it completed, by design.)
  for (const std::string& name : entriesOf(caseDir)) {
    const bool output = name == "out" || name == "out2";
    EXPECT_TRUE(output && (c.exitCode == 0 || fs::is_directory(caseDir + "/" + name)))
        << cmd << ": left '" << name << "' in its output directory";
  }
  for (const auto& e : fs::recursive_directory_iterator(caseDir))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos)
        << cmd << ": left a temporary " << e.path();
  fs::remove_all(caseDir);
}

// clang-format off
const Case kCases[] = {
  // ---- penumbra-bake (global) ----
  {"no_subcommand", "", 1, "penumbra-bake:"},
  {"unknown_subcommand", "bake-everything", 1, "penumbra-bake:"},
  // ---- irradiance ----
  {"irr_missing_file", "irradiance {missing}", 2, "missing-file"},
  {"irr_truncated_third_hdr", "irradiance {hdr_third}", 3, "truncated"},
  {"irr_truncated_hdr_header", "irradiance {hdr_header_cut}", 3, "header"},
  {"irr_hdr_no_pixels", "irradiance {hdr_no_pixels}", 3, "truncated"},
  {"irr_absurd_hdr_size", "irradiance {hdr_absurd}", 3, "absurd image size"},
  {"irr_zero_hdr_size", "irradiance {hdr_zero}", 3, "zero"},
  {"irr_unsupported_orientation", "irradiance {hdr_flipped}", 3, "resolution line"},
  {"irr_truncated_exr", "irradiance {exr_half}", 3, "half.exr"},
  {"irr_truncated_tiled_exr", "irradiance {exr_tiled_cut}", 3, "tiled_cut.exr"},
  {"irr_truncated_exr_header", "irradiance {exr_header_cut}", 3, "exr_header_cut.exr"},
  {"irr_exr_huge_attribute_fuzz_regression", "irradiance {exr_huge_attribute}", 3,
   "corrupt or truncated OpenEXR"},
  {"irr_exr_slow_attribute_fuzz_regression", "irradiance {exr_slow_attribute}", 3,
   "corrupt or truncated OpenEXR"},
  {"irr_png_is_not_hdr", "irradiance {png}", 3, "not an HDR image"},
  {"irr_wrong_magic", "irradiance {garbage}", 3, "not an HDR image"},
  {"irr_empty_file", "irradiance {empty}", 3, "empty file"},
  {"irr_nan_texels", "irradiance {exr_nan}", 3, "2 non-finite texels"},
  {"irr_nan_texels_clamp_is_not_replace", "irradiance {exr_nan} --clamp-negative", 3,
   "--replace-nonfinite"},
  {"irr_wrong_aspect_for_layout", "irradiance {hdr} --layout hcross", 3, "royal_esplanade"},
  {"irr_auto_square_is_probe_but_equirect_forced", "irradiance {exr_square} --layout equirect", 3,
   "square.exr"},
  {"irr_empty_dir_as_faces", "irradiance {empty_dir}", 2, "px"},
  {"irr_order_zero", "irradiance {hdr} --order 0", 1, "--order"},
  {"irr_order_too_high", "irradiance {hdr} --order 31", 1, "--order"},
  {"irr_order_not_a_number", "irradiance {hdr} --order three", 1, "--order"},
  {"irr_unknown_window", "irradiance {hdr} --window blackman", 1, "--window"},
  {"irr_unknown_layout", "irradiance {hdr} --layout sphere", 1, "--layout"},
  {"irr_unknown_flag", "irradiance {hdr} --frobnicate", 1, "frobnicate"},
  {"irr_output_in_missing_dir", "irradiance {hdr} -o {nodir}", 2, "no/such/dir"},
  {"irr_output_under_a_file", "irradiance {hdr} -o {under_file}", 2, "plain_file"},
  {"irr_output_is_a_directory", "irradiance {hdr} -o {empty_dir}", 2, "empty_dir"},
  // ---- prt ----
  {"prt_missing_mesh", "prt {missing} -o {out}", 2, "missing-file"},
  {"prt_missing_output_option", "prt {teapot}", 1, "--output"},
  {"prt_truncated_glb", "prt {glb_third} -o {out}", 3, "suzi_third.glb"},
  {"prt_glb_header_cut", "prt {glb_header_cut} -o {out}", 3, "suzi_cut.glb"},
  {"prt_glb_wrong_magic", "prt {glb_text} -o {out}", 3, "text.glb"},
  {"prt_truncated_gltf_json", "prt {gltf_cut} -o {out}", 3, "cut.gltf"},
  {"prt_gltf_missing_bin", "prt {gltf_nobin} -o {out}", 2, "2CylinderEngine.bin"},
  {"prt_gltf_without_meshes", "prt {gltf_empty_obj} -o {out}", 3, "empty.gltf"},
  {"prt_degenerate_only_mesh", "prt {obj_degenerate} -o {out}", 3, "flat.obj"},
  {"prt_nan_position", "prt {obj_nan} -o {out}", 3, "nan.obj"},
  {"prt_no_faces", "prt {obj_no_faces} -o {out}", 3, "points.obj"},
  {"prt_truncated_ply_header", "prt {ply_cut} -o {out}", 3, "cut.ply"},
  {"prt_absurd_ply_vertex_count", "prt {ply_absurd} -o {out}", 3, "absurd.ply"},
  {"prt_truncated_stl", "prt {stl_cut} -o {out}", 3, "cut.stl"},
  {"prt_unknown_extension", "prt {unknown_ext} -o {out}", 3, "mesh.xyz"},
  {"prt_directory_as_mesh", "prt {dir_as_mesh} -o {out}", 2, "empty_dir"},
  {"prt_order_too_low", "prt {teapot} --order 1 -o {out}", 1, "--order"},
  {"prt_order_too_high", "prt {teapot} --order 9 -o {out}", 1, "--order"},
  {"prt_zero_rays", "prt {teapot} --rays 0 -o {out}", 1, "--rays"},
  {"prt_negative_bounces", "prt {teapot} --mode interreflected --bounces -1 -o {out}", 1, "--bounces"},
  {"prt_unknown_mode", "prt {teapot} --mode glossy -o {out}", 1, "--mode"},
  {"prt_albedo_out_of_range", "prt {teapot} --albedo 2,0,0 -o {out}", 1, "--albedo"},
  {"prt_albedo_two_components", "prt {teapot} --albedo 1,1 -o {out}", 1, "--albedo"},
  {"prt_negative_threads", "prt {teapot} --threads -3 -o {out}", 1, "--threads"},
  {"prt_output_in_missing_dir", "prt {teapot} --mode unshadowed --quiet -o {nodir}", 2, "no/such/dir"},
  {"prt_output_is_a_directory", "prt {teapot} --mode unshadowed --quiet -o {empty_dir}", 2, "empty_dir"},
  {"prt_report_under_a_file", "prt {teapot} --mode unshadowed --quiet -o {out} --report {under_file}", 2,
   "plain_file"},
  // ---- info ----
  {"info_missing_pack", "info {missing}", 2, "missing-file"},
  {"info_empty_pack", "info {pnb_empty}", 3, "empty.pnb"},
  {"info_wrong_magic", "info {pnb_garbage}", 3, "garbage.pnb"},
  {"info_truncated_pack", "info {pnb_third}", 3, "third.pnb"},
  {"info_header_only_pack", "info {pnb_header}", 3, "header.pnb"},
  {"info_flipped_byte", "info {pnb_flipped}", 3, "flipped.pnb"},
  {"info_hdr_instead_of_pack", "info {hdr}", 3, "royal_esplanade"},
  {"info_directory_as_pack", "info {empty_dir}", 2, "empty_dir"},
  {"info_unknown_object", "info {pack} --object kettle", 1, "kettle"},
  {"info_bad_vertex_range", "info {pack} --vertices 9-3", 1, "--vertices"},
  // ---- relight ----
  {"relight_missing_env_option", "relight {pack}", 1, "--env"},
  {"relight_missing_pack", "relight {missing} --env {hdr}", 2, "missing-file"},
  {"relight_truncated_pack", "relight {pnb_third} --env {hdr}", 3, "third.pnb"},
  {"relight_truncated_env", "relight {pack} --env {hdr_third}", 3, "truncated"},
  {"relight_nan_env", "relight {pack} --env {exr_nan}", 3, "non-finite"},
  {"relight_output_in_missing_dir", "relight {pack} --env {hdr} -o {nodir}", 2, "no/such/dir"},
  // ---- wavelet ----
  {"wavelet_missing_cube", "wavelet {teapot} -o {out}", 1, "--cube"},
  {"wavelet_cube_not_power_of_two", "wavelet {teapot} --cube 12 -o {out}", 1, "--cube 12"},
  {"wavelet_cube_too_large", "wavelet {teapot} --cube 128 -o {out}", 1, "--cube 128"},
  {"wavelet_bits_out_of_range", "wavelet {teapot} --cube 8 --bits 5 -o {out}", 1, "--bits 5"},
  {"wavelet_zero_rays_per_texel", "wavelet {teapot} --cube 8 --rays-per-texel 0 -o {out}", 1,
   "--rays-per-texel"},
  {"wavelet_bad_view", "wavelet {teapot} --cube 8 --view 1,2 -o {out}", 1, "--view"},
  {"wavelet_unknown_object", "wavelet {teapot} --cube 8 --object kettle -o {out}", 1, "kettle"},
  {"wavelet_missing_mesh", "wavelet {missing} --cube 8 -o {out}", 2, "missing-file"},
  {"wavelet_truncated_glb", "wavelet {glb_third} --cube 8 -o {out}", 3, "suzi_third.glb"},
  {"wavelet_degenerate_mesh", "wavelet {obj_degenerate} --cube 8 -o {out}", 3, "flat.obj"},
  {"wavelet_output_in_missing_dir", "wavelet {teapot} --cube 8 --quiet -o {nodir}", 2,
   "no/such/dir"},
  // ---- scene ----
  {"scene_missing_file", "scene {missing} -o {out}", 2, "missing-file"},
  {"scene_truncated_json", "scene {scene_cut} -o {out}", 3, "not valid JSON"},
  {"scene_unknown_key", "scene {scene_typo} -o {out}", 3, "/objectz"},
  {"scene_not_an_object", "scene {scene_not_object} -o {out}", 3, "array_scene.json"},
  {"scene_hdr_instead_of_json", "scene {hdr} -o {out}", 3, "royal_esplanade"},
  // ---- penumbra-render (all rejected before a GL context exists) ----
  {"render_no_mesh_or_pack", "--env {hdr} -o {out}", 1, "--mesh", true},
  {"render_mesh_and_pack", "--mesh {teapot} --pack {pack} --env {hdr} -o {out}", 1, "--mesh", true},
  {"render_nothing_to_write", "--mesh {teapot} --env {hdr}", 1, "nothing to write", true},
  {"render_order_too_high", "--mesh {teapot} --env {hdr} --order 9 -o {out}", 1, "--order", true},
  {"render_unknown_window", "--mesh {teapot} --env {hdr} --window kaiser -o {out}", 1, "--window", true},
  {"render_bad_albedo", "--mesh {teapot} --env {hdr} --albedo 1,x,0 -o {out}", 1, "--albedo", true},
  {"render_nan_rotation", "--mesh {teapot} --env {hdr} --rotate-y nan -o {out}", 1, "finite", true},
  {"render_missing_env", "--mesh {teapot} --env {missing} -o {out}", 2, "missing-file", true},
  {"render_truncated_env", "--mesh {teapot} --env {hdr_third} -o {out}", 3, "truncated", true},
  {"render_truncated_mesh", "--mesh {glb_third} --env {hdr} -o {out}", 3, "suzi_third.glb", true},
  {"render_degenerate_mesh", "--mesh {obj_degenerate} --env {hdr} -o {out}", 3, "flat.obj", true},
  {"render_garbage_pack", "--pack {pnb_garbage} --env {hdr} -o {out}", 3, "garbage.pnb", true},

  // ==== hostile input (docs/RELIABILITY.md §3), one or more cases per class ====
  // ---- headers are trusted: counts checked against the bytes present before allocating ----
  {"hostile_ply_vertex_count_wraps", "prt {ply_count_wraps} -o {out}", 3, "truncated PLY"},
  {"hostile_ply_face_list_minus5", "prt {ply_list_minus5} -o {out}", 3, "list of -5"},
  {"hostile_ply_face_list_2g", "prt {ply_list_2g} -o {out}", 3, "more than the file holds"},
  {"hostile_off_claims_3e8_faces", "prt {off_3e8_faces} -o {out}", 3, "truncated OFF"},
  {"hostile_off_2e9_vertex_polygon", "prt {off_2e9_polygon} -o {out}", 3, "more than the file"},
  {"hostile_gltf_accessor_count_2g", "prt {gltf_accessor_2g} -o {out}", 3, "a bake's limit"},
  {"hostile_gltf_accessor_beyond_its_buffer", "prt {gltf_accessor_1m} -o {out}", 3, "run past"},
  {"hostile_exr_data_window_without_pixels", "irradiance {exr_no_pixels}", 3, "truncated OpenEXR"},
  {"hostile_hdr_size_beyond_its_bytes", "irradiance {hdr_claims}", 3, "truncated Radiance"},
  {"hostile_render_exr_without_pixels", "--mesh {teapot} --env {exr_no_pixels} -o {out}", 3,
   "truncated OpenEXR", true},
  // ---- stack and graph bombs in glTF ----
  {"hostile_gltf_30000_nested_arrays", "prt {gltf_nested_extras} -o {out}", 3, "nests deeper"},
  {"hostile_gltf_node_dag_40_levels", "prt {gltf_dag} -o {out}", 3, "reached twice"},
  {"hostile_gltf_100001_instances", "prt {gltf_instances} -o {out}", 3, "mesh primitive instances"},
  // ---- special files: refused before they are opened or read ----
  {"hostile_irradiance_dev_zero", "irradiance /dev/zero", 2, "character device"},
  {"hostile_irradiance_dev_urandom", "irradiance /dev/urandom", 2, "character device"},
  {"hostile_irradiance_fifo", "irradiance {fifo_hdr}", 2, "FIFO"},
  {"hostile_irradiance_link_to_dev_zero", "irradiance {zero_hdr}", 2, "character device"},
  {"hostile_cube_face_fifo", "irradiance {faces_fifo}", 2, "FIFO"},
  {"hostile_relight_env_dev_urandom", "relight {pack} --env /dev/urandom", 2, "character device"},
  {"hostile_prt_mesh_fifo", "prt {fifo_obj} -o {out}", 2, "FIFO"},
  {"hostile_prt_mesh_dev_zero", "prt /dev/zero -o {out}", 2, "character device"},
  {"hostile_gltf_buffer_dev_zero", "prt {gltf_buffer_zero} -o {out}", 2, "character device"},
  {"hostile_gltf_buffer_fifo", "prt {gltf_buffer_fifo} -o {out}", 2, "FIFO"},
  {"hostile_scene_file_fifo", "scene {fifo_scene} -o {out}", 2, "FIFO"},
  {"hostile_scene_file_directory", "scene {empty_dir} -o {out}", 2, "directory"},
  {"hostile_info_fifo", "info {fifo_pnb}", 2, "FIFO"},
  {"hostile_info_dev_zero", "info /dev/zero", 2, "character device"},
  {"hostile_render_env_dev_zero", "--mesh builtin:sphere --env /dev/zero -o {out}", 2,
   "character device", true},
  {"hostile_render_mesh_fifo", "--mesh {fifo_obj} --env {hdr} -o {out}", 2, "FIFO", true},
  // ---- crashes: floats the tracer sees as floats ----
  {"hostile_wavelet_view_eye_1e39",
   "wavelet {teapot} --cube 8 --view 'eye=1e39,0,0;target=0,0,0;fov=40;size=8x8' -o {out}", 1,
   "magnitude at most 1e18"},
  // ---- silent wrong output with exit 0 ----
  {"hostile_gltf_scale_zero", "prt {gltf_scale0} -o {out}", 3, "singular"},
  {"hostile_gltf_all_zero_matrix", "prt {gltf_zero_matrix} -o {out}", 3, "singular"},
  {"hostile_scene_object_scaled_1e_minus300", "scene {scene_scale_tiny} -o {out} --quiet", 3,
   "scales by 1e-300"},
  {"hostile_relight_map_near_flt_max", "relight {pack} --env {exr_flt_max}", 3,
   "overflows float"},
  {"hostile_relight_rgbe_255", "relight {pack} --env {hdr_rgbe_max} --layout equirect", 3,
   "overflows float"},
  {"hostile_dropped_faces_are_reported", "prt {obj_dropped} --mode unshadowed --quiet -o {out}", 0,
   "1 faces dropped"},
  // ---- values inside the documented ranges that hung ----
  {"hostile_scene_grid_subdivided_to_1e6_vertices", "scene {scene_grid} -o {out} --quiet", 0, ""},
  // ---- output paths ----
  {"hostile_output_is_the_input", "prt {teapot_copy} --mode unshadowed -o {teapot_copy}", 1,
   "names an input"},
  {"hostile_irradiance_output_is_the_map", "irradiance {hdr_claims} -o {hdr_claims}", 1,
   "names an input"},
  {"hostile_report_equals_output", "prt {teapot} --mode unshadowed -o {out} --report {out}", 1,
   "same file as -o"},
  {"hostile_depfile_equals_output", "prt {teapot} --mode unshadowed -o {out} --depfile {out}", 1,
   "same file as -o"},
  {"hostile_two_outputs_on_stdout", "prt {teapot} --mode unshadowed -o - --report -", 1,
   "both write to standard output"},
  {"hostile_render_exr_equals_png", "--mesh {teapot} --env {hdr} -o {out} --exr {out}", 1,
   "same file as -o", true},
  {"hostile_output_checked_before_the_bake", "prt {teapot} --rays 65536 -o {nodir}", 2,
   "no/such/dir"},
  // ---- reads outside a confinement root ----
  {"hostile_confined_gltf_buffer_above_root", "--confine {confined} prt {confined_gltf} -o {out}", 3,
   "outside the confinement root"},
  {"hostile_confined_scene_mesh_outside", "scene {confined_scene} --confine {confined} -o {out}", 3,
   "outside the confinement root"},
  {"hostile_confined_map_outside", "irradiance {hdr} --confine {confined}", 3,
   "outside the confinement root"},
  {"hostile_confine_not_a_directory", "--confine {teapot} irradiance {hdr}", 1, "--confine"},
};
// clang-format on

// ---- output paths that are not regular files (a table case cannot make a device node) ----

// A copy of /dev/full as -o became a JSON file with exit 0; now the device is written in place
// and the full disk is an I/O error, the node left as it was.
TEST(HostileOutput, DeviceNodeAsOutputIsWrittenInPlaceAndFullIsAnIoError) {
  TempDir dir;
  const std::string full = dir.file("full");
  if (mknod(full.c_str(), S_IFCHR | 0666, makedev(1, 7)) != 0)
    GTEST_SKIP() << "cannot create a device node here (needs CAP_MKNOD)";
  const std::string hdr = std::string(PENUMBRA_DATA_DIR) + "/envmaps/royal_esplanade_1k.hdr";
  const Limited r = runLimited(
      shellQuote(PENUMBRA_BAKE) + " irradiance " + shellQuote(hdr) + " -o " + shellQuote(full),
      dir.path().string());
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  struct stat st {};
  ASSERT_EQ(lstat(full.c_str(), &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode)) << "the device node was replaced by a file";
  EXPECT_EQ(entriesOf(dir.path()), std::set<std::string>{"full"});
}

// "-o /dev/stdout" as root replaced the system's /dev/stdout link by a file; a link into
// /proc/self/fd is written through, and "-" means standard output for every JSON output.
TEST(HostileOutput, StdoutAliasesWriteThroughAndKeepTheLink) {
  TempDir dir;
  const std::string hdr = std::string(PENUMBRA_DATA_DIR) + "/envmaps/royal_esplanade_1k.hdr";
  const std::string link = dir.file("link_to_stdout");
  fs::create_symlink("/proc/self/fd/1", link);
  const Limited viaLink = runLimited(
      shellQuote(PENUMBRA_BAKE) + " irradiance " + shellQuote(hdr) + " -o " + shellQuote(link),
      dir.path().string());
  EXPECT_EQ(viaLink.exitCode, 0) << viaLink.err;
  EXPECT_TRUE(fs::is_symlink(link));
  const Limited dash = runLimited(
      shellQuote(PENUMBRA_BAKE) + " irradiance " + shellQuote(hdr) + " -o -", dir.path().string());
  EXPECT_EQ(dash.exitCode, 0) << dash.err;
  EXPECT_FALSE(dash.out.empty());
  EXPECT_EQ(viaLink.out, dash.out);
  EXPECT_EQ(entriesOf(dir.path()), std::set<std::string>{"link_to_stdout"});
  const std::string teapot = std::string(PENUMBRA_DATA_DIR) + "/meshes/teapot.obj";
  const Limited report =
      runLimited(shellQuote(PENUMBRA_BAKE) + " prt " + shellQuote(teapot) +
                     " --mode unshadowed --quiet --report - -o " + shellQuote(dir.file("t.pnb")),
                 dir.path().string());
  EXPECT_EQ(report.exitCode, 0) << report.err;
  EXPECT_NE(report.out.find("\"rays_cast\""), std::string::npos) << report.out.substr(0, 200);
}

// An output naming the input is refused before the work starts: the input is left as it was.
TEST(HostileOutput, OutputNamingTheInputLeavesTheInputAlone) {
  TempDir dir;
  const std::string mesh = dir.file("teapot.obj");
  fs::copy_file(std::string(PENUMBRA_DATA_DIR) + "/meshes/teapot.obj", mesh);
  const std::string before = readWholeFile(mesh);
  fs::create_symlink("teapot.obj", dir.file("alias.obj"));
  const Limited r =
      runLimited(shellQuote(PENUMBRA_BAKE) + " prt " + shellQuote(mesh) +
                     " --mode unshadowed --quiet -o " + shellQuote(dir.file("alias.obj")),
                 dir.path().string());
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_NE(r.err.find("names an input"), std::string::npos) << r.err;
  EXPECT_EQ(readWholeFile(mesh), before);
}

INSTANTIATE_TEST_SUITE_P(Cli, BadInput, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           return std::string(i.param.name);
                         });

}  // namespace
