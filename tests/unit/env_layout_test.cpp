// Cube layouts of bake/env: crosses are proven to be nets of environment.h's cube (texels adjacent
// across every fold have adjacent directions), OpenEXR's cube strip against
// Imf::CubeMap::direction, and Debevec's angular probe against his published formula.
#include <penumbra/bake/env_loader.h>
#include <penumbra/bake/exr_writer.h>

#include <ImfChannelList.h>
#include <ImfEnvmap.h>
#include <ImfEnvmapAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <ImfStandardAttributes.h>
#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include "run_process.h"

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <map>

using namespace penumbra;
using core::CubeFace;
using core::ImageRgb;

namespace {

// This process's own directory, removed at exit (two runs at once, or ctest -j, never share it).
std::string tempDir() {
  static const penumbra::test::TempDir dir;
  return dir.path().string();
}

double angle(const glm::dvec3& a, const glm::dvec3& b) {
  return std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0));
}

// A cross whose texels hold their own (x, y) image coordinates; after loading, every face texel
// tells where in the cross it came from.
void checkCrossIsANet(bake::EnvLayout layout, int cols, int rows, int n) {
  ImageRgb cross(cols * n, rows * n);
  for (int y = 0; y < cross.height; ++y)
    for (int x = 0; x < cross.width; ++x) cross.set(x, y, glm::vec3(float(x), float(y), 1.0f));
  const std::string path = tempDir() + "/cross_" + bake::envLayoutName(layout) + ".exr";
  ASSERT_TRUE(bake::writeExrRgb(path, cross));
  bake::EnvLoadOptions o;
  o.layout = layout;
  bake::EnvLoadStats stats;
  auto env = bake::loadEnvironment(path, o, &stats);
  ASSERT_TRUE(env) << env.status().message();
  ASSERT_EQ(env->kind, core::EnvironmentMap::Kind::kCube);
  ASSERT_EQ(env->cubeSize(), n);
  EXPECT_EQ(stats.layout, layout);
  // Cross pixel → direction of the face texel it became.
  std::map<std::pair<int, int>, glm::dvec3> dirOf;
  for (int f = 0; f < 6; ++f) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const glm::vec3 v = env->faces[f].at(i, j);
        ASSERT_EQ(v.z, 1.0f);
        dirOf[{int(v.x), int(v.y)}] = core::cubeTexelDirection(static_cast<CubeFace>(f), n, i, j);
      }
    }
  }
  ASSERT_EQ(dirOf.size(), std::size_t(6 * n * n));  // six disjoint blocks
  // Neighbouring texels on one face are at most ~2/N rad apart (centre of the face); across a fold
  // the same must hold, while a wrongly turned face would put its neighbour ~a face away.
  const double limit = 2.05 * 2.0 / n;
  int folds = 0;
  for (const auto& [p, d] : dirOf) {
    for (const auto& q :
         {std::make_pair(p.first + 1, p.second), std::make_pair(p.first, p.second + 1)}) {
      auto it = dirOf.find(q);
      if (it == dirOf.end()) continue;
      const bool crossesFold = (p.first / n != q.first / n) || (p.second / n != q.second / n);
      folds += crossesFold;
      EXPECT_LT(angle(d, it->second), limit)
          << "cross pixels (" << p.first << "," << p.second << ") and (" << q.first << ","
          << q.second << ")" << (crossesFold ? " across a fold" : "");
    }
  }
  EXPECT_EQ(folds, 5 * n);  // a cross has five folds
}

}  // namespace

TEST(EnvLayout, HorizontalCrossIsANetOfTheCube) {
  checkCrossIsANet(bake::EnvLayout::kHCross, 4, 3, 16);
}

TEST(EnvLayout, VerticalCrossIsANetOfTheCube) {
  checkCrossIsANet(bake::EnvLayout::kVCross, 3, 4, 16);
}

TEST(EnvLayout, AutoPicksCrossesByAspect) {
  const std::string dir = tempDir();
  ASSERT_TRUE(bake::writeExrRgb(dir + "/h.exr", ImageRgb(32, 24)));
  ASSERT_TRUE(bake::writeExrRgb(dir + "/v.exr", ImageRgb(24, 32)));
  bake::EnvLoadStats s;
  ASSERT_TRUE(bake::loadEnvironment(dir + "/h.exr", {}, &s));
  EXPECT_EQ(s.layout, bake::EnvLayout::kHCross);
  ASSERT_TRUE(bake::loadEnvironment(dir + "/v.exr", {}, &s));
  EXPECT_EQ(s.layout, bake::EnvLayout::kVCross);
}

TEST(EnvLayout, OpenExrCubeStripMatchesImfCubeMapDirection) {
  // Each strip pixel holds the direction OpenEXR assigns to it.
  const int n = 12;
  const Imath::Box2i dw(Imath::V2i(0, 0), Imath::V2i(n - 1, 6 * n - 1));
  std::vector<float> px(std::size_t(n) * 6 * n * 3, -7.0f);
  for (int f = 0; f < 6; ++f) {
    for (int y = 0; y < n; ++y) {
      for (int x = 0; x < n; ++x) {
        const auto face = static_cast<Imf::CubeMapFace>(f);
        const Imath::V2f pif{float(x), float(y)};
        const Imath::V3f d = Imf::CubeMap::direction(face, dw, pif).normalized();
        const Imath::V2f pos = Imf::CubeMap::pixelPosition(face, dw, pif);
        float* p = &px[(std::size_t(std::lround(pos.y)) * n + std::size_t(std::lround(pos.x))) * 3];
        p[0] = d.x, p[1] = d.y, p[2] = d.z;
      }
    }
  }
  const std::string path = tempDir() + "/strip.exr";
  {
    Imf::Header h(n, 6 * n);
    h.channels().insert("R", Imf::Channel(Imf::FLOAT));
    h.channels().insert("G", Imf::Channel(Imf::FLOAT));
    h.channels().insert("B", Imf::Channel(Imf::FLOAT));
    Imf::addEnvmap(h, Imf::ENVMAP_CUBE);
    Imf::OutputFile file(path.c_str(), h);
    Imf::FrameBuffer fb;
    for (int c = 0; c < 3; ++c) {
      fb.insert(c == 0   ? "R"
                : c == 1 ? "G"
                         : "B",
                Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(px.data() + c), 12, 12 * n));
    }
    file.setFrameBuffer(fb);
    file.writePixels(6 * n);
  }
  bake::EnvLoadStats stats;
  auto env = bake::loadEnvironment(path, {}, &stats);
  ASSERT_TRUE(env) << env.status().message();
  ASSERT_EQ(env->kind, core::EnvironmentMap::Kind::kCube);
  ASSERT_EQ(env->cubeSize(), n);
  EXPECT_NE(stats.format.find("envmap=cube"), std::string::npos);
  // OpenEXR's samples reach the face edges, ours stop half a texel short: the directions agree to
  // within half a texel (≈ 1/N rad), and every strip pixel is used once.
  double worst = 0;
  for (int f = 0; f < 6; ++f) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const glm::dvec3 ref(env->faces[f].at(i, j));
        ASSERT_NEAR(glm::length(ref), 1.0, 1e-5) << "unfilled strip pixel used";
        worst = std::max(worst,
                         angle(ref, core::cubeTexelDirection(static_cast<CubeFace>(f), n, i, j)));
      }
    }
  }
  EXPECT_LT(worst, 1.0 / n);
}

TEST(EnvLayout, AngularProbeFollowsDebevecsFormula) {
  // Probe pixels hold the direction Debevec's formula gives them: the centre looks along −Z,
  // image right is +X, image up is +Y, and the rim is +Z.
  const int side = 256;
  ImageRgb probe(side, side);
  for (int y = 0; y < side; ++y) {
    for (int x = 0; x < side; ++x) {
      const double u = 2.0 * (x + 0.5) / side - 1.0, v = 1.0 - 2.0 * (y + 0.5) / side;
      const double r = std::min(1.0, std::sqrt(u * u + v * v));
      const double theta = M_PI * r;
      const double s = r > 0 ? std::sin(theta) / std::sqrt(u * u + v * v) : M_PI;
      const glm::dvec3 d(u * s, v * s, -std::cos(theta));
      probe.set(x, y, glm::vec3(glm::normalize(d) + glm::dvec3(2.0)));  // keep texels positive
    }
  }
  const std::string path = tempDir() + "/probe.exr";
  ASSERT_TRUE(bake::writeExrRgb(path, probe));
  bake::EnvLoadStats stats;
  auto env = bake::loadEnvironment(path, {}, &stats);
  ASSERT_TRUE(env) << env.status().message();
  EXPECT_EQ(stats.layout, bake::EnvLayout::kProbe);
  ASSERT_EQ(env->cubeSize(), side / 4);
  const int n = env->cubeSize();
  double sum = 0;
  int count = 0;
  for (int f = 0; f < 6; ++f) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const glm::dvec3 d = core::cubeTexelDirection(static_cast<CubeFace>(f), n, i, j);
        if (d.z > 0.9) continue;  // the rim: every direction there is a ring of the probe
        const double a = angle(glm::dvec3(env->faces[f].at(i, j)) - glm::dvec3(2.0), d);
        EXPECT_LT(a, 0.06) << "face " << f << " texel " << i << "," << j;
        sum += a;
        ++count;
      }
    }
  }
  EXPECT_LT(sum / count, 0.01);
}
