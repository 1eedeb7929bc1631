// `penumbra-bake reflectance-field`: image-based relighting from a reflectance field (Masselus et
// al. 2003; bake/reflectance_field.h). `capture` ray traces a known scene's basis images (EXR +
// manifest); `import` reads such a directory, builds the per-channel Haar transport and writes it
// as a pack of three per-pixel wavelet objects (NAME.r, NAME.g, NAME.b), and with --env relights
// it into an EXR.
#include "cli_common.h"
#include "depfile.h"

#include <penumbra/bake/env_loader.h>
#include <penumbra/bake/exr_writer.h>
#include <penumbra/bake/pack_writer.h>
#include <penumbra/bake/reflectance_field.h>
#include <penumbra/core/environment_lighting.h>

#include <filesystem>
#include <memory>

namespace penumbra::cli {
namespace {

struct CaptureArgs {
  std::string mesh, view = "eye=0,2,4;target=0,0.5,0;fov=45;size=64x48", basis = "box", output;
  int cube = 16, grid = 4, fineCube = 32, rays = 4;
  double overlap = 0.6, kd = 0.8, ks = 0.0, exponent = 32;
};

struct ImportArgs {
  std::string directory, output, env, relit, name = "field";
  bool rowColumn = false;
  int bits = 8;
  float drop = 0.0f;
};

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
  auto cap = bake::captureReflectanceField(scene->objects, *camera, m, s, n, bases);
  if (!cap) return reportFailure(cap.status());
  if (core::Status st = bake::writeReflectanceField(cap->field, a.output); !st)
    return reportFailure(st);
  return 0;
}

int runImport(const ImportArgs& a) {
  if (core::Status s = checkOutputs({a.directory, a.env}, {{"-o", a.output}, {"--relit", a.relit}});
      !s)
    return reportFailure(s);
  if (!a.relit.empty() && a.env.empty())
    return reportFailure(core::Status::usage("--relit needs --env"));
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
  for (int c = 0; c < 3; ++c) {
    bake::PackObject o;
    o.name = a.name + suffix[c];
    o.hasWavelet = true;
    o.wavelet = (*t)[std::size_t(c)];
    o.waveletRows = bake::WaveletRows::kPixels;
    o.imageWidth = std::uint32_t(field->width);
    o.imageHeight = std::uint32_t(field->height);
    if (core::Status s = pack.addObject(std::move(o)); !s) return reportFailure(s);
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
      {"cube_size", field->cubeSize}};
  if (core::Status s = pack.setMetadataJson(meta.dump()); !s) return reportFailure(s);
  if (core::Status s = writePack(pack, a.output); !s) return reportFailure(s);
  if (!a.relit.empty()) {
    auto env = bake::loadEnvironment(a.env, {}, nullptr);
    if (!env) return reportFailure(env.status());
    core::EnvironmentLightingSettings ls;
    ls.cubeFaceSize = core::defaultCubeFaceSize(field->cubeSize);
    auto lighting = core::computeEnvironmentLighting(*env, ls);
    if (!lighting) return reportFailure(lighting.status());
    auto img = bake::relightReflectance(*t, field->width, field->height, lighting->cube);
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
  return {app, [c, cap, imp] { return c->parsed() ? runCapture(*cap) : runImport(*imp); }};
}

}  // namespace penumbra::cli
