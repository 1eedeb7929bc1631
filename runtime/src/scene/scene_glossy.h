// The scene layer's glossy PRT drawables (scene.h, DrawnPath::kGlossy): a part whose SH unit pack
// holds glossy transfer (runtime/glossy_transfer.h) keeps it read in place from the mapped pack,
// its GPU buffers, and what the last lighting made of it.
#pragma once

#include <penumbra/gl/glossy_mesh_buffers.h>
#include <penumbra/runtime/glossy_transfer.h>
#include <penumbra/runtime/path_choice.h>

#include <glm/vec3.hpp>

#include <cstdint>
#include <optional>
#include <vector>

namespace penumbra::scene {

struct GlossyDrawable {
  runtime::GlossyTransferView view;  // in the mapped pack
  std::vector<double> lobe;          // λ_l of its material
  runtime::GlossyObjectInfo info;    // for the chooser
  std::optional<gl::GlossyMeshBuffers> buffers;
  // Per lighting change: the lighting in the bake frame at the glossy order, and what is streamed
  // to the GPU (CPCA: the clusters' projected lighting; whole matrices: t per vertex).
  std::vector<glm::vec3> lighting, streamed;
  std::uint64_t litGeneration = 0;
  int drawnOrder = 0;  // bands of the lobe drawn (the chooser may cap them by screen size)
};

}  // namespace penumbra::scene
