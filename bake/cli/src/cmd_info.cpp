// `penumbra-bake info`: a pack's metadata and object table as JSON, and optionally the stored
// data of a range of vertices (for pipelines and for tests that check a bake against a reference).
#include "cli_common.h"

#include <penumbra/bake/input_file.h>
#include <penumbra/runtime/pack.h>

#include <memory>
#include <vector>

namespace penumbra::cli {
namespace {

struct InfoArgs {
  std::string pack;
  std::string object;
  std::string vertices;  // "A:B", half-open
};

bool parseRange(const std::string& text, std::size_t* a, std::size_t* b) {
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos) return false;
  try {
    std::size_t used = 0;
    const std::string first = text.substr(0, colon), second = text.substr(colon + 1);
    *a = std::stoull(first, &used);
    if (used != first.size()) return false;
    *b = std::stoull(second, &used);
    if (used != second.size()) return false;
  } catch (const std::exception&) {
    return false;
  }
  return *a <= *b;
}

nlohmann::json vertexJson(const runtime::PackView& pack, std::size_t obj, std::size_t v,
                          const std::vector<float>& transfer) {
  const runtime::PackObjectInfo& info = pack.object(obj);
  const runtime::Span<float> p = pack.positions(obj), n = pack.normals(obj);
  nlohmann::json j = {{"index", v},
                      {"position", {p[3 * v], p[3 * v + 1], p[3 * v + 2]}},
                      {"normal", {n[3 * v], n[3 * v + 1], n[3 * v + 2]}}};
  if (info.hasTransfer()) {
    const std::size_t coeffs = std::size_t(info.order) * info.order;
    const float* t = &transfer[v * info.transferRowSize()];
    nlohmann::json tj = nlohmann::json::array();
    for (std::size_t k = 0; k < coeffs; ++k) {
      if (info.channels == 1)
        tj.push_back(t[k]);
      else
        tj.push_back({t[3 * k], t[3 * k + 1], t[3 * k + 2]});
    }
    j["transfer"] = tj;
  }
  return j;
}

int runInfo(const InfoArgs& args) {
  // Before the pack reader opens it: a FIFO would block open(2), a device is no pack.
  if (core::Status s = bake::checkInputFile(args.pack); !s) return reportFailure(s);
  core::Expected<runtime::PackFile> file = runtime::PackFile::open(args.pack);
  if (!file) return reportFailure(file.status());
  const runtime::PackView& pack = file->view();

  std::size_t first = 0, last = 0;
  const bool withVertices = !args.vertices.empty();
  if (withVertices && !parseRange(args.vertices, &first, &last))
    return reportFailure(core::Status::usage("--vertices takes A:B with A <= B (half-open range)"));
  if (!args.object.empty() && !pack.findObject(args.object))
    return reportFailure(
        core::Status::usage("pack " + args.pack + " has no object '" + args.object + "'"));

  nlohmann::json doc;
  doc["pack"] = args.pack;
  doc["version"] = std::to_string(pack.versionMajor()) + "." + std::to_string(pack.versionMinor());
  doc["bytes"] = pack.sizeBytes();
  const nlohmann::json meta = nlohmann::json::parse(pack.metadataJson(), nullptr, false);
  doc["metadata"] = meta.is_discarded() ? nlohmann::json(std::string(pack.metadataJson())) : meta;
  nlohmann::json objects = nlohmann::json::array();
  for (std::size_t i = 0; i < pack.objectCount(); ++i) {
    const runtime::PackObjectInfo& info = pack.object(i);
    if (!args.object.empty() && info.name != args.object) continue;
    nlohmann::json o = {
        {"name", std::string(info.name)},
        {"vertex_count", info.vertexCount},
        {"triangles", info.triangleCount},
        {"order", info.order},
        {"channels", info.channels},
        {"storage", info.storage == runtime::TransferStorage::kFloat16 ? "float16" : "float32"},
        {"albedo_in_transfer", info.albedoInTransfer},
        {"albedo", {info.albedo[0], info.albedo[1], info.albedo[2]}},
        {"world_from_object",
         std::vector<double>(info.worldFromObject, info.worldFromObject + 16)}};
    if (withVertices) {
      if (last > info.vertexCount)
        return reportFailure(core::Status::usage("--vertices " + args.vertices + " is past the " +
                                                 std::to_string(info.vertexCount) +
                                                 " vertices of '" + std::string(info.name) + "'"));
      std::vector<float> transfer(info.transferValueCount());
      if (info.hasTransfer()) pack.copyTransferFloat32(i, transfer.data(), transfer.size());
      nlohmann::json vs = nlohmann::json::array();
      for (std::size_t v = first; v < last; ++v) vs.push_back(vertexJson(pack, i, v, transfer));
      o["vertices"] = vs;
    }
    objects.push_back(o);
  }
  doc["objects"] = objects;
  if (core::Status s = writeJson(doc, ""); !s) return reportFailure(s);
  return 0;
}

}  // namespace

Command registerInfo(CLI::App& root) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* app = root.add_subcommand("info", "Print a pack's metadata (and vertex data) as JSON");
  app->add_option("PACK", args->pack, "a .pnb pack")->required();
  app->add_option("--object", args->object, "only this object");
  app->add_option("--vertices", args->vertices, "also print vertices A..B-1 of each object");
  return {app, [args] { return runInfo(*args); }};
}

}  // namespace penumbra::cli
