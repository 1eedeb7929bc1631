// The renderer as a linear operator on the lighting (Marschner & Greenberg 1997): for every pixel
// of a photo that shows the model, the exit radiance each basis function (lighting_basis.h) would
// put there, B_c(pixel) = Σ_t x_{t,c}·A_{t,c}(pixel), computed the way penumbra-render draws the
// model, so that a render by Penumbra is exactly A·x for the lighting it was lit with:
//  - Which surface a pixel sees: one Embree ray per pixel through its centre (scene::Camera's
//    view and OpenGL projection: pixel (x, y), row 0 at the top, looks through NDC
//    ((2x+1)/W − 1, 1 − (2y+1)/H), as gl/framebuffer.h reads pixels back), nearest hit, the
//    materials' pass rules of ray_scene.h (single-sided surfaces seen from behind and MASK holes
//    let the ray through, as the renderer culls and discards them). Ray casting rather than
//    rasterising: the renderer samples each pixel at its centre without multisampling, so the
//    ray finds the triangle the rasteriser covers it with, and its barycentrics are exactly the
//    perspective-correct weights GL interpolates vertex values with; and it needs no GL context
//    (penumbra-bake has none) and reuses the bake's Embree scene.
//  - What that surface does with light: the baked per-vertex transfer, interpolated with those
//    barycentrics as the renderer interpolates per-vertex colours — SH: bake/transfer's PRT
//    (unshadowed, shadowed or interreflected; the object's albedo inside, as penumbra-bake prt
//    bakes it); Haar: bake/wavelet's float transport rows (visibility × cosine × ΔΩ/π × the
//    row albedo) at the terms' coefficients. Shadows make the operator better conditioned: a
//    shadowed surface sees lighting a convex one integrates away.
//  - Per-pixel albedo: textured objects' transfer is baked for ρ = 1, and each pixel multiplies
//    baseColorFactor.rgb × the base-colour texture at the interpolated texture coordinate (the
//    fragment rule of surface_material.frag); untextured objects carry ρ in the transfer.
// Pixels are left out (and counted) when the ray misses, hits a BLEND or transmissive surface
// (drawn blended, not a diffuse surface), lies within `erode` pixels of a silhouette (a neighbour
// misses, shows another object or a depth more than 5% per pixel of distance away: there the
// rasteriser and the ray may disagree and the pixel mixes two surfaces), or the mask excludes it.
#pragma once

#include <penumbra/bake/lighting_basis.h>
#include <penumbra/bake/prt_bake.h>
#include <penumbra/bake/scene_mesh.h>
#include <penumbra/core/status.h>
#include <penumbra/scene/camera.h>

#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace penumbra::bake {

struct PhotoOperatorSettings {
  PrtMode mode = PrtMode::kShadowed;  // SH transfer (penumbra-bake prt --mode)
  int bounces = 1;                    // interreflected only
  int rays = 256;                     // SH: directions per vertex (penumbra-bake prt --rays)
  int raysPerTexel = 1;               // Haar: penumbra-bake wavelet --rays-per-texel
  std::uint64_t seed = 1;             // the bakes' seed
  int erode = 1;                      // pixels dropped next to silhouettes
  // Mask coverage for validation: keep this fraction (0, 1] of the usable pixels, the leftmost
  // ones (by column, then row), as if the rest of the model were hidden in the photo.
  double keepFraction = 1.0;
  int threads = 0;  // 0: TBB's default
};

struct PhotoPixelCounts {
  std::size_t pixels = 0;        // W·H
  std::size_t hit = 0;           // rays that found the model
  std::size_t blended = 0;       // hit a BLEND / transmissive surface (left out)
  std::size_t eroded = 0;        // next to a silhouette (left out)
  std::size_t masked = 0;        // on the model but outside the mask
  std::size_t uncovered = 0;     // left out by keepFraction
  std::size_t used = 0;          // in the operator
  std::size_t verticesUsed = 0;  // vertices whose transfer the used pixels interpolate
};

// One used pixel: its index y·W + x, the three vertex slots its triangle interpolates and their
// weights, and the per-pixel albedo factor (1 where ρ is in the transfer).
struct PhotoSample {
  std::uint32_t pixel = 0;
  std::uint32_t slot[3] = {0, 0, 0};
  float weight[3] = {0, 0, 0};
  glm::vec3 factor{1.0f};
};

class PhotoOperator {
 public:
  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t terms() const { return terms_; }
  const std::vector<PhotoSample>& samples() const { return samples_; }
  const PhotoPixelCounts& counts() const { return counts_; }

  // Row of A for sample s and channel c (0..2): K doubles.
  void row(std::size_t s, int channel, double* out) const;
  // A·x at sample s: RGB exit radiance under coefficients x (K RGB triples).
  glm::dvec3 apply(std::size_t s, const std::vector<glm::dvec3>& x) const;
  // A·x as a W×H image: used pixels rendered, the others `background`.
  core::ImageRgb render(const std::vector<glm::dvec3>& x, const glm::vec3& background) const;

 private:
  friend core::Expected<PhotoOperator> buildPhotoOperator(const std::vector<MeshObject>&,
                                                          const scene::Camera&, int, int,
                                                          const std::vector<std::uint8_t>&,
                                                          const LightingBasis&,
                                                          const PhotoOperatorSettings&);
  int width_ = 0, height_ = 0;
  std::size_t terms_ = 0;
  std::vector<PhotoSample> samples_;
  std::vector<float> vertexRows_;  // slots × K × 3 (RGB per term)
  PhotoPixelCounts counts_;
};

// The operator of `objects` (world space through their transforms) seen by `camera` in a
// width × height image. `mask`: empty (every pixel) or width·height entries, non-zero = use.
// Usage error for a bad size or mask; invalid input for bad meshes (bakePrt's and
// bakeWaveletTransport's messages) or when no pixel is usable (the message says why: the model
// is outside the view, or the mask / erosion removed every pixel); internal for Embree failures.
core::Expected<PhotoOperator> buildPhotoOperator(const std::vector<MeshObject>& objects,
                                                 const scene::Camera& camera, int width, int height,
                                                 const std::vector<std::uint8_t>& mask,
                                                 const LightingBasis& basis,
                                                 const PhotoOperatorSettings& settings);

// The world-space bounding box of every object (what scene::parseCamera and autoCamera frame and
// fit their clip planes to, as penumbra-render's Scene::worldBounds does).
scene::Bounds worldBoundsOf(const std::vector<MeshObject>& objects);

// Unit world direction of the ray through pixel (x, y)'s centre (the renderer's convention above).
glm::dvec3 pixelRayDirection(const scene::Camera& camera, int width, int height, int x, int y);

}  // namespace penumbra::bake
