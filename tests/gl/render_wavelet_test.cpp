// penumbra-render --pack on wavelet packs (Ng, Ramamoorthi & Hanrahan 2003), end to end: the GL
// image against an independent CPU rasterisation (ray casting every pixel centre, perspective-
// correct barycentric interpolation) of `penumbra-bake relight`'s per-vertex CSV colours; the
// --rotate-y lookup against a map whose columns were shifted by a quarter turn; per-pixel packs
// against relight's EXR; bad option combinations.
#include <penumbra/bake/env_loader.h>
#include <penumbra/bake/exr_writer.h>
#include <penumbra/runtime/pack.h>

#include <ImfArray.h>
#include <ImfRgbaFile.h>
#include <gtest/gtest.h>

#include "gl_test_context.h"
#include "test_data.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace penumbra {
namespace {

int runTool(const char* exe, const std::string& args) {
  const std::string cmd = std::string(exe) + " " + args + " 2>/dev/null >/dev/null";
  const int raw = std::system(cmd.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}
int render(const std::string& args) { return runTool(PENUMBRA_RENDER_EXE, args); }
int bake(const std::string& args) { return runTool(PENUMBRA_BAKE_EXE, args); }

std::string tmpPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("penumbra_render_wavelet_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

struct Image {
  int w = 0, h = 0;
  std::vector<glm::dvec3> px;  // row 0 at the top
};

Image readExr(const std::string& path) {
  Imf::RgbaInputFile in(path.c_str());
  const Imath::Box2i dw = in.dataWindow();
  Image img;
  img.w = dw.max.x - dw.min.x + 1;
  img.h = dw.max.y - dw.min.y + 1;
  Imf::Array2D<Imf::Rgba> px(img.h, img.w);
  in.setFrameBuffer(&px[0][0] - dw.min.x - dw.min.y * img.w, 1, img.w);
  in.readPixels(dw.min.y, dw.max.y);
  for (int y = 0; y < img.h; ++y)
    for (int x = 0; x < img.w; ++x) img.px.emplace_back(px[y][x].r, px[y][x].g, px[y][x].b);
  return img;
}

// object,index,x,y,z,r,g,b → per-vertex colours of the first object.
std::vector<glm::dvec3> readCsvColors(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<glm::dvec3> out;
  while (std::getline(in, line)) {
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream s(line);
    std::string name;
    double idx, x, y, z, r, g, b;
    if (s >> name >> idx >> x >> y >> z >> r >> g >> b) out.emplace_back(r, g, b);
  }
  return out;
}

struct Mesh {
  std::vector<glm::dvec3> world;
  std::vector<std::uint32_t> indices;
  glm::dvec3 lo{1e300}, hi{-1e300};
};

Mesh readPackMesh(const std::string& pack) {
  Mesh m;
  auto file = runtime::PackFile::open(pack);
  EXPECT_TRUE(bool(file)) << file.status().message();
  if (!file) return m;
  const runtime::PackView& v = file->view();
  const glm::dmat4 world = glm::make_mat4(v.object(0).worldFromObject);
  const auto p = v.positions(0);
  for (std::size_t i = 0; i < v.object(0).vertexCount; ++i) {
    m.world.push_back(glm::dvec3(world * glm::dvec4(p[3 * i], p[3 * i + 1], p[3 * i + 2], 1)));
    m.lo = glm::min(m.lo, m.world.back());
    m.hi = glm::max(m.hi, m.world.back());
  }
  const auto idx = v.indices(0);
  m.indices.assign(idx.begin(), idx.end());
  return m;
}

// Nearest hit of the ray through pixel (x, y)'s centre: colour interpolated with the hit's
// barycentrics (exact perspective-correct interpolation). False for background.
bool castPixel(const Mesh& m, const std::vector<glm::dvec3>& colors, const glm::dvec3& eye,
               const glm::dvec3& dir, glm::dvec3* out) {
  double best = 1e300;
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const glm::dvec3 a = m.world[m.indices[t]], b = m.world[m.indices[t + 1]],
                     c = m.world[m.indices[t + 2]];
    const glm::dvec3 e1 = b - a, e2 = c - a, p = glm::cross(dir, e2);
    const double det = glm::dot(e1, p);
    if (std::abs(det) < 1e-14) continue;
    const glm::dvec3 s = eye - a;
    const double u = glm::dot(s, p) / det;
    if (u < 0 || u > 1) continue;
    const glm::dvec3 q = glm::cross(s, e1);
    const double v = glm::dot(dir, q) / det;
    if (v < 0 || u + v > 1) continue;
    const double d = glm::dot(e2, q) / det;
    if (d <= 0 || d >= best) continue;
    best = d;
    *out = (1 - u - v) * colors[m.indices[t]] + u * colors[m.indices[t + 1]] +
           v * colors[m.indices[t + 2]];
  }
  return best < 1e300;
}

struct Comparison {
  std::size_t pixels = 0;
  double maxRel = 0, meanRel = 0;
};

// GL image vs ray-cast CSV colours over pixels whose 3×3 neighbourhood is all object (away from
// silhouettes, where coverage rules decide), relative to the object's mean radiance.
Comparison compareToCsv(const Image& gl, const Mesh& m, const std::vector<glm::dvec3>& colors,
                        const glm::dvec3& eye, const glm::dvec3& target, double fovDeg) {
  const glm::dmat4 view = glm::lookAt(eye, target, glm::dvec3(0, 1, 0));
  const glm::dmat4 invView = glm::inverse(view);
  const double tanHalf = std::tan(glm::radians(fovDeg) / 2), aspect = double(gl.w) / gl.h;
  std::vector<int> hit(std::size_t(gl.w) * gl.h, 0);
  std::vector<glm::dvec3> ref(hit.size());
  for (int y = 0; y < gl.h; ++y) {
    for (int x = 0; x < gl.w; ++x) {
      const double nx = (x + 0.5) / gl.w * 2 - 1, ny = 1 - (y + 0.5) / gl.h * 2;
      const glm::dvec3 dirCam(nx * tanHalf * aspect, ny * tanHalf, -1);
      const glm::dvec3 dir = glm::dvec3(invView * glm::dvec4(dirCam, 0));
      hit[std::size_t(y) * gl.w + x] =
          castPixel(m, colors, eye, dir, &ref[std::size_t(y) * gl.w + x]);
    }
  }
  double mean = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < hit.size(); ++i)
    if (hit[i]) mean += (ref[i].x + ref[i].y + ref[i].z) / 3, ++n;
  mean /= std::max<std::size_t>(n, 1);
  Comparison c;
  for (int y = 1; y + 1 < gl.h; ++y) {
    for (int x = 1; x + 1 < gl.w; ++x) {
      bool interior = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          interior = interior && hit[std::size_t(y + dy) * gl.w + x + dx];
      if (!interior) continue;
      const std::size_t i = std::size_t(y) * gl.w + x;
      const glm::dvec3 d = glm::abs(gl.px[i] - ref[i]);
      const double rel = std::max({d.x, d.y, d.z}) / mean;
      c.maxRel = std::max(c.maxRel, rel);
      c.meanRel += rel;
      ++c.pixels;
    }
  }
  c.meanRel /= std::max<std::size_t>(c.pixels, 1);
  return c;
}

class RenderWavelet : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    pack_ = tmpPath("teapot_w8.pnb");
    const std::string mesh = test::dataPath("meshes/teapot.obj");
    bakeRc_ = bake("wavelet " + mesh + " --cube 8 --quiet --threads 2 -o " + pack_);
  }
  static void TearDownTestSuite() { std::filesystem::remove(pack_); }
  void SetUp() override {
    ASSERT_EQ(bakeRc_, 0) << "penumbra-bake wavelet failed";
    if (!gl::HeadlessContext::create()) {
      if (test::ciRequiresGl()) FAIL() << "CI=true but no OpenGL context";
      GTEST_SKIP() << "no OpenGL context";
    }
  }
  static std::string pack_;
  static int bakeRc_;
};
std::string RenderWavelet::pack_;
int RenderWavelet::bakeRc_ = -1;

std::string cameraSpec(const Mesh& m, glm::dvec3* eye, glm::dvec3* target) {
  *target = 0.5 * (m.lo + m.hi);
  const double r = 0.5 * glm::length(m.hi - m.lo);
  *eye = *target + glm::dvec3(0.9 * r, 0.8 * r, 2.6 * r);
  char buf[256];
  std::snprintf(buf, sizeof buf, "'eye=%.17g,%.17g,%.17g;target=%.17g,%.17g,%.17g;fov=40'", eye->x,
                eye->y, eye->z, target->x, target->y, target->z);
  return buf;
}

TEST_F(RenderWavelet, ImageMatchesRelightCsvRasterised) {
  PENUMBRA_REQUIRE_DATA(env, "envmaps/pedestrian_overpass_1k.hdr");
  const Mesh m = readPackMesh(pack_);
  ASSERT_FALSE(m.world.empty());
  glm::dvec3 eye, target;
  const std::string cam = cameraSpec(m, &eye, &target);
  for (const char* select : {"area", "unweighted", "transport"}) {
    const std::string csv = tmpPath(std::string(select) + ".csv");
    const std::string exr = tmpPath(std::string(select) + ".exr");
    ASSERT_EQ(bake("relight " + pack_ + " --env " + env + " --terms 40 --select " + select +
                   " -o " + csv),
              0);
    ASSERT_EQ(render("--pack " + pack_ + " --env " + env + " --terms 40 --select " + select +
                     " --background grey --width 96 --height 72 --camera " + cam + " --exr " + exr),
              0);
    const std::vector<glm::dvec3> colors = readCsvColors(csv);
    ASSERT_EQ(colors.size(), m.world.size());
    const Comparison c = compareToCsv(readExr(exr), m, colors, eye, target, 40);
    std::printf(
        "[ wavelet render ] select %s: %zu interior pixels, |GL - raster(CSV)| / mean: "
        "max %.3g mean %.3g\n",
        select, c.pixels, c.maxRel, c.meanRel);
    // The EXR holds half floats (2^-11 relative steps): measured max 8.4e-4, mean 3.7e-4.
    EXPECT_GT(c.pixels, 400u);
    EXPECT_LT(c.maxRel, 2e-3) << select;
    EXPECT_LT(c.meanRel, 1e-3) << select;
    std::filesystem::remove(csv);
    std::filesystem::remove(exr);
  }
  // Fewer terms change the image (the comparison can fail): K = 3 vs the CSV of K = 40.
  const std::string csv = tmpPath("k40.csv"), exr = tmpPath("k3.exr");
  ASSERT_EQ(bake("relight " + pack_ + " --env " + env + " --terms 40 -o " + csv), 0);
  ASSERT_EQ(render("--pack " + pack_ + " --env " + env +
                   " --terms 3 --background grey --width 96 "
                   "--height 72 --camera " +
                   cam + " --exr " + exr),
            0);
  const Comparison c = compareToCsv(readExr(exr), m, readCsvColors(csv), eye, target, 40);
  std::printf("[ wavelet render ] K 3 vs CSV K 40: mean %.3g\n", c.meanRel);
  EXPECT_GT(c.meanRel, 1e-2);
  std::filesystem::remove(csv);
  std::filesystem::remove(exr);
}

// --rotate-y 90 on a map matches rotate 0 on the map with its columns shifted a quarter turn:
// R·(1,0,0) = (0,0,-1), so the rotated map's texel at azimuth u shows the original's at u + 1/4.
TEST_F(RenderWavelet, RotateYLooksUpRotatedDirections) {
  PENUMBRA_REQUIRE_DATA(env, "envmaps/royal_esplanade_1k.hdr");
  auto map = bake::loadEnvironment(env, bake::EnvLoadOptions(), nullptr);
  ASSERT_TRUE(bool(map)) << map.status().message();
  const core::ImageRgb& src = map->equirect;
  ASSERT_EQ(src.width % 4, 0);
  core::ImageRgb shifted(src.width, src.height);
  for (int y = 0; y < src.height; ++y)
    for (int x = 0; x < src.width; ++x)
      shifted.set(x, y, src.at((x + src.width / 4) % src.width, y));
  const std::string shiftedPath = tmpPath("shifted.exr");
  ASSERT_TRUE(bool(bake::writeExrRgb(shiftedPath, shifted)));
  const std::string a = tmpPath("rot90.exr"), b = tmpPath("shift.exr"), c = tmpPath("rot0.exr");
  const std::string common =
      " --terms 60 --background grey --width 64 --height 48 --camera auto --pack " + pack_;
  ASSERT_EQ(render("--env " + env + " --rotate-y 90 --exr " + a + common), 0);
  ASSERT_EQ(render("--env " + shiftedPath + " --exr " + b + common), 0);
  ASSERT_EQ(render("--env " + env + " --exr " + c + common), 0);
  const Image ia = readExr(a), ib = readExr(b), ic = readExr(c);
  ASSERT_EQ(ia.px.size(), ib.px.size());
  double diffRot = 0, diffNone = 0, sum = 0;
  for (std::size_t i = 0; i < ia.px.size(); ++i) {
    diffRot = std::max(diffRot, glm::length(ia.px[i] - ib.px[i]));
    diffNone += glm::length(ic.px[i] - ib.px[i]);
    sum += glm::length(ib.px[i]);
  }
  std::printf(
      "[ wavelet render ] rotate-y 90 vs shifted map: max |d| %.3g (scene mean %.3g); "
      "rotate 0 vs shifted: mean rel %.3g\n",
      diffRot, sum / ia.px.size(), diffNone / sum);
  // A rotation resamples the radiance cube (core::lightingCube, as a game does without the map),
  // the shifted map is resampled onto the cube directly: the two differ by that resampling only,
  // measured 2.3e-3 of the scene's mean at worst, 20× below the wrong-direction difference.
  EXPECT_LT(diffRot, 5e-3 * sum / double(ia.px.size()));
  EXPECT_GT(diffNone / sum, 0.02);
  for (const auto& p : {shiftedPath, a, b, c}) std::filesystem::remove(p);
}

TEST_F(RenderWavelet, PixelPackWritesTheRelitImage) {
  PENUMBRA_REQUIRE_DATA(env, "envmaps/pedestrian_overpass_1k.hdr");
  const std::string mesh = test::dataPath("meshes/teapot.obj");
  const std::string view = tmpPath("view.pnb"), ref = tmpPath("view_ref.exr"),
                    out = tmpPath("view_out.exr");
  ASSERT_EQ(bake("wavelet " + mesh +
                 " --cube 8 --quiet --threads 2 --view "
                 "'eye=0,1.5,6;target=0,0.8,0;fov=40;size=24x18' -o " +
                 view),
            0);
  ASSERT_EQ(bake("relight " + view + " --env " + env + " --terms 30 --select transport -o " + ref),
            0);
  ASSERT_EQ(
      render("--pack " + view + " --env " + env + " --terms 30 --select transport --exr " + out),
      0);
  const Image a = readExr(ref), b = readExr(out);
  ASSERT_EQ(a.w, 24);
  ASSERT_EQ(b.w, 24);
  ASSERT_EQ(b.h, 18);
  double maxd = 0;
  for (std::size_t i = 0; i < a.px.size(); ++i)
    maxd = std::max(maxd, glm::length(a.px[i] - b.px[i]));
  EXPECT_EQ(maxd, 0.0);  // the same CPU product, the same half-float EXR encoding
  // Its camera and size are baked.
  EXPECT_EQ(render("--pack " + view + " --env " + env + " --width 64 --exr " + out), 1);
  EXPECT_EQ(render("--pack " + view + " --env " + env + " --camera auto --exr " + out), 1);
  for (const auto& p : {view, ref, out}) std::filesystem::remove(p);
}

TEST_F(RenderWavelet, BadOptionCombinationsExitOne) {
  PENUMBRA_REQUIRE_DATA(env, "envmaps/royal_esplanade_1k.hdr");
  const std::string png = tmpPath("bad.png");
  EXPECT_EQ(render("--mesh builtin:sphere --env " + env + " --terms 10 -o " + png), 1);
  EXPECT_EQ(render("--mesh builtin:sphere --env " + env + " --select area -o " + png), 1);
  EXPECT_EQ(render("--pack " + pack_ + " --env " + env + " --terms 0 -o " + png), 1);
  EXPECT_EQ(render("--pack " + pack_ + " --env " + env + " --select best -o " + png), 1);
  EXPECT_EQ(render("--pack " + pack_ + " --env " + env + " --terms -3 -o " + png), 1);
  // An SH-only pack refuses the wavelet options.
  const std::string sh = tmpPath("sh.pnb");
  ASSERT_EQ(
      bake("prt " + test::dataPath("meshes/teapot.obj") + " --order 2 --rays 4 --quiet -o " + sh),
      0);
  EXPECT_EQ(render("--pack " + sh + " --env " + env + " --terms 10 -o " + png), 1);
  EXPECT_EQ(render("--pack " + sh + " --env " + env + " --width 32 --height 24 -o " + png), 0);
  std::filesystem::remove(sh);
  std::filesystem::remove(png);
}

}  // namespace
}  // namespace penumbra
