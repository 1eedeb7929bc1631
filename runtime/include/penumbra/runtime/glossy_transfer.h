// Low-frequency glossy PRT at run time: per-vertex SH transfer matrices (Sloan, Kautz & Snyder,
// SIGGRAPH 2002, §6), stored whole or as clustered PCA (Sloan, Hall, Hart & Snyder, SIGGRAPH
// 2003), as a pack holds them (pack.h: PackView::glossy, docs/PACK_FORMAT.md "Glossy transfer").
//
// Quantities (docs/CONVENTIONS.md "Glossy transfer matrices"; bake/glossy_bake.h):
//  - L: radiance SH of the distant lighting in the object's bake frame (Lighting::inObjectFrame),
//    n² RGB coefficients, n the transfer's order.
//  - M_v: the vertex's n² × n² matrix, value (i, j, c) at ((i·n² + j)·channels + c), i the
//    transferred-radiance coefficient, j the lighting coefficient. Transferred incident radiance
//    t_v = M_v·L (per channel c: t_{i,c} = Σ_j M_{ij,c} L_{j,c}; mono matrices serve every
//    channel).
//  - CPCA: M_v ≈ B_{c,0} + Σ_{k<N} w_{v,k} B_{c,k+1}, c = clusterOf[v]. Per frame each cluster's
//    rows are applied to the lighting once (projectGlossyLighting: P_{c,r} = B_{c,r}·L, n² RGB
//    each) and a vertex needs only t_v = P_{c,0} + Σ_k w_{v,k} P_{c,k+1}: N·n² multiply-adds per
//    channel instead of n⁴.
//  - Exit radiance towards the eye along the reflected view direction R = reflect(−v, n) (bake
//    frame): B = specular ⊙ Σ_i λ_{l(i)} t_i Y_i(R), λ the material's zonal lobe
//    (core/sh_lobe.h). The shader adds the diffuse SH PRT term Σ L_i T_i when the object has one.
#pragma once

#include <penumbra/core/sh_lobe.h>

#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace penumbra::runtime {

enum class GlossyStorage : std::uint32_t { kMatrices = 0, kCpca = 1 };
enum class GlossyWeightType : std::uint32_t { kFloat32 = 0, kInt16 = 1 };
// How the bake made the matrices (bake::PrtMode's order).
enum class GlossyTransferMode : std::uint32_t {
  kUnshadowed = 0,
  kShadowed = 1,
  kInterreflected = 2
};

struct GlossyMaterial {
  core::LobeKind lobe = core::LobeKind::kPhong;
  float parameter = 16.0f;        // Phong exponent (>= 0) or GGX α (0.02..1)
  float specular[3] = {1, 1, 1};  // linear RGB scale of the glossy term, each in [0, 1]
};

// One object's glossy transfer, read in place (pointers into a pack's buffer or the caller's
// arrays, valid while they live). order 0 = none.
struct GlossyTransferView {
  int order = 0;     // n, 2..6
  int channels = 0;  // 1 or 3
  std::uint32_t vertices = 0;
  GlossyStorage storage = GlossyStorage::kMatrices;
  GlossyTransferMode mode = GlossyTransferMode::kShadowed;
  GlossyMaterial material;
  // kMatrices: vertices × dimension() floats.
  const float* matrices = nullptr;
  // kCpca: K clusters, N vectors; basis K·(N+1) rows of dimension() floats (row 0 the mean);
  // weights vertices × N as float32 or int16 × weightScale[c·N + k].
  std::uint32_t clusters = 0, vectors = 0;
  GlossyWeightType weightType = GlossyWeightType::kFloat32;
  const std::uint32_t* clusterOf = nullptr;
  const float* basis = nullptr;
  const float* weightsFloat32 = nullptr;
  const std::int16_t* weightsInt16 = nullptr;
  const float* weightScale = nullptr;
  // The bake's ‖M − M̂‖_F / ‖M‖_F over the object (0 for kMatrices).
  float compressionError = 0;

  explicit operator bool() const { return order != 0; }
  std::size_t coefficients() const { return std::size_t(order) * std::size_t(order); }
  std::size_t dimension() const { return coefficients() * coefficients() * std::size_t(channels); }
  float weight(std::uint32_t v, std::uint32_t k) const {
    return weightType == GlossyWeightType::kFloat32
               ? weightsFloat32[std::size_t(v) * vectors + k]
               : float(weightsInt16[std::size_t(v) * vectors + k]) *
                     weightScale[std::size_t(clusterOf[v]) * vectors + k];
  }
  // Bytes the stored transfer takes (what the chooser and the accuracy report call storage).
  std::size_t storedBytes() const;
};

// λ_0 … λ_{order−1} of the view's material (core::lobeFactors).
std::vector<double> glossyLobe(const GlossyTransferView& view);

// t_i = Σ_j M_ij L_j for an n² × n² matrix (one channel set: value (i·n² + j)·channels + c);
// `lighting` n² RGB, `out` n² RGB.
void applyTransferMatrix(int order, int channels, const float* matrix, const glm::vec3* lighting,
                         glm::vec3* out);

// CPCA, once per frame: P_{c,r} = B_{c,r}·L into `out`, clusters·(N+1)·n² RGB (index
// (c·(N+1) + r)·n² + i). `lighting` n² RGB in the bake frame.
void projectGlossyLighting(const GlossyTransferView& view, const glm::vec3* lighting,
                           glm::vec3* out);

// The vertex's transferred radiance t_v (n² RGB): M_v·L (kMatrices) or from the projection
// (kCpca; `projected` from projectGlossyLighting, `lighting` unused).
void glossyTransferredRadiance(const GlossyTransferView& view, std::uint32_t vertex,
                               const glm::vec3* lighting, const glm::vec3* projected,
                               glm::vec3* out);

// specular ⊙ Σ_i λ_{l(i)} t_i Y_i(R), R the unit reflected view direction in the bake frame (the
// CPU reference of the vertex program, in double).
glm::dvec3 glossyExitRadiance(int order, const std::vector<double>& lobe, const glm::vec3* t,
                              const glm::dvec3& reflected, const float specular[3]);

}  // namespace penumbra::runtime
