// Resampling an environment map onto a wavelet pack's lighting cube (Ng, Ramamoorthi & Hanrahan
// 2003 light the cube's raw texel radiance), rotated by looking up Rᵀ·ω for each texel direction ω.
#include "wavelet_lighting.h"

#include <algorithm>

namespace penumbra::render {

core::EnvironmentMap waveletLightingCube(const core::EnvironmentMap& env, int n,
                                         const glm::dmat3& rotation) {
  const bool identity = rotation == glm::dmat3(1.0);
  if (identity && env.kind == core::EnvironmentMap::Kind::kCube && env.cubeSize() == n) return env;
  core::EnvironmentMap equirect = env;
  if (env.kind == core::EnvironmentMap::Kind::kCube)
    equirect = core::cubeToEquirect(env, 4 * env.cubeSize(), 2 * env.cubeSize(), 2);
  // The supersampling of cmd_relight.cpp: every source texel under a cube texel is seen.
  const int ss = std::max(2, std::min(16, equirect.equirect.width / (4 * n) + 1));
  if (identity) return core::equirectToCube(equirect, n, ss);
  // equirectToCube's sample grid, with the lookup direction rotated back into the map's frame.
  const glm::dmat3 mapFromWorld = glm::transpose(rotation);
  core::EnvironmentMap cube;
  cube.kind = core::EnvironmentMap::Kind::kCube;
  cube.source = env.source;
  for (auto& f : cube.faces) f = core::ImageRgb(n, n);
  const double inv = 1.0 / (double(ss) * ss);
  for (int face = 0; face < 6; ++face) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        glm::dvec3 sum(0.0);
        for (int b = 0; b < ss; ++b) {
          const double v = 2.0 * (j + (b + 0.5) / ss) / n - 1.0;
          for (int a = 0; a < ss; ++a) {
            const double u = 2.0 * (i + (a + 0.5) / ss) / n - 1.0;
            const glm::dvec3 d = core::cubeDirection(static_cast<core::CubeFace>(face), u, v);
            sum += core::sampleEnvironment(equirect, mapFromWorld * d);
          }
        }
        cube.faces[face].set(i, j, glm::vec3(sum * inv));
      }
    }
  }
  return cube;
}

}  // namespace penumbra::render
