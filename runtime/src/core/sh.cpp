// Real spherical harmonics of sh.h: fully normalised associated Legendre recurrences (sectoral,
// then three-term in l) with cos(mφ)·sinᵐθ, sin(mφ)·sinᵐθ built from (x, y) by angle addition.
#include <penumbra/core/sh.h>

#include <cassert>
#include <cmath>
#include <vector>

namespace penumbra::core {

int shBand(int i) {
  assert(i >= 0 && "shBand(): negative index");
  int l = static_cast<int>(std::sqrt(static_cast<double>(i)));
  // sqrt of a perfect square can round either way; settle l*l <= i < (l+1)^2 exactly.
  while (l * l > i) --l;
  while ((l + 1) * (l + 1) <= i) ++l;
  return l;
}

namespace {

// Recurrence factors depend only on (l, m): tabulate them once for the common orders so the hot
// loop has no square roots. Larger orders compute them on the fly (same formulas).
constexpr int kTableOrder = 32;

struct RecurrenceTable {
  double sectoral[kTableOrder];        // −√((2m+1)/(2m)), m >= 1
  double a[kTableOrder][kTableOrder];  // [l][m], l > m
  double b[kTableOrder][kTableOrder];
  RecurrenceTable() {
    for (int m = 1; m < kTableOrder; ++m) sectoral[m] = sectoralFactor(m);
    for (int l = 0; l < kTableOrder; ++l)
      for (int m = 0; m < l; ++m) {
        a[l][m] = factorA(l, m);
        b[l][m] = factorB(l, m);
      }
  }
  static double sectoralFactor(int m) { return -std::sqrt((2.0 * m + 1.0) / (2.0 * m)); }
  static double factorA(int l, int m) {
    const double l2 = double(l) * l, m2 = double(m) * m;
    return std::sqrt((4.0 * l2 - 1.0) / (l2 - m2));
  }
  static double factorB(int l, int m) {
    if (l == m + 1) return 0.0;
    const double lm1 = l - 1.0, m2 = double(m) * m;
    return std::sqrt((lm1 * lm1 - m2) / (4.0 * lm1 * lm1 - 1.0));
  }
};

const RecurrenceTable& recurrenceTable() {
  static const RecurrenceTable table;
  return table;
}

}  // namespace

void shEvaluate(int order, const glm::dvec3& d, double* out) {
  assert(order >= 1 && "shEvaluate(): order must be >= 1");
  assert(std::abs(d.x * d.x + d.y * d.y + d.z * d.z - 1.0) < 1e-4 &&
         "shEvaluate(): direction must be unit length");
  const RecurrenceTable& t = recurrenceTable();
  const double x = d.x, y = d.y, z = d.z;
  constexpr double kSqrt2 = 1.41421356237309504880;
  // pmm = K_m^m·P_m^m / sinᵐθ. Dividing out sinᵐθ (it is carried by (x + iy)ᵐ instead) keeps
  // every quantity a polynomial in z, so the poles need no special case.
  double pmm = 0.28209479177387814347;  // 1/(2√π)
  // (c, s) = Re, Im of (x + iy)ᵐ = sinᵐθ·(cos mφ, sin mφ).
  double c = 1.0, s = 0.0;
  for (int m = 0; m < order; ++m) {
    if (m > 0) {
      pmm *= m < kTableOrder ? t.sectoral[m] : RecurrenceTable::sectoralFactor(m);
      const double cNext = x * c - y * s;
      s = x * s + y * c;
      c = cNext;
    }
    const double wc = m == 0 ? 1.0 : kSqrt2 * c;
    const double ws = kSqrt2 * s;
    // Three-term recurrence in l for fixed m on the fully normalised functions:
    //   P̄_l = a_l (z P̄_{l-1} − b_l P̄_{l-2}),  a_l = √((4l²−1)/(l²−m²)),
    //   b_l = √(((l−1)²−m²)/(4(l−1)²−1)).
    double pPrev = 0.0, p = pmm;
    for (int l = m; l < order; ++l) {
      if (l > m) {
        const bool tab = l < kTableOrder;
        const double a = tab ? t.a[l][m] : RecurrenceTable::factorA(l, m);
        const double b = tab ? t.b[l][m] : RecurrenceTable::factorB(l, m);
        const double pNext = a * (z * p - b * pPrev);
        pPrev = p;
        p = pNext;
      }
      const int base = l * (l + 1);
      out[base + m] = p * wc;
      if (m > 0) out[base - m] = p * ws;
    }
  }
}

void shEvaluate(int order, const glm::vec3& d, float* out) {
  assert(order >= 1 && "shEvaluate(): order must be >= 1");
  if (order > kMaxFastShOrder) {
    const std::size_t n = static_cast<std::size_t>(order) * order;
    double stack[16 * 16];
    std::vector<double> heap;
    double* tmp = stack;
    if (n > sizeof(stack) / sizeof(double)) {
      heap.resize(n);
      tmp = heap.data();
    }
    shEvaluate(order, glm::dvec3(d), tmp);
    for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<float>(tmp[i]);
    return;
  }
  const float x = d.x, y = d.y, z = d.z;
  out[0] = 0.28209479177387814f;
  if (order == 1) return;
  out[1] = -0.48860251190291992f * y;
  out[2] = 0.48860251190291992f * z;
  out[3] = -0.48860251190291992f * x;
  if (order == 2) return;
  const float x2 = x * x, y2 = y * y, z2 = z * z;
  const float xy = x * y, yz = y * z, xz = x * z;
  const float x2my2 = x2 - y2;
  out[4] = 1.0925484305920791f * xy;
  out[5] = -1.0925484305920791f * yz;
  out[6] = 0.31539156525252001f * (3.0f * z2 - 1.0f);
  out[7] = -1.0925484305920791f * xz;
  out[8] = 0.54627421529603954f * x2my2;
  if (order == 3) return;
  const float y3x2my2 = y * (3.0f * x2 - y2);
  const float xx2m3y2 = x * (x2 - 3.0f * y2);
  const float fz2m1 = 5.0f * z2 - 1.0f;
  out[9] = -0.59004358992664351f * y3x2my2;
  out[10] = 2.8906114426405541f * xy * z;
  out[11] = -0.45704579946446574f * y * fz2m1;
  out[12] = 0.37317633259011539f * z * (5.0f * z2 - 3.0f);
  out[13] = -0.45704579946446574f * x * fz2m1;
  out[14] = 1.4453057213202770f * z * x2my2;
  out[15] = -0.59004358992664351f * xx2m3y2;
  if (order == 4) return;
  const float sz2m1 = 7.0f * z2 - 1.0f;
  const float sz2m3 = 7.0f * z2 - 3.0f;
  out[16] = 2.5033429417967045f * xy * x2my2;
  out[17] = -1.7701307697799305f * z * y3x2my2;
  out[18] = 0.94617469575756002f * xy * sz2m1;
  out[19] = -0.66904654355728917f * yz * sz2m3;
  out[20] = 0.10578554691520430f * (35.0f * z2 * z2 - 30.0f * z2 + 3.0f);
  out[21] = -0.66904654355728917f * xz * sz2m3;
  out[22] = 0.47308734787878001f * x2my2 * sz2m1;
  out[23] = -1.7701307697799305f * z * xx2m3y2;
  out[24] = 0.62583573544917613f * (x2 * x2 - 6.0f * x2 * y2 + y2 * y2);
}

double shReconstruct(int order, const double* coeffs, const glm::dvec3& d) {
  std::vector<double> y(static_cast<std::size_t>(order) * order);
  shEvaluate(order, d, y.data());
  double sum = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i) sum += coeffs[i] * y[i];
  return sum;
}

}  // namespace penumbra::core
