// Scene bake, stage 2: each environment map into env.<name>.pnb, through the one routine the
// runtime's lighting comes from (core::computeEnvironmentLighting: radiance SH, window, radiance
// cube; Ramamoorthi & Hanrahan 2001, Ng, Ramamoorthi & Hanrahan 2003), or SH lighting written by
// Filament's cmgen through core::environmentLightingFromSh.
#include "scene_bake_stages.h"

#include <penumbra/bake/content_hash.h>
#include <penumbra/bake/env_loader.h>
#include <penumbra/bake/input_file.h>
#include <penumbra/bake/pack_writer.h>
#include <penumbra/core/environment_lighting.h>
#include <penumbra/core/sh.h>
#include <penumbra/core/sh_convert.h>

#include <algorithm>
#include <filesystem>

namespace penumbra::bake::detail {

namespace {

// cmgen's sh.txt as lighting of the scene's order (at least): its radiance (core::cmgenShRadiance),
// zero beyond the bands it gives. Unwindowed: cmgen's own window, if any, is in its numbers.
core::Expected<core::EnvironmentLighting> lightingFromCmgenSh(const std::string& path, int order,
                                                              int cubeFaceSize) {
  std::string text;
  if (core::Status s = readInputFile(path, &text, std::uint64_t(1) << 20); !s) return s;
  core::Expected<core::CmgenSh> sh = core::parseCmgenSh(text, path);
  if (!sh) return sh.status();
  const int n = std::max(order, sh->order);
  std::vector<glm::dvec3> radiance = core::cmgenShRadiance(*sh);
  radiance.resize(std::size_t(core::shCount(n)), glm::dvec3(0.0));
  return core::environmentLightingFromSh(n, radiance, cubeFaceSize);
}

}  // namespace

core::Expected<UnitRecord> environmentRecord(BakeContext* c, const SceneEnvironment& env) {
  core::Expected<std::uint64_t> fh = c->hashOf(env.path);
  if (!fh)
    return core::Status::io(c->scene.file + ": environment '" + env.name +
                            "': " + fh.status().message());
  ContentHash h;
  h.field(c->options.toolVersion).field("environment lighting").u64(*fh).field(env.layout);
  if (env.cmgenSh) h.field("cmgen sh");
  h.u64(env.clampNegative ? 1 : 0)
      .u64(std::uint64_t(c->lightingOrder))
      .u64(std::uint64_t(c->lightingCube));
  UnitRecord r;
  r.id = "env." + env.name;
  r.kind = "environment";
  r.file = r.id + ".pnb";
  r.hash = hashHex(h.value());
  r.inputs = {env.path};
  return r;
}

core::Status bakeEnvironmentPack(BakeContext* c, const SceneEnvironment& env,
                                 const std::string& packPath) {
  const std::string& label = c->scene.file;
  const int order = c->lightingOrder, cubeFaceSize = c->lightingCube;
  core::Expected<core::EnvironmentLighting> lighting =
      core::Status::internal("environment lighting not computed");
  if (env.cmgenSh) {
    lighting = lightingFromCmgenSh(env.path, order, cubeFaceSize);
  } else {
    EnvLoadOptions lo;
    if (!parseEnvLayout(env.layout, &lo.layout)) lo.layout = EnvLayout::kAuto;
    lo.clampNegative = env.clampNegative;
    core::Expected<core::EnvironmentMap> map = loadEnvironment(env.path, lo, nullptr);
    if (!map)
      return core::Status(map.status().errorClass(),
                          label + ": environment '" + env.name + "': " + map.status().message());
    core::EnvironmentLightingSettings ls;
    ls.order = order;
    ls.cubeFaceSize = cubeFaceSize;
    ls.threads = c->options.threads;
    lighting = core::computeEnvironmentLighting(*map, ls);
  }
  if (!lighting)
    return core::Status(lighting.status().errorClass(),
                        label + ": environment '" + env.name + "': " + lighting.status().message());
  const int lightingOrder = lighting->order;
  lighting->name = env.name;
  lighting->source = std::filesystem::path(env.path).filename().string();
  PackBuilder pack;
  if (core::Status s = pack.setEnvironment(std::move(*lighting)); !s) return s;
  const json meta = {{"tool", c->options.toolVersion},
                     {"kind", "environment"},
                     {"unit", "env." + env.name},
                     {"source", std::filesystem::path(env.path).filename().string()},
                     {"settings",
                      {{"order", lightingOrder},
                       {"cube", cubeFaceSize},
                       {"window", env.cmgenSh ? "none (cmgen sh.txt)" : "auto"}}}};
  if (core::Status s = pack.setMetadataJson(meta.dump()); !s) return s;
  return pack.write(packPath);
}

}  // namespace penumbra::bake::detail
