// The orthonormal non-standard 2D Haar basis of one N×N face, written from haar2d.h's layout
// description and independent of the code under test (for references built by brute force).
#pragma once

#include <algorithm>

namespace penumbra::test {

// ψ_k(i, j): coefficient k = y·N + x of an N×N face at texel (column i, row j).
inline long double haarBasis(int n, int k, int i, int j) {
  const int x = k % n, y = k / n;
  if (x == 0 && y == 0) return 1.0L / n;
  int s = 1;
  while (2 * s <= std::max(x, y)) s *= 2;
  const int size = n / s;
  const int a = x % s, b = y % s;
  const int x0 = a * size, y0 = b * size;
  if (i < x0 || i >= x0 + size || j < y0 || j >= y0 + size) return 0.0L;
  const bool right = i >= x0 + size / 2, bottom = j >= y0 + size / 2;
  const bool horizontal = x >= s && y < s, vertical = x < s && y >= s;
  int sign;
  if (horizontal)
    sign = right ? -1 : 1;
  else if (vertical)
    sign = bottom ? -1 : 1;
  else
    sign = (right != bottom) ? -1 : 1;
  return sign / static_cast<long double>(size);
}

}  // namespace penumbra::test
