// BakedScene: the output of `penumbra-bake scene` (docs/SCENE.md: the binary manifest, packs,
// environment packs) or a single pack, into immutable runtime objects (baked_scene.h). Statuses
// only: this is code a game built with -fno-exceptions links.
#include <penumbra/runtime/baked_scene.h>

#include <glm/gtc/type_ptr.hpp>

#include <sys/stat.h>
#include <cassert>
#include <cmath>
#include <limits>

namespace penumbra::runtime {
namespace {

constexpr const char* kManifestName = "scene_manifest.pnb";

bool isDirectory(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

std::string parentOf(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

std::string joinPath(const std::string& dir, std::string_view name) {
  return dir.empty() || dir == "." ? std::string(name) : dir + "/" + std::string(name);
}

core::Status invalid(const std::string& file, const std::string& what) {
  return core::Status::invalid(file + ": " + what);
}

glm::dmat4 mat4Of(const double (&m)[16]) { return glm::make_mat4(m); }

glm::dmat3 mat3Of(const double (&m)[9]) { return glm::make_mat3(m); }

// World bounds of a part's vertices.
void boundPart(const PackView& v, std::size_t index, BakedPart* part) {
  const Span<float> pos = v.positions(index);
  part->worldMin = glm::dvec3(std::numeric_limits<double>::max());
  part->worldMax = -part->worldMin;
  for (std::size_t k = 0; k + 2 < pos.size(); k += 3) {
    const glm::dvec3 w(part->worldFromObject * glm::dvec4(pos[k], pos[k + 1], pos[k + 2], 1.0));
    part->worldMin = glm::min(part->worldMin, w);
    part->worldMax = glm::max(part->worldMax, w);
  }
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
  static core::Status fromManifest(BakedScene* s, const PackFile& manifest,
                                   const BakedSceneOptions& options);
  static core::Status fromObjects(BakedScene* s, std::unique_ptr<PackFile> pack);
  static void finish(BakedScene* s);
};

core::Expected<BakedEnvironment> BakedScene::loadEnvironment(const std::string& path,
                                                             const PackOptions& options) {
  core::Expected<PackFile> pack = PackFile::open(path, options);
  if (!pack) return pack.status();
  if (!pack->view().hasEnvironment())
    return invalid(path, "holds no environment lighting (an ENVH chunk)");
  BakedEnvironment env;
  env.lighting = pack->view().environment();
  env.name = env.lighting.name;
  env.source = env.lighting.source;
  env.file = path;
  return env;
}

core::Status BakedSceneLoader::fromManifest(BakedScene* s, const PackFile& manifest,
                                            const BakedSceneOptions& options) {
  const SceneManifestView& m = *manifest.view().scene();
  const std::string& file = s->manifest_;
  s->name_ = std::string(m.name);

  // Units: the pack behind each one (environments are read below).
  std::vector<const PackFile*> unitPack(m.units.size(), nullptr);
  for (std::size_t u = 0; u < m.units.size(); ++u) {
    const SceneUnitRecord& unit = m.units[u];
    if (unit.kind == SceneUnitKind::kEnvironment) continue;
    const std::string path = joinPath(s->directory_, unit.file);
    core::Expected<PackFile> pack = PackFile::open(path, options.pack);
    if (!pack) return pack.status();
    if (options.verifyHeaderCrcs && pack->view().headerCrc() != unit.headerCrc)
      return invalid(path, "is not the pack " + file + " names for unit '" + std::string(unit.id) +
                               "' (header CRC differs: a file from another bake? re-run "
                               "penumbra-bake scene)");
    s->packs_.push_back(std::make_unique<PackFile>(std::move(*pack)));
    unitPack[u] = s->packs_.back().get();
  }

  for (const SceneEnvironmentRecord& e : m.environments) {
    const SceneUnitRecord& unit = m.units[e.unit];
    const std::string path = joinPath(s->directory_, unit.file);
    core::Expected<PackFile> pack = PackFile::open(path, options.pack);
    if (!pack) return pack.status();
    if (options.verifyHeaderCrcs && pack->view().headerCrc() != unit.headerCrc)
      return invalid(path, "is not the environment " + file + " names for '" + std::string(e.name) +
                               "' (header CRC differs)");
    if (!pack->view().hasEnvironment())
      return invalid(path, "holds no environment lighting (an ENVH chunk)");
    BakedEnvironment env;
    env.name = std::string(e.name);
    env.source = std::string(e.source);
    env.file = path;
    env.lighting = pack->view().environment();
    env.lighting.name = env.name;
    s->environments_.push_back(std::move(env));
  }
  if (s->environments_.empty()) return invalid(file, "lists no environment");

  for (const SceneObjectRecord& r : m.objects) {
    BakedObject o;
    o.name = std::string(r.name);
    o.hero = r.hero;
    o.instanceOf = std::string(r.instanceOf);
    o.bakedFromWorld = mat3Of(r.bakedFromWorld);
    auto unitOf = [&](std::uint32_t u) {
      return u == kNoSceneUnit ? BakedUnit{} : BakedUnit{std::string(m.units[u].id), unitPack[u]};
    };
    o.sh = unitOf(r.shUnit);
    o.wavelet = unitOf(r.waveletUnit);
    o.mesh = unitOf(r.meshUnit);
    if (o.sh)
      o.shEffect = m.units[r.shUnit].kind == SceneUnitKind::kShadowed ? ShEffect::kShadowed
                                                                      : ShEffect::kInterreflected;
    for (std::uint32_t k = 0; k < r.partCount; ++k) {
      const ScenePartRecord& pr = m.parts[r.firstPart + k];
      BakedPart part;
      part.name = std::string(pr.name);
      part.packObject = std::string(pr.packObject);
      part.worldFromObject = mat4Of(pr.worldFromObject);
      const std::string where = "object '" + o.name + "' part '" + part.name + "'";
      // Each unit's pack must hold the part, with the data that unit promises.
      auto resolve = [&](const BakedUnit& u, bool needSh, bool needWavelet,
                         std::size_t* out) -> core::Status {
        *out = kNoPackObject;
        if (!u) return core::Status::ok();
        const std::optional<std::size_t> idx = u.pack->view().findObject(part.packObject);
        if (!idx)
          return invalid(file, where + ": '" + part.packObject + "' is not in " + u.pack->path());
        if (needSh && !u.pack->view().object(*idx).hasTransfer())
          return invalid(
              file, where + ": '" + part.packObject + "' has no SH transfer in " + u.pack->path());
        const PackWaveletInfo* w = u.pack->view().wavelet(*idx);
        if (needWavelet && (!w || w->rowKind != WaveletRows::kVertices))
          return invalid(file, where + ": '" + part.packObject +
                                   "' has no per-vertex wavelet transport in " + u.pack->path());
        *out = *idx;
        return core::Status::ok();
      };
      if (core::Status st = resolve(o.sh, true, false, &part.sh); !st) return st;
      if (core::Status st = resolve(o.wavelet, false, true, &part.wavelet); !st) return st;
      if (core::Status st = resolve(o.mesh, false, false, &part.mesh); !st) return st;
      if (o.sh && o.wavelet) {
        const PackObjectInfo& a = o.sh.pack->view().object(part.sh);
        const PackObjectInfo& b = o.wavelet.pack->view().object(part.wavelet);
        if (a.vertexCount != b.vertexCount || a.triangleCount != b.triangleCount)
          return invalid(file, where + ": '" + part.packObject + "' has other vertices in " +
                                   o.sh.pack->path() + " than in " + o.wavelet.pack->path());
      }
      o.parts.push_back(std::move(part));
    }
    s->objects_.push_back(std::move(o));
  }
  if (s->objects_.empty()) return invalid(file, "lists no object");
  return core::Status::ok();
}

core::Status BakedSceneLoader::fromObjects(BakedScene* s, std::unique_ptr<PackFile> pack) {
  const PackView& v = pack->view();
  const std::string& file = pack->path();
  s->packs_.push_back(std::move(pack));
  const PackFile* pf = s->packs_.back().get();
  for (std::size_t i = 0; i < v.objectCount(); ++i) {
    const PackObjectInfo& info = v.object(i);
    const PackWaveletInfo* w = v.wavelet(i);
    if (w && w->rowKind == WaveletRows::kPixels) continue;  // an image, not an object
    if (info.vertexCount == 0 || info.triangleCount == 0) continue;
    BakedObject o;
    o.name = std::string(info.name);
    BakedPart part;
    part.name = o.name;
    part.packObject = o.name;
    part.worldFromObject = glm::make_mat4(info.worldFromObject);
    const BakedUnit unit{o.name, pf};
    if (info.hasTransfer()) {
      o.sh = unit;
      o.shEffect = ShEffect::kShadowed;  // a pack does not say; shadowed is the common case
      part.sh = i;
    }
    if (w) {
      o.wavelet = unit;
      o.hero = true;
      part.wavelet = i;
    }
    if (!o.sh && !o.wavelet) {
      o.mesh = unit;
      part.mesh = i;
    }
    o.parts.push_back(std::move(part));
    s->objects_.push_back(std::move(o));
  }
  if (s->objects_.empty())
    return invalid(file,
                   "holds no object to draw (no vertex mesh; per-pixel wavelet views are "
                   "images: render them with penumbra-render)");
  if (v.hasEnvironment()) {
    BakedEnvironment env;
    env.lighting = v.environment();
    env.name = env.lighting.name;
    env.source = env.lighting.source;
    env.file = file;
    s->environments_.push_back(std::move(env));
  }
  return core::Status::ok();
}

void BakedSceneLoader::finish(BakedScene* s) {
  for (BakedObject& o : s->objects_)
    for (BakedPart& p : o.parts) {
      std::size_t index = 0;
      const PackView& v = s->meshPack(o, p, &index);
      boundPart(v, index, &p);
    }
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
  const bool dir = isDirectory(path);
  s.manifest_ = dir ? joinPath(path, kManifestName) : path;
  s.directory_ = dir ? path : parentOf(path);
  core::Expected<PackFile> manifest = PackFile::open(s.manifest_, options.pack);
  if (!manifest) {
    if (dir && manifest.status().errorClass() == core::ErrorClass::kIo)
      return core::Status::io(path + ": no " + kManifestName +
                              " there (bake one with penumbra-bake scene SCENE.json -o DIR): " +
                              manifest.status().message());
    return manifest.status();
  }
  core::Status st;
  if (manifest->view().scene()) {
    st = BakedSceneLoader::fromManifest(&s, *manifest, options);
  } else if (dir) {
    return invalid(s.manifest_, "holds no scene manifest (an SCNH chunk)");
  } else {
    s.name_ = path;
    st = BakedSceneLoader::fromObjects(&s, std::make_unique<PackFile>(std::move(*manifest)));
  }
  if (!st) return st;
  BakedSceneLoader::finish(&s);
  return s;
}

core::Expected<BakedScene> BakedScene::fromPack(PackFile file) {
  BakedScene s;
  s.manifest_ = file.path();
  s.directory_ = parentOf(file.path());
  s.name_ = file.path();
  if (core::Status st =
          BakedSceneLoader::fromObjects(&s, std::make_unique<PackFile>(std::move(file)));
      !st)
    return st;
  BakedSceneLoader::finish(&s);
  return s;
}

BakedScene::~BakedScene() = default;

const PackView& BakedScene::meshPack(const BakedObject& o, const BakedPart& part,
                                     std::size_t* index) const {
  *index = o.sh ? part.sh : o.wavelet ? part.wavelet : part.mesh;
  assert(*index != kNoPackObject && "BakedScene::meshPack: a part of another scene?");
  return (o.sh ? o.sh : o.wavelet ? o.wavelet : o.mesh).pack->view();
}

PrtObject BakedScene::partData(const BakedObject& o, const BakedPart& part) const {
  std::size_t i = 0;
  const PackView& v = meshPack(o, part, &i);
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
