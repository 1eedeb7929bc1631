// `penumbra-bake export-gltf`: a pack's meshes and SH PRT transfer (Sloan, Kautz & Snyder 2002) as
// a binary glTF 2.0 file (Khronos glTF 2.0 specification, §3.7.2.1: application-specific vertex
// attributes start with an underscore), optionally with COLOR_0 relit under an environment map.
// Layout of the transfer attributes: docs/EXPORTS.md.
#include "cli_common.h"

#include <penumbra/bake/env_loader.h>
#include <penumbra/core/environment_lighting.h>
#include <penumbra/core/rotation.h>
#include <penumbra/runtime/lighting.h>
#include <penumbra/runtime/pack.h>
#include <penumbra/runtime/prt_scene.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace penumbra::cli {
namespace {

// glTF 2.0 numbers (specification §3.6.2 and §4.4).
constexpr int kFloat = 5126;
constexpr int kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;
constexpr int kTriangles = 4;
constexpr std::uint32_t kGlbMagic = 0x46546C67;     // "glTF"
constexpr std::uint32_t kChunkJson = 0x4E4F534A;    // "JSON"
constexpr std::uint32_t kChunkBin = 0x004E4942;     // "BIN\0"
constexpr const char* kTransferPrefix = "_PRT_SH";  // + 0, 1, …: VEC4 float each

struct ExportArgs {
  std::string pack;
  std::string output;
  std::string env;
  std::string layout = "auto";
  std::string window = "none";
  double rotateYDeg = 0;
  double colorScale = 1;
  std::vector<CLI::Option*> envOnly;
};

// The binary chunk and the accessors into it, built together so offsets and counts agree.
class GlbBuilder {
 public:
  // A tightly packed accessor of `count` elements of `components` floats or uint32s; bufferViews
  // start on 4-byte boundaries (§3.6.2.4: vertex attribute data is 4-byte aligned).
  int addFloats(const float* data, std::size_t count, const char* type, int components, int target,
                bool bounds) {
    nlohmann::json a = {{"bufferView", addView(data, count * components * 4, target)},
                        {"componentType", kFloat},
                        {"count", count},
                        {"type", type}};
    if (bounds) {
      std::vector<float> lo(components, std::numeric_limits<float>::max()),
          hi(components, std::numeric_limits<float>::lowest());
      for (std::size_t i = 0; i < count; ++i)
        for (int c = 0; c < components; ++c) {
          lo[c] = std::min(lo[c], data[i * components + c]);
          hi[c] = std::max(hi[c], data[i * components + c]);
        }
      a["min"] = lo;
      a["max"] = hi;
    }
    accessors_.push_back(a);
    return int(accessors_.size()) - 1;
  }
  int addIndices(const std::uint32_t* data, std::size_t count) {
    accessors_.push_back({{"bufferView", addView(data, count * 4, kElementArrayBuffer)},
                          {"componentType", kUnsignedInt},
                          {"count", count},
                          {"type", "SCALAR"}});
    return int(accessors_.size()) - 1;
  }

  // The GLB container (§4.4): 12-byte header, the JSON chunk padded with spaces, the binary chunk
  // padded with zeros, each chunk a multiple of 4 bytes.
  std::string finish(nlohmann::json doc) {
    doc["accessors"] = accessors_;
    doc["bufferViews"] = views_;
    doc["buffers"] = nlohmann::json::array({{{"byteLength", bin_.size()}}});
    std::string json = doc.dump();
    json.resize((json.size() + 3) & ~std::size_t(3), ' ');
    std::string bin = bin_;
    bin.resize((bin.size() + 3) & ~std::size_t(3), '\0');
    std::string out;
    auto u32 = [&out](std::uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
    u32(kGlbMagic);
    u32(2);
    u32(std::uint32_t(12 + 8 + json.size() + 8 + bin.size()));
    u32(std::uint32_t(json.size()));
    u32(kChunkJson);
    out += json;
    u32(std::uint32_t(bin.size()));
    u32(kChunkBin);
    out += bin;
    return out;
  }

 private:
  int addView(const void* data, std::size_t bytes, int target) {
    bin_.resize((bin_.size() + 3) & ~std::size_t(3), '\0');
    views_.push_back(
        {{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", bytes}, {"target", target}});
    bin_.append(static_cast<const char*>(data), bytes);
    return int(views_.size()) - 1;
  }

  std::string bin_;
  nlohmann::json accessors_ = nlohmann::json::array();
  nlohmann::json views_ = nlohmann::json::array();
};

bool isIdentity(const double* m) {
  for (int i = 0; i < 16; ++i)
    if (m[i] != (i % 5 == 0 ? 1.0 : 0.0)) return false;
  return true;
}

// The relit exit radiance of every SH object of the pack under `args.env`, by the routines
// `penumbra-bake relight` uses (core::computeEnvironmentLighting, Lighting, PrtScene::relight),
// keyed by object name.
core::Expected<std::map<std::string, std::vector<glm::vec3>>> relightAll(
    const ExportArgs& args, const runtime::PackView& view) {
  bake::EnvLoadOptions envOptions;
  if (!bake::parseEnvLayout(args.layout, &envOptions.layout))
    return core::Status::usage("unknown --layout '" + args.layout + "'");
  core::ShWindow window = core::ShWindow::kNone;
  if (!core::parseShWindow(args.window, &window))
    return core::Status::usage("--window '" + args.window +
                               "' is not one of none, hann, lanczos, auto");
  core::Expected<runtime::PrtScene> scene = runtime::PrtScene::fromPack(view);
  if (!scene)
    return core::Status::usage(args.pack + " holds no SH PRT object to relight with --env (" +
                               scene.status().message() + ")");
  core::Expected<core::EnvironmentMap> env = bake::loadEnvironment(args.env, envOptions, nullptr);
  if (!env) return env.status();
  core::EnvironmentLightingSettings ls;
  ls.order = scene->maxOrder();
  ls.window = window;
  ls.cubeFaceSize = 8;  // SH only: the cube is not used
  core::Expected<core::EnvironmentLighting> lit = core::computeEnvironmentLighting(*env, ls);
  if (!lit) return lit.status();
  core::Expected<runtime::Lighting> lighting = runtime::Lighting::Builder()
                                                   .radiance(ls.order, lit->windowed)
                                                   .rotation(core::rotationAboutY(args.rotateYDeg))
                                                   .build();
  if (!lighting) return lighting.status();
  std::map<std::string, std::vector<glm::vec3>> out;
  std::vector<glm::vec3> coeffs;
  for (std::size_t i = 0; i < scene->objectCount(); ++i) {
    const runtime::PrtObject& o = scene->object(i);
    // Transfer was baked in world space at the pack's pose: no per-object rotation.
    lighting->inObjectFrame(glm::dmat3(1.0), o.order, &coeffs);
    scene->relight(i, coeffs, &out[o.name]);
  }
  return out;
}

nlohmann::json transferExtras(const runtime::PackObjectInfo& info, std::size_t attributes) {
  nlohmann::json names = nlohmann::json::array();
  for (std::size_t a = 0; a < attributes; ++a) names.push_back(kTransferPrefix + std::to_string(a));
  const bool scaled = !info.albedoInTransfer;
  return {
      {"attributes", names},
      {"order", info.order},
      {"channels", info.channels},
      {"layout",
       "value i = k*channels + c of coefficient k = l(l+1)+m and channel c is component i % 4 of "
       "_PRT_SH<i / 4>; the last attribute is zero-padded"},
      {"basis", "real orthonormal SH, index l(l+1)+m, Condon-Shortley phase (docs/CONVENTIONS.md)"},
      {"frame",
       "world (glTF: right-handed, +Y up) at this node's pose: light with world-frame radiance "
       "SH, not turned by the node transform"},
      {"quantity",
       "exit radiance B_c = output_scale_c * sum_k L_{k,c} T_{k,c} with L the radiance SH (no "
       "1/pi); T includes albedo/pi, the cosine and visibility"},
      {"albedo_in_transfer", info.albedoInTransfer},
      {"output_scale", scaled ? nlohmann::json{info.albedo[0], info.albedo[1], info.albedo[2]}
                              : nlohmann::json{1.0, 1.0, 1.0}},
      {"source_storage", info.storage == runtime::TransferStorage::kFloat16
                             ? "float16 (widened exactly)"
                             : "float32"}};
}

int runExportGltf(const ExportArgs& args) {
  if (args.env.empty())
    for (const CLI::Option* o : args.envOnly)
      if (o->count())
        return reportFailure(core::Status::usage(o->get_name() + " needs --env (COLOR_0 relit)"));
  if (!(args.colorScale >= 0) || !std::isfinite(args.colorScale))
    return reportFailure(core::Status::usage("--color-scale must be a finite number >= 0"));
  if (core::Status s = checkOutputs({args.pack, args.env}, {{"-o", args.output}}); !s)
    return reportFailure(s);
  core::Expected<runtime::PackFile> file = runtime::PackFile::open(args.pack);
  if (!file) return reportFailure(file.status());
  const runtime::PackView& view = file->view();

  std::map<std::string, std::vector<glm::vec3>> relit;
  if (!args.env.empty()) {
    auto r = relightAll(args, view);
    if (!r) return reportFailure(r.status());
    relit = std::move(*r);
  }

  GlbBuilder glb;
  nlohmann::json nodes = nlohmann::json::array(), meshes = nlohmann::json::array(),
                 materials = nlohmann::json::array(), sceneNodes = nlohmann::json::array();
  std::size_t clamped = 0;
  for (std::size_t i = 0; i < view.objectCount(); ++i) {
    const runtime::PackObjectInfo& info = view.object(i);
    if (info.vertexCount == 0 || info.triangleCount == 0) continue;  // nothing glTF can hold
    const std::size_t n = info.vertexCount;
    nlohmann::json attributes = {
        {"POSITION", glb.addFloats(view.positions(i).data(), n, "VEC3", 3, kArrayBuffer, true)},
        {"NORMAL", glb.addFloats(view.normals(i).data(), n, "VEC3", 3, kArrayBuffer, false)}};
    nlohmann::json meshExtras = nlohmann::json::object();
    if (info.hasTransfer()) {
      // The row of order²·channels values, cut into zero-padded VEC4s (glTF has no wider type).
      const std::size_t row = info.transferRowSize(), count = (row + 3) / 4;
      std::vector<float> t(info.transferValueCount());
      view.copyTransferFloat32(i, t.data(), t.size());
      std::vector<float> v4(n * 4);
      for (std::size_t a = 0; a < count; ++a) {
        std::fill(v4.begin(), v4.end(), 0.0f);
        for (std::size_t v = 0; v < n; ++v)
          for (std::size_t c = 0; c < 4 && 4 * a + c < row; ++c)
            v4[4 * v + c] = t[v * row + 4 * a + c];
        attributes[kTransferPrefix + std::to_string(a)] =
            glb.addFloats(v4.data(), n, "VEC4", 4, kArrayBuffer, false);
      }
      meshExtras["penumbra_prt"] = transferExtras(info, count);
    }
    if (auto it = relit.find(std::string(info.name)); it != relit.end()) {
      // COLOR_0 is a [0, 1] linear multiplier (the validator's ACCESSOR_NON_CLAMPED): scaled and
      // clamped, the count of clamped components reported.
      std::vector<float> rgb(n * 3);
      for (std::size_t v = 0; v < n; ++v)
        for (int c = 0; c < 3; ++c) {
          const float x = float(args.colorScale * it->second[v][c]);
          rgb[3 * v + c] = std::clamp(x, 0.0f, 1.0f);
          clamped += rgb[3 * v + c] != x;
        }
      attributes["COLOR_0"] = glb.addFloats(rgb.data(), n, "VEC3", 3, kArrayBuffer, false);
    }
    const runtime::Span<std::uint32_t> idx = view.indices(i);
    const std::string name(info.name);
    materials.push_back(
        {{"name", name},
         {"pbrMetallicRoughness",
          {{"baseColorFactor", {info.albedo[0], info.albedo[1], info.albedo[2], 1.0}},
           {"metallicFactor", 0.0},
           {"roughnessFactor", 1.0}}}});
    nlohmann::json primitive = {{"attributes", attributes},
                                {"indices", glb.addIndices(idx.data(), idx.size())},
                                {"material", materials.size() - 1},
                                {"mode", kTriangles}};
    nlohmann::json mesh = {{"name", name}, {"primitives", {primitive}}};
    if (!meshExtras.empty()) mesh["extras"] = meshExtras;
    meshes.push_back(mesh);
    nlohmann::json node = {{"name", name}, {"mesh", meshes.size() - 1}};
    if (!isIdentity(info.worldFromObject))
      node["matrix"] = std::vector<double>(info.worldFromObject, info.worldFromObject + 16);
    nodes.push_back(node);
    sceneNodes.push_back(nodes.size() - 1);
  }
  if (meshes.empty())
    return reportFailure(core::Status::invalid(args.pack + ": no object with triangles to export"));

  nlohmann::json penumbra = {{"pack", std::filesystem::path(args.pack).filename().string()},
                             {"docs", "docs/EXPORTS.md"}};
  if (!args.env.empty())
    penumbra["color_0"] = {
        {"map", std::filesystem::path(args.env).filename().string()},
        {"window", args.window},
        {"rotate_y_deg", args.rotateYDeg},
        {"scale", args.colorScale},
        {"quantity",
         "min(1, max(0, scale * B)): linear exit radiance B as penumbra-bake relight computes it"},
        {"clamped_components", clamped}};
  nlohmann::json doc = {{"asset",
                         {{"version", "2.0"},
                          {"generator", "penumbra-bake " PENUMBRA_VERSION},
                          {"extras", {{"penumbra", penumbra}}}}},
                        {"scene", 0},
                        {"scenes", {{{"nodes", sceneNodes}}}},
                        {"nodes", nodes},
                        {"meshes", meshes},
                        {"materials", materials}};
  // "-": the GLB on stdout; a file goes through writeFileAtomic.
  if (core::Status s = writeText(args.output, glb.finish(std::move(doc))); !s)
    return reportFailure(s);
  return 0;
}

}  // namespace

Command registerExportGltf(CLI::App& root) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* app = root.add_subcommand(
      "export-gltf",
      "Write a pack's meshes and SH transfer as binary glTF (_PRT_SH0... attributes)");
  app->add_option("PACK", args->pack, "a .pnb pack")->required();
  app->add_option("-o,--output", args->output, "the .glb file to write (\"-\": stdout)")
      ->required();
  app->add_option("--env", args->env, "also write COLOR_0 relit under this map (EXR, .hdr, faces)");
  args->envOnly.push_back(
      app->add_option("--layout", args->layout, "--env: auto|equirect|hcross|vcross|probe|faces"));
  args->envOnly.push_back(
      app->add_option("--window", args->window, "--env: none (default), hann, lanczos or auto"));
  args->envOnly.push_back(
      app->add_option("--rotate-y", args->rotateYDeg, "--env: rotate the map about +Y by DEG"));
  args->envOnly.push_back(app->add_option("--color-scale", args->colorScale,
                                          "--env: COLOR_0 = clamp(scale * radiance, 0, 1)"));
  return {app, [args] { return runExportGltf(*args); }};
}

}  // namespace penumbra::cli
