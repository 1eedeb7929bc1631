// PackView's accessors (penumbra/runtime/pack.h): spans into the validated buffer (geometry,
// texture coordinates and images), the transfer widened from IEEE binary16 on request, and copies
// of the wavelet transport and of the environment lighting.
#include <penumbra/runtime/pack.h>

#include <cstring>

#include "runtime/pack_layout.h"

namespace penumbra::runtime {

std::optional<std::size_t> PackView::findObject(std::string_view name) const {
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    if (objects_[i].info.name == name) return i;
  }
  return std::nullopt;
}

Span<float> PackView::positions(std::size_t i) const {
  return {at(i).positions, std::size_t{at(i).info.vertexCount} * 3};
}

Span<float> PackView::normals(std::size_t i) const {
  return {at(i).normals, std::size_t{at(i).info.vertexCount} * 3};
}

Span<std::uint32_t> PackView::indices(std::size_t i) const {
  return {at(i).indices, std::size_t{at(i).info.triangleCount} * 3};
}

Span<float> PackView::transferFloat32(std::size_t i) const {
  const Object& o = at(i);
  if (!o.transfer || o.info.storage != TransferStorage::kFloat32) return {};
  return {static_cast<const float*>(o.transfer), o.info.transferValueCount()};
}

Span<std::uint16_t> PackView::transferFloat16Bits(std::size_t i) const {
  const Object& o = at(i);
  if (!o.transfer || o.info.storage != TransferStorage::kFloat16) return {};
  return {static_cast<const std::uint16_t*>(o.transfer), o.info.transferValueCount()};
}

void PackView::copyTransferFloat32(std::size_t i, float* out, std::size_t outCount) const {
  const Object& o = at(i);
  const std::size_t n = o.info.transferValueCount();
  assert(outCount == n && "PackView::copyTransferFloat32(): buffer size != transferValueCount()");
  (void)outCount;
  if (n == 0) return;
  assert(out && "PackView::copyTransferFloat32(): null buffer");
  if (o.info.storage == TransferStorage::kFloat32) {
    std::memcpy(out, o.transfer, n * sizeof(float));
  } else {
    const std::uint16_t* h = static_cast<const std::uint16_t*>(o.transfer);
    for (std::size_t k = 0; k < n; ++k) out[k] = pack::halfToFloat(h[k]);
  }
}

Span<float> PackView::texcoords(std::size_t i) const {
  const Object& o = at(i);
  if (!o.info.hasTexture) return {};
  return {o.texcoords, std::size_t{o.info.vertexCount} * 2};
}

PackImage PackView::baseColorImage(std::size_t i) const {
  const Object& o = at(i);
  return o.info.hasTexture ? o.image : PackImage{};
}

PackView::WaveletArrays PackView::waveletArrays(std::size_t i) const {
  const Object& o = at(i);
  WaveletArrays a;
  if (!o.info.hasWavelet) return a;
  const PackWaveletInfo& w = o.wavelet;
  const auto n = [](std::uint64_t v) { return static_cast<std::size_t>(v); };
  a.lightRunBegin = {reinterpret_cast<const std::uint64_t*>(o.wv[0]), n(w.lights + 1)};
  a.runBlock = {reinterpret_cast<const std::uint32_t*>(o.wv[1]), n(w.runs)};
  if (w.quantized) a.runScale = {reinterpret_cast<const float*>(o.wv[2]), n(w.runs)};
  a.runNnzBegin = {reinterpret_cast<const std::uint64_t*>(o.wv[3]), n(w.runs + 1)};
  a.rowInBlock = {o.wv[4], n(w.nonZeros)};
  if (w.quantized) {
    a.qvalue = {reinterpret_cast<const std::int8_t*>(o.wv[5]), n(w.nonZeros)};
  } else {
    a.fvalue = {reinterpret_cast<const float*>(o.wv[5]), n(w.nonZeros)};
  }
  a.columnNorm = {reinterpret_cast<const float*>(o.wv[6]), n(w.lights)};
  a.albedo = {reinterpret_cast<const float*>(o.wv[7]), n(std::uint64_t{w.rows} * 3)};
  return a;
}

core::WaveletTransport PackView::copyWaveletTransport(std::size_t i) const {
  core::WaveletTransport t;
  const Object& o = at(i);
  if (!o.info.hasWavelet) return t;
  const WaveletArrays a = waveletArrays(i);
  t.faceSize = static_cast<int>(o.wavelet.faceSize);
  t.rows = o.wavelet.rows;
  t.quantized = o.wavelet.quantized;
  t.bits = o.wavelet.quantized ? static_cast<int>(o.wavelet.bits) : 8;
  t.lightRunBegin.assign(a.lightRunBegin.begin(), a.lightRunBegin.end());
  t.runBlock.assign(a.runBlock.begin(), a.runBlock.end());
  t.runScale.assign(a.runScale.begin(), a.runScale.end());
  t.runNnzBegin.assign(a.runNnzBegin.begin(), a.runNnzBegin.end());
  t.rowInBlock.assign(a.rowInBlock.begin(), a.rowInBlock.end());
  t.qvalue.assign(a.qvalue.begin(), a.qvalue.end());
  t.fvalue.assign(a.fvalue.begin(), a.fvalue.end());
  t.columnNorm.assign(a.columnNorm.begin(), a.columnNorm.end());
  t.albedo.assign(a.albedo.begin(), a.albedo.end());
  return t;
}

core::EnvironmentLighting PackView::environment() const {
  core::EnvironmentLighting l;
  if (!environment_) return l;
  const Environment& e = *environment_;
  const auto coefficients = [](const unsigned char* p, std::size_t count) {
    std::vector<glm::dvec3> v(count);
    static_assert(sizeof(glm::dvec3) == pack::kShCoefficientBytes, "dvec3 is three doubles");
    std::memcpy(v.data(), p, count * sizeof(glm::dvec3));
    return v;
  };
  const std::size_t n = static_cast<std::size_t>(e.order);
  l.name = std::string(e.name);
  l.source = std::string(e.source);
  l.order = e.order;
  l.radiance = coefficients(
      e.radiance, std::size_t{pack::kEnvironmentRadianceOrder} * pack::kEnvironmentRadianceOrder);
  l.windowed = coefficients(e.windowed, n * n);
  l.window.mode = e.mode;
  l.window.shape = e.shape;
  l.window.width = e.width;
  l.window.minIrradiance = e.minIrradiance;
  l.window.factors.resize(n);
  std::memcpy(l.window.factors.data(), e.factors, n * sizeof(double));
  l.totalEnergy = e.totalEnergy;
  l.cube.kind = core::EnvironmentMap::Kind::kCube;
  l.cube.source = l.source;
  const std::size_t faceFloats = std::size_t(e.faceSize) * std::size_t(e.faceSize) * 3;
  for (std::size_t f = 0; f < 6; ++f) {
    l.cube.faces[f] = core::ImageRgb(e.faceSize, e.faceSize);
    std::memcpy(l.cube.faces[f].rgb.data(), e.cube + f * faceFloats * sizeof(float),
                faceFloats * sizeof(float));
  }
  return l;
}

}  // namespace penumbra::runtime
