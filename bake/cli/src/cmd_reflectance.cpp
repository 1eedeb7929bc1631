// `penumbra-bake reflectance-field`: image-based relighting from a reflectance field (Masselus et
// al. 2003; bake/reflectance_field.h). `capture` ray traces a known scene's basis images (EXR +
// manifest); `import` reads such a directory, builds the per-channel Haar transport and writes it
// as a pack of three per-pixel wavelet objects (NAME.r, NAME.g, NAME.b), and with --env relights
// it into an EXR. With --cells > 1 the capture is a 4D incident light field (rays binned by the
// light-plane cell they cross) and the pack holds one NAME.s<k>.c object per cell wavelet k.
#include "cli_common.h"
#include "depfile.h"

#include <penumbra/bake/env_loader.h>
#include <penumbra/bake/exr_writer.h>
#include <penumbra/bake/hdr_image.h>
#include <penumbra/bake/pack_writer.h>
#include <penumbra/bake/reflectance_field.h>
#include <penumbra/core/environment_lighting.h>
#include <penumbra/runtime/reflectance_relight.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>

namespace penumbra::cli {
namespace {

struct CaptureArgs {
  std::string mesh, view = "eye=0,2,4;target=0,0.5,0;fov=45;size=64x48", basis = "box", output;
  std::string plane = "origin=-2,3,-2;u=4,0,0;v=0,0,4";
  int cube = 16, grid = 4, fineCube = 32, rays = 4, cells = 1, fineCells = 0;
  double overlap = 0.6, kd = 0.8, ks = 0.0, exponent = 32;
};

struct ImportArgs {
  std::string directory, output, env, relit, pattern, name = "field";
  bool rowColumn = false;
  int bits = 8;
  float drop = 0.0f;
};

// "origin=x,y,z;u=x,y,z;v=x,y,z": the light plane of a 4D capture.
core::Expected<bake::LightPlane> parsePlane(const std::string& text) {
  bake::LightPlane p;
  int seen = 0;
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t end = std::min(text.find(';', at), text.size());
    const std::string item = text.substr(at, end - at);
    at = end + 1;
    const std::size_t eq = item.find('=');
    glm::dvec3 v;
    char c1 = 0, c2 = 0;
    std::istringstream in(eq == std::string::npos ? "" : item.substr(eq + 1));
    std::string rest;
    if (eq == std::string::npos || !(in >> v.x >> c1 >> v.y >> c2 >> v.z) || c1 != ',' ||
        c2 != ',' || (in >> rest) || !std::isfinite(v.x + v.y + v.z))
      return core::Status::usage("--plane '" + text + "': expected origin=x,y,z;u=x,y,z;v=x,y,z");
    const std::string key = item.substr(0, eq);
    if (key == "origin")
      p.origin = v, seen |= 1;
    else if (key == "u")
      p.edgeU = v, seen |= 2;
    else if (key == "v")
      p.edgeV = v, seen |= 4;
    else
      return core::Status::usage("--plane: unknown key '" + key + "'");
  }
  if (seen != 7) return core::Status::usage("--plane '" + text + "' needs origin, u and v");
  return p;
}

int runCapture(const CaptureArgs& a) {
  if (!std::filesystem::is_directory(a.output))
    return reportFailure(core::Status::usage("-o " + a.output + " must be an existing directory"));
  auto camera = bake::parseWaveletCamera(a.view);
  if (!camera) return reportFailure(camera.status());
  const int n = a.cube;
  if (n < 1 || n > 64 || (n & (n - 1)) || a.grid < 1 || n % a.grid || a.fineCube % n)
    return reportFailure(core::Status::usage(
        "--cube must be a power of two in 1..64, divisible by --grid, and divide --fine-cube"));
  std::vector<bake::LightBasis> bases;
  if (a.basis == "box")
    bases = bake::patchBases(n, a.grid);
  else if (a.basis == "gaussian")
    bases = bake::gaussianBases(n, a.grid, a.overlap);
  else if (a.basis == "rows-columns")
    bases = bake::rowColumnBases(n, a.grid);
  else
    return reportFailure(
        core::Status::usage("--basis '" + a.basis + "': expected box, gaussian or rows-columns"));
  auto scene = importForBake(a.mesh, 0, {});
  if (!scene) return reportFailure(scene.status());
  bake::WaveletBakeSettings s;
  s.cubeSize = a.fineCube;
  s.raysPerTexel = a.rays;
  bake::WaveletMaterial m;
  m.kd = float(a.kd);
  m.ks = float(a.ks);
  m.exponent = float(a.exponent);
  if (a.cells > 1) {
    // A 4D field: box bases over cells × direction patches, rays traced to the plane.
    const int fine = a.fineCells ? a.fineCells : a.cells;
    if (a.basis != "box")
      return reportFailure(core::Status::usage("--cells > 1 (a 4D field) takes --basis box"));
    auto plane = parsePlane(a.plane);
    if (!plane) return reportFailure(plane.status());
    auto cap = bake::captureLightField(scene->objects, *camera, m, s, *plane, fine, a.cells, n,
                                       bake::lightFieldBases(a.cells, 1, n, a.grid));
    if (!cap) return reportFailure(cap.status());
    if (core::Status st = bake::writeReflectanceField(cap->field, a.output); !st)
      return reportFailure(st);
    return 0;
  }
  auto cap = bake::captureReflectanceField(scene->objects, *camera, m, s, n, bases);
  if (!cap) return reportFailure(cap.status());
  if (core::Status st = bake::writeReflectanceField(cap->field, a.output); !st)
    return reportFailure(st);
  return 0;
}

int runImport(const ImportArgs& a) {
  if (core::Status s =
          checkOutputs({a.directory, a.env, a.pattern}, {{"-o", a.output}, {"--relit", a.relit}});
      !s)
    return reportFailure(s);
  if (!a.relit.empty() && a.env.empty())
    return reportFailure(core::Status::usage("--relit needs --env"));
  if (!a.pattern.empty() && a.relit.empty())
    return reportFailure(core::Status::usage("--pattern needs --env and --relit"));
  bake::ReflectanceImportOptions io;
  io.rowColumn = a.rowColumn;
  auto field = bake::importReflectanceField(a.directory, io);
  if (!field) return reportFailure(field.status());
  core::WaveletBuildOptions bo;
  bo.quantize = a.bits != 0;
  bo.quantization.bits = a.bits == 0 ? 8 : a.bits;
  bo.dropThreshold = a.drop;
  auto t = bake::buildReflectanceTransport(*field, bo);
  if (!t) return reportFailure(t.status());
  bake::PackBuilder pack;
  const char* suffix[3] = {".r", ".g", ".b"};
  for (std::size_t s = 0; s < t->slices.size(); ++s)
    for (int c = 0; c < 3; ++c) {
      bake::PackObject o;
      o.name = a.name + (field->cells > 1 ? ".s" + std::to_string(s) : std::string()) + suffix[c];
      o.hasWavelet = true;
      o.wavelet = t->slices[s][std::size_t(c)];
      o.waveletRows = bake::WaveletRows::kPixels;
      o.imageWidth = std::uint32_t(field->width);
      o.imageHeight = std::uint32_t(field->height);
      if (core::Status st = pack.addObject(std::move(o)); !st) return reportFailure(st);
    }
  nlohmann::json meta = {
      {"tool", "penumbra-bake " PENUMBRA_VERSION},
      {"kind", "reflectance-field"},
      {"quantity",
       "pixel p, channel c (object NAME.c): B = sum_j Ltilde_(j,c) Ttilde_j(p), T(t) = sum_k "
       "I_k(p) w_k(t) dOmega_t / measure_k (docs/REFLECTANCE_FIELDS.md)"},
      {"images", field->measuredImages},
      {"bases", field->bases.size()},
      {"reconstructed_patches", field->reconstructedPatches},
      {"cube_size", field->cubeSize},
      {"cells", field->cells}};
  if (core::Status s = pack.setMetadataJson(meta.dump()); !s) return reportFailure(s);
  if (core::Status s = writePack(pack, a.output); !s) return reportFailure(s);
  if (!a.relit.empty()) {
    auto env = bake::loadEnvironment(a.env, {}, nullptr);
    if (!env) return reportFailure(env.status());
    core::EnvironmentLightingSettings ls;
    ls.cubeFaceSize = core::defaultCubeFaceSize(field->cubeSize);
    auto lighting = core::computeEnvironmentLighting(*env, ls);
    if (!lighting) return reportFailure(lighting.status());
    if (!a.pattern.empty() && field->cells == 1)
      return reportFailure(core::Status::usage("--pattern applies to 4D fields (cells > 1)"));
    const core::EnvironmentMap cube =
        core::lightingCube(lighting->cube, field->cubeSize, glm::dmat3(1.0));
    std::vector<core::EnvironmentMap> cells(t->slices.size(), cube);
    if (!a.pattern.empty()) {
      auto pattern = bake::loadHdrImage(a.pattern);
      if (!pattern) return reportFailure(pattern.status());
      auto light = runtime::patternLightField(cube, *pattern, field->cells);
      if (!light)
        return reportFailure(
            core::Status::invalid("--pattern " + a.pattern + ": " + light.status().message()));
      cells = std::move(*light);
    }
    auto img = bake::relightLightField(*t, cells);
    if (!img) return reportFailure(img.status());
    if (core::Status s = bake::writeExrRgb(a.relit, *img); !s) return reportFailure(s);
  }
  return 0;
}

}  // namespace

Command registerReflectanceField(CLI::App& root) {
  CLI::App* app = root.add_subcommand(
      "reflectance-field", "Reflectance fields: ray-traced capture, import into a relighting pack");
  app->require_subcommand(1);
  auto cap = std::make_shared<CaptureArgs>();
  CLI::App* c = app->add_subcommand("capture", "Ray trace a scene's basis images (EXR + manifest)");
  c->add_option("MESH", cap->mesh, "the scene")->required();
  c->add_option("--view", cap->view, "eye=x,y,z;target=x,y,z;fov=deg;size=WxH")
      ->capture_default_str();
  c->add_option("--basis", cap->basis, "box, gaussian or rows-columns")->capture_default_str();
  c->add_option("--cube", cap->cube, "direction cube face size N of the bases")
      ->capture_default_str();
  c->add_option("--grid", cap->grid, "patches per face side (N/grid texels each)")
      ->capture_default_str();
  c->add_option("--overlap", cap->overlap, "gaussian: sigma over the patch's angular size")
      ->capture_default_str();
  c->add_option("--fine-cube", cap->fineCube, "cube the capture traces, a multiple of --cube")
      ->capture_default_str();
  c->add_option("--rays", cap->rays, "jittered rays per fine texel")->capture_default_str();
  c->add_option("--cells", cap->cells,
                "light-plane cells per side: > 1 captures a 4D incident light field")
      ->capture_default_str();
  c->add_option("--fine-cells", cap->fineCells,
                "cells the capture bins rays in, a multiple of --cells (default --cells)");
  c->add_option("--plane", cap->plane, "4D: the light plane, origin=x,y,z;u=x,y,z;v=x,y,z")
      ->capture_default_str();
  c->add_option("--kd", cap->kd, "diffuse reflectance")->capture_default_str();
  c->add_option("--ks", cap->ks, "Blinn-Phong specular reflectance")->capture_default_str();
  c->add_option("-o,--output", cap->output, "an existing directory")->required();
  auto imp = std::make_shared<ImportArgs>();
  CLI::App* i = app->add_subcommand("import", "Import a field into a relighting pack");
  i->add_option("DIR", imp->directory, "directory with manifest.json and the images")->required();
  i->add_flag("--row-column", imp->rowColumn,
              "the images are each face's rows and columns: reconstruct the patches");
  i->add_option("--bits", imp->bits, "quantization bits 6..8, 0 for float")
      ->check(CLI::IsMember({0, 6, 7, 8}))
      ->capture_default_str();
  i->add_option("--drop", imp->drop, "drop |Haar coefficient| <= this before quantizing");
  i->add_option("--name", imp->name, "object name prefix in the pack")->capture_default_str();
  i->add_option("-o,--output", imp->output, "the .pnb pack ('-': stdout)")->required();
  i->add_option("--env", imp->env, "relight under this environment map");
  i->add_option("--relit", imp->relit, "write the relit image here (linear EXR)");
  i->add_option("--pattern", imp->pattern,
                "4D fields: an image over the light plane multiplying --env");
  return {app, [c, cap, imp] { return c->parsed() ? runCapture(*cap) : runImport(*imp); }};
}

}  // namespace penumbra::cli
