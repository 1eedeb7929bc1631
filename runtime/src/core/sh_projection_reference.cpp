// The reference SH projection of environment maps (Ramamoorthi & Hanrahan 2001, eq. 10, as a texel
// sum with exact texel solid angles): the basis by the double recurrence at every texel, over fixed
// row blocks reduced in order. Slow and plain on purpose: what the structured path is tested
// against.
#include <penumbra/core/sh_projection.h>

#include <penumbra/core/sh.h>

#include "parallel_rows.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace penumbra::core {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kRowsPerBlock = 8;

// Partial sums of one block: 3·order² coefficients, then Σ ΔΩ.
struct Accumulator {
  std::vector<double> c;
  double solidAngle = 0;
  std::vector<double> y;  // scratch basis values

  explicit Accumulator(int order) : c(std::size_t(3) * shCount(order), 0.0), y(shCount(order)) {}

  void add(int order, const glm::dvec3& d, const float* rgb, double dOmega) {
    solidAngle += dOmega;
    if (rgb[0] == 0.0f && rgb[1] == 0.0f && rgb[2] == 0.0f) return;
    shEvaluate(order, d, y.data());
    const double r = rgb[0] * dOmega, g = rgb[1] * dOmega, b = rgb[2] * dOmega;
    const int n = shCount(order);
    double* out = c.data();
    for (int k = 0; k < n; ++k) {
      out[3 * k + 0] += y[k] * r;
      out[3 * k + 1] += y[k] * g;
      out[3 * k + 2] += y[k] * b;
    }
  }
};

// rowFn(row, acc) projects one row.
template <typename RowFn>
std::vector<Accumulator> projectRows(int order, std::size_t rows, int threads, RowFn&& rowFn) {
  const std::size_t blocks = (rows + kRowsPerBlock - 1) / kRowsPerBlock;
  std::vector<Accumulator> parts(blocks, Accumulator(order));
  detail::forEachBlock(blocks, threads, [&](std::size_t b) {
    const std::size_t end = std::min(rows, (b + 1) * kRowsPerBlock);
    for (std::size_t row = b * kRowsPerBlock; row < end; ++row) rowFn(row, parts[b]);
  });
  return parts;
}

std::vector<Accumulator> projectEquirect(const EnvironmentMap& env, int order, int threads) {
  const ImageRgb& img = env.equirect;
  const int w = img.width, h = img.height;
  const bool exr = env.mapping == EquirectMapping::kOpenExrLatLong;
  // Per-column azimuth terms (x = cos e·colX, z = cos e·colZ) and OpenEXR's half seam columns,
  // shared by every row.
  std::vector<double> colX(w), colZ(w), colWeight(w, 1.0);
  for (int i = 0; i < w; ++i) {
    if (exr) {
      const double lon = w > 1 ? -2.0 * kPi * (double(i) / (w - 1) - 0.5) : 0.0;
      colX[i] = std::sin(lon);
      colZ[i] = std::cos(lon);
      if (w > 1 && (i == 0 || i == w - 1)) colWeight[i] = 0.5;
    } else {
      const double a = 2.0 * kPi * ((i + 0.5) / w - 0.5);
      colX[i] = std::cos(a);
      colZ[i] = std::sin(a);
    }
  }
  // Column 0 of an OpenEXR map is a half-width cell; dOmegaRow is always a full-width one.
  const double firstColumnWeight = colWeight[0];
  return projectRows(order, std::size_t(h), threads, [&](std::size_t row, Accumulator& acc) {
    const int j = static_cast<int>(row);
    double e;
    if (exr) {
      e = h > 1 ? -kPi * (double(j) / (h - 1) - 0.5) : 0.0;
    } else {
      e = kPi * (0.5 - (j + 0.5) / h);
    }
    const double sinE = std::sin(e), cosE = std::cos(e);
    const double dOmegaRow = equirectTexelSolidAngle(env.mapping, w, h, 0, j) / firstColumnWeight;
    const float* px = &img.rgb[std::size_t(j) * std::size_t(w) * 3];
    for (int i = 0; i < w; ++i) {
      const glm::dvec3 d(colX[i] * cosE, sinE, colZ[i] * cosE);
      acc.add(order, d, px + std::size_t(i) * 3, dOmegaRow * colWeight[i]);
    }
  });
}

std::vector<Accumulator> projectCube(const EnvironmentMap& env, int order, int threads) {
  const int n = env.cubeSize();
  std::vector<double> coord(n);
  for (int i = 0; i < n; ++i) coord[i] = 2.0 * (i + 0.5) / n - 1.0;
  // cornerArea(x_i, y_j) for every texel-corner (i, j): texel solid angles as four-term sums.
  std::vector<double> corner(std::size_t(n + 1) * std::size_t(n + 1));
  for (int j = 0; j <= n; ++j) {
    const double y = 2.0 * j / n - 1.0;
    for (int i = 0; i <= n; ++i) {
      const double x = 2.0 * i / n - 1.0;
      corner[std::size_t(j) * (n + 1) + i] = std::atan2(x * y, std::sqrt(x * x + y * y + 1.0));
    }
  }
  return projectRows(order, std::size_t(6) * n, threads, [&](std::size_t row, Accumulator& acc) {
    const auto face = static_cast<CubeFace>(row / std::size_t(n));
    const int j = static_cast<int>(row % std::size_t(n));
    const ImageRgb& img = env.faces[static_cast<int>(face)];
    const double v = coord[j];
    const double* c0 = &corner[std::size_t(j) * (n + 1)];
    const double* c1 = c0 + (n + 1);
    const float* px = &img.rgb[std::size_t(j) * std::size_t(n) * 3];
    for (int i = 0; i < n; ++i) {
      const double u = coord[i];
      // The one face table (environment.h); a second copy here would be a convention bug waiting.
      const glm::dvec3 d = cubeDirection(face, u, v);
      const double dOmega = c0[i] - c1[i] - c0[i + 1] + c1[i + 1];
      acc.add(order, d, px + std::size_t(i) * 3, dOmega);
    }
  });
}

}  // namespace

std::vector<glm::dvec3> projectEnvironmentReference(const EnvironmentMap& env, int order,
                                                    ShProjectionStats* stats, int threads) {
  assert(order >= 1 && "projectEnvironmentReference(): order must be >= 1");
  std::vector<Accumulator> parts;
  if (env.kind == EnvironmentMap::Kind::kEquirect) {
    assert(!env.equirect.empty() && "projectEnvironmentReference(): empty map");
    parts = projectEquirect(env, order, threads);
  } else {
    assert(env.cubeSize() > 0 && "projectEnvironmentReference(): empty cube");
    parts = projectCube(env, order, threads);
  }
  const int count = shCount(order);
  std::vector<glm::dvec3> out(count, glm::dvec3(0.0));
  double solidAngle = 0;
  for (const Accumulator& p : parts) {
    for (int k = 0; k < count; ++k) {
      out[k] += glm::dvec3(p.c[3 * k], p.c[3 * k + 1], p.c[3 * k + 2]);
    }
    solidAngle += p.solidAngle;
  }
  if (stats) {
    stats->solidAngle = solidAngle;
    stats->texels = env.texels();
  }
  return out;
}

}  // namespace penumbra::core
