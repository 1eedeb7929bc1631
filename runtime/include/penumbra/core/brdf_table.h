// Per-material BRDF tables of the triple product (Ng, Ramamoorthi & Hanrahan 2004, section 6: the
// BRDF in the global frame, sampled over normals and view directions, one sparse Haar cube per
// entry). Entry (normal slot i, view slot o) holds, over the 6×N×N lighting cube texels t,
//   ρ̃(t) = f_r(ω_t → v_o)·max(n_i·ω_t, 0)·ΔΩ_t
// with n_i, v_o the texel-centre directions of a 6×Nn×Nn and a 6×Nv×Nv cube (environment.h faces),
// ω_t the lighting texel's centre and ΔΩ_t its exact solid angle — the one place ΔΩ is applied in
// the triple product, so B = Σ_t L_t·V_t·ρ̃_t with L raw texel radiance and V the fraction of the
// texel that is unoccluded. Lobes that do not depend on the view (Lambert) have one view slot.
// Entry index = normalSlot·viewSlots + viewSlot; slot of a direction = the texel that contains it
// (cubeSlotOf). Rows are Haar-transformed in double, then sparsified and quantized per entry
// (haar_rows.h); building is parallel over entries and byte-identical at any thread count.
#pragma once

#include <penumbra/core/glossy_brdf.h>
#include <penumbra/core/haar_rows.h>
#include <penumbra/core/job_system.h>
#include <penumbra/core/status.h>

#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>

namespace penumbra::core {

inline constexpr int kBrdfTableMaxSlotFace = 64;

struct BrdfTableLayout {
  int faceSize = 32;       // N of the lighting and visibility cube: a power of two in 1..256
  int normalFaceSize = 8;  // Nn in 1..64
  int viewFaceSize = 4;    // Nv in 1..64 (view-dependent lobes)
};

inline std::size_t brdfNormalSlots(const BrdfTableLayout& l) {
  return 6 * std::size_t(l.normalFaceSize) * std::size_t(l.normalFaceSize);
}
inline std::size_t brdfViewSlots(const BrdfTableLayout& l, const BrdfLobe& lobe) {
  return lobe.viewDependent() ? 6 * std::size_t(l.viewFaceSize) * std::size_t(l.viewFaceSize) : 1;
}

struct BrdfTable {
  BrdfTableLayout layout;
  BrdfLobe lobe;
  HaarRows rows;  // brdfNormalSlots · brdfViewSlots entries

  std::size_t viewSlots() const { return brdfViewSlots(layout, lobe); }
};

Status validateBrdfTableLayout(const BrdfTableLayout& layout);

// The texel of a 6×M×M cube holding unit direction d: face·M² + j·M + i (cubeFaceOf's face and
// u, v; the texel edges go to the higher texel, u = 1 to the last one).
std::uint32_t cubeSlotOf(const glm::dvec3& d, int m);
// Centre direction of slot s of a 6×M×M cube.
glm::dvec3 cubeSlotDirection(std::uint32_t s, int m);

// ρ̃ of one entry in the texel domain (6N² values, face-major), for unit normal and view.
void brdfEntryTexels(const BrdfLobe& lobe, int faceSize, const glm::dvec3& normal,
                     const glm::dvec3& view, double* texels);

// The whole table; usage error for a bad lobe or layout. jobs: null = the shared pool.
Expected<BrdfTable> buildBrdfTable(const BrdfLobe& lobe, const BrdfTableLayout& layout,
                                   const HaarRowsOptions& options, JobSystem* jobs = nullptr);

}  // namespace penumbra::core
