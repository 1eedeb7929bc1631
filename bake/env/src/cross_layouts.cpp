// Cube faces cut out of horizontal and vertical crosses (nets of environment.h's OpenGL cube:
// each fold of the net joins texels whose directions are neighbours).
#include "env_layouts.h"

namespace penumbra::bake::detail {

namespace {

// Copies the N×N block at (bx, by) (in face units); rotate180 reverses rows and columns.
core::ImageRgb cutBlock(const core::ImageRgb& src, int n, int bx, int by, bool rotate180) {
  core::ImageRgb face(n, n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int si = rotate180 ? n - 1 - i : i;
      const int sj = rotate180 ? n - 1 - j : j;
      face.set(i, j, src.at(bx * n + si, by * n + sj));
    }
  }
  return face;
}

enum Face { kPx = 0, kNx, kPy, kNy, kPz, kNz };

}  // namespace

std::array<core::ImageRgb, 6> cutHorizontalCross(const core::ImageRgb& cross) {
  const int n = cross.width / 4;
  std::array<core::ImageRgb, 6> f;
  f[kPy] = cutBlock(cross, n, 1, 0, false);
  f[kNx] = cutBlock(cross, n, 0, 1, false);
  f[kPz] = cutBlock(cross, n, 1, 1, false);
  f[kPx] = cutBlock(cross, n, 2, 1, false);
  f[kNz] = cutBlock(cross, n, 3, 1, false);
  f[kNy] = cutBlock(cross, n, 1, 2, false);
  return f;
}

std::array<core::ImageRgb, 6> cutVerticalCross(const core::ImageRgb& cross) {
  const int n = cross.width / 3;
  std::array<core::ImageRgb, 6> f;
  f[kPy] = cutBlock(cross, n, 1, 0, false);
  f[kNx] = cutBlock(cross, n, 0, 1, false);
  f[kPz] = cutBlock(cross, n, 1, 1, false);
  f[kPx] = cutBlock(cross, n, 2, 1, false);
  f[kNy] = cutBlock(cross, n, 1, 2, false);
  // Below −Y the net continues onto −Z seen upside down: its OpenGL image is rotated 180° there.
  f[kNz] = cutBlock(cross, n, 1, 3, true);
  return f;
}

}  // namespace penumbra::bake::detail
