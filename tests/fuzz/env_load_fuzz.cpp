// libFuzzer entry point for environment-map loading (bake/env): OpenEXR and Radiance .hdr, chosen
// by magic number, every layout auto-detection path, with and without
// replaceNonFinite/clampNegative. The input goes to a scratch file because loadEnvironment takes a
// path.
#include "fuzz_temp_file.h"

#include <penumbra/bake/env_loader.h>

#include <cmath>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = penumbra::fuzz::writeScratch("env", ".img", data, size);
  penumbra::bake::EnvLoadOptions options;
  // The last byte (when there is one) picks the options, so mutations explore both.
  const unsigned flags = size > 0 ? data[size - 1] : 0;
  options.replaceNonFinite = (flags & 1) != 0;
  options.clampNegative = (flags & 2) != 0;
  penumbra::bake::EnvLoadStats stats;
  auto env = penumbra::bake::loadEnvironment(path, options, &stats);
  if (!env) {
    if (env.status().message().empty()) __builtin_trap();
    return 0;
  }
  // With replaceNonFinite every accepted texel is finite; with clampNegative none is negative.
  auto check = [&](const penumbra::core::ImageRgb& img) {
    if (img.rgb.size() != img.texels() * 3) __builtin_trap();
    for (float v : img.rgb) {
      if (!std::isfinite(v)) __builtin_trap();  // non-finite is an error or replaced, never kept
      if (options.clampNegative && v < 0) __builtin_trap();
    }
  };
  if (env->kind == penumbra::core::EnvironmentMap::Kind::kEquirect) {
    check(env->equirect);
  } else {
    for (const auto& f : env->faces) check(f);
  }
  return 0;
}
