// Parameterized re-shading bake (Séquin & Smyrl, "Parameterized Ray Tracing", SIGGRAPH 1989) of
// diffuse interreflected SH PRT (Sloan, Kautz & Snyder 2002; prt_bake.h): the transfer is stored
// split by bounce and by the editable objects whose albedo each bounce went through, as the
// polynomial of runtime/reshade.h, so an albedo edit re-evaluates instead of re-baking.
//
// The same rays as bakePrt (its visibility pass and stored hits: the same settings give the same
// hits), gathered per monomial: the bounce-b term of a path that bounced off objects o_1 … o_b is
// the product of their albedos; an editable object's uniform albedo ρ_e becomes a variable, every
// other albedo (per vertex, textures included) stays a number in the coefficient. The receiver's
// own ρ/π multiplies at the end (a variable when the receiver is editable; left out, as bakePrt
// does, for textured receivers). Evaluated at the bake's albedos the expression equals bakePrt's
// interreflected transfer (float rounding apart); at edited albedos it equals bakePrt run with
// those albedos (tests/unit/reshade_test.cpp: within 1e-5 relative for 1–3 bounces).
#pragma once

#include <penumbra/bake/prt_bake.h>
#include <penumbra/bake/scene_mesh.h>
#include <penumbra/core/status.h>
#include <penumbra/runtime/reshade.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace penumbra::bake {

struct ReshadeSettings {
  // order, rays, seed, directions, query, threads, bounces (1..kMaxReshadeBounces) as bakePrt;
  // the mode is always interreflected.
  PrtSettings prt;
  std::vector<std::uint32_t> editable;  // object indices whose albedo stays editable
  int maxEditable = 16;                 // bound on editable.size() (at most kMaxReshadeEditable)
  // Bound on the coefficient floats the expression may hold (terms × order² × channels), checked
  // bounce by bounce before the memory is taken; invalid input naming the count when exceeded.
  std::size_t maxCoefficients = std::size_t{1} << 28;
};
inline constexpr int kMaxReshadeEditable = 255;
inline constexpr int kMaxReshadeBounces = 7;

// Storage of the expression and what sharing saved.
struct ReshadeStorage {
  std::size_t rows = 0, variables = 0, monomials = 0, signatures = 0;
  std::size_t terms = 0;  // Σ_rows |signature|
  std::size_t maxTermsPerRow = 0;
  std::size_t coefficientBytes = 0;  // terms · order² · channels · 4
  std::size_t indexBytes = 0;        // monomial table + signatures + row signatures
  // Without sharing: every row lists its terms, each term its monomial's variables (degree u32s)
  // and a u32 count.
  std::size_t unsharedIndexBytes = 0;
  std::size_t plainTransferBytes = 0;       // rows · order² · 3 · 4: one evaluated RGB transfer
  std::vector<std::size_t> termsPerDegree;  // terms whose monomial has degree d (index d)
};

struct ReshadeResult {
  runtime::ReshadeData data;  // objectRowBegin over every input object, in order
  int channels = 1;           // coefficient channels (3 when a fixed albedo is coloured)
  ReshadeStorage storage;
  PrtStats prtStats;
  double secondsGather = 0;  // the polynomial bounces (after bakePrt's visibility pass)
};

// Usage error for settings out of range (bounces, editable count or index, duplicates); invalid
// input for an editable object with per-vertex albedo (a texture) or what bakePrt refuses.
core::Expected<ReshadeResult> bakeReshade(const std::vector<MeshObject>& objects,
                                          const ReshadeSettings& settings,
                                          const PrtProgress& progress = {});

}  // namespace penumbra::bake
