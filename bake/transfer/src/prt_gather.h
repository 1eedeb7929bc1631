// The PRT bake's visibility pass handed to other integrators of the same rays (private to
// bake/transfer): the direct transfer U⁰ without any albedo and every front-face hit that the
// bounces gather from, exactly as bakePrt's interreflected mode traces them (prt_bake.cpp). The
// parameterized re-shading bake (reshade_bake.cpp) gathers the same hits into polynomials, so an
// edited albedo reproduces bakePrt's result with the same rays.
#pragma once

#include <penumbra/bake/prt_bake.h>
#include <penumbra/bake/ray_scene.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace penumbra::bake {

struct PrtGatherHit {
  std::uint32_t object, primitive;
  float u, v;    // barycentrics of the hit on the triangle (vertex 1, vertex 2)
  float weight;  // max(n·ω, 0) of the ray that found it
};

struct PrtGather {
  int order = 0;
  int rays = 0;                         // R: the bounce weight is 4π/R
  std::vector<WorldMesh> world;         // per object, world space
  std::vector<std::size_t> objectBase;  // first global row of each object
  std::size_t vertices = 0;             // rows over all objects
  std::vector<double> direct;           // vertices · order²: U⁰ = T⁰/ρ(receiver), mono
  std::vector<std::uint64_t> hitBegin;  // vertices + 1: hits of row r are [hitBegin[r], [r+1])
  std::vector<PrtGatherHit> hits;
};

// Runs bakePrt's setup and visibility pass for `settings` (mode forced to interreflected, so every
// object is traced and hits are kept) and returns them instead of bouncing. Same errors as
// bakePrt.
core::Expected<PrtGather> tracePrtGather(const std::vector<MeshObject>& objects,
                                         const PrtSettings& settings, PrtStats* stats = nullptr,
                                         const PrtProgress& progress = {});

}  // namespace penumbra::bake
