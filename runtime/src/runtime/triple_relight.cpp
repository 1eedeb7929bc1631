// All-frequency glossy relighting with a changing view by the triple product of lighting,
// visibility and BRDF Haar coefficients (Ng, Ramamoorthi & Hanrahan, "Triple Product Wavelet
// Integrals for All-Frequency Relighting", SIGGRAPH 2004, sections 5–6).
#include <penumbra/core/haar_triple.h>
#include <penumbra/runtime/triple_relight.h>

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <string>

#include "triple_kernels.h"

namespace penumbra::runtime {

namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// cubeSlotOf in float for the per-vertex view slot (the same major-axis rule and texel edges).
std::uint32_t slotOf(const glm::vec3& d, int m) {
  const float ax = std::abs(d.x), ay = std::abs(d.y), az = std::abs(d.z);
  int face;
  float sc, tc, ma;
  if (ax >= ay && ax >= az) {
    face = d.x >= 0 ? 0 : 1;
    sc = d.x >= 0 ? -d.z : d.z;
    tc = -d.y;
    ma = ax;
  } else if (ay >= az) {
    face = d.y >= 0 ? 2 : 3;
    sc = d.x;
    tc = d.y >= 0 ? d.z : -d.z;
    ma = ay;
  } else {
    face = d.z >= 0 ? 4 : 5;
    sc = d.z >= 0 ? d.x : -d.x;
    tc = -d.y;
    ma = az;
  }
  if (!(ma > 0.0f)) return 0;
  const int i = std::clamp(int(std::floor((sc / ma + 1.0f) * 0.5f * float(m))), 0, m - 1);
  const int j = std::clamp(int(std::floor((tc / ma + 1.0f) * 0.5f * float(m))), 0, m - 1);
  return std::uint32_t((face * m + j) * m + i);
}

}  // namespace

TripleMaterialView tripleMaterialOf(const std::vector<core::BrdfTable>& tables) {
  TripleMaterialView m;
  if (!tables.empty()) m.layout = tables[0].layout;
  for (const core::BrdfTable& t : tables) {
    m.lobes.push_back(t.lobe);
    m.tables.push_back(core::viewOf(t.rows));
  }
  return m;
}

core::Status checkTripleInputs(const core::HaarRowsView& visibility,
                               const TripleMaterialView& material, std::size_t positions,
                               std::size_t normals) {
  if (material.lobes.empty() || material.lobes.size() != material.tables.size())
    return core::Status::invalid("glossy material has " + std::to_string(material.lobes.size()) +
                                 " lobes and " + std::to_string(material.tables.size()) +
                                 " tables; expected at least one lobe, one table each");
  if (core::Status s = core::validateBrdfTableLayout(material.layout); !s)
    return core::Status::invalid(s.message());
  if (material.layout.faceSize != visibility.faceSize)
    return core::Status::invalid(
        "glossy material tables are on a " + std::to_string(material.layout.faceSize) +
        "-texel cube but the visibility on " + std::to_string(visibility.faceSize));
  for (std::size_t l = 0; l < material.lobes.size(); ++l) {
    const core::HaarRowsView& t = material.tables[l];
    const std::size_t entries = core::brdfNormalSlots(material.layout) *
                                core::brdfViewSlots(material.layout, material.lobes[l]);
    if (t.faceSize != visibility.faceSize || t.rows != entries)
      return core::Status::invalid(
          "glossy material lobe " + std::to_string(l) + " (" +
          core::brdfModelName(material.lobes[l].model) + ") has " + std::to_string(t.rows) +
          " entries on a " + std::to_string(t.faceSize) + "-texel cube, expected " +
          std::to_string(entries) + " on " + std::to_string(visibility.faceSize));
  }
  if (positions != visibility.rows || normals != visibility.rows)
    return core::Status::invalid("glossy object has " + std::to_string(visibility.rows) +
                                 " visibility rows but " + std::to_string(positions) +
                                 " positions and " + std::to_string(normals) + " normals");
  return core::Status::ok();
}

struct TripleRelighter::Impl {
  core::HaarRowsView vis;
  TripleMaterialView mat;
  std::vector<glm::vec3> positions;
  std::vector<std::uint32_t> normalSlot;
  core::JobSystem* jobs = nullptr;
  int parts = 1;
  bool viewDependent = false;
  std::size_t viewSlots = 1, keys = 1, faceN = 1;
  core::CubeWaveletsRgb lighting;
  std::vector<float> supportTexels, priority;
  std::vector<std::uint32_t> selection;
  core::HaarProduct product;
  const detail::TripleKernels* kernels = &detail::tripleSse2Kernels();
  // Per frame.
  std::vector<std::uint32_t> key, order, bucket;
  std::vector<std::uint64_t> sortable;
  struct Group {
    std::uint32_t key, begin, end;
  };
  std::vector<Group> groups;
  std::vector<std::size_t> partGroup;  // parts + 1
  struct Part {
    std::vector<float> p;  // 6N² RGBx
    core::HaarProduct::Scratch scratch;
    std::uint64_t visNnz = 0, brdfNnz = 0;
  };
  std::vector<Part> part;

  explicit Impl(int n) : product(n) {}

  void runPart(int k, float* out) {
    Part& pt = part[std::size_t(k)];
    pt.visNnz = pt.brdfNnz = 0;
    if (pt.p.size() != 4 * 6 * faceN) pt.p.assign(4 * 6 * faceN, 0.0f);
    for (std::size_t g = partGroup[std::size_t(k)]; g < partGroup[std::size_t(k) + 1]; ++g) {
      const Group& gr = groups[g];
      const std::uint32_t ns = gr.key / std::uint32_t(viewSlots);
      for (std::size_t l = 0; l < mat.lobes.size(); ++l) {
        const core::HaarRowsView& t = mat.tables[l];
        const std::uint32_t entry = mat.lobes[l].viewDependent() ? gr.key : ns;
        const std::size_t row = 6 * std::size_t(entry);
        const float tint[3] = {mat.lobes[l].tint.x, mat.lobes[l].tint.y, mat.lobes[l].tint.z};
        product.accumulateFaces(t.faceBegin + row, t.index, t.qvalue, t.fvalue,
                                t.quantized ? t.faceScale + row : nullptr, tint, pt.p.data(),
                                pt.scratch);
        pt.brdfNnz += t.faceBegin[row + 6] - t.faceBegin[row];
      }
      for (std::uint32_t i = gr.begin; i < gr.end; ++i) {
        const std::uint32_t v = order[i];
        const std::size_t k0 = 6 * std::size_t(v);
        if (vis.quantized)
          kernels->gatherQuantized(vis.faceBegin + k0, vis.index, vis.qvalue, vis.faceScale + k0,
                                   pt.p.data(), faceN, out + 3 * std::size_t(v));
        else
          kernels->gatherFloat(vis.faceBegin + k0, vis.index, vis.fvalue, pt.p.data(), faceN,
                               out + 3 * std::size_t(v));
        pt.visNnz += vis.rowNonZeros(v);
      }
      product.clear(pt.p.data(), pt.scratch);
    }
  }
};

TripleRelighter::TripleRelighter(const core::HaarRowsView& visibility, TripleMaterialView material,
                                 const std::vector<glm::vec3>& worldPositions,
                                 const std::vector<glm::vec3>& worldNormals, core::JobSystem* jobs,
                                 int parts)
    : impl_(std::make_unique<Impl>(visibility.faceSize)) {
  assert(checkTripleInputs(visibility, material, worldPositions.size(), worldNormals.size()) &&
         "TripleRelighter: inconsistent inputs (checkTripleInputs)");
  Impl& m = *impl_;
  m.vis = visibility;
  m.mat = std::move(material);
  m.positions = worldPositions;
  m.jobs = jobs;
  const int concurrency =
      parts > 0 ? parts : (jobs ? *jobs : core::defaultJobSystem()).concurrency();
  m.parts = std::max(1, concurrency);
  m.part.resize(std::size_t(m.parts));
  m.faceN = std::size_t(visibility.faceSize) * std::size_t(visibility.faceSize);
  for (const core::BrdfLobe& l : m.mat.lobes)
    m.viewDependent = m.viewDependent || l.viewDependent();
  const core::BrdfTableLayout& lay = m.mat.layout;
  m.viewSlots = m.viewDependent ? 6 * std::size_t(lay.viewFaceSize) * lay.viewFaceSize : 1;
  m.keys = core::brdfNormalSlots(lay) * m.viewSlots;
  m.normalSlot.resize(worldNormals.size());
  for (std::size_t v = 0; v < worldNormals.size(); ++v) {
    const glm::vec3 nv = worldNormals[v];
    m.normalSlot[v] = nv == glm::vec3(0.0f) ? 0u : slotOf(nv, lay.normalFaceSize);
  }
  if (const detail::TripleKernels* k = detail::tripleAvx2Kernels()) m.kernels = k;
  m.supportTexels = core::cubeSupportTexels(visibility.faceSize);
  const std::size_t lights = core::cubeWaveletCount(visibility.faceSize);
  m.lighting.n = visibility.faceSize;
  m.lighting.r.assign(lights, 0.0f);
  m.lighting.g.assign(lights, 0.0f);
  m.lighting.b.assign(lights, 0.0f);
}

TripleRelighter::~TripleRelighter() = default;

core::Status TripleRelighter::setLighting(const core::EnvironmentMap& cube) {
  core::Expected<core::CubeWaveletsRgb> w = core::cubeHaarForwardRgb(cube);
  if (!w) return w.status();
  return setLightingWavelets(std::move(w.value()));
}

core::Status TripleRelighter::setLightingWavelets(core::CubeWaveletsRgb wavelets) {
  const std::size_t lights = core::cubeWaveletCount(impl_->vis.faceSize);
  if (wavelets.n != impl_->vis.faceSize || wavelets.r.size() != lights ||
      wavelets.g.size() != lights || wavelets.b.size() != lights)
    return core::Status::invalid("lighting cube has " + std::to_string(wavelets.n) +
                                 "-texel faces but the glossy visibility was baked at " +
                                 std::to_string(impl_->vis.faceSize) + "; resample the lighting");
  impl_->lighting = std::move(wavelets);
  return core::Status::ok();
}

const core::CubeWaveletsRgb& TripleRelighter::lightingWavelets() const { return impl_->lighting; }

TripleFrameStats TripleRelighter::relight(const TripleRelightOptions& options, const glm::vec3& eye,
                                          float* rgbOut) {
  const auto t0 = std::chrono::steady_clock::now();
  Impl& m = *impl_;
  const bool area = options.priority != core::WaveletPriority::kUnweighted;
  core::waveletPriorities(m.lighting, area ? core::WaveletPriority::kArea : options.priority,
                          area ? m.supportTexels.data() : nullptr, m.priority);
  m.selection =
      core::selectWaveletTerms(m.priority, options.terms, m.selection, options.hysteresis);
  const double selectMs = msSince(t0);
  TripleFrameStats s = relightTerms(m.selection, eye, rgbOut);
  s.selectMilliseconds += selectMs;
  s.milliseconds = s.selectMilliseconds + s.productMilliseconds;
  return s;
}

TripleFrameStats TripleRelighter::relightTerms(const std::vector<std::uint32_t>& terms,
                                               const glm::vec3& eye, float* rgbOut) {
  Impl& m = *impl_;
  assert(std::is_sorted(terms.begin(), terms.end()) && "relightTerms(): terms must be increasing");
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<float> rgb(3 * terms.size());
  for (std::size_t i = 0; i < terms.size(); ++i) {
    assert(terms[i] < m.lighting.count() && "relightTerms(): light out of range");
    rgb[3 * i] = m.lighting.r[terms[i]];
    rgb[3 * i + 1] = m.lighting.g[terms[i]];
    rgb[3 * i + 2] = m.lighting.b[terms[i]];
  }
  m.product.setFirst(terms.data(), rgb.data(), terms.size());
  TripleFrameStats s;
  s.terms = terms.size();
  s.closure = m.product.closureSize();
  s.selectMilliseconds = msSince(t0);
  const auto t1 = std::chrono::steady_clock::now();

  // Entry key per vertex: normal slot × view slots + the slot of the direction to the eye.
  const std::uint32_t rows = m.vis.rows;
  m.key.resize(rows);
  const int nv = m.mat.layout.viewFaceSize;
  for (std::uint32_t v = 0; v < rows; ++v) {
    std::uint32_t view = 0;
    if (m.viewDependent) {
      const glm::vec3 d = eye - m.positions[v];
      view = slotOf(d, nv);
    }
    m.key[v] = m.normalSlot[v] * std::uint32_t(m.viewSlots) + view;
  }
  // Vertices bucketed by key, in key order (vertices increasing within a key).
  m.order.resize(rows);
  if (m.keys <= std::max<std::size_t>(65536, 4 * std::size_t(rows))) {
    m.bucket.assign(m.keys + 1, 0);
    for (std::uint32_t v = 0; v < rows; ++v) ++m.bucket[m.key[v] + 1];
    for (std::size_t k = 0; k < m.keys; ++k) m.bucket[k + 1] += m.bucket[k];
    for (std::uint32_t v = 0; v < rows; ++v) m.order[m.bucket[m.key[v]]++] = v;
  } else {
    m.sortable.resize(rows);
    for (std::uint32_t v = 0; v < rows; ++v)
      m.sortable[v] = std::uint64_t(m.key[v]) << 32 | std::uint64_t(v);
    std::sort(m.sortable.begin(), m.sortable.end());
    for (std::uint32_t v = 0; v < rows; ++v) m.order[v] = std::uint32_t(m.sortable[v]);
  }
  m.groups.clear();
  for (std::uint32_t i = 0; i < rows;) {
    std::uint32_t j = i + 1;
    while (j < rows && m.key[m.order[j]] == m.key[m.order[i]]) ++j;
    m.groups.push_back({m.key[m.order[i]], i, j});
    i = j;
  }
  // Parts: contiguous group ranges of about equal weight (vertices + the per-entry product, taken
  // as worth 8 vertices).
  const int parts =
      int(std::min<std::size_t>(std::size_t(m.parts), std::max<std::size_t>(1, m.groups.size())));
  std::uint64_t total = 0;
  for (const Impl::Group& g : m.groups) total += (g.end - g.begin) + 8;
  m.partGroup.assign(std::size_t(parts) + 1, m.groups.size());
  m.partGroup[0] = 0;
  {
    std::uint64_t acc = 0;
    int k = 1;
    for (std::size_t g = 0; g < m.groups.size() && k < parts; ++g) {
      acc += (m.groups[g].end - m.groups[g].begin) + 8;
      if (acc * std::uint64_t(parts) >= total * std::uint64_t(k))
        m.partGroup[std::size_t(k++)] = g + 1;
    }
    for (; k < parts; ++k) m.partGroup[std::size_t(k)] = m.groups.size();
  }
  core::parallelFor(m.jobs, parts, [&](int k) { m.runPart(k, rgbOut); });
  s.entries = m.groups.size();
  for (int k = 0; k < parts; ++k) {
    s.visibilityNonZeros += m.part[std::size_t(k)].visNnz;
    s.brdfNonZeros += m.part[std::size_t(k)].brdfNnz;
  }
  s.productMilliseconds = msSince(t1);
  s.milliseconds = s.selectMilliseconds + s.productMilliseconds;
  return s;
}

core::Status TripleRelighter::setProductIsa(WaveletProductIsa isa) {
  if (isa != WaveletProductIsa::kSse2 && !detail::tripleAvx2Kernels())
    return core::Status::invalid("setProductIsa(): this CPU or build has no AVX2");
  impl_->kernels =
      isa == WaveletProductIsa::kSse2 ? &detail::tripleSse2Kernels() : detail::tripleAvx2Kernels();
  return core::Status::ok();
}

WaveletProductIsa TripleRelighter::productIsa() const {
  return impl_->kernels == &detail::tripleSse2Kernels() ? WaveletProductIsa::kSse2
                                                        : WaveletProductIsa::kAvx2Fma;
}

const std::vector<std::uint32_t>& TripleRelighter::selection() const { return impl_->selection; }
int TripleRelighter::threads() const { return impl_->parts; }
std::uint32_t TripleRelighter::rows() const { return impl_->vis.rows; }

}  // namespace penumbra::runtime
