// Ground truth for what a drawn path shows: the shadowed diffuse exit radiance of every vertex of
// a set of world meshes under a distant radiance cube, by summing over every cube texel with one
// visibility ray each —
//   B(x) = a/π · Σ_t L_t · V(x, ω_t) · max(n·ω_t, 0) · Δω_t
// (t over the 6·M² texels of the lighting cube, ω_t the texel centre's direction, Δω_t its exact
// solid angle; a is applied by the caller: what this computes is the sum times 1/π).
//
// Direct light only: no interreflection, and surfaces occlude as opaque, double-sided triangles
// (materials are not consulted). An editor shows it beside the drawn path ("what accuracy costs,
// seen where the artist works"); tests use it as an independent reference to the PRT bake, whose
// integration (random directions, SH projection) it shares nothing with but Embree.
//
// Progressive: texels are visited in a fixed pseudo-random order, a pass at a time; after k of
// the T texels a vertex's estimate is its partial sum × T / k — an unbiased estimate of the full
// sum over a random subset — and after the last pass it is the full sum exactly. Deterministic:
// the same inputs give the same numbers at any thread count.
#pragma once

#include <penumbra/bake/ray_scene.h>
#include <penumbra/core/environment.h>
#include <penumbra/core/job_system.h>
#include <penumbra/core/status.h>

#include <glm/vec3.hpp>

#include <atomic>
#include <cstddef>
#include <memory>
#include <vector>

namespace penumbra::bake {

class ReferenceRadiance {
 public:
  // `meshes`: world space (toWorld); every mesh's vertices get an estimate, every mesh occludes.
  // `lighting`: a kCube map in the world frame (core::lightingCube applies a rotation), finite,
  // faces of any size ≥ 1. Invalid input for a non-cube or non-finite lighting; Embree failures
  // are internal errors.
  static core::Expected<ReferenceRadiance> create(std::vector<WorldMesh> meshes,
                                                  const core::EnvironmentMap& lighting);
  ReferenceRadiance(ReferenceRadiance&&) noexcept;
  ReferenceRadiance& operator=(ReferenceRadiance&&) noexcept;
  ~ReferenceRadiance();

  // Visits the next `texels` texels (at least 1) for every vertex on `jobs` (null: the shared
  // pool). Returns false without work once every texel is done. Stops early, leaving the pass
  // undone, when `cancel` becomes true.
  // Starts over under other lighting (same rules as create), keeping the ray scene.
  core::Status restart(const core::EnvironmentMap& lighting);

  bool runPass(std::size_t texels, core::JobSystem* jobs = nullptr,
               const std::atomic<bool>* cancel = nullptr);
  std::size_t texelsDone() const;
  std::size_t texelCount() const;  // 6·M²
  bool done() const { return texelsDone() == texelCount(); }
  std::size_t vertexCount() const;  // over every mesh
  std::uint64_t raysTraced() const;

  // Mesh `mesh`'s per-vertex estimate of (1/π) Σ L V cos⁺ Δω as of the last finished pass (zero
  // before the first; vertices whose normal is zero stay zero).
  std::vector<glm::vec3> estimate(std::size_t mesh) const;

 private:
  struct Impl;
  explicit ReferenceRadiance(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace penumbra::bake
