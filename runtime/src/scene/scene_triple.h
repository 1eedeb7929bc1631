// The scene layer's triple product drawables (scene.h, DrawnPath::kTriple): a part whose pack
// object holds triple data (format 1.6: per-vertex visibility and its material's BRDF tables,
// runtime/triple_relight.h) keeps it read in place from the mapped pack, its relighter, and what
// the last relighting was for. The output depends on the eye (the BRDF's view slot), so unlike
// the wavelet path it is relit when the camera moves, not only when the lighting changes.
#pragma once

#include <penumbra/gl/streamed_color_mesh.h>
#include <penumbra/runtime/pack.h>
#include <penumbra/runtime/path_choice.h>
#include <penumbra/runtime/triple_relight.h>

#include <glm/vec3.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

namespace penumbra::scene {

struct TripleDrawable {
  const runtime::PackView::TripleView* view = nullptr;  // in the mapped pack
  runtime::TripleObjectInfo info;                       // for the chooser
  std::unique_ptr<runtime::TripleRelighter> relighter;
  // A part with wavelet transport streams both paths' colours through its one StreamedColorMesh
  // (same mesh); otherwise this one.
  std::optional<gl::StreamedColorMesh> ownStream;
  std::vector<float> rgb;  // rows × 3, the relighter's output (tints, i.e. albedo, included)
  // What rgb and the stream hold: lighting generation, K and eye (0: nothing yet).
  std::uint64_t litGeneration = 0;
  std::size_t litTerms = 0;
  glm::vec3 litEye{0.0f};
};

}  // namespace penumbra::scene
