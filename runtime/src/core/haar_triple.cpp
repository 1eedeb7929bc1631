// Haar tripling coefficients by the rules of Ng, Ramamoorthi & Hanrahan, "Triple Product Wavelet
// Integrals for All-Frequency Relighting" (SIGGRAPH 2004), and the product of two sparse Haar
// signals in time linear in their retained terms (top-down parent sums, bottom-up child sums).
#include <penumbra/core/haar2d.h>
#include <penumbra/core/haar_triple.h>

#include <algorithm>
#include <cassert>
#include <cstring>

namespace penumbra::core {

namespace {

int log2Of(int n) {
  int l = 0;
  while ((1 << l) < n) ++l;
  return l;
}

// In-face coefficient k > 0 → its node and type.
struct Coef {
  bool scaling = true;
  int s = 0, a = 0, b = 0, type = 0;
};

Coef decode(int n, int k) {
  Coef c;
  if (k == 0) return c;
  const int x = k % n, y = k / n;
  int s = 1;
  while (s * 2 <= std::max(x, y)) s *= 2;
  c.scaling = false;
  c.s = s;
  c.a = x & (s - 1);
  c.b = y & (s - 1);
  c.type = x >= s && y < s ? 0 : x < s ? 1 : 2;
  return c;
}

// Does node p strictly contain node c? Then `quadrant` is the quadrant of p that holds c.
bool strictlyContains(const Coef& p, const Coef& c, int* quadrant) {
  if (c.s <= p.s) return false;
  int shift = 0;
  while ((p.s << shift) < c.s) ++shift;
  if ((c.a >> shift) != p.a || (c.b >> shift) != p.b) return false;
  const int ca = c.a >> (shift - 1), cb = c.b >> (shift - 1);  // the child of p holding c
  *quadrant = (ca & 1) + 2 * (cb & 1);
  return true;
}

std::size_t nodeId(int s, int a, int b) {
  return (std::size_t(s) * std::size_t(s) - 1) / 3 + std::size_t(b) * std::size_t(s) +
         std::size_t(a);
}

}  // namespace

double haarTripleCoefficient(int n, int i, int j, int k) {
  assert(isHaarSize(n) && i >= 0 && j >= 0 && k >= 0 && i < n * n && j < n * n && k < n * n &&
         "haarTripleCoefficient(): coefficient out of range");
  const Coef c[3] = {decode(n, i), decode(n, j), decode(n, k)};
  const int idx[3] = {i, j, k};
  const int scalings = int(c[0].scaling) + int(c[1].scaling) + int(c[2].scaling);
  if (scalings == 3) return 1.0 / n;  // rule 1
  // Rule 2: a repeated wavelet and a third function constant on its support.
  for (int r = 0; r < 3; ++r) {
    const int p = (r + 1) % 3, q = (r + 2) % 3;
    if (idx[p] != idx[q] || c[p].scaling) continue;
    if (idx[r] == idx[p]) return 0.0;  // ∫ψ³ = 0
    if (c[r].scaling) return 1.0 / n;
    int quadrant = 0;
    if (!strictlyContains(c[r], c[p], &quadrant)) return 0.0;
    return double(haarQuadrantSign(c[r].type, quadrant)) * double(c[r].s) / double(n);
  }
  // Rule 3: three different types of one node.
  if (scalings == 0 && c[0].s == c[1].s && c[1].s == c[2].s && c[0].a == c[1].a &&
      c[1].a == c[2].a && c[0].b == c[1].b && c[1].b == c[2].b && c[0].type != c[1].type &&
      c[1].type != c[2].type && c[0].type != c[2].type)
    return double(c[0].s) / double(n);
  return 0.0;
}

double cubeHaarTripleCoefficient(int n, std::size_t i, std::size_t j, std::size_t k) {
  const std::size_t f = std::size_t(n) * std::size_t(n);
  if (i / f != j / f || j / f != k / f) return 0.0;
  return haarTripleCoefficient(n, int(i % f), int(j % f), int(k % f));
}

HaarProduct::HaarProduct(int n) : n_(n), nodesPerFace_(haarNodeCount(n)) {
  assert(isHaarSize(n) && n <= 256 && "HaarProduct: N must be a power of two in 1..256");
  aMean_.assign(6 * nodesPerFace_ * 4, 0.0f);
  aScale_.assign(6 * 4, 0.0f);
}

void HaarProduct::prepare(Scratch& s) const {
  s.b.assign(6 * std::size_t(n_) * std::size_t(n_), 0.0f);
  s.touched.clear();
  s.touched.reserve(1024);
  s.bMean.assign(slot_.size(), 0.0f);
  s.w.assign(slot_.size() * 4, 0.0f);
}

void HaarProduct::setFirst(const std::uint32_t* index, const float* rgb, std::size_t count) {
  const std::size_t faceN = std::size_t(n_) * std::size_t(n_);
  std::vector<float> dense(6 * faceN * 4, 0.0f);
  for (std::size_t e = 0; e < count; ++e) {
    assert(index[e] < 6 * faceN && "HaarProduct::setFirst(): index out of range");
    for (int c = 0; c < 3; ++c) dense[std::size_t(index[e]) * 4 + c] = rgb[3 * e + c];
  }
  const float invN = 1.0f / float(n_);
  std::fill(aMean_.begin(), aMean_.end(), 0.0f);
  for (int f = 0; f < 6; ++f) {
    const float* af = &dense[f * faceN * 4];
    std::memcpy(&aScale_[std::size_t(f) * 4], af, 4 * sizeof(float));
    if (nodesPerFace_ == 0) continue;
    float* mean = &aMean_[std::size_t(f) * nodesPerFace_ * 4];
    for (int c = 0; c < 4; ++c) mean[c] = af[c] * invN;  // root node: φ only
    // Top-down: a child's mean is its parent's plus the parent's wavelets on that quadrant.
    for (int s = 1; 2 * s < n_; s *= 2) {
      const float inv = float(s) / float(n_);
      for (int b = 0; b < s; ++b)
        for (int a = 0; a < s; ++a) {
          const float* pm = &mean[nodeId(s, a, b) * 4];
          const float* h = &af[(std::size_t(b) * n_ + s + a) * 4];
          const float* v = &af[(std::size_t(s + b) * n_ + a) * 4];
          const float* d = &af[(std::size_t(s + b) * n_ + s + a) * 4];
          for (int q = 0; q < 4; ++q) {
            float* cm = &mean[nodeId(2 * s, 2 * a + (q & 1), 2 * b + (q >> 1)) * 4];
            const float sh = haarQuadrantSign(0, q) * inv, sv = haarQuadrantSign(1, q) * inv,
                        sd = haarQuadrantSign(2, q) * inv;
            for (int c = 0; c < 4; ++c) cm[c] = pm[c] + h[c] * sh + v[c] * sv + d[c] * sd;
          }
        }
    }
  }
  // The closure of a's wavelets: their nodes and every ancestor, parents first.
  std::vector<std::int32_t> slotOf(6 * nodesPerFace_, -1);
  std::vector<std::uint8_t> mark(6 * nodesPerFace_, 0);
  for (std::size_t e = 0; e < count; ++e) {
    const int face = int(index[e] / faceN);
    Coef c = decode(n_, int(index[e] % faceN));
    if (c.scaling) continue;
    while (true) {
      std::uint8_t& m = mark[std::size_t(face) * nodesPerFace_ + nodeId(c.s, c.a, c.b)];
      if (m) break;
      m = 1;
      if (c.s == 1) break;
      c.s /= 2;
      c.a /= 2;
      c.b /= 2;
    }
  }
  slot_.clear();
  for (int f = 0; f < 6; ++f) {
    for (int s = 1; s < n_; s *= 2)
      for (int b = 0; b < s; ++b)
        for (int a = 0; a < s; ++a) {
          const std::size_t node = std::size_t(f) * nodesPerFace_ + nodeId(s, a, b);
          if (!mark[node]) continue;
          Slot sl;
          sl.face = std::uint32_t(f);
          const std::uint32_t base = std::uint32_t(f * faceN);
          sl.pos[0] = base + std::uint32_t(b * n_ + s + a);
          sl.pos[1] = base + std::uint32_t((s + b) * n_ + a);
          sl.pos[2] = base + std::uint32_t((s + b) * n_ + s + a);
          sl.invSize = float(s) / float(n_);
          if (s == 1) {
            sl.parent = -1;
            sl.invParentSize = 1.0f / float(n_);
          } else {
            const int ps = s / 2, pa = a / 2, pb = b / 2;
            sl.parent = slotOf[std::size_t(f) * nodesPerFace_ + nodeId(ps, pa, pb)];
            assert(sl.parent >= 0);
            sl.quadrant = std::uint8_t((a & 1) + 2 * (b & 1));
            sl.invParentSize = float(ps) / float(n_);
            sl.parentPos[0] = base + std::uint32_t(pb * n_ + ps + pa);
            sl.parentPos[1] = base + std::uint32_t((ps + pb) * n_ + pa);
            sl.parentPos[2] = base + std::uint32_t((ps + pb) * n_ + ps + pa);
          }
          for (int t = 0; t < 3; ++t) {
            std::memcpy(sl.a[t], &dense[std::size_t(sl.pos[t]) * 4], 4 * sizeof(float));
            sl.hasA = sl.hasA || sl.a[t][0] != 0.0f || sl.a[t][1] != 0.0f || sl.a[t][2] != 0.0f;
          }
          slotOf[node] = std::int32_t(slot_.size());
          slot_.push_back(sl);
        }
  }
}

void HaarProduct::finish(float* out, Scratch& s, const float tint[3]) const {
  if (s.bMean.size() < slot_.size()) {
    s.bMean.resize(slot_.size());
    s.w.resize(slot_.size() * 4);
  }
  const std::size_t faceN = std::size_t(n_) * std::size_t(n_);
  const float* b = s.b.data();
  const float t4[4] = {tint[0], tint[1], tint[2], 0.0f};
  const float invN = 1.0f / float(n_);
  // Parent sums, top-down: the mean of b over each closure node.
  for (std::size_t x = 0; x < slot_.size(); ++x) {
    const Slot& sl = slot_[x];
    if (sl.parent < 0) {
      s.bMean[x] = b[sl.face * faceN] * invN;
    } else {
      const int q = sl.quadrant;
      s.bMean[x] = s.bMean[std::size_t(sl.parent)] + (b[sl.parentPos[0]] * haarQuadrantSign(0, q) +
                                                      b[sl.parentPos[1]] * haarQuadrantSign(1, q) +
                                                      b[sl.parentPos[2]] * haarQuadrantSign(2, q)) *
                                                         sl.invParentSize;
    }
  }
  // Terms at a's own nodes: the repeated wavelet against b's parent sum, the three types of a
  // node, and the node's own a·b products that its ancestors see.
  for (std::size_t x = 0; x < slot_.size(); ++x) {
    const Slot& sl = slot_[x];
    float* w = &s.w[4 * x];
    if (!sl.hasA) {
      w[0] = w[1] = w[2] = w[3] = 0.0f;
      continue;
    }
    const float bt[3] = {b[sl.pos[0]], b[sl.pos[1]], b[sl.pos[2]]};
    const float m = s.bMean[x];
    const float is = sl.invSize;
    for (int c = 0; c < 4; ++c) {
      const float ah = sl.a[0][c], av = sl.a[1][c], ad = sl.a[2][c];
      out[4 * sl.pos[0] + c] += t4[c] * (ah * m + (av * bt[2] + ad * bt[1]) * is);
      out[4 * sl.pos[1] + c] += t4[c] * (av * m + (ah * bt[2] + ad * bt[0]) * is);
      out[4 * sl.pos[2] + c] += t4[c] * (ad * m + (ah * bt[1] + av * bt[0]) * is);
      w[c] = ah * bt[0] + av * bt[1] + ad * bt[2];
    }
  }
  // Child sums, bottom-up: each enclosing wavelet sees W of the subtree in each quadrant.
  for (std::size_t x = slot_.size(); x-- > 0;) {
    const Slot& sl = slot_[x];
    const float* w = &s.w[4 * x];
    if (w[0] == 0.0f && w[1] == 0.0f && w[2] == 0.0f) continue;
    if (sl.parent < 0) {
      for (int c = 0; c < 4; ++c) out[4 * sl.face * faceN + c] += t4[c] * w[c] * invN;
      continue;
    }
    const int q = sl.quadrant;
    for (int t = 0; t < 3; ++t) {
      const float f = haarQuadrantSign(t, q) * sl.invParentSize;
      for (int c = 0; c < 4; ++c) out[4 * sl.parentPos[t] + c] += t4[c] * w[c] * f;
    }
    float* pw = &s.w[4 * std::size_t(sl.parent)];
    for (int c = 0; c < 4; ++c) pw[c] += w[c];
  }
  // Rule 1: the scaling functions.
  for (int f = 0; f < 6; ++f) {
    const float bf = b[f * faceN] * invN;
    if (bf == 0.0f) continue;
    for (int c = 0; c < 4; ++c) out[4 * f * faceN + c] += t4[c] * aScale_[4 * f + c] * bf;
  }
}

void HaarProduct::accumulate(const std::uint32_t* bIndex, const float* bValue, std::size_t count,
                             const float tint[3], float* out, Scratch& s) const {
  const std::size_t faceN = std::size_t(n_) * std::size_t(n_);
  if (s.b.size() != 6 * faceN) prepare(s);
  const std::size_t first = s.touched.size();
  for (std::size_t e = 0; e < count; ++e) {
    assert(bIndex[e] < 6 * faceN && "HaarProduct::accumulate(): index out of range");
    s.b[bIndex[e]] = bValue[e];
    s.touched.push_back(bIndex[e]);
  }
  finish(out, s, tint);
  // b's wavelets against a's parent sums.
  const float t4[4] = {tint[0], tint[1], tint[2], 0.0f};
  for (std::size_t e = first; e < s.touched.size(); ++e) {
    const std::uint32_t j = s.touched[e];
    const std::size_t f = j / faceN, k = j % faceN;
    if (k != 0) {
      const int x = int(k) & (n_ - 1), y = int(k / std::size_t(n_));
      int sl = 1;
      while (sl * 2 <= std::max(x, y)) sl *= 2;
      const float* am = &aMean_[(f * nodesPerFace_ + nodeId(sl, x & (sl - 1), y & (sl - 1))) * 4];
      const float v = s.b[j];
      for (int c = 0; c < 4; ++c) out[4 * std::size_t(j) + c] += t4[c] * am[c] * v;
    }
  }
  for (std::size_t e = first; e < s.touched.size(); ++e) s.b[s.touched[e]] = 0.0f;
}

void HaarProduct::accumulateFaces(const std::uint64_t* faceBegin, const std::uint16_t* index,
                                  const std::int8_t* q, const float* fvalue, const float* faceScale,
                                  const float tint[3], float* out, Scratch& s) const {
  const std::size_t faceN = std::size_t(n_) * std::size_t(n_);
  if (s.b.size() != 6 * faceN) prepare(s);
  const std::size_t first = s.touched.size();
  for (int f = 0; f < 6; ++f) {
    const std::uint32_t base = std::uint32_t(f * faceN);
    const float scale = q ? faceScale[f] : 1.0f;
    for (std::uint64_t e = faceBegin[f]; e < faceBegin[f + 1]; ++e) {
      const std::uint32_t j = base + index[e];
      s.b[j] = q ? float(q[e]) * scale : fvalue[e];
      s.touched.push_back(j);
    }
  }
  finish(out, s, tint);
  const int shift = log2Of(n_);
  const float t4[4] = {tint[0], tint[1], tint[2], 0.0f};
  for (std::size_t e = first; e < s.touched.size(); ++e) {
    const std::uint32_t j = s.touched[e];
    const std::uint32_t k = j & std::uint32_t(faceN - 1);
    if (k == 0) continue;
    const int x = int(k) & (n_ - 1), y = int(k >> shift);
    const int m = x | y;
    const int sl = 1 << (31 - __builtin_clz(unsigned(m)));
    const float* am =
        &aMean_[((j >> (2 * shift)) * nodesPerFace_ + nodeId(sl, x & (sl - 1), y & (sl - 1))) * 4];
    const float v = s.b[j];
    for (int c = 0; c < 4; ++c) out[4 * std::size_t(j) + c] += t4[c] * am[c] * v;
  }
  for (std::size_t e = first; e < s.touched.size(); ++e) s.b[s.touched[e]] = 0.0f;
}

void HaarProduct::clear(float* out, Scratch& s) const {
  const std::size_t faceN = std::size_t(n_) * std::size_t(n_);
  for (const Slot& sl : slot_)
    for (int t = 0; t < 3; ++t) std::memset(&out[4 * std::size_t(sl.pos[t])], 0, 16);
  for (int f = 0; f < 6; ++f) std::memset(&out[4 * f * faceN], 0, 16);
  for (std::uint32_t j : s.touched) std::memset(&out[4 * std::size_t(j)], 0, 16);
  s.touched.clear();
}

}  // namespace penumbra::core
