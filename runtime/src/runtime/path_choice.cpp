// PathChooser: SH order or wavelet term count per object and frame, with a hysteresis band and an
// M-frame gate against flicker (docs/PATH_CHOICE.md; Ng et al. 2003 for when wavelets pay).
#include <penumbra/runtime/path_choice.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>

namespace penumbra::runtime {
namespace {

struct Option {
  LightingPath path = LightingPath::kSh;
  int order = 0;
  std::size_t terms = 0;
  double error = 0, cost = 0;
};

// a beats b by factor f: meeting the budget beats missing it by more than f; both meeting, the
// cost decides; both missing, the error.
bool beats(const Option& a, const Option& b, double budget, double f) {
  const bool am = a.error <= budget, bm = b.error <= budget;
  if (am && bm) return a.cost * f < b.cost;
  if (am) return b.error > f * budget;
  if (bm) return false;
  return a.error * f < b.error;
}

std::string percent(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g%%", 100.0 * x);
  return buf;
}

std::string describe(const Option& o) {
  char buf[96];
  if (o.path == LightingPath::kSh || o.path == LightingPath::kGlossy)
    std::snprintf(buf, sizeof buf, "%s order %d (err %s, %.3g ms)",
                  o.path == LightingPath::kSh ? "sh" : "glossy", o.order, percent(o.error).c_str(),
                  o.cost);
  else
    std::snprintf(buf, sizeof buf, "%s %zu terms (err %s, %.3g ms)",
                  o.path == LightingPath::kTriple ? "triple" : "wavelet", o.terms,
                  percent(o.error).c_str(), o.cost);
  return buf;
}

bool termsPath(LightingPath p) { return p == LightingPath::kWavelet || p == LightingPath::kTriple; }

bool sameChoice(const Option& o, const PathState& s) {
  return o.path == s.path && (termsPath(o.path) ? o.terms == s.terms : o.order == s.shOrder);
}

}  // namespace

const char* lightingPathName(LightingPath p) {
  return p == LightingPath::kSh        ? "sh"
         : p == LightingPath::kWavelet ? "wavelet"
         : p == LightingPath::kGlossy  ? "glossy"
                                       : "triple";
}

const char* waveletProductDeviceName(WaveletProductDevice d) {
  return d == WaveletProductDevice::kGpu ? "gpu" : "cpu";
}

TripleObjectInfo describeTripleProduct(const core::HaarRowsView& visibility,
                                       const TripleMaterialView& material) {
  TripleObjectInfo info;
  info.faceSize = visibility.faceSize;
  info.rows = visibility.rows;
  info.visibilityNonZeros = double(visibility.nonZeros);
  info.tableEntries = core::brdfNormalSlots(material.layout);
  bool viewDependent = false;
  for (std::size_t l = 0; l < material.lobes.size(); ++l) {
    viewDependent = viewDependent || material.lobes[l].viewDependent();
    const core::HaarRowsView& t = material.tables[l];
    if (t.rows > 0) info.entryNonZeros += double(t.nonZeros) / double(t.rows);
  }
  if (viewDependent)
    info.tableEntries *=
        6 * std::size_t(material.layout.viewFaceSize) * std::size_t(material.layout.viewFaceSize);
  return info;
}

WaveletObjectInfo describeWaveletTransport(const core::WaveletTransport& t) {
  return describeWaveletTransport(core::viewOf(t));
}

WaveletObjectInfo describeWaveletTransport(const core::WaveletTransportView& t) {
  WaveletObjectInfo info;
  info.faceSize = t.faceSize;
  info.rows = t.rows;
  const std::size_t lights = t.lights;
  info.columnNorm.assign(t.columnNorm, t.columnNorm + lights);
  const double cells = double(t.rows) * double(lights);
  info.density = cells > 0 ? double(t.nonZeros) / cells : 0.0;
  info.lightNonZeros.resize(lights);
  for (std::size_t j = 0; j < lights; ++j)
    info.lightNonZeros[j] =
        std::uint32_t(t.runNnzBegin[t.lightRunBegin[j + 1]] - t.runNnzBegin[t.lightRunBegin[j]]);
  return info;
}

PathChooser::Builder& PathChooser::Builder::config(const PathChooserConfig& c) {
  config_ = c;
  return *this;
}

core::Expected<PathChooser> PathChooser::Builder::build() const {
  const PathChooserConfig& c = config_;
  auto bad = [](const std::string& m) { return core::Status::invalid("path chooser: " + m); };
  if (!(c.errorBudget > 0) || !std::isfinite(c.errorBudget))
    return bad("error budget must be a positive relative L2 error");
  if (!(c.shMsPerMillionVertexCoefficients >= 0) || !(c.waveletMsPerMillionNonZeros >= 0) ||
      !(c.waveletFixedMs >= 0) || !(c.waveletGpuMsPerMillionNonZeros >= 0) ||
      !(c.waveletGpuFixedMs >= 0))
    return bad("costs must be >= 0 ms");
  if (c.maxTerms == 0) return bad("maxTerms must be >= 1");
  if (!(c.waveletMinPixels >= 0)) return bad("waveletMinPixels must be >= 0");
  if (c.shOrderPixels.size() > 7) return bad("at most 7 SH order thresholds (orders 1..8)");
  for (std::size_t i = 0; i < c.shOrderPixels.size(); ++i)
    if (!(c.shOrderPixels[i] > 0) || (i > 0 && !(c.shOrderPixels[i] > c.shOrderPixels[i - 1])))
      return bad("SH order thresholds must be positive and strictly ascending");
  if (!(c.glossyMsPerMillionMultiplyAdds >= 0) || !(c.glossyMinPixels >= 0))
    return bad("glossy cost and minimum size must be >= 0");
  if (!(c.tripleMsPerMillionNonZeros >= 0) || !(c.tripleMinPixels >= 0))
    return bad("triple product cost and minimum size must be >= 0");
  if (!(c.hysteresis >= 1) || !std::isfinite(c.hysteresis))
    return bad("hysteresis factor must be >= 1");
  if (c.switchFrames < 1) return bad("switchFrames must be >= 1");
  return PathChooser(c);
}

double PathChooser::shError(const LightingSpectrum& s, int order) const {
  return s.shDiffuseError(order);
}

double PathChooser::shCostMs(std::size_t vertices, int order) const {
  return config_.shMsPerMillionVertexCoefficients * double(vertices) * double(order) * order * 1e-6;
}

double PathChooser::glossyError(const GlossyObjectInfo& g, const LightingSpectrum& s,
                                int order) const {
  return shError(s, order) + g.compressionError;
}

double PathChooser::glossyCostMs(const GlossyObjectInfo& g, std::size_t vertices, int order) const {
  const double n2 = double(order) * order;
  return config_.glossyMsPerMillionMultiplyAdds * double(g.rows) * n2 * n2 * 3 * 1e-6 +
         config_.shMsPerMillionVertexCoefficients * double(vertices) * n2 * double(g.vectors + 2) *
             1e-6;
}

double PathChooser::tripleError(const TripleObjectInfo& t, const LightingSpectrum& s,
                                std::size_t k) const {
  return s.waveletLightingError(k) + t.truncationError;
}

double PathChooser::tripleCostMs(const TripleObjectInfo& t, std::size_t k) const {
  const double entries = double(std::min<std::size_t>(t.rows, t.tableEntries));
  return config_.waveletFixedMs +
         config_.tripleMsPerMillionNonZeros *
             (t.visibilityNonZeros + entries * (t.entryNonZeros + 2.0 * double(k))) * 1e-6;
}

int PathChooser::shOrderCap(double px) const {
  for (std::size_t i = 0; i < config_.shOrderPixels.size(); ++i)
    if (px < config_.shOrderPixels[i]) return int(i) + 1;
  return 8;
}

void PathChooser::refresh(const ObjectCapabilities& object, const LightingSpectrum& s,
                          PathState* st) const {
  const WaveletObjectInfo* info = object.wavelet;
  if (st->cachedFingerprint == s.fingerprint() && st->cachedInfo == info &&
      st->nonZerosPrefix.size() == s.maxTerms() + 1)
    return;
  const std::size_t kMax = s.maxTerms(), lights = s.lights();
  const auto& order = s.termOrder();
  const auto& energy = s.orderedCoefficientEnergy();
  st->weightedResidual.clear();
  if (info->columnNorm.size() == lights) {
    std::vector<double> suffix(lights + 1, 0.0);
    for (std::size_t i = lights; i-- > 0;) {
      const double c = info->columnNorm[order[i]];
      suffix[i] = suffix[i + 1] + energy[i] * c * c;
    }
    st->weightedResidual.assign(suffix.begin(), suffix.begin() + std::ptrdiff_t(kMax) + 1);
  }
  st->nonZerosPrefix.assign(kMax + 1, 0.0);
  const bool known = info->lightNonZeros.size() == lights;
  for (std::size_t k = 1; k <= kMax; ++k) {
    // Zero coefficients are never selected (core::selectWaveletTerms): they cost nothing.
    const double add = k > s.nonZeroTerms() ? 0.0
                       : known              ? double(info->lightNonZeros[order[k - 1]])
                                            : double(info->rows) * info->density;
    st->nonZerosPrefix[k] = st->nonZerosPrefix[k - 1] + add;
  }
  st->cachedFingerprint = s.fingerprint();
  st->cachedInfo = info;
}

double PathChooser::waveletError(const ObjectCapabilities& object, const LightingSpectrum& s,
                                 std::size_t k, PathState* st) const {
  refresh(object, s, st);
  if (st->weightedResidual.empty()) return s.waveletLightingError(k);
  const double den = st->weightedResidual[0];
  const double num = st->weightedResidual[std::min(k, st->weightedResidual.size() - 1)];
  return den > 0 ? std::sqrt(num / den) : 0.0;
}

double PathChooser::waveletCostMs(const ObjectCapabilities& object, const LightingSpectrum& s,
                                  std::size_t k, PathState* st) const {
  refresh(object, s, st);
  const bool gpu = config_.waveletDevice == WaveletProductDevice::kGpu;
  return (gpu ? config_.waveletGpuFixedMs : config_.waveletFixedMs) +
         (gpu ? config_.waveletGpuMsPerMillionNonZeros : config_.waveletMsPerMillionNonZeros) *
             st->nonZerosPrefix[std::min(k, s.maxTerms())] * 1e-6;
}

Decision PathChooser::choose(const ObjectCapabilities& object, double px, const LightingSpectrum& s,
                             PathState* st) const {
  assert(st != nullptr);
  assert(object.maxShOrder > 0 || object.wavelet != nullptr || object.glossy != nullptr ||
         object.triple != nullptr);
  assert(object.triple == nullptr || object.triple->faceSize == s.waveletFaceSize());
  assert(object.wavelet == nullptr || object.wavelet->faceSize == s.waveletFaceSize());
  const PathChooserConfig& c = config_;
  const double budget = c.errorBudget, h = c.hysteresis;

  // ---- the best of each path this frame ----
  const bool shData = object.maxShOrder > 0;
  const int shHard = std::min(object.maxShOrder, s.maxShOrder());
  Option sh;
  sh.path = LightingPath::kSh;
  if (shData) {
    const int cap = std::max(1, std::min(shHard, shOrderCap(px)));
    sh.order = cap;
    for (int n = 1; n <= cap; ++n)
      if (shError(s, n) <= budget) {
        sh.order = n;
        break;
      }
    sh.error = shError(s, sh.order);
    sh.cost = shCostMs(object.vertices, sh.order);
  }
  const bool wData = object.wavelet != nullptr;
  std::size_t kHard = 0;
  Option wv;
  wv.path = LightingPath::kWavelet;
  if (wData) {
    kHard = s.maxTerms();
    if (object.waveletTermsAvailable > 0) kHard = std::min(kHard, object.waveletTermsAvailable);
    const std::size_t cap = std::max<std::size_t>(1, std::min(kHard, c.maxTerms));
    // The error is non-increasing in k: bisect for the fewest terms within budget.
    std::size_t lo = 1, hi = cap;
    if (waveletError(object, s, cap, st) <= budget) {
      while (lo < hi) {
        const std::size_t mid = lo + (hi - lo) / 2;
        if (waveletError(object, s, mid, st) <= budget)
          hi = mid;
        else
          lo = mid + 1;
      }
      wv.terms = lo;
    } else {
      wv.terms = cap;
    }
    wv.error = waveletError(object, s, wv.terms, st);
    wv.cost = waveletCostMs(object, s, wv.terms, st);
  }
  const bool wAllowed = wData && px >= c.waveletMinPixels;
  const bool gData = object.glossy != nullptr;
  Option gl;
  gl.path = LightingPath::kGlossy;
  if (gData) {
    gl.order = std::max(1, std::min({object.glossy->order, s.maxShOrder(), shOrderCap(px)}));
    gl.error = glossyError(*object.glossy, s, gl.order);
    gl.cost = glossyCostMs(*object.glossy, object.vertices, gl.order);
  }
  // The dead band: a glossy object already drawn glossy keeps it down to 1/h of the threshold.
  const bool gCurrent = st->initialized && st->path == LightingPath::kGlossy;
  const bool gAllowed =
      gData && (px >= c.glossyMinPixels || (gCurrent && px * h >= c.glossyMinPixels));

  // The triple product: the fewest lighting terms within budget (its error is non-increasing in k).
  const bool tData = object.triple != nullptr;
  std::size_t tHard = 0;
  Option tr;
  tr.path = LightingPath::kTriple;
  if (tData) {
    tHard = std::max<std::size_t>(1, s.maxTerms());
    const std::size_t cap = std::max<std::size_t>(1, std::min(tHard, c.maxTerms));
    std::size_t lo = 1, hi = cap;
    if (tripleError(*object.triple, s, cap) <= budget) {
      while (lo < hi) {
        const std::size_t mid = lo + (hi - lo) / 2;
        if (tripleError(*object.triple, s, mid) <= budget)
          hi = mid;
        else
          lo = mid + 1;
      }
      tr.terms = lo;
    } else {
      tr.terms = cap;
    }
    tr.error = tripleError(*object.triple, s, tr.terms);
    tr.cost = tripleCostMs(*object.triple, tr.terms);
  }
  const bool tCurrent = st->initialized && st->path == LightingPath::kTriple;
  const bool tAllowed =
      tData && (px >= c.tripleMinPixels || (tCurrent && px * h >= c.tripleMinPixels));

  Option target;
  std::string why;
  if (tAllowed && !(gAllowed && beats(gl, tr, budget, 1.0))) {
    target = tr;
    char buf[96];
    std::snprintf(buf, sizeof buf, "all-frequency glossy surface, %.0f px on screen", px);
    why = buf;
  } else if (gAllowed) {
    target = gl;
    char buf[64];
    std::snprintf(buf, sizeof buf, "glossy surface, %.0f px on screen", px);
    why = buf;
  } else if (!shData && !wData && !gData) {
    target = tr;
    why = "triple product data only";
  } else if (!shData && !wData) {
    target = gl;
    why = "glossy transfer only";
  } else if (!shData) {
    target = wv;
    why = "no SH transfer baked";
  } else if (!wData) {
    target = sh;
    why = "no wavelet data";
  } else if (!wAllowed) {
    target = sh;
    char buf[64];
    std::snprintf(buf, sizeof buf, "small on screen (%.0f px < %.0f px)", px, c.waveletMinPixels);
    why = buf;
  } else if (beats(wv, sh, budget, 1.0)) {
    target = wv;
    why = sh.error > budget ? "SH misses the budget (" + describe(sh) + ")"
                            : "wavelets cheaper than " + describe(sh);
  } else {
    target = sh;
    why = wv.error > budget && sh.error <= budget ? "wavelets miss the budget"
                                                  : "SH cheaper or as good (" + describe(wv) + ")";
  }

  Decision d;
  d.shCandidateOrder = sh.order;
  d.shCandidateError = sh.error;
  d.shCandidateCostMs = sh.cost;
  if (wData) {
    d.waveletCandidateTerms = wv.terms;
    d.waveletCandidateError = wv.error;
    d.waveletCandidateCostMs = wv.cost;
  }
  auto adopt = [&](const Option& o, const std::string& reason) {
    d.changed = !st->initialized || !sameChoice(o, *st);
    st->initialized = true;
    st->path = o.path;
    st->shOrder = !termsPath(o.path) ? o.order : 0;
    st->terms = termsPath(o.path) ? o.terms : 0;
    st->pending = 0;
    d.path = o.path;
    d.shOrder = st->shOrder;
    d.terms = st->terms;
    d.estimatedError = o.error;
    d.estimatedCostMs = o.cost;
    d.withinBudget = o.error <= budget;
    d.pendingFrames = 0;
    d.reason = reason;
    st->last = d;
    return d;
  };

  if (!st->initialized) return adopt(target, describe(target) + ": " + why + " (first frame)");

  // ---- the current choice under this frame's lighting ----
  Option cur;
  cur.path = st->path;
  if (cur.path == LightingPath::kTriple) {
    if (!tData || st->terms < 1 || st->terms > tHard)
      return adopt(target,
                   describe(target) + ": forced, triple product data not available; " + why);
    cur.terms = st->terms;
    cur.error = tripleError(*object.triple, s, cur.terms);
    cur.cost = tripleCostMs(*object.triple, cur.terms);
  } else if (cur.path == LightingPath::kGlossy) {
    if (!gData || st->shOrder < 1 || st->shOrder > object.glossy->order)
      return adopt(target, describe(target) + ": forced, glossy order not baked; " + why);
    cur.order = st->shOrder;
    cur.error = glossyError(*object.glossy, s, cur.order);
    cur.cost = glossyCostMs(*object.glossy, object.vertices, cur.order);
  } else if (cur.path == LightingPath::kSh) {
    if (!shData || st->shOrder < 1 || st->shOrder > shHard)
      return adopt(target, describe(target) + ": forced, SH order " + std::to_string(st->shOrder) +
                               " not baked; " + why);
    cur.order = st->shOrder;
    cur.error = shError(s, cur.order);
    cur.cost = shCostMs(object.vertices, cur.order);
  } else {
    if (!wData || st->terms < 1 || st->terms > kHard)
      return adopt(target, describe(target) + ": forced, wavelet terms not available; " + why);
    cur.terms = st->terms;
    cur.error = waveletError(object, s, cur.terms, st);
    cur.cost = waveletCostMs(object, s, cur.terms, st);
  }
  // Screen thresholds get the same dead band: the current choice stays allowed down to 1/h of
  // the size that would allow it.
  const bool softOut =
      cur.path == LightingPath::kTriple   ? !tAllowed || cur.terms > c.maxTerms
      : cur.path == LightingPath::kGlossy ? !gAllowed || cur.order > shOrderCap(px * h)
      : cur.path == LightingPath::kSh     ? cur.order > shOrderCap(px * h)
                                          : (px * h < c.waveletMinPixels || cur.terms > c.maxTerms);

  bool wanted = false;
  if (!sameChoice(target, *st)) {
    if (softOut) {
      wanted = true;
    } else if (target.path == LightingPath::kTriple && cur.path != LightingPath::kTriple) {
      // Chosen for its look, as the glossy path: wanted once the object is clearly large enough.
      wanted = px >= c.tripleMinPixels * h;
    } else if (target.path == LightingPath::kTriple) {
      wanted = (cur.error > h * budget && target.error < cur.error) ||
               (target.error <= budget && cur.cost > h * target.cost);
    } else if (target.path == LightingPath::kGlossy) {
      // Chosen for its look, not its numbers: wanted once the object is clearly large enough.
      wanted = cur.path != LightingPath::kGlossy ? px >= c.glossyMinPixels * h
                                                 : target.order != cur.order;
    } else if (target.path != cur.path) {
      wanted = beats(target,
                     cur.path == LightingPath::kSh        ? sh
                     : cur.path == LightingPath::kWavelet ? wv
                                                          : cur,
                     budget, h);
    } else {
      wanted = (cur.error > h * budget && target.error < cur.error) ||
               (target.error <= budget && cur.cost > h * target.cost);
    }
  }
  if (wanted) {
    st->pending = (st->pending > 0 && st->pendingPath == target.path) ? st->pending + 1 : 1;
    st->pendingPath = target.path;
    if (st->pending >= c.switchFrames) {
      char buf[48];
      std::snprintf(buf, sizeof buf, " (after %d frames)", c.switchFrames);
      return adopt(target, describe(target) + ": " + why + buf);
    }
  } else {
    st->pending = 0;
  }
  d.path = cur.path;
  d.shOrder = !termsPath(cur.path) ? cur.order : 0;
  d.terms = termsPath(cur.path) ? cur.terms : 0;
  d.estimatedError = cur.error;
  d.estimatedCostMs = cur.cost;
  d.withinBudget = cur.error <= budget;
  d.changed = false;
  d.pendingFrames = st->pending;
  if (wanted) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "; switch to %s wanted %d/%d frames",
                  lightingPathName(target.path), st->pending, c.switchFrames);
    d.reason = describe(cur) + ": kept" + buf;
  } else if (sameChoice(target, *st)) {
    d.reason = describe(cur) + ": " + why;
  } else {
    d.reason = describe(cur) + ": kept, " + describe(target) + " not better by the factor " +
               std::to_string(h).substr(0, 4);
  }
  st->last = d;
  return d;
}

}  // namespace penumbra::runtime
