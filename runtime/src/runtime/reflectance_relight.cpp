// Reflectance-field relighting, 2D and 4D (runtime/reflectance_relight.h): the pack's objects, the
// separable lighting transform, and the per-slice products through WaveletRelighter.
#include <penumbra/core/haar2d.h>
#include <penumbra/runtime/pack.h>
#include <penumbra/runtime/reflectance_relight.h>
#include <penumbra/runtime/wavelet_relight.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

namespace penumbra::runtime {
namespace {

// "NAME.s12" → (NAME, 12); "NAME" → (NAME, -1).
std::pair<std::string, long> splitSlice(std::string_view base) {
  const std::size_t dot = base.rfind(".s");
  if (dot == std::string_view::npos || dot + 2 >= base.size() || dot == 0)
    return {std::string(base), -1};
  long k = 0;
  for (std::size_t i = dot + 2; i < base.size(); ++i) {
    if (base[i] < '0' || base[i] > '9' || k > 1000) return {std::string(base), -1};
    k = k * 10 + (base[i] - '0');
  }
  return {std::string(base.substr(0, dot)), k};
}

// P when count = P² for a power of two P in 1..16 (the cell grids a field may have), else 0.
int cellsPerSide(std::size_t count) {
  for (int p = 1; p <= 16; p *= 2)
    if (std::size_t(p) * std::size_t(p) == count) return p;
  return 0;
}

}  // namespace

core::Expected<ReflectanceFieldObjects> findReflectanceField(const PackView& pack) {
  ReflectanceFieldObjects out;
  std::map<long, std::array<long, 3>> slices;  // slice (−1 for 2D) → object per channel
  for (std::size_t i = 0; i < pack.objectCount(); ++i) {
    const std::string_view name = pack.object(i).name;
    const PackWaveletInfo* w = pack.wavelet(i);
    if (!w || w->rowKind != WaveletRows::kPixels)
      return core::Status::invalid(
          "object '" + std::string(name) +
          "' is not a per-pixel wavelet transport: not a reflectance field");
    const int c = name.size() > 2 && name[name.size() - 2] == '.'
                      ? std::string_view("rgb").find(name.back())
                      : -1;
    if (c < 0)
      return core::Status::invalid("object '" + std::string(name) +
                                   "' is not named NAME.r, .g or .b: not a reflectance field");
    auto [base, slice] = splitSlice(name.substr(0, name.size() - 2));
    if (out.name.empty()) {
      out.name = base;
      out.faceSize = int(w->faceSize);
      out.width = int(w->width);
      out.height = int(w->height);
    }
    if (base != out.name)
      return core::Status::invalid("objects of two fields ('" + out.name + "', '" + base +
                                   "') in one pack");
    if (int(w->faceSize) != out.faceSize || int(w->width) != out.width ||
        int(w->height) != out.height)
      return core::Status::invalid("object '" + std::string(name) +
                                   "' differs from the others in face size or view");
    auto& slot = slices.try_emplace(slice, std::array<long, 3>{-1, -1, -1}).first->second;
    slot[std::size_t(c)] = long(i);
  }
  if (slices.empty()) return core::Status::invalid("the pack holds no reflectance field");
  const bool flat = slices.count(-1) > 0;
  if (flat && slices.size() > 1)
    return core::Status::invalid("field '" + out.name + "' mixes 2D (NAME.c) and 4D (NAME.s<k>.c)");
  const std::size_t count = slices.size();
  const int p = cellsPerSide(count);
  if (!flat && p == 0)
    return core::Status::invalid("field '" + out.name + "' has " + std::to_string(count) +
                                 " slices; a 4D field has P² for P a power of two in 1..16");
  out.cells = flat ? 1 : p;
  long expect = flat ? -1 : 0;
  for (const auto& [s, objs] : slices) {
    if (s != expect)
      return core::Status::invalid("field '" + out.name + "' lacks slice " +
                                   std::to_string(expect));
    ++expect;
    for (int c = 0; c < 3; ++c)
      if (objs[std::size_t(c)] < 0)
        return core::Status::invalid("field '" + out.name + "' slice " + std::to_string(s) +
                                     " lacks channel " + "rgb"[c]);
    out.slices.push_back({std::size_t(objs[0]), std::size_t(objs[1]), std::size_t(objs[2])});
  }
  return out;
}

std::vector<std::array<core::WaveletTransportView, 3>> reflectanceFieldViews(
    const PackView& pack, const ReflectanceFieldObjects& objects) {
  std::vector<std::array<core::WaveletTransportView, 3>> out;
  for (const auto& s : objects.slices)
    out.push_back({waveletTransportView(pack, s[0]), waveletTransportView(pack, s[1]),
                   waveletTransportView(pack, s[2])});
  return out;
}

core::Expected<std::vector<core::CubeWaveletsRgb>> lightFieldWavelets(
    const std::vector<core::EnvironmentMap>& cells, int faceSize) {
  const int p = cellsPerSide(cells.size());
  if (p == 0)
    return core::Status::invalid(
        "a light field needs P² cell maps, P a power of two in 1..16; got " +
        std::to_string(cells.size()));
  std::vector<core::CubeWaveletsRgb> out;
  for (const core::EnvironmentMap& m : cells) {
    if (m.kind != core::EnvironmentMap::Kind::kCube || m.cubeSize() != faceSize)
      return core::Status::invalid("light field cell maps must be cubes of face size " +
                                   std::to_string(faceSize));
    for (const core::ImageRgb& f : m.faces)
      for (float v : f.rgb)
        if (!std::isfinite(v)) return core::Status::invalid("light field has a non-finite texel");
    auto w = core::cubeHaarForwardRgb(m);
    if (!w) return w.status();
    out.push_back(std::move(*w));
  }
  if (p == 1) return out;
  const std::size_t lights = core::cubeWaveletCount(faceSize), cellCount = cells.size();
  std::vector<double> plane(cellCount);
  for (int c = 0; c < 3; ++c)
    for (std::size_t j = 0; j < lights; ++j) {
      auto channel = [c](core::CubeWaveletsRgb& w) -> std::vector<float>& {
        return c == 0 ? w.r : c == 1 ? w.g : w.b;
      };
      for (std::size_t i = 0; i < cellCount; ++i) plane[i] = channel(out[i])[j];
      core::haarForward2d(plane.data(), p);
      for (std::size_t s = 0; s < cellCount; ++s) channel(out[s])[j] = float(plane[s]);
    }
  return out;
}

core::Expected<std::vector<core::EnvironmentMap>> patternLightField(
    const core::EnvironmentMap& cube, const core::ImageRgb& pattern, int cells) {
  if (pattern.width < 1 || pattern.height < 1 ||
      pattern.rgb.size() != std::size_t(pattern.width) * std::size_t(pattern.height) * 3)
    return core::Status::invalid("the light-plane pattern is empty");
  for (float v : pattern.rgb)
    if (!std::isfinite(v) || v < 0)
      return core::Status::invalid("the light-plane pattern holds a negative or non-finite value");
  const std::size_t count = std::size_t(cells) * std::size_t(cells);
  std::vector<double> sum(count * 3, 0.0);
  std::vector<std::size_t> hits(count, 0);
  const auto at = [&](int x, int y, int c) {
    return pattern.rgb[3 * (std::size_t(y) * std::size_t(pattern.width) + std::size_t(x)) + c];
  };
  for (int y = 0; y < pattern.height; ++y)
    for (int x = 0; x < pattern.width; ++x) {
      const int a = int((x + 0.5) / pattern.width * cells);
      const int b = int((y + 0.5) / pattern.height * cells);
      const std::size_t i = std::size_t(b) * std::size_t(cells) + std::size_t(a);
      ++hits[i];
      for (int c = 0; c < 3; ++c) sum[3 * i + c] += at(x, y, c);
    }
  std::vector<core::EnvironmentMap> out(count, cube);
  for (int b = 0; b < cells; ++b)
    for (int a = 0; a < cells; ++a) {
      const std::size_t i = std::size_t(b) * std::size_t(cells) + std::size_t(a);
      float scale[3];
      const int x = std::min(pattern.width - 1, int((a + 0.5) / cells * pattern.width));
      const int y = std::min(pattern.height - 1, int((b + 0.5) / cells * pattern.height));
      for (int c = 0; c < 3; ++c)
        scale[c] = hits[i] ? float(sum[3 * i + c] / double(hits[i])) : at(x, y, c);
      for (core::ImageRgb& face : out[i].faces)
        for (std::size_t t = 0; t < face.texels(); ++t)
          for (int c = 0; c < 3; ++c) face.rgb[3 * t + c] *= scale[c];
    }
  return out;
}

core::Status relightReflectanceField(
    const std::vector<std::array<core::WaveletTransportView, 3>>& slices,
    const std::vector<core::CubeWaveletsRgb>& lighting, float* rgbOut, core::JobSystem* jobs) {
  if (slices.empty() || slices.size() != lighting.size())
    return core::Status::invalid("reflectance relighting: " + std::to_string(slices.size()) +
                                 " slices for " + std::to_string(lighting.size()) + " lightings");
  const std::uint32_t rows = slices[0][0].rows;
  const int n = slices[0][0].faceSize;
  for (const auto& s : slices)
    for (const core::WaveletTransportView& t : s)
      if (t.rows != rows || t.faceSize != n)
        return core::Status::invalid("reflectance relighting: slices differ in rows or face size");
  std::fill(rgbOut, rgbOut + std::size_t(rows) * 3, 0.0f);
  std::vector<std::uint32_t> all(core::cubeWaveletCount(n));
  std::iota(all.begin(), all.end(), 0u);
  std::vector<float> rgb(std::size_t(rows) * 3);
  for (std::size_t s = 0; s < slices.size(); ++s)
    for (int c = 0; c < 3; ++c) {
      WaveletRelighter relighter(slices[s][std::size_t(c)], jobs);
      if (core::Status st = relighter.setLightingWavelets(lighting[s]); !st) return st;
      relighter.relightTerms(all, rgb.data());
      for (std::size_t p = 0; p < rows; ++p) rgbOut[3 * p + c] += rgb[3 * p + c];
    }
  return core::Status::ok();
}

}  // namespace penumbra::runtime
