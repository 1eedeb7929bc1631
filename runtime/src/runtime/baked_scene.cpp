// BakedScene: reads and validates the output of `penumbra-bake scene` (docs/SCENE.md: manifest,
// packs, env.<name>.json) into immutable runtime objects (baked_scene.h).
#include <penumbra/runtime/baked_scene.h>

#include <nlohmann/json.hpp>

#include <cassert>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

namespace penumbra::runtime {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Thrown only inside this file; open() turns it into the Status.
struct LoadError {
  core::Status status;
};

[[noreturn]] void invalid(const std::string& file, const std::string& pointer,
                          const std::string& what) {
  throw LoadError{core::Status::invalid(file + ": " + pointer + ": " + what)};
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw LoadError{core::Status::io(path + ": cannot open (" + std::strerror(errno) + ")")};
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw LoadError{core::Status::io(path + ": read error")};
  return s.str();
}

json parseJson(const std::string& path, const std::string& text) {
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    throw LoadError{core::Status::invalid(path + ": not valid JSON (" + e.what() + ")")};
  }
}

// FNV-1a 64 (bake/plan content_hash.h), printed as 16 lower-case hex digits.
std::string fnv1aHex(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  char s[17];
  std::snprintf(s, sizeof s, "%016llx", static_cast<unsigned long long>(h));
  return s;
}

// Typed access with the JSON pointer of the key in every error.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }

  const json& at(const json& j, const std::string& ptr, const char* key, json::value_t type) const {
    if (!j.is_object()) invalid(file_, ptr, "must be an object");
    const auto it = j.find(key);
    const std::string p = ptr + "/" + key;
    if (it == j.end()) invalid(file_, p, "missing");
    const bool ok = type == json::value_t::number_float ? it->is_number() : it->type() == type;
    if (!ok) invalid(file_, p, std::string("must be ") + typeName(type));
    return *it;
  }
  std::string string(const json& j, const std::string& ptr, const char* key) const {
    return at(j, ptr, key, json::value_t::string).get<std::string>();
  }
  // `count` finite numbers.
  std::vector<double> numbers(const json& j, const std::string& ptr, const char* key,
                              std::size_t count) const {
    const json& a = at(j, ptr, key, json::value_t::array);
    if (a.size() != count)
      invalid(file_, ptr + "/" + key, "must hold " + std::to_string(count) + " numbers");
    std::vector<double> v;
    for (const json& x : a) {
      if (!x.is_number() || !std::isfinite(x.get<double>()))
        invalid(file_, ptr + "/" + key, "must hold finite numbers");
      v.push_back(x.get<double>());
    }
    return v;
  }

 private:
  static const char* typeName(json::value_t t) {
    switch (t) {
      case json::value_t::string:
        return "a string";
      case json::value_t::array:
        return "an array";
      case json::value_t::object:
        return "an object";
      case json::value_t::boolean:
        return "true or false";
      default:
        return "a number";
    }
  }
  std::string file_;
};

bool isProperRotation(const glm::dmat3& m) {
  const glm::dmat3 e = glm::transpose(m) * m - glm::dmat3(1.0);
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r)
      if (std::abs(e[c][r]) > 1e-6) return false;
  return std::abs(glm::determinant(m) - 1.0) < 1e-6;
}

// A file named by the manifest must be a plain name inside the scene directory.
std::string fileInDir(const Reader& r, const std::string& dir, const std::string& ptr,
                      const std::string& name) {
  if (name.empty() || name.find('/') != std::string::npos || name.find('\\') != std::string::npos ||
      name == "." || name == "..")
    invalid(r.file(), ptr, "'" + name + "' is not a file name inside the scene directory");
  return (fs::path(dir) / name).string();
}

void checkHash(const Reader& r, const std::string& ptr, const json& unit, const std::string& path,
               const std::string& bytes) {
  const std::string want = r.string(unit, ptr, "output_hash");
  const std::string got = fnv1aHex(bytes);
  if (want != got)
    throw LoadError{core::Status::invalid(path + ": content hash " + got + " differs from " + want +
                                          " recorded in " + r.file() + " " + ptr +
                                          " (file from another bake? re-run penumbra-bake scene)")};
}

}  // namespace

const char* shEffectName(ShEffect e) {
  switch (e) {
    case ShEffect::kShadowed:
      return "shadowed";
    case ShEffect::kInterreflected:
      return "interreflected";
    default:
      return "none";
  }
}

class BakedSceneLoader {
 public:
  static void load(BakedScene* s, const std::string& path, const BakedSceneOptions& options);
};

void BakedSceneLoader::load(BakedScene* s, const std::string& path,
                            const BakedSceneOptions& options) {
  std::error_code ec;
  const bool isDir = fs::is_directory(path, ec);
  if (!isDir && !fs::exists(path, ec))
    throw LoadError{core::Status::io(path +
                                     ": no scene directory or scene_manifest.json there "
                                     "(bake one with penumbra-bake scene SCENE.json -o DIR)")};
  s->manifest_ = isDir ? (fs::path(path) / "scene_manifest.json").string() : path;
  s->directory_ = fs::path(s->manifest_).parent_path().string();
  if (s->directory_.empty()) s->directory_ = ".";
  const Reader r(s->manifest_);
  const json m = parseJson(s->manifest_, readFile(s->manifest_));
  if (r.string(m, "", "format") != "penumbra-scene-manifest")
    invalid(r.file(), "/format", "must be \"penumbra-scene-manifest\"");
  if (r.at(m, "", "version", json::value_t::number_float) != 1)
    invalid(r.file(), "/version", "must be 1 (a newer penumbra-bake wrote this manifest?)");
  s->name_ = r.string(m, "", "scene");

  // Units: id → index into /units, plus the pack opened for each PRT/wavelet/mesh unit.
  const json& units = r.at(m, "", "units", json::value_t::array);
  std::map<std::string, std::size_t> unitIndex;
  std::map<std::string, const PackFile*> unitPack;
  for (std::size_t u = 0; u < units.size(); ++u) {
    const std::string ptr = "/units/" + std::to_string(u);
    const std::string id = r.string(units[u], ptr, "id");
    if (!unitIndex.emplace(id, u).second) invalid(r.file(), ptr + "/id", "'" + id + "' repeated");
    if (r.string(units[u], ptr, "kind") == "environment") continue;
    const std::string file =
        fileInDir(r, s->directory_, ptr + "/file", r.string(units[u], ptr, "file"));
    if (options.verifyContentHashes) checkHash(r, ptr, units[u], file, readFile(file));
    core::Expected<PackFile> pack = PackFile::open(file, options.pack);
    if (!pack) throw LoadError{pack.status()};
    s->packs_.push_back(std::make_unique<PackFile>(std::move(pack.value())));
    unitPack[id] = s->packs_.back().get();
  }

  const json& envs = r.at(m, "", "environments", json::value_t::array);
  for (std::size_t e = 0; e < envs.size(); ++e) {
    const std::string ptr = "/environments/" + std::to_string(e);
    BakedEnvironment env;
    env.name = r.string(envs[e], ptr, "name");
    env.source = r.string(envs[e], ptr, "source");
    env.file = fileInDir(r, s->directory_, ptr + "/file", r.string(envs[e], ptr, "file"));
    if (s->findEnvironment(env.name))
      invalid(r.file(), ptr + "/name", "'" + env.name + "' repeated");
    const std::string bytes = readFile(env.file);
    const auto u = unitIndex.find("env." + env.name);
    if (options.verifyContentHashes && u != unitIndex.end())
      checkHash(r, "/units/" + std::to_string(u->second), units[u->second], env.file, bytes);
    const Reader er(env.file);
    const json ej = parseJson(env.file, bytes);
    const json& sh = er.at(ej, "", "radiance_sh", json::value_t::array);
    const int order = int(std::lround(std::sqrt(double(sh.size()))));
    if (order < 1 || order > 8 || std::size_t(order * order) != sh.size())
      invalid(env.file, "/radiance_sh",
              "must hold order² RGB triples, order 1..8 (has " + std::to_string(sh.size()) + ")");
    for (std::size_t i = 0; i < sh.size(); ++i) {
      if (!sh[i].is_array() || sh[i].size() != 3)
        invalid(env.file, "/radiance_sh/" + std::to_string(i), "must be an RGB triple");
      glm::dvec3 c;
      for (int k = 0; k < 3; ++k) {
        if (!sh[i][k].is_number() || !std::isfinite(sh[i][k].get<double>()))
          invalid(env.file, "/radiance_sh/" + std::to_string(i), "must hold finite numbers");
        c[k] = sh[i][k].get<double>();
      }
      env.radiance.push_back(c);
    }
    env.order = order;
    s->environments_.push_back(std::move(env));
  }
  if (s->environments_.empty()) invalid(r.file(), "/environments", "lists no environment");

  const json& objects = r.at(m, "", "objects", json::value_t::array);
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const std::string ptr = "/objects/" + std::to_string(i);
    const json& jo = objects[i];
    BakedObject o;
    o.name = r.string(jo, ptr, "name");
    if (s->findObject(o.name)) invalid(r.file(), ptr + "/name", "'" + o.name + "' repeated");
    o.hero = r.at(jo, ptr, "hero", json::value_t::boolean).get<bool>();
    if (jo.contains("instance_of")) o.instanceOf = r.string(jo, ptr, "instance_of");
    const std::vector<double> b = r.numbers(jo, ptr, "baked_from_world", 9);
    for (int c = 0; c < 3; ++c)
      for (int row = 0; row < 3; ++row) o.bakedFromWorld[c][row] = b[std::size_t(c * 3 + row)];
    if (!isProperRotation(o.bakedFromWorld))
      invalid(r.file(), ptr + "/baked_from_world", "is not a proper rotation (column-major 3×3)");

    const json& ju = r.at(jo, ptr, "units", json::value_t::object);
    for (auto it = ju.begin(); it != ju.end(); ++it) {
      const std::string kptr = ptr + "/units/" + it.key();
      if (!it->is_string()) invalid(r.file(), kptr, "must be a unit id (string)");
      const std::string id = it->get<std::string>();
      const auto p = unitPack.find(id);
      if (p == unitPack.end()) invalid(r.file(), kptr, "no pack unit '" + id + "' in /units");
      BakedUnit unit{id, p->second};
      if (it.key() == "shadowed" || it.key() == "interreflected") {
        if (o.sh) invalid(r.file(), kptr, "a second SH transfer unit");
        o.sh = unit;
        o.shEffect = it.key() == "shadowed" ? ShEffect::kShadowed : ShEffect::kInterreflected;
      } else if (it.key() == "wavelet") {
        o.wavelet = unit;
      } else if (it.key() == "mesh") {
        o.mesh = unit;
      } else {
        invalid(r.file(), kptr, "unknown effect (shadowed, interreflected, wavelet or mesh)");
      }
    }
    if (!o.sh && !o.wavelet && !o.mesh) invalid(r.file(), ptr + "/units", "names no unit");
    if (o.wavelet && !o.hero) invalid(r.file(), ptr, "has wavelet transport but is not a hero");

    const json& parts = r.at(jo, ptr, "parts", json::value_t::array);
    if (parts.empty()) invalid(r.file(), ptr + "/parts", "is empty");
    for (std::size_t k = 0; k < parts.size(); ++k) {
      const std::string pptr = ptr + "/parts/" + std::to_string(k);
      BakedPart part;
      part.name = r.string(parts[k], pptr, "name");
      part.packObject = r.string(parts[k], pptr, "pack_object");
      const std::vector<double> w = r.numbers(parts[k], pptr, "world_from_object", 16);
      for (int c = 0; c < 4; ++c)
        for (int row = 0; row < 4; ++row)
          part.worldFromObject[c][row] = w[std::size_t(c * 4 + row)];
      // Each unit's pack must hold the part, with the data that unit promises.
      auto resolve = [&](const BakedUnit& u, const char* what) {
        if (!u) return kNoPackObject;
        const std::optional<std::size_t> idx = u.pack->view().findObject(part.packObject);
        if (!idx)
          invalid(r.file(), pptr + "/pack_object",
                  "'" + part.packObject + "' is not in " + u.pack->path());
        const PackView& v = u.pack->view();
        if (std::string(what) == "sh" && !v.object(*idx).hasTransfer())
          invalid(r.file(), pptr,
                  "'" + part.packObject + "' has no SH transfer in " + u.pack->path());
        if (std::string(what) == "wavelet" && !v.wavelet(*idx))
          invalid(r.file(), pptr,
                  "'" + part.packObject + "' has no wavelet transport in " + u.pack->path());
        return *idx;
      };
      part.sh = resolve(o.sh, "sh");
      part.wavelet = resolve(o.wavelet, "wavelet");
      part.mesh = resolve(o.mesh, "mesh");
      if (o.sh && o.wavelet) {
        const PackObjectInfo& a = o.sh.pack->view().object(part.sh);
        const PackObjectInfo& b = o.wavelet.pack->view().object(part.wavelet);
        if (a.vertexCount != b.vertexCount || a.triangleCount != b.triangleCount)
          invalid(r.file(), pptr,
                  "'" + part.packObject + "' has other vertices in " + o.sh.pack->path() +
                      " than in " + o.wavelet.pack->path());
      }
      const PackFile& pf = *(o.sh ? o.sh : o.wavelet ? o.wavelet : o.mesh).pack;
      const std::size_t idx = o.sh ? part.sh : o.wavelet ? part.wavelet : part.mesh;
      const Span<float> pos = pf.view().positions(idx);
      part.worldMin = glm::dvec3(std::numeric_limits<double>::max());
      part.worldMax = -part.worldMin;
      for (std::size_t v = 0; v + 2 < pos.size(); v += 3) {
        const glm::dvec3 w(part.worldFromObject * glm::dvec4(pos[v], pos[v + 1], pos[v + 2], 1.0));
        part.worldMin = glm::min(part.worldMin, w);
        part.worldMax = glm::max(part.worldMax, w);
      }
      o.parts.push_back(std::move(part));
    }
    s->objects_.push_back(std::move(o));
  }
  if (s->objects_.empty()) invalid(r.file(), "/objects", "lists no object");
  s->worldMin_ = s->objects_[0].parts[0].worldMin;
  s->worldMax_ = s->objects_[0].parts[0].worldMax;
  for (const BakedObject& o : s->objects_)
    for (const BakedPart& p : o.parts) {
      s->worldMin_ = glm::min(s->worldMin_, p.worldMin);
      s->worldMax_ = glm::max(s->worldMax_, p.worldMax);
    }
}

core::Expected<BakedScene> BakedScene::open(const std::string& path,
                                            const BakedSceneOptions& options) {
  BakedScene s;
  try {
    BakedSceneLoader::load(&s, path, options);
  } catch (const LoadError& e) {
    return e.status;
  } catch (const std::exception& e) {  // allocation failures, filesystem errors
    return core::Status::internal(path + ": " + e.what());
  }
  return s;
}

BakedScene::~BakedScene() = default;

PrtObject BakedScene::partData(const BakedObject& o, const BakedPart& part) const {
  const PackView& v = (o.sh ? o.sh : o.wavelet ? o.wavelet : o.mesh).pack->view();
  const std::size_t i = o.sh ? part.sh : o.wavelet ? part.wavelet : part.mesh;
  assert(i != kNoPackObject && "BakedScene::partData: a part of another scene?");
  const PackObjectInfo& info = v.object(i);
  PrtObject p;
  p.name = part.name;
  p.albedo = glm::vec3(info.albedo[0], info.albedo[1], info.albedo[2]);
  p.worldFromObject = part.worldFromObject;
  const Span<float> pos = v.positions(i), nrm = v.normals(i);
  const Span<std::uint32_t> idx = v.indices(i);
  for (std::size_t k = 0; k + 2 < pos.size(); k += 3) {
    p.positions.emplace_back(pos[k], pos[k + 1], pos[k + 2]);
    if (nrm.size() == pos.size()) p.normals.emplace_back(nrm[k], nrm[k + 1], nrm[k + 2]);
  }
  p.indices.assign(idx.begin(), idx.end());
  if (o.sh && info.hasTransfer()) {
    p.order = int(info.order);
    p.channels = int(info.channels);
    p.albedoInTransfer = info.albedoInTransfer;
    p.transfer.resize(info.transferValueCount());
    v.copyTransferFloat32(i, p.transfer.data(), p.transfer.size());
  }
  return p;
}

std::optional<std::size_t> BakedScene::findObject(std::string_view name) const {
  for (std::size_t i = 0; i < objects_.size(); ++i)
    if (objects_[i].name == name) return i;
  return std::nullopt;
}

std::optional<std::size_t> BakedScene::findEnvironment(std::string_view name) const {
  for (std::size_t i = 0; i < environments_.size(); ++i)
    if (environments_[i].name == name) return i;
  return std::nullopt;
}

}  // namespace penumbra::runtime
