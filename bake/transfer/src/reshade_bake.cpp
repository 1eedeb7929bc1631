// Parameterized re-shading bake (Séquin & Smyrl, "Parameterized Ray Tracing", SIGGRAPH 1989) of
// interreflected diffuse SH PRT (Sloan, Kautz & Snyder 2002): bakePrt's bounces gathered per
// monomial in the editable albedos.
#include <penumbra/bake/reshade_bake.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <map>
#include <string>
#include <unordered_map>

#include "prt_gather.h"

namespace penumbra::bake {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::size_t kBlockRows = 64;

// A monomial as the multiset of its variables: up to 8 bytes, each variable + 1, increasing from
// the low byte, zero bytes after the last. 0 is the constant 1.
using Key = std::uint64_t;

int degreeOf(Key k) {
  int d = 0;
  for (; k != 0; k >>= 8) ++d;
  return d;
}

Key times(Key k, std::uint32_t variable) {
  const std::uint64_t slot = variable + 1;
  Key out = 0;
  int shift = 0;
  bool placed = false;
  for (; k != 0; k >>= 8) {
    const std::uint64_t s = k & 0xFFu;
    if (!placed && slot <= s) {
      out |= slot << shift;
      shift += 8;
      placed = true;
    }
    out |= s << shift;
    shift += 8;
  }
  if (!placed) out |= slot << shift;
  return out;
}

// The key without its largest variable, and that variable.
Key parentOf(Key k, std::uint32_t* variable) {
  const int d = degreeOf(k);
  const int shift = 8 * (d - 1);
  *variable = static_cast<std::uint32_t>((k >> shift) & 0xFFu) - 1;
  return k & ~(Key{0xFF} << shift);
}

// The terms of one row: keys increasing, values keys.size() × width doubles.
struct RowTerms {
  std::vector<Key> keys;
  std::vector<double> values;
};

// Sums (key, values) contributions in arrival order (deterministic), then sorts by key.
class TermAccumulator {
 public:
  explicit TermAccumulator(std::size_t width) : width_(width) {}
  void clear() {
    index_.clear();
    keys_.clear();
    acc_.clear();
  }
  double* slot(Key k) {
    auto [it, inserted] = index_.try_emplace(k, keys_.size());
    if (inserted) {
      keys_.push_back(k);
      acc_.resize(acc_.size() + width_, 0.0);
    }
    return acc_.data() + it->second * width_;
  }
  void finish(double scale, RowTerms& out) const {
    std::vector<std::size_t> order(keys_.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return keys_[a] < keys_[b]; });
    out.keys.clear();
    out.values.clear();
    for (std::size_t i : order) {
      const double* a = acc_.data() + i * width_;
      if (std::all_of(a, a + width_, [](double x) { return x == 0.0; })) continue;
      out.keys.push_back(keys_[i]);
      for (std::size_t j = 0; j < width_; ++j) out.values.push_back(scale * a[j]);
    }
  }
  std::size_t size() const { return keys_.size(); }

 private:
  std::size_t width_;
  std::unordered_map<Key, std::size_t> index_;
  std::vector<Key> keys_;
  std::vector<double> acc_;
};

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

core::Status checkSettings(const std::vector<MeshObject>& objects, const ReshadeSettings& s) {
  if (s.maxEditable < 0 || s.maxEditable > kMaxReshadeEditable)
    return core::Status::usage("re-shading editable-object limit " + std::to_string(s.maxEditable) +
                               " is out of range 0..255");
  if (s.editable.size() > std::size_t(s.maxEditable))
    return core::Status::usage(std::to_string(s.editable.size()) +
                               " editable objects, the limit is " + std::to_string(s.maxEditable));
  if (s.prt.bounces < 1 || s.prt.bounces > kMaxReshadeBounces)
    return core::Status::usage("re-shading bounces " + std::to_string(s.prt.bounces) +
                               " is out of range 1.." + std::to_string(kMaxReshadeBounces));
  std::vector<std::uint8_t> seen(objects.size(), 0);
  for (std::uint32_t o : s.editable) {
    if (o >= objects.size())
      return core::Status::usage("editable object index " + std::to_string(o) + " out of range (" +
                                 std::to_string(objects.size()) + " objects)");
    if (seen[o]++) return core::Status::usage("object '" + objects[o].name + "' is editable twice");
    if (!objects[o].vertexAlbedo.empty() || objects[o].albedoPerFragment())
      return core::Status::invalid("object '" + objects[o].name +
                                   "': an editable albedo must be uniform (it has a texture or "
                                   "per-vertex albedo)");
  }
  return core::Status::ok();
}

class ReshadeBaker {
 public:
  ReshadeBaker(const std::vector<MeshObject>& objects, const ReshadeSettings& s, const PrtGather& g)
      : objects_(objects), s_(s), g_(g), n2_(std::size_t(g.order) * std::size_t(g.order)) {
    variableOf_.assign(objects.size(), -1);
    for (std::size_t e = 0; e < s.editable.size(); ++e) variableOf_[s.editable[e]] = int(e);
    bool grey = !s.prt.rgb;
    for (std::size_t o = 0; o < objects.size(); ++o) {
      if (variableOf_[o] >= 0) continue;
      const MeshObject& m = objects[o];
      grey = grey && m.albedo.r == m.albedo.g && m.albedo.g == m.albedo.b;
      for (const glm::vec3& a : m.vertexAlbedo) grey = grey && a.r == a.g && a.g == a.b;
    }
    channels_ = grey ? 1 : 3;
    width_ = n2_ * std::size_t(channels_);
    objectOfRow_.resize(g.vertices);
    for (std::size_t o = 0; o < objects.size(); ++o)
      for (std::size_t v = 0; v < objects[o].positions.size(); ++v)
        objectOfRow_[g.objectBase[o] + v] = std::uint32_t(o);
  }

  core::Expected<ReshadeResult> run();

 private:
  double albedo(std::uint32_t object, std::uint32_t v, int c) const {
    const MeshObject& o = objects_[object];
    return o.vertexAlbedo.empty() ? o.albedo[c] : o.vertexAlbedo[v][c];
  }
  template <typename F>
  void forRows(F&& body) {
    const std::size_t blocks = (g_.vertices + kBlockRows - 1) / kBlockRows;
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, blocks, 1),
        [&](const tbb::blocked_range<std::size_t>& r) {
          TermAccumulator acc(width_);
          for (std::size_t b = r.begin(); b != r.end(); ++b)
            for (std::size_t row = b * kBlockRows;
                 row < std::min(g_.vertices, (b + 1) * kBlockRows); ++row)
              body(row, acc);
        },
        tbb::simple_partitioner());
  }
  void bounceRow(std::size_t row, const std::vector<RowTerms>& prev, TermAccumulator& acc,
                 RowTerms& out) const;
  core::Status budget(std::size_t terms) const {
    if (terms * width_ <= s_.maxCoefficients) return core::Status::ok();
    return core::Status::invalid("re-shading needs more than " +
                                 std::to_string(s_.maxCoefficients) + " coefficients (" +
                                 std::to_string(terms) + " terms of " + std::to_string(width_) +
                                 "); use fewer editable objects or bounces, or raise the limit");
  }

  const std::vector<MeshObject>& objects_;
  const ReshadeSettings& s_;
  const PrtGather& g_;
  const std::size_t n2_;
  int channels_ = 1;
  std::size_t width_ = 0;
  std::vector<int> variableOf_;
  std::vector<std::uint32_t> objectOfRow_;
};

void ReshadeBaker::bounceRow(std::size_t row, const std::vector<RowTerms>& prev,
                             TermAccumulator& acc, RowTerms& out) const {
  acc.clear();
  for (std::uint64_t h = g_.hitBegin[row]; h < g_.hitBegin[row + 1]; ++h) {
    const PrtGatherHit& hit = g_.hits[h];
    const std::uint32_t* tri = g_.world[hit.object].indices.data() + 3 * std::size_t(hit.primitive);
    const double bary[3] = {1.0 - double(hit.u) - double(hit.v), hit.u, hit.v};
    const int e = variableOf_[hit.object];
    for (int k = 0; k < 3; ++k) {
      const RowTerms& p = prev[g_.objectBase[hit.object] + tri[k]];
      const double w = double(hit.weight) * bary[k];
      double sc[3];
      for (int c = 0; c < channels_; ++c) sc[c] = e >= 0 ? w : w * albedo(hit.object, tri[k], c);
      for (std::size_t t = 0; t < p.keys.size(); ++t) {
        double* a = acc.slot(e >= 0 ? times(p.keys[t], std::uint32_t(e)) : p.keys[t]);
        const double* pv = p.values.data() + t * width_;
        for (std::size_t i = 0; i < n2_; ++i)
          for (int c = 0; c < channels_; ++c) {
            const std::size_t j = i * std::size_t(channels_) + std::size_t(c);
            a[j] += sc[c] * pv[j];
          }
      }
    }
  }
  const double weight = 4.0 * kPi / double(g_.rays);
  acc.finish(weight / kPi, out);
}

core::Expected<ReshadeResult> ReshadeBaker::run() {
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t rows = g_.vertices;
  // Bounce 0: U⁰, no albedo yet.
  std::vector<RowTerms> prev(rows), total(rows);
  for (std::size_t r = 0; r < rows; ++r) {
    const double* d = g_.direct.data() + r * n2_;
    if (std::all_of(d, d + n2_, [](double x) { return x == 0.0; })) continue;
    prev[r].keys.push_back(0);
    prev[r].values.resize(width_);
    for (std::size_t i = 0; i < n2_; ++i)
      for (int c = 0; c < channels_; ++c) prev[r].values[i * channels_ + c] = d[i];
  }
  total = prev;
  std::vector<RowTerms> next(rows);
  for (int b = 1; b <= s_.prt.bounces; ++b) {
    std::atomic<std::size_t> terms{0};
    std::atomic<bool> over{false};
    forRows([&](std::size_t r, TermAccumulator& acc) {
      if (over.load(std::memory_order_relaxed)) return;
      bounceRow(r, prev, acc, next[r]);
      if ((terms += next[r].keys.size()) * width_ > s_.maxCoefficients) over = true;
    });
    std::size_t all = 0;
    forRows([&](std::size_t r, TermAccumulator& acc) {
      // total += next, merged by key.
      if (over.load(std::memory_order_relaxed)) return;
      acc.clear();
      for (const RowTerms* src : {&total[r], &next[r]})
        for (std::size_t t = 0; t < src->keys.size(); ++t) {
          double* a = acc.slot(src->keys[t]);
          for (std::size_t j = 0; j < width_; ++j) a[j] += src->values[t * width_ + j];
        }
      acc.finish(1.0, total[r]);
    });
    for (const RowTerms& t : total) all += t.keys.size();
    if (over) return budget(terms.load());
    if (core::Status st = budget(all); !st) return st;
    prev.swap(next);
  }
  prev.clear();
  next.clear();

  // The receiver's ρ: a variable for editable objects, a number otherwise (1 for textured ones).
  forRows([&](std::size_t r, TermAccumulator& acc) {
    const std::uint32_t o = objectOfRow_[r];
    const int e = variableOf_[o];
    const std::uint32_t v = std::uint32_t(r - g_.objectBase[o]);
    RowTerms& t = total[r];
    if (e >= 0) {
      for (Key& k : t.keys) k = times(k, std::uint32_t(e));  // order kept: one variable added
      return;
    }
    if (objects_[o].albedoPerFragment()) return;
    (void)acc;
    for (std::size_t k = 0; k < t.keys.size(); ++k)
      for (std::size_t i = 0; i < n2_; ++i)
        for (int c = 0; c < channels_; ++c)
          t.values[k * width_ + i * channels_ + c] *= albedo(o, v, c);
  });

  // The monomial table: every key used and its parents, by (degree, key), so parent < child.
  std::map<std::pair<int, Key>, std::uint32_t> dict;
  dict[{0, 0}] = 0;
  for (const RowTerms& t : total)
    for (Key k : t.keys)
      for (Key p = k; p != 0;) {
        if (!dict.emplace(std::make_pair(degreeOf(p), p), 0).second) break;
        std::uint32_t var;
        p = parentOf(p, &var);
      }
  ReshadeResult res;
  runtime::ReshadeData& d = res.data;
  d.order = std::uint32_t(g_.order);
  d.channels = std::uint32_t(channels_);
  d.bounces = std::uint32_t(s_.prt.bounces);
  for (std::uint32_t o : s_.editable) {
    d.variableObject.push_back(o);
    for (int c = 0; c < 3; ++c) d.variableAlbedo.push_back(objects_[o].albedo[c]);
  }
  {
    std::uint32_t id = 0;
    for (auto& [dk, value] : dict) value = id++;
    d.monomialParent.resize(dict.size());
    d.monomialVariable.resize(dict.size());
    for (const auto& [dk, id2] : dict) {
      if (id2 == 0) {
        d.monomialParent[0] = runtime::kReshadeNoParent;
        d.monomialVariable[0] = 0;
        continue;
      }
      std::uint32_t var;
      const Key p = parentOf(dk.second, &var);
      d.monomialParent[id2] = dict.at({degreeOf(p), p});
      d.monomialVariable[id2] = var;
    }
  }
  // Signatures (first-use order) and coefficients, row after row.
  std::map<std::vector<std::uint32_t>, std::uint32_t> signatures;
  std::vector<std::vector<std::uint32_t>> signatureList;
  ReshadeStorage& st = res.storage;
  st.termsPerDegree.assign(std::size_t(s_.prt.bounces) + 2, 0);
  d.objectRowBegin.reserve(objects_.size() + 1);
  for (std::size_t o = 0; o <= objects_.size(); ++o)
    d.objectRowBegin.push_back(std::uint32_t(o < objects_.size() ? g_.objectBase[o] : rows));
  d.rowSignature.resize(rows);
  std::vector<std::pair<std::uint32_t, std::size_t>> ids;
  std::vector<std::uint32_t> sig;
  for (std::size_t r = 0; r < rows; ++r) {
    const RowTerms& t = total[r];
    ids.clear();
    for (std::size_t k = 0; k < t.keys.size(); ++k)
      ids.emplace_back(dict.at({degreeOf(t.keys[k]), t.keys[k]}), k);
    std::sort(ids.begin(), ids.end());
    sig.clear();
    for (const auto& [id, k] : ids) sig.push_back(id);
    if (sig.empty()) sig.push_back(0);  // nothing reaches this row: one zero constant term
    auto [it, inserted] = signatures.emplace(sig, std::uint32_t(signatureList.size()));
    if (inserted) signatureList.push_back(sig);
    d.rowSignature[r] = it->second;
    if (ids.empty()) {
      d.coefficients.insert(d.coefficients.end(), width_, 0.0f);
      ++st.termsPerDegree[0];
    }
    for (const auto& [id, k] : ids) {
      for (std::size_t j = 0; j < width_; ++j)
        d.coefficients.push_back(static_cast<float>(t.values[k * width_ + j]));
      ++st.termsPerDegree[std::size_t(degreeOf(t.keys[k]))];
    }
    st.unsharedIndexBytes += 4;
    for (const auto& [id, k] : ids)
      st.unsharedIndexBytes += 4 + 4 * std::size_t(degreeOf(t.keys[k]));
    st.maxTermsPerRow = std::max(st.maxTermsPerRow, sig.size());
  }
  d.signatureBegin.push_back(0);
  for (const auto& s : signatureList) {
    d.signatureMonomials.insert(d.signatureMonomials.end(), s.begin(), s.end());
    d.signatureBegin.push_back(std::uint32_t(d.signatureMonomials.size()));
  }

  st.rows = rows;
  st.variables = d.variableObject.size();
  st.monomials = d.monomialParent.size();
  st.signatures = signatureList.size();
  st.terms = d.coefficients.size() / width_;
  st.coefficientBytes = d.coefficients.size() * sizeof(float);
  st.indexBytes =
      4 * (d.monomialParent.size() + d.monomialVariable.size() + d.signatureBegin.size() +
           d.signatureMonomials.size() + d.objectRowBegin.size() + d.rowSignature.size()) +
      12 * d.variableObject.size() + 4 * d.variableObject.size();
  st.plainTransferBytes = rows * n2_ * 3 * sizeof(float);
  res.channels = channels_;
  res.secondsGather = seconds(t0);
  if (core::Status v = runtime::validateReshade(runtime::viewOf(d)); !v)
    return core::Status::internal("re-shading bake built an invalid expression: " + v.message());
  return res;
}

}  // namespace

core::Expected<ReshadeResult> bakeReshade(const std::vector<MeshObject>& objects,
                                          const ReshadeSettings& settings,
                                          const PrtProgress& progress) {
  if (core::Status st = checkSettings(objects, settings); !st) return st;
  PrtStats prtStats;
  auto gather = tracePrtGather(objects, settings.prt, &prtStats, progress);
  if (!gather) return gather.status();
  try {
    ReshadeBaker baker(objects, settings, *gather);
    core::Expected<ReshadeResult> out = core::Status::internal("re-shading bake did not run");
    if (settings.prt.threads > 0) {
      tbb::task_arena arena(settings.prt.threads);
      arena.execute([&] { out = baker.run(); });
    } else {
      out = baker.run();
    }
    if (out) out->prtStats = std::move(prtStats);
    return out;
  } catch (const std::bad_alloc&) {
    return core::Status::internal("re-shading bake ran out of memory");
  }
}

}  // namespace penumbra::bake
