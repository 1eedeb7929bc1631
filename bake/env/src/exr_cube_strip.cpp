// OpenEXR's cube-map strip (ImfEnvmap.h, Imf::CubeMap) into OpenGL faces: each of our texel centres
// is located in the strip by Imf::CubeMap itself, so OpenEXR stays the reference for its layout.
#include "env_layouts.h"

#include <ImathBox.h>
#include <ImfEnvmap.h>

#include <cmath>

namespace penumbra::bake::detail {

std::array<core::ImageRgb, 6> convertExrCubeStrip(const core::ImageRgb& strip) {
  const int n = strip.width;
  const Imath::Box2i dw(Imath::V2i(0, 0), Imath::V2i(strip.width - 1, strip.height - 1));
  std::array<core::ImageRgb, 6> faces;
  for (int f = 0; f < 6; ++f) {
    faces[f] = core::ImageRgb(n, n);
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const glm::dvec3 d = core::cubeTexelDirection(static_cast<core::CubeFace>(f), n, i, j);
        Imf::CubeMapFace exrFace;
        Imath::V2f inFace;
        Imf::CubeMap::faceAndPixelPosition(Imath::V3f(float(d.x), float(d.y), float(d.z)), dw,
                                           exrFace, inFace);
        // OpenEXR's samples sit on a grid that reaches the face edges ((N−1)/N of ours); every one
        // of our centres falls within half a sample of exactly one of them.
        inFace.x = std::round(inFace.x);
        inFace.y = std::round(inFace.y);
        const Imath::V2f p = Imf::CubeMap::pixelPosition(exrFace, dw, inFace);
        const int x = static_cast<int>(std::lround(p.x));
        const int y = static_cast<int>(std::lround(p.y));
        faces[f].set(i, j, strip.at(x, y));
      }
    }
  }
  return faces;
}

}  // namespace penumbra::bake::detail
