// Haar tripling coefficients and the linear-time wavelet product (Ng, Ramamoorthi & Hanrahan,
// "Triple Product Wavelet Integrals for All-Frequency Relighting", SIGGRAPH 2004, sections 4–5).
//
// Basis: the orthonormal non-standard 2D Haar basis of one N×N face in the layout of haar2d.h
// (texel space, no solid angle), one tree per cube face (wavelet_cube.h). A basis function Ψ is
// the scaling function φ = 1/N on the face, or a wavelet ψ of type H, V or D on a square "node" of
// S×S texels (S = N/s at level s) taking ±1/S there and 0 elsewhere.
//
// Tripling coefficient C_ijk = Σ_texels Ψ_i Ψ_j Ψ_k. Non-zero exactly when (any permutation):
//   1. i, j, k are all the scaling function of one face:              C = 1/N
//   2. two are the same wavelet ψ and the third is φ of its face:     C = 1/N
//      or a wavelet of a node strictly containing ψ's:                C = ±1/S₃ — the third
//      function's value on ψ's support (its sign in the quadrant that holds ψ; S₃ its size)
//   3. three distinct wavelets of one node (types H, V, D):            C = +1/S (H·V = D pointwise)
// Everything else is 0: functions of different faces, ∫ψ³ = 0, a wavelet against a constant.
//
// Product. For signals a, b on the cube, c = a ⊙ b (texel by texel) has coefficients
// c̃_j = Σ_ik C_ijk ã_i b̃_k; with the rules above, per wavelet j = ψ of node x:
//   c̃_ψ = ã_ψ·b̄(x) + b̃_ψ·ā(x)                       rule 2, ψ the repeated wavelet
//       + Σ_{q} sign_ψ(q)·W(child q of x)/S_x          rule 2, ψ the enclosing one
//       + (ã_t1·b̃_t2 + ã_t2·b̃_t1)/S_x                 rule 3, t1, t2 the node's other types
//   c̃_φ = (ã_φ·b̃_φ + W(root))/N                       rules 1 and 2
// where f̄(x) = the mean of f over x's support (φ and the wavelets of strictly enclosing nodes —
// the parent sums, computed top-down) and W(x) = Σ ã_ψ'·b̃_ψ' over the wavelets of x's subtree
// (computed bottom-up). Both passes visit each node of a's closure (its wavelets' nodes and their
// ancestors) once, so a product costs O(|closure(a)| + nnz(b)), never the O(n³) triple sum; the
// triple product B = Σ_ijk C_ijk L̃_i Ṽ_j ρ̃_k is then Σ_j Ṽ_j·(L ⊙ ρ)~_j.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace penumbra::core {

// One face: C_ijk for in-face coefficients i, j, k in [0, N²) (haar2d.h layout), by the rules.
double haarTripleCoefficient(int n, int i, int j, int k);
// The cube: coefficients j = face·N² + k (wavelet_cube.h); 0 unless all three share a face.
double cubeHaarTripleCoefficient(int n, std::size_t i, std::size_t j, std::size_t k);

// A wavelet node of one face: level s (1, 2, ..., N/2), (a, b) in [0, s)², support S = N/s texels
// with corner (a·S, b·S). Its coefficients sit at H (s+a, b), V (a, s+b), D (s+a, s+b).
// Node ids are level-ordered: id = (s² − 1)/3 + b·s + a, so a parent's id is below its children's;
// (N² − 1)/3 nodes per face.
inline std::size_t haarNodeCount(int n) { return (std::size_t(n) * std::size_t(n) - 1) / 3; }

// Sign (+1 or −1) of a wavelet of type t (0 H, 1 V, 2 D) on quadrant q = qx + 2·qy of its support
// (qx = 1 the right half, qy = 1 the bottom half): H + left, V + top, D + top-left/bottom-right.
inline float haarQuadrantSign(int type, int q) {
  const int qx = q & 1, qy = q >> 1;
  return type == 0   ? (qx ? -1.0f : 1.0f)
         : type == 1 ? (qy ? -1.0f : 1.0f)
                     : (qx == qy ? 1.0f : -1.0f);
}

// Products a ⊙ b of one fixed sparse RGB signal a (a frame's K lighting terms) with many sparse
// mono signals b (per-vertex BRDF slices), in the Haar domain, in O(|closure(a)| + nnz(b)) each.
// setFirst() is O(6N²) (the means of a over every node). accumulate() may run on several threads
// at once, each with its own Scratch and output; results do not depend on which thread runs them.
class HaarProduct {
 public:
  struct Scratch {
    std::vector<float> b;                // 6N², dense b (zero outside its non-zeros)
    std::vector<std::uint32_t> touched;  // b's positions written in b and the output
    std::vector<float> bMean;            // per closure slot
    std::vector<float> w;                // per closure slot, RGBx
  };

  explicit HaarProduct(int n);
  int faceSize() const { return n_; }

  // a: `count` coefficients at distinct cube indices (any order), RGB values (count · 3).
  void setFirst(const std::uint32_t* index, const float* rgb, std::size_t count);
  void prepare(Scratch& s) const;  // sizes a scratch for this face size

  // out (6N²·4 floats, RGBx per cube coefficient) += tint ⊙ Haar(a ⊙ b) for b given as `count`
  // (cube index, value) pairs (distinct indices). Call clear() on the same scratch before out is
  // reused for another product; between, several accumulate() calls sum into out.
  void accumulate(const std::uint32_t* bIndex, const float* bValue, std::size_t count,
                  const float tint[3], float* out, Scratch& s) const;
  // The same with b as per-face quantized runs (haar_rows.h): for face f, in-face indices
  // index[faceBegin[f] .. faceBegin[f+1]) with values q·scale[f] (q int8) or float values.
  void accumulateFaces(const std::uint64_t* faceBegin, const std::uint16_t* index,
                       const std::int8_t* q, const float* fvalue, const float* faceScale,
                       const float tint[3], float* out, Scratch& s) const;
  // Zeroes every output entry the accumulate() calls since the last clear() wrote, and the
  // scratch's dense b. Cost O(|closure(a)| + the b non-zeros seen).
  void clear(float* out, Scratch& s) const;

  std::size_t closureSize() const { return slot_.size(); }

 private:
  struct Slot {
    std::uint32_t face = 0;
    std::int32_t parent = -1;   // slot index, −1 for a level-1 node (its only ancestor is φ)
    std::uint8_t quadrant = 0;  // in the parent
    float invSize = 0;          // 1/S of this node
    float invParentSize = 0;    // 1/S of the parent (or 1/N for a level-1 node, φ's value)
    std::uint32_t pos[3] = {0, 0, 0};  // cube indices of its H, V, D coefficients
    std::uint32_t parentPos[3] = {0, 0, 0};
    float a[3][4] = {};  // a's H, V, D coefficients, RGBx (zero where a has none)
    bool hasA = false;
  };
  void finish(float* out, Scratch& s, const float tint[3]) const;

  int n_ = 0;
  std::size_t nodesPerFace_ = 0;
  std::vector<float> aMean_;   // per node (6 · nodesPerFace), RGBx: mean of a over its support
  std::vector<float> aScale_;  // per face, RGBx: a's scaling coefficient
  std::vector<Slot> slot_;     // closure of a, parents first
};

}  // namespace penumbra::core
