// Structured SH projection of environment maps (Ramamoorthi & Hanrahan 2001, eq. 10, as a texel sum
// with exact texel solid angles): separable rows for equirect maps (the basis is a row factor times
// cos/sin(mφ) about the map's pole), one basis shared by the six cube faces with the mirror
// symmetries of a face folded in, each frame turned into sh.h's once (core/sh_convert.h).
#include <penumbra/core/sh.h>
#include <penumbra/core/sh_convert.h>
#include <penumbra/core/sh_projection.h>

#include "parallel_rows.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace penumbra::core {

namespace {

constexpr double kPi = 3.14159265358979323846;

// out[g][c] += Σ_i x[c][i]·t[g][i] for G tables and three channels, two lanes per sum (i even,
// i odd) added as lane 0 + lane 1 at the end: one fixed order whether SSE2 or scalar runs it.
template <int G>
void dots(const double* const x[3], const double* const* t, int count, double (*out)[3]) {
  int i = 0;
  double lane[G][3][2] = {};
#if defined(__SSE2__)
  __m128d acc[G][3];
  for (int g = 0; g < G; ++g)
    for (int c = 0; c < 3; ++c) acc[g][c] = _mm_setzero_pd();
  for (; i + 2 <= count; i += 2) {
    const __m128d x0 = _mm_loadu_pd(x[0] + i), x1 = _mm_loadu_pd(x[1] + i),
                  x2 = _mm_loadu_pd(x[2] + i);
    for (int g = 0; g < G; ++g) {
      const __m128d tg = _mm_loadu_pd(t[g] + i);
      acc[g][0] = _mm_add_pd(acc[g][0], _mm_mul_pd(x0, tg));
      acc[g][1] = _mm_add_pd(acc[g][1], _mm_mul_pd(x1, tg));
      acc[g][2] = _mm_add_pd(acc[g][2], _mm_mul_pd(x2, tg));
    }
  }
  for (int g = 0; g < G; ++g)
    for (int c = 0; c < 3; ++c) _mm_storeu_pd(lane[g][c], acc[g][c]);
#else
  for (; i + 2 <= count; i += 2)
    for (int g = 0; g < G; ++g)
      for (int c = 0; c < 3; ++c)
        for (int k = 0; k < 2; ++k) lane[g][c][k] += x[c][i + k] * t[g][i + k];
#endif
  if (i < count)
    for (int g = 0; g < G; ++g)
      for (int c = 0; c < 3; ++c) lane[g][c][0] += x[c][i] * t[g][i];
  for (int g = 0; g < G; ++g)
    for (int c = 0; c < 3; ++c) out[g][c] += lane[g][c][0] + lane[g][c][1];
}

// sums[k][c] += Σ_i x[c][i]·table(k)[i] for every k in `which`, four tables at a time (the three
// channels are loaded once per four tables).
void dotsOver(const double* const x[3], const std::vector<int>& which, const double* tables,
              std::size_t stride, int count, double (*sums)[3]) {
  std::size_t a = 0;
  const double* t[4];
  double out[4][3];
  while (a < which.size()) {
    const int g = int(std::min<std::size_t>(4, which.size() - a));
    for (int q = 0; q < g; ++q) {
      t[q] = tables + std::size_t(which[a + q]) * stride;
      out[q][0] = out[q][1] = out[q][2] = 0.0;
    }
    switch (g) {
      case 4:
        dots<4>(x, t, count, out);
        break;
      case 3:
        dots<3>(x, t, count, out);
        break;
      case 2:
        dots<2>(x, t, count, out);
        break;
      default:
        dots<1>(x, t, count, out);
        break;
    }
    for (int q = 0; q < g; ++q)
      for (int c = 0; c < 3; ++c) sums[which[a + q]][c] += out[q][c];
    a += std::size_t(g);
  }
}

std::vector<glm::dvec3> toVectors(const std::vector<double>& c, int count) {
  std::vector<glm::dvec3> out(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) out[k] = glm::dvec3(c[3 * k], c[3 * k + 1], c[3 * k + 2]);
  return out;
}

// ---- equirect ---------------------------------------------------------------------------------
// Both mappings put a row on a circle of constant y: d = (cos e·X_i, sin e, cos e·Z_i). In the
// frame (x', y', z') = (x, z, y) the pole is +Y and the column is the azimuth φ_i = atan2(Z_i,
// X_i), so Y_lm(d') = R_l|m|(e)·{cos mφ (m ≥ 0), sin |m|φ (m < 0)} with R_lm the basis at φ = 0
// (sh.cpp's recurrence at (cos e, 0, sin e)). Per row: the 2n−1 column sums Σ_i L_i·w_i·cos mφ_i,
// Σ_i L_i·w_i·sin mφ_i (w_i the seam half-weights of OpenEXR's mapping), then n² products.
// three.js columns i and i + W/2 lie half a turn apart: cos/sin m(φ + π) = (−1)^m cos/sin mφ, so
// even m see L_i + L_{i+W/2} and odd m L_i − L_{i+W/2} over half the columns.
std::vector<glm::dvec3> projectEquirect(const EnvironmentMap& env, int order, int threads,
                                        double* solidAngle) {
  const ImageRgb& img = env.equirect;
  const int w = img.width, h = img.height;
  const bool exr = env.mapping == EquirectMapping::kOpenExrLatLong;
  const bool fold = !exr && w % 2 == 0;
  const int cols = fold ? w / 2 : w;
  // Table f: 0 = w_i; 2m−1 = w_i·cos mφ_i; 2m = w_i·sin mφ_i (m = 1..n−1).
  const int functions = 2 * order - 1;
  std::vector<double> table(std::size_t(functions) * cols);
  double weightSum = 0;
  for (int i = 0; i < w; ++i) {
    double phi, weight = 1.0;
    if (exr) {
      const double lon = w > 1 ? -2.0 * kPi * (double(i) / (w - 1) - 0.5) : 0.0;
      phi = std::atan2(std::cos(lon), std::sin(lon));
      if (w > 1 && (i == 0 || i == w - 1)) weight = 0.5;
    } else {
      phi = 2.0 * kPi * ((i + 0.5) / w - 0.5);
    }
    weightSum += weight;
    if (i >= cols) continue;
    table[i] = weight;
    for (int m = 1; m < order; ++m) {
      table[std::size_t(2 * m - 1) * cols + i] = weight * std::cos(m * phi);
      table[std::size_t(2 * m) * cols + i] = weight * std::sin(m * phi);
    }
  }
  // Which tables read the folded sum (even m) and which the difference (odd m).
  std::vector<int> even{0}, odd;
  for (int m = 1; m < order; ++m) {
    std::vector<int>& v = fold && (m & 1) ? odd : even;
    v.push_back(2 * m - 1);
    v.push_back(2 * m);
  }
  const double firstColumnWeight = exr && w > 1 ? 0.5 : 1.0;

  constexpr int kRowsPerBlock = 8;
  const int count = shCount(order);
  const std::size_t blocks = (std::size_t(h) + kRowsPerBlock - 1) / kRowsPerBlock;
  std::vector<std::vector<double>> parts(blocks);
  std::vector<double> partSolidAngle(blocks, 0.0);
  detail::forEachBlock(blocks, threads, [&](std::size_t b) {
    std::vector<double>& acc = parts[b];
    acc.assign(std::size_t(3) * count, 0.0);
    std::vector<double> planar(std::size_t(6) * cols);
    double* s[3] = {&planar[0], &planar[std::size_t(cols)], &planar[std::size_t(2) * cols]};
    double* d[3] = {&planar[std::size_t(3) * cols], &planar[std::size_t(4) * cols],
                    &planar[std::size_t(5) * cols]};
    std::vector<double> y(static_cast<std::size_t>(count));
    std::vector<double> sums(std::size_t(3) * functions);
    const int end = std::min(h, int(b + 1) * kRowsPerBlock);
    for (int j = int(b) * kRowsPerBlock; j < end; ++j) {
      double e;
      if (exr) {
        e = h > 1 ? -kPi * (double(j) / (h - 1) - 0.5) : 0.0;
      } else {
        e = kPi * (0.5 - (j + 0.5) / h);
      }
      const double dOmegaRow = equirectTexelSolidAngle(env.mapping, w, h, 0, j) / firstColumnWeight;
      partSolidAngle[b] += dOmegaRow * weightSum;
      const float* px = &img.rgb[std::size_t(j) * std::size_t(w) * 3];
      if (fold) {
        const float* qx = px + std::size_t(cols) * 3;
        for (int i = 0; i < cols; ++i)
          for (int c = 0; c < 3; ++c) {
            const double a = px[3 * i + c], q = qx[3 * i + c];
            s[c][i] = a + q;
            d[c][i] = a - q;
          }
      } else {
        for (int i = 0; i < cols; ++i)
          for (int c = 0; c < 3; ++c) s[c][i] = px[3 * i + c];
      }
      std::fill(sums.begin(), sums.end(), 0.0);
      auto* f = reinterpret_cast<double(*)[3]>(sums.data());
      dotsOver(s, even, table.data(), std::size_t(cols), cols, f);
      if (!odd.empty()) dotsOver(d, odd, table.data(), std::size_t(cols), cols, f);
      shEvaluate(order, glm::dvec3(std::cos(e), 0.0, std::sin(e)), y.data());
      for (int l = 0; l < order; ++l) {
        const int base = l * (l + 1);
        for (int m = -l; m <= l; ++m) {
          const int fi = m == 0 ? 0 : m > 0 ? 2 * m - 1 : -2 * m;
          const double r = dOmegaRow * y[std::size_t(base + std::abs(m))];
          double* o = &acc[std::size_t(3) * (base + m)];
          for (int c = 0; c < 3; ++c) o[c] += r * f[fi][c];
        }
      }
    }
  });
  std::vector<double> local(std::size_t(3) * count, 0.0);
  double omega = 0;
  for (std::size_t b = 0; b < blocks; ++b) {
    for (std::size_t k = 0; k < local.size(); ++k) local[k] += parts[b][k];
    omega += partSolidAngle[b];
  }
  *solidAngle = omega;
  // d = Q·d' with d' = (x, z, y): the local coefficients are those of f(Q·ω'), so f's are
  // transformSh(Q) of them.
  const glm::dmat3 q(1, 0, 0, 0, 0, 1, 0, 1, 0);
  return transformSh(order, toVectors(local, count), q);
}

// ---- cube -------------------------------------------------------------------------------------
// Face f's texel (i, j) lies at M_f·(u, −v, 1)/r (environment.h's table is the +Z face turned by
// the signed permutation M_f), so in the face's own frame every face has the same directions and
// solid angles: the basis of a row is evaluated once for all six. Mirroring u (x' → −x') and v
// (y' → −y') multiplies Y_lm by s_u = (−1)^m, (−1)^(|m|+1) and s_v = 1, −1 for m ≥ 0, m < 0, so
// the texels (i, j), (i', j), (i, j'), (i', j') (i' = N−1−i, j' = N−1−j) enter as the four sums
// L(i,j) + s_u L(i',j) + s_v (L(i,j') + s_u L(i',j')), and a quarter of the face is evaluated.
glm::dmat3 faceFrame(CubeFace face) {
  const glm::dvec3 z = cubeDirection(face, 0.0, 0.0);
  const glm::dvec3 x = cubeDirection(face, 1.0, 0.0) * std::sqrt(2.0) - z;
  const glm::dvec3 y = -(cubeDirection(face, 0.0, 1.0) * std::sqrt(2.0) - z);
  glm::dmat3 m(x, y, z);
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) m[c][r] = std::round(m[c][r]);
  return m;
}

std::vector<glm::dvec3> projectCube(const EnvironmentMap& env, int order, int threads,
                                    double* solidAngle) {
  const int n = env.cubeSize();
  const int half = (n + 1) / 2;
  const int count = shCount(order);
  std::vector<double> coord(n);
  for (int i = 0; i < n; ++i) coord[i] = 2.0 * (i + 0.5) / n - 1.0;
  std::vector<double> corner(std::size_t(n + 1) * std::size_t(n + 1));
  for (int j = 0; j <= n; ++j) {
    const double y = 2.0 * j / n - 1.0;
    for (int i = 0; i <= n; ++i) {
      const double x = 2.0 * i / n - 1.0;
      corner[std::size_t(j) * (n + 1) + i] = std::atan2(x * y, std::sqrt(x * x + y * y + 1.0));
    }
  }
  auto dOmega = [&](int i, int j) {
    const double* c0 = &corner[std::size_t(j) * (n + 1)];
    const double* c1 = c0 + (n + 1);
    return c0[i] - c1[i] - c0[i + 1] + c1[i + 1];
  };
  // Class of each basis function: bit 0 odd in u, bit 1 odd in v.
  std::vector<int> byClass[4];
  for (int l = 0; l < order; ++l)
    for (int m = -l; m <= l; ++m) {
      const int am = std::abs(m);
      const bool oddU = m >= 0 ? (am & 1) : !(am & 1);
      const bool oddV = m < 0;
      byClass[int(oddU) | int(oddV) << 1].push_back(shIndex(l, m));
    }

  constexpr int kPairsPerBlock = 4;
  const std::size_t blocks = (std::size_t(half) + kPairsPerBlock - 1) / kPairsPerBlock;
  const std::size_t faceStride = std::size_t(3) * count;
  std::vector<std::vector<double>> parts(blocks);
  std::vector<double> partSolidAngle(blocks, 0.0);
  detail::forEachBlock(blocks, threads, [&](std::size_t b) {
    std::vector<double>& acc = parts[b];
    acc.assign(6 * faceStride, 0.0);
    std::vector<double> basis(std::size_t(count) * half);  // [k][i], times ΔΩ
    std::vector<double> folded(std::size_t(12) * half);    // [class][channel][i]
    std::vector<double> y(static_cast<std::size_t>(count));
    const int end = std::min(half, int(b + 1) * kPairsPerBlock);
    for (int j = int(b) * kPairsPerBlock; j < end; ++j) {
      const int jm = n - 1 - j;
      for (int i = 0; i < n; ++i) {
        partSolidAngle[b] += 6.0 * dOmega(i, j);
        if (jm != j) partSolidAngle[b] += 6.0 * dOmega(i, jm);
      }
      const double v = coord[j];
      for (int i = 0; i < half; ++i) {
        const double u = coord[i];
        const double inv = 1.0 / std::sqrt(u * u + v * v + 1.0);
        shEvaluate(order, glm::dvec3(u * inv, -v * inv, inv), y.data());
        const double w = dOmega(i, j);
        for (int k = 0; k < count; ++k) basis[std::size_t(k) * half + i] = y[k] * w;
      }
      for (int f = 0; f < 6; ++f) {
        const float* row0 = &env.faces[f].rgb[std::size_t(j) * n * 3];
        const float* row1 = &env.faces[f].rgb[std::size_t(jm) * n * 3];
        for (int i = 0; i < half; ++i) {
          const int im = n - 1 - i;
          for (int c = 0; c < 3; ++c) {
            const double a = row0[3 * i + c], bb = row0[3 * im + c];
            const double p = i == im ? a : a + bb, q = i == im ? a : a - bb;
            double pp = p, qq = q, pm = p, qm = q;
            if (jm != j) {
              const double a1 = row1[3 * i + c], b1 = row1[3 * im + c];
              const double p1 = i == im ? a1 : a1 + b1, q1 = i == im ? a1 : a1 - b1;
              pp = p + p1, qq = q + q1, pm = p - p1, qm = q - q1;
            }
            folded[(std::size_t(0) * 3 + c) * half + i] = pp;  // even u, even v
            folded[(std::size_t(1) * 3 + c) * half + i] = qq;  // odd u, even v
            folded[(std::size_t(2) * 3 + c) * half + i] = pm;  // even u, odd v
            folded[(std::size_t(3) * 3 + c) * half + i] = qm;  // odd u, odd v
          }
        }
        auto* sums = reinterpret_cast<double(*)[3]>(&acc[std::size_t(f) * faceStride]);
        for (int cls = 0; cls < 4; ++cls) {
          if (byClass[cls].empty()) continue;
          const double* x[3] = {&folded[(std::size_t(cls) * 3 + 0) * half],
                                &folded[(std::size_t(cls) * 3 + 1) * half],
                                &folded[(std::size_t(cls) * 3 + 2) * half]};
          dotsOver(x, byClass[cls], basis.data(), std::size_t(half), half, sums);
        }
      }
    }
  });
  std::vector<glm::dvec3> out(std::size_t(count), glm::dvec3(0.0));
  std::vector<double> local(faceStride);
  for (int f = 0; f < 6; ++f) {
    std::fill(local.begin(), local.end(), 0.0);
    for (std::size_t b = 0; b < blocks; ++b)
      for (std::size_t k = 0; k < faceStride; ++k) local[k] += parts[b][f * faceStride + k];
    const std::vector<glm::dvec3> world =
        transformSh(order, toVectors(local, count), faceFrame(static_cast<CubeFace>(f)));
    for (int k = 0; k < count; ++k) out[k] += world[k];
  }
  double omega = 0;
  for (double s : partSolidAngle) omega += s;
  *solidAngle = omega;
  return out;
}

}  // namespace

std::vector<glm::dvec3> projectEnvironment(const EnvironmentMap& env, int order,
                                           ShProjectionStats* stats, int threads) {
  assert(order >= 1 && "projectEnvironment(): order must be >= 1");
  double solidAngle = 0;
  std::vector<glm::dvec3> out;
  if (env.kind == EnvironmentMap::Kind::kEquirect) {
    assert(!env.equirect.empty() && "projectEnvironment(): empty map");
    out = projectEquirect(env, order, threads, &solidAngle);
  } else {
    assert(env.cubeSize() > 0 && "projectEnvironment(): empty cube");
    out = projectCube(env, order, threads, &solidAngle);
  }
  if (stats) {
    stats->solidAngle = solidAngle;
    stats->texels = env.texels();
  }
  return out;
}

}  // namespace penumbra::core
