// Orthonormal non-standard 2D Haar wavelet transform on square faces (Stollnitz, DeRose & Salesin
// 1995; the per-face transform of Ng, Ramamoorthi & Hanrahan, SIGGRAPH 2003).
#include <penumbra/core/haar2d.h>

#include <cassert>
#include <vector>

namespace penumbra::core {

bool isHaarSize(int n) { return n >= 1 && n <= 1024 && (n & (n - 1)) == 0; }

namespace {

// One analysis step on the top-left m×m block of an n-wide face: 2×2 blocks become one average
// and three details, written in quad-tree order through a scratch copy of the block.
template <typename T>
void forwardStep(T* face, int n, int m, std::vector<T>& scratch) {
  const int h = m / 2;
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) scratch[std::size_t(j) * m + i] = face[std::size_t(j) * n + i];
  for (int b = 0; b < h; ++b) {
    const T* r0 = &scratch[std::size_t(2 * b) * m];
    const T* r1 = r0 + m;
    T* o0 = face + std::size_t(b) * n;
    T* o1 = face + std::size_t(b + h) * n;
    for (int a = 0; a < h; ++a) {
      const T p = r0[2 * a], q = r0[2 * a + 1], r = r1[2 * a], t = r1[2 * a + 1];
      o0[a] = T(0.5) * ((p + q) + (r + t));
      o0[a + h] = T(0.5) * ((p - q) + (r - t));
      o1[a] = T(0.5) * ((p + q) - (r + t));
      o1[a + h] = T(0.5) * ((p - q) - (r - t));
    }
  }
}

template <typename T>
void inverseStep(T* face, int n, int m, std::vector<T>& scratch) {
  const int h = m / 2;
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) scratch[std::size_t(j) * m + i] = face[std::size_t(j) * n + i];
  for (int b = 0; b < h; ++b) {
    const T* s0 = &scratch[std::size_t(b) * m];
    const T* s1 = &scratch[std::size_t(b + h) * m];
    T* o0 = face + std::size_t(2 * b) * n;
    T* o1 = o0 + n;
    for (int a = 0; a < h; ++a) {
      const T avg = s0[a], hor = s0[a + h], ver = s1[a], dia = s1[a + h];
      o0[2 * a] = T(0.5) * ((avg + hor) + (ver + dia));
      o0[2 * a + 1] = T(0.5) * ((avg - hor) + (ver - dia));
      o1[2 * a] = T(0.5) * ((avg + hor) - (ver + dia));
      o1[2 * a + 1] = T(0.5) * ((avg - hor) - (ver - dia));
    }
  }
}

template <typename T>
void forward(T* face, int n) {
  assert(face && isHaarSize(n) && "haarForward2d(): N must be a power of two in 1..1024");
  if (n == 1) return;
  std::vector<T> scratch(std::size_t(n) * n);
  for (int m = n; m >= 2; m /= 2) forwardStep(face, n, m, scratch);
}

template <typename T>
void inverse(T* face, int n) {
  assert(face && isHaarSize(n) && "haarInverse2d(): N must be a power of two in 1..1024");
  if (n == 1) return;
  std::vector<T> scratch(std::size_t(n) * n);
  for (int m = 2; m <= n; m *= 2) inverseStep(face, n, m, scratch);
}

}  // namespace

void haarForward2d(float* face, int n) { forward(face, n); }
void haarForward2d(double* face, int n) { forward(face, n); }
void haarInverse2d(float* face, int n) { inverse(face, n); }
void haarInverse2d(double* face, int n) { inverse(face, n); }

HaarSupport haarSupport(int n, int k) {
  assert(isHaarSize(n) && k >= 0 && k < n * n && "haarSupport(): coefficient out of range");
  const int x = k % n, y = k / n;
  HaarSupport s;
  if (x == 0 && y == 0) {
    s.scaling = true;
    s.size = n;
    return s;
  }
  int level = 0;
  int scale = 1;  // s: the largest power of two <= max(x, y)
  while (scale * 2 <= (x > y ? x : y)) {
    scale *= 2;
    ++level;
  }
  s.level = level;
  s.size = n / scale;
  s.x0 = (x % scale) * s.size;
  s.y0 = (y % scale) * s.size;
  return s;
}

std::uint32_t haarSupportTexels(int n, int k) {
  const HaarSupport s = haarSupport(n, k);
  return std::uint32_t(s.size) * std::uint32_t(s.size);
}

}  // namespace penumbra::core
