// The environment stage of the .pnb reader (docs/PACK_FORMAT.md, "Environment lighting (1.2)"): the
// ENVH header bound to its ESHR, ESHW, EWIN and ECUB arrays, their values scanned, then the decoded
// core::EnvironmentLighting checked by the routine the writer runs too (pack_validate.h).
#include <penumbra/core/sh.h>

#include <cmath>
#include <cstring>

#include "runtime/pack_parser.h"
#include "runtime/pack_validate.h"

namespace penumbra::runtime {

// ENVH stores core::ShWindow as u32: the file's numbers are these, whatever the enum becomes.
static_assert(static_cast<int>(core::ShWindow::kNone) == 0 &&
              static_cast<int>(core::ShWindow::kHann) == 1 &&
              static_cast<int>(core::ShWindow::kLanczos) == 2 &&
              static_cast<int>(core::ShWindow::kAuto) == 3);

namespace {

bool isFaceSize(std::uint32_t n) {
  return n >= 1 && n <= pack::kEnvironmentMaxFaceSize && (n & (n - 1)) == 0;
}

double readDouble(const unsigned char* p, std::uint64_t k) {
  double v;
  std::memcpy(&v, p + 8 * k, 8);
  return v;
}

}  // namespace

core::Status PackParser::parseEnvironment(PackView& view) {
  if (envChunk_ == SIZE_MAX) return core::Status::ok();
  const std::uint64_t h = chunks_[envChunk_].offset;
  std::string who = "the environment lighting";
  const std::uint32_t layout = u32(h + pack::kEnvhLayout);
  if (layout != pack::kEnvhLayoutVersion) {
    return fail(who + " has layout version " + std::to_string(layout) + ", expected " +
                std::to_string(pack::kEnvhLayoutVersion) + "; file corrupt");
  }
  PackView::Environment env;
  if (core::Status s = readString(h + pack::kEnvhName, true, who, "name", env.name); !s) return s;
  who = "environment '" + std::string(env.name) + "'";
  chunks_[envChunk_].owner = who;
  if (core::Status s = readString(h + pack::kEnvhSource, true, who, "source", env.source); !s) {
    return s;
  }
  const std::uint32_t order = u32(h + pack::kEnvhOrder);
  const std::uint32_t radianceOrder = u32(h + pack::kEnvhRadianceOrder);
  const std::uint32_t mode = u32(h + pack::kEnvhWindowMode);
  const std::uint32_t shape = u32(h + pack::kEnvhWindowShape);
  const std::uint32_t faceSize = u32(h + pack::kEnvhCubeFaceSize);
  std::memcpy(&env.width, d_ + h + pack::kEnvhWindowWidth, 8);
  std::memcpy(&env.minIrradiance, d_ + h + pack::kEnvhMinIrradiance, 8);
  std::memcpy(&env.totalEnergy, d_ + h + pack::kEnvhTotalEnergy, 8);
  if (order < 1 || order > std::uint32_t{core::kMaxShOrder}) {
    return fail(who + " has SH order " + std::to_string(order) + ", outside 1..8; file corrupt");
  }
  if (radianceOrder != pack::kEnvironmentRadianceOrder) {
    return fail(who + " has radiance SH of order " + std::to_string(radianceOrder) +
                ", expected 8; file corrupt");
  }
  // core::ShWindow: kNone, kHann, kLanczos, kAuto; a shape is what kAuto resolved to, never kAuto.
  if (mode > static_cast<std::uint32_t>(core::ShWindow::kAuto) ||
      shape >= static_cast<std::uint32_t>(core::ShWindow::kAuto)) {
    return fail(who + " has window mode " + std::to_string(mode) + " and shape " +
                std::to_string(shape) + " (expected mode 0..3, shape 0..2); file corrupt");
  }
  if (!isFaceSize(faceSize)) {
    return fail(who + " has cube face size " + std::to_string(faceSize) +
                ", not a power of two in 1..1024; file corrupt");
  }
  if (!std::isfinite(env.width) || env.width < 0 || !std::isfinite(env.minIrradiance)) {
    return fail(who + " has a window width or minimum irradiance that is not finite (or a " +
                "negative width); file corrupt");
  }
  if (!std::isfinite(env.totalEnergy) || env.totalEnergy < 0) {
    return fail(who + " has total energy " + std::to_string(env.totalEnergy) +
                ", expected finite and >= 0; file corrupt");
  }
  env.order = static_cast<int>(order);
  env.mode = static_cast<core::ShWindow>(mode);
  env.shape = static_cast<core::ShWindow>(shape);
  env.faceSize = static_cast<int>(faceSize);
  const std::uint64_t counts[pack::kEnvhArrayCount] = {std::uint64_t{radianceOrder} * radianceOrder,
                                                       std::uint64_t{order} * order, order,
                                                       6ull * faceSize * faceSize};
  const unsigned char** arrays[pack::kEnvhArrayCount] = {&env.radiance, &env.windowed, &env.factors,
                                                         &env.cube};
  for (std::size_t k = 0; k < pack::kEnvhArrayCount; ++k) {
    const std::uint32_t type = pack::kEnvhArrayTypes[k];
    std::size_t ci = 0;
    if (core::Status s = bindChunk(u32(h + pack::kEnvhChunks + 4 * k), type, who, ci); !s) {
      return s;
    }
    if (chunks_[ci].count != counts[k]) {
      return fail(who + ": its " + typeName(type) + " chunk holds " +
                  std::to_string(chunks_[ci].count) + " elements, expected " +
                  std::to_string(counts[k]) + "; file corrupt");
    }
    *arrays[k] = d_ + chunks_[ci].offset;
  }
  for (std::size_t k = pack::kEnvhReserved; k < pack::kEnvhSize; ++k) {
    if (d_[h + k] != 0) return fail(who + " has non-zero reserved header bytes; file corrupt");
  }
  view.environment_ = env;
  return core::Status::ok();
}

core::Status PackParser::checkEnvironmentContents(const PackView& view) {
  if (!view.environment_) return core::Status::ok();
  const PackView::Environment& env = *view.environment_;
  const std::string who = "environment '" + std::string(env.name) + "'";
  const std::uint64_t n = static_cast<std::uint64_t>(env.order);
  for (std::uint64_t k = 0;
       k < 3 * pack::kEnvironmentRadianceOrder * pack::kEnvironmentRadianceOrder; ++k) {
    if (!std::isfinite(readDouble(env.radiance, k))) {
      return fail(who + ": radiance coefficient " + std::to_string(k / 3) +
                  " is not finite; file corrupt");
    }
  }
  for (std::uint64_t k = 0; k < 3 * n * n; ++k) {
    if (!std::isfinite(readDouble(env.windowed, k))) {
      return fail(who + ": windowed coefficient " + std::to_string(k / 3) +
                  " is not finite; file corrupt");
    }
  }
  for (std::uint64_t l = 0; l < n; ++l) {
    const double w = readDouble(env.factors, l);
    if (!(w >= 0.0 && w <= 1.0)) {
      return fail(who + ": window factor of band " + std::to_string(l) + " is " +
                  std::to_string(w) + ", outside [0, 1]; file corrupt");
    }
  }
  const std::uint64_t faceTexels = std::uint64_t(env.faceSize) * std::uint64_t(env.faceSize);
  for (std::uint64_t k = 0; k < 6 * faceTexels * 3; ++k) {
    float v;
    std::memcpy(&v, env.cube + 4 * k, 4);
    if (!std::isfinite(v)) {
      return fail(who + ": cube texel " + std::to_string(k / 3 % faceTexels) + " of face " +
                  std::to_string(k / 3 / faceTexels) + " is not finite; file corrupt");
    }
  }
  // The invariants between the arrays (windowed = radiance × factors, ...), as the writer checked.
  if (core::Status s = pack::validateEnvironment(view.environment()); !s) {
    return fail(s.message() + "; file corrupt");
  }
  return core::Status::ok();
}

namespace pack {

core::Status validateEnvironment(const core::EnvironmentLighting& l) {
  const std::string who = "environment '" + l.name + "'";
  const auto bad = [&](const std::string& what) {
    return core::Status::invalid(who + ": " + what);
  };
  if (l.name.empty() || l.name.find('\0') != std::string::npos) {
    return core::Status::invalid("environment lighting with an empty name or a NUL byte in it");
  }
  if (l.source.empty() || l.source.find('\0') != std::string::npos) {
    return bad("the source is empty or holds a NUL byte");
  }
  const auto mode = static_cast<std::uint32_t>(l.window.mode);
  const auto shape = static_cast<std::uint32_t>(l.window.shape);
  if (mode > static_cast<std::uint32_t>(core::ShWindow::kAuto) ||
      shape >= static_cast<std::uint32_t>(core::ShWindow::kAuto)) {
    return bad("window mode " + std::to_string(mode) + " or shape " + std::to_string(shape) +
               " is not a window (a shape is none, hann or lanczos)");
  }
  if (!std::isfinite(l.window.width) || l.window.width < 0 ||
      !std::isfinite(l.window.minIrradiance)) {
    return bad("window width or minimum irradiance not finite (or a negative width)");
  }
  if (l.cube.kind != core::EnvironmentMap::Kind::kCube)
    return bad("the radiance map is not a cube");
  const int s = l.cube.cubeSize();
  if (s < 1 || s > static_cast<int>(pack::kEnvironmentMaxFaceSize)) {
    return bad("cube face size " + std::to_string(s) + " is not a power of two in 1..1024");
  }
  for (const core::ImageRgb& f : l.cube.faces) {
    if (f.width != s || f.height != s || f.rgb.size() != std::size_t(s) * std::size_t(s) * 3) {
      return bad("cube faces are not " + std::to_string(s) + "×" + std::to_string(s) +
                 " RGB images");
    }
  }
  return core::validateEnvironmentLighting(l);
}

}  // namespace pack

}  // namespace penumbra::runtime
