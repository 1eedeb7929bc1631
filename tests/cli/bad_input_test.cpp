// Bad input through every command: truncated files of every format, wrong magic, NaN/Inf texels,
// degenerate-only meshes, absurd sizes, directories instead of files, unwritable outputs and bad
// option values. Each case asserts the exit-code class (1 usage, 2 I/O, 3 invalid input,
// 4 internal), that stderr is exactly one line, and part of that line. Every command runs under
// `timeout 60`, so a hang (exit 124) fails instead of stalling the suite.
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <string>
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
  const char* message;  // must appear in the one stderr line
  bool render = false;  // penumbra-render instead of penumbra-bake
};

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
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    auto& f = *files_;
    auto put = [&](const std::string& key, const std::string& name, const std::string& bytes) {
      f[key] = dir_->file(name);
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
      f["exr_nan"] = dir_->file("nan.exr");
      writeFloatExr(f["exr_nan"], 64, 32, rgb);
      f["exr_square"] = dir_->file("square.exr");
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
    fs::create_directories(dir_->file("empty_dir"));
    f["empty_dir"] = dir_->file("empty_dir");
    f["dir_as_mesh"] = dir_->file("empty_dir");
    // A real pack, and truncated copies of it.
    f["pack"] = dir_->file("teapot.pnb");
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
    delete dir_;
    dir_ = nullptr;
  }

  static std::string expand(std::string args) {
    for (std::size_t open; (open = args.find('{')) != std::string::npos;) {
      const std::size_t close = args.find('}', open);
      const std::string key = args.substr(open + 1, close - open - 1);
      std::string value;
      if (key == "out")
        value = dir_->file("out");
      else if (key == "nodir")
        value = dir_->file("no/such/dir/out");
      else if (key == "under_file")
        value = dir_->file("plain_file/out");
      else if (key == "missing")
        value = dir_->file("missing-file");
      else {
        EXPECT_TRUE(files_->count(key)) << "no fixture " << key;
        value = (*files_)[key];
      }
      args.replace(open, close - open + 1, shellQuote(value));
    }
    return args;
  }

  static TempDir* dir_;
  static std::map<std::string, std::string>* files_;
};
TempDir* BadInput::dir_ = nullptr;
std::map<std::string, std::string>* BadInput::files_ = new std::map<std::string, std::string>;

TEST_P(BadInput, ExitCodeAndOneLineMessage) {
  const Case& c = GetParam();
#ifndef PENUMBRA_RENDER
  if (c.render) GTEST_SKIP() << "penumbra-render is not built in this configuration";
  const char* program = PENUMBRA_BAKE;
#else
  const char* program = c.render ? PENUMBRA_RENDER : PENUMBRA_BAKE;
#endif
  const std::string cmd = "timeout 60 " + shellQuote(program) + " " + expand(c.args);
  const auto t0 = std::chrono::steady_clock::now();
  const ProcessResult r = runCommand(cmd);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.exitCode, c.exitCode) << cmd << "\nstderr: " << r.err;
  // One line: the message and its newline, nothing else (no stack trace, no sanitizer report).
  ASSERT_FALSE(r.err.empty()) << cmd;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line:\n" << r.err;
  EXPECT_NE(r.err.find(c.message), std::string::npos)
      << "expected '" << c.message << "' in: " << r.err;
  EXPECT_TRUE(r.out.empty() || c.exitCode == 0) << "stdout on failure: " << r.out.substr(0, 200);
  // Bad input is rejected quickly (the truncated-.hdr hang spun for minutes): 20 s at most.
  EXPECT_LT(seconds, 20.0) << cmd;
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
};
// clang-format on

INSTANTIATE_TEST_SUITE_P(Cli, BadInput, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           return std::string(i.param.name);
                         });

}  // namespace
