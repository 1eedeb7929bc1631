// `penumbra-bake relight`: per-vertex exit radiance of a baked pack under an environment map,
// evaluated on the CPU (B = Σ L_i T_i, Sloan, Kautz & Snyder 2002) — the reference the GL path is
// tested against, and a tool for pipelines. CSV rows: object,index,x,y,z,r,g,b (linear radiance;
// x, y, z the stored object-space position).
#include "cli_common.h"

#include <penumbra/bake/atomic_file.h>
#include <penumbra/bake/env_loader.h>
#include <penumbra/core/sh_projection.h>
#include <penumbra/runtime/lighting.h>
#include <penumbra/runtime/pack.h>
#include <penumbra/runtime/prt_scene.h>

#include <glm/gtc/constants.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

namespace penumbra::cli {
namespace {

struct RelightArgs {
  std::string pack;
  std::string env;
  std::string layout = "auto";
  double rotateYDeg = 0;
  std::string output;
};

glm::dmat3 rotationY(double deg) {
  const double a = deg * glm::pi<double>() / 180.0;
  const double c = std::cos(a), s = std::sin(a);
  return glm::dmat3(glm::dvec3(c, 0, -s), glm::dvec3(0, 1, 0), glm::dvec3(s, 0, c));
}

void appendNumber(std::string* out, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  *out += buf;
}

int runRelight(const RelightArgs& args) {
  bake::EnvLoadOptions envOptions;
  if (!bake::parseEnvLayout(args.layout, &envOptions.layout))
    return reportFailure(core::Status::usage("unknown --layout '" + args.layout + "'"));
  core::Expected<runtime::PackFile> file = runtime::PackFile::open(args.pack);
  if (!file) return reportFailure(file.status());
  core::Expected<runtime::PrtScene> scene = runtime::PrtScene::fromPack(file->view());
  if (!scene)
    return reportFailure(core::Status::invalid(args.pack + ": " + scene.status().message()));
  core::Expected<core::EnvironmentMap> env = bake::loadEnvironment(args.env, envOptions, nullptr);
  if (!env) return reportFailure(env.status());

  const int order = scene->maxOrder();
  core::Expected<runtime::Lighting> lighting = runtime::Lighting::Builder()
                                                   .radiance(order, core::projectEnvironment(*env, order))
                                                   .rotation(rotationY(args.rotateYDeg))
                                                   .build();
  if (!lighting) return reportFailure(lighting.status());

  std::string csv = "object,index,x,y,z,r,g,b\n";
  std::vector<glm::vec3> coeffs, colors;
  for (std::size_t i = 0; i < scene->objectCount(); ++i) {
    const runtime::PrtObject& o = scene->object(i);
    // Transfer was baked in world space at the pack's pose: no per-object rotation.
    lighting->inObjectFrame(glm::dmat3(1.0), o.order, &coeffs);
    scene->relight(i, coeffs, &colors);
    for (std::size_t v = 0; v < o.vertexCount(); ++v) {
      csv += o.name;
      csv += ',';
      csv += std::to_string(v);
      for (float x : {o.positions[v].x, o.positions[v].y, o.positions[v].z, colors[v].x,
                      colors[v].y, colors[v].z}) {
        csv += ',';
        appendNumber(&csv, x);
      }
      csv += '\n';
    }
  }
  if (args.output.empty()) {
    std::cout << csv;
    std::cout.flush();
    return std::cout ? 0 : reportFailure(core::Status::io("cannot write to standard output"));
  }
  if (core::Status s = bake::writeFileAtomic(args.output, csv); !s) return reportFailure(s);
  return 0;
}

}  // namespace

Command registerRelight(CLI::App& root) {
  auto args = std::make_shared<RelightArgs>();
  CLI::App* app = root.add_subcommand(
      "relight", "Per-vertex exit radiance of a pack under an environment map, as CSV");
  app->add_option("PACK", args->pack, "a .pnb pack")->required();
  app->add_option("--env", args->env, "environment map (EXR, .hdr, faces)")->required();
  app->add_option("--layout", args->layout, "auto|equirect|hcross|vcross|probe|faces")
      ->capture_default_str();
  app->add_option("--rotate-y", args->rotateYDeg, "rotate the map about +Y by DEG degrees");
  app->add_option("-o,--output", args->output, "write the CSV here instead of stdout");
  return {app, [args] { return runRelight(*args); }};
}

}  // namespace penumbra::cli
