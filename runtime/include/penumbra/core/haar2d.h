// Orthonormal non-standard 2D Haar transform of one square face (Ng, Ramamoorthi & Hanrahan 2003;
// Stollnitz, DeRose & Salesin, "Wavelets for Computer Graphics", non-standard decomposition).
//
// Data: an N×N face, row-major, texel (i, j) (column i, row j) at k = j·N + i; N a power of two,
// 1..1024 (isHaarSize). The transforms work in place and are orthonormal, so Parseval holds:
// Σ x² = Σ x̃², and B = Σ_k L_k T_k = Σ_k L̃_k T̃_k for any two faces L, T.
//
// Coefficient layout (the usual quad-tree / "Mallat" layout of the non-standard transform):
//   x̃(0, 0)                         the scaling coefficient: (Σ texels)/N, support = whole face;
//   for each level s = 1, 2, 4, ..., N/2 and (a, b) in [0, s)²:
//     x̃(s + a, b)       horizontal detail   (+ left half, − right half of its support)
//     x̃(a, s + b)       vertical detail     (+ top half, − bottom half)
//     x̃(s + a, s + b)   diagonal detail     (+ top-left and bottom-right, − the other two)
//   whose support is the (N/s)×(N/s) texel square with corner (a·N/s, b·N/s).
// "Top" means smaller row index j. One step maps each 2×2 block (p q / r t) of the current
// approximation to ((p+q+r+t)/2, (p−q+r−t)/2, (p+q−r−t)/2, (p−q−r+t)/2): each basis function has
// unit L2 norm in texel space (no solid-angle weighting; that lives in the transport, DESIGN.md).
#pragma once

#include <cstdint>

namespace penumbra::core {

// True for N = 1, 2, 4, ..., 1024.
bool isHaarSize(int n);

// In-place forward / inverse transform of one N×N face (asserts isHaarSize(n)). Double-precision
// overloads are for references and bakes; float is the runtime path.
void haarForward2d(float* face, int n);
void haarForward2d(double* face, int n);
void haarInverse2d(float* face, int n);
void haarInverse2d(double* face, int n);

// Support of coefficient k = y·N + x of an N×N face in the layout above.
struct HaarSupport {
  int level = 0;  // 0 for the scaling coefficient and the coarsest details (s = 1), log2(s) else
  bool scaling = false;
  int x0 = 0, y0 = 0;  // top-left texel of the support
  int size = 0;        // the support is size×size texels: N for the scaling function, N/s else
};
HaarSupport haarSupport(int n, int k);

// Support area in texels (size²): the "area" of area-weighted term selection (Ng 2003) — the
// wavelet's support, not its transport column's non-zero count.
std::uint32_t haarSupportTexels(int n, int k);

}  // namespace penumbra::core
