// The lighting bases of inverse lighting (Marschner & Greenberg, "Inverse Lighting for
// Photography", 1997): what the unknowns of the linear problem are, how smooth a lighting is, and
// where its radiance must be non-negative.
//
// Two kinds, both of distant radiance L(ω) in world directions (glTF frame, core/environment.h):
//  - SH of order n (2..8): x_i = L_i, the radiance coefficients of core/sh.h (real, orthonormal,
//    index l(l+1)+m, Condon–Shortley phase; no π, no cosine), K = n².
//  - Haar on a 6×N×N cube (N a power of two in 8..64, core/wavelet_cube.h): x_t = L̃_j(t), the
//    orthonormal Haar coefficient of RAW texel radiance for the t-th of K fixed terms, taken in
//    coarse-to-fine order: group 0 holds every face's scaling coefficient (6 terms: one mean per
//    face), group g ≥ 1 the details of support N/2^(g−1) (6·3·4^(g−1) terms), each group in
//    (face, in-face index) order; K = 6, 24, 96, 384, … are whole groups, other K cut the last
//    group short. Terms outside the set are zero: the recovered lighting is band-limited in scale,
//    not adapted to the photo (a fixed basis keeps the problem linear).
//
// First-order smoothness (the regulariser): ‖Dx‖² with
//  - SH: ∫ |∇_S L|² dω = Σ_i l(l+1)·x_i² exactly (the Laplace–Beltrami eigenvalues of an
//    orthonormal basis), so DᵀD = diag(l(l+1)); the constant is free.
//  - Haar: Σ over neighbouring cube texels (a, b) of (L(a) − L(b))², 4-neighbours within a face and
//    the texel pairs facing each other across the twelve face edges (each pair once), L the texel
//    radiance the K terms synthesise; a constant lighting is free.
// Non-negativity is asked of the reconstructed radiance at a fixed direction set: the 1,536 texel
// centres of a 6×16×16 cube for SH, every texel of the 6×N×N cube for Haar (exact: the Haar
// lighting is constant on texels).
#pragma once

#include <penumbra/core/environment.h>
#include <penumbra/core/environment_lighting.h>
#include <penumbra/core/status.h>

#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace penumbra::bake {

class LightingBasis {
 public:
  enum class Kind { kSh, kHaar };

  // Usage error for an order outside 2..8.
  static core::Expected<LightingBasis> sh(int order);
  // Usage error unless N is a power of two in 8..64 and 1 <= terms <= min(6·N², 1536).
  static core::Expected<LightingBasis> haar(int faceSize, std::size_t terms);

  Kind kind() const { return kind_; }
  std::size_t count() const { return count_; }  // K
  int order() const { return order_; }          // SH: n; Haar: 0
  int faceSize() const { return faceSize_; }    // Haar: N; SH: 0
  // Haar: the cube coefficient index j = face·N² + k of each term, in term order.
  const std::vector<std::uint32_t>& haarTerms() const { return haarTerms_; }
  // "sh order 3 (9 coefficients)", "haar 6x16x16, 96 terms".
  std::string describe() const;

  // Basis values at a unit direction: K doubles (Haar: the term's value on the texel holding d).
  void evaluate(const glm::dvec3& d, double* out) const;
  // DᵀD of the smoothness above, K×K row-major (symmetric, positive semi-definite).
  std::vector<double> smoothnessGram() const;
  // The constraint directions' basis values: rows × K row-major (rows() = constraintCount()).
  std::size_t constraintCount() const;
  std::vector<double> constraintMatrix() const;

  // The basis coefficients of an environment as Penumbra lights with it: SH, the first n² of its
  // unwindowed radiance SH; Haar, the terms' coefficients of core::lightingCube(lighting.cube, N,
  // identity). What a renderer truncated to this basis draws.
  std::vector<glm::dvec3> coefficientsOf(const core::EnvironmentLighting& lighting) const;
  // The radiance the coefficients describe on a 6×n×n cube (texel centres; Haar: n = N, the texel
  // values themselves). Not clamped.
  core::EnvironmentMap toCube(const std::vector<glm::dvec3>& coefficients, int n) const;
  // The same as a W×H equirect map in three.js's mapping (texel centres).
  core::ImageRgb toEquirect(const std::vector<glm::dvec3>& coefficients, int width) const;

 private:
  Kind kind_ = Kind::kSh;
  std::size_t count_ = 0;
  int order_ = 0;
  int faceSize_ = 0;
  std::vector<std::uint32_t> haarTerms_;
  // Haar: per term, its texel values on its face (N² doubles) — the synthesis matrix by columns.
  std::vector<double> haarTexels_;
  std::vector<std::int32_t> termOfCoefficient_;  // Haar: 6·N² entries, −1 for unused
  void haarTexelValues(std::uint32_t texel, std::vector<std::pair<std::size_t, double>>* out) const;
};

}  // namespace penumbra::bake
