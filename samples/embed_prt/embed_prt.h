// samples/embed_prt: how a game embeds Penumbra's SH PRT runtime (Sloan, Kautz & Snyder 2002).
// Load once (pack, scene, lighting, GL objects: every builder validated here), then per frame
// rotate the environment and draw. Shared by the GLFW window and the headless front-end.
#pragma once

#include <penumbra/core/status.h>
#include <penumbra/gl/prt_mesh_buffers.h>
#include <penumbra/gl/prt_shading.h>
#include <penumbra/runtime/lighting.h>

#include <glm/mat4x4.hpp>

#include <string>
#include <vector>

namespace penumbra::sample {

class EmbedPrt {
 public:
  // `pack`: a .pnb from `penumbra-bake prt`; `lightingJson`: the output of `penumbra-bake
  // irradiance --order N` (its "radiance_sh": N² RGB radiance coefficients, N in 1..8). Needs a
  // current OpenGL 3.3 core context.
  static core::Expected<EmbedPrt> create(const std::string& pack, const std::string& lightingJson);

  // Draws the scene at time `seconds` (environment turning about +Y at 30°/s) into the bound
  // framebuffer (linear radiance), seen by a camera framing the pack's objects.
  core::Status drawFrame(double seconds, double aspect);

 private:
  struct Object {
    gl::PrtMeshBuffers buffers;
    glm::dmat4 worldFromObject;
  };
  EmbedPrt(gl::PrtShading shading) : shading_(std::move(shading)) {}
  gl::PrtShading shading_;
  std::vector<Object> objects_;
  int order_ = 0;
  std::vector<glm::dvec3> radiance_;  // in the map's frame
  glm::dvec3 centre_{0.0};
  double radius_ = 1.0;
  std::vector<glm::vec3> lighting_;  // scratch: one object's lighting this frame
};

}  // namespace penumbra::sample
