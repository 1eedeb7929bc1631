// PathChooserConfig::waveletDevice: the wavelet cost is the configured device's fixed cost plus its
// per-non-zero cost times the non-zeros of the k terms, summed here from the object's own table;
// the decision's wavelet candidate is costed on that device; bad GPU costs are refused.
#include <penumbra/core/environment.h>
#include <penumbra/runtime/lighting_spectrum.h>
#include <penumbra/runtime/path_choice.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

namespace penumbra {
namespace {

constexpr int kN = 8;

// A dim sky with one very bright texel: wavelets win on error, SH cannot meet a tight budget.
runtime::LightingSpectrum sunSpectrum() {
  core::EnvironmentMap m;
  m.kind = core::EnvironmentMap::Kind::kCube;
  for (int f = 0; f < 6; ++f) {
    m.faces[f] = core::ImageRgb(kN, kN);
    for (int j = 0; j < kN; ++j)
      for (int i = 0; i < kN; ++i) m.faces[f].set(i, j, glm::vec3(0.05f));
  }
  m.faces[2].set(3, 2, glm::vec3(5000.0f));
  runtime::LightingSpectrumOptions o;
  o.waveletFaceSize = kN;
  o.threads = 1;
  auto s = runtime::LightingSpectrum::compute(m, o);
  EXPECT_TRUE(s) << s.status().message();
  return std::move(s.value());
}

runtime::WaveletObjectInfo heroInfo() {
  runtime::WaveletObjectInfo info;
  info.faceSize = kN;
  info.rows = 50000;
  const std::size_t lights = 6 * kN * kN;
  info.lightNonZeros.resize(lights);
  for (std::size_t j = 0; j < lights; ++j) info.lightNonZeros[j] = 2000 + 37 * std::uint32_t(j);
  info.columnNorm.assign(lights, 1.0f);
  info.density = 0.1;
  return info;
}

runtime::PathChooser chooser(const runtime::PathChooserConfig& c) {
  auto b = runtime::PathChooser::Builder().config(c).build();
  EXPECT_TRUE(b) << b.status().message();
  return std::move(b.value());
}

TEST(PathChooserDevice, CostIsTheConfiguredDevicesModel) {
  const runtime::LightingSpectrum s = sunSpectrum();
  const runtime::WaveletObjectInfo info = heroInfo();
  runtime::ObjectCapabilities obj;
  obj.maxShOrder = 3;
  obj.vertices = info.rows;
  obj.wavelet = &info;
  runtime::PathChooserConfig cpu;
  cpu.waveletMsPerMillionNonZeros = 4.0;
  cpu.waveletFixedMs = 0.3;
  cpu.waveletGpuMsPerMillionNonZeros = 0.25;
  cpu.waveletGpuFixedMs = 0.02;
  runtime::PathChooserConfig gpu = cpu;
  gpu.waveletDevice = runtime::WaveletProductDevice::kGpu;
  EXPECT_STREQ(runtime::waveletProductDeviceName(gpu.waveletDevice), "gpu");
  EXPECT_STREQ(runtime::waveletProductDeviceName(cpu.waveletDevice), "cpu");
  const runtime::PathChooser onCpu = chooser(cpu), onGpu = chooser(gpu);
  for (std::size_t k : {1u, 10u, 100u}) {
    runtime::PathState a, b;
    const double cpuMs = onCpu.waveletCostMs(obj, s, k, &a);
    const double gpuMs = onGpu.waveletCostMs(obj, s, k, &b);
    // The k-term prefix's non-zeros are the same for both; recover them from the CPU cost and
    // check they are those of at most k distinct lights of the table (the prefix stops at the
    // lighting's last non-zero coefficient).
    const double nnz = (cpuMs - 0.3) / 4.0 * 1e6;
    std::vector<std::uint32_t> sorted = info.lightNonZeros;
    std::sort(sorted.begin(), sorted.end());
    const double hi = std::accumulate(sorted.end() - long(k), sorted.end(), 0.0);
    EXPECT_GE(nnz, double(sorted.front()) - 0.5) << k;
    EXPECT_LE(nnz, hi + 0.5) << k;
    EXPECT_NEAR(gpuMs, 0.02 + 0.25 * nnz * 1e-6, 1e-9) << k;
  }
}

TEST(PathChooserDevice, TheDecisionCarriesTheDevicesCost) {
  const runtime::LightingSpectrum s = sunSpectrum();
  const runtime::WaveletObjectInfo info = heroInfo();
  runtime::ObjectCapabilities obj;
  obj.maxShOrder = 3;
  obj.vertices = info.rows;
  obj.wavelet = &info;
  runtime::PathChooserConfig cpu;
  cpu.switchFrames = 1;
  cpu.errorBudget = 0.02;
  cpu.waveletMsPerMillionNonZeros = 50.0;  // a CPU far too slow for the wavelet path
  cpu.waveletGpuMsPerMillionNonZeros = 0.01;
  runtime::PathChooserConfig gpu = cpu;
  gpu.waveletDevice = runtime::WaveletProductDevice::kGpu;
  runtime::PathState a, b;
  const runtime::Decision dc = chooser(cpu).choose(obj, 400, s, &a);
  const runtime::Decision dg = chooser(gpu).choose(obj, 400, s, &b);
  std::printf("cpu: %s\ngpu: %s\n", dc.reason.c_str(), dg.reason.c_str());
  EXPECT_LT(dg.waveletCandidateCostMs, dc.waveletCandidateCostMs);
  EXPECT_EQ(dg.path, runtime::LightingPath::kWavelet);
}

TEST(PathChooserDevice, RefusesBadGpuCosts) {
  for (double bad : {-1.0, std::nan("")}) {
    runtime::PathChooserConfig c;
    c.waveletGpuMsPerMillionNonZeros = bad;
    EXPECT_FALSE(runtime::PathChooser::Builder().config(c).build());
    c = runtime::PathChooserConfig();
    c.waveletGpuFixedMs = bad;
    EXPECT_FALSE(runtime::PathChooser::Builder().config(c).build());
  }
}

}  // namespace
}  // namespace penumbra
