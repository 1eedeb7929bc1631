// The scene stage of the .pnb reader (docs/PACK_FORMAT.md, "Scene manifest (1.2)"): the SCNH header
// bound to its SUNT, SENV, SOBJ and SPRT record tables, every string bound to STRS, then the
// decoded manifest checked by the routine the writer runs too (pack_validate.h).
#include <algorithm>
#include <cmath>
#include <cstring>

#include "runtime/pack_parser.h"
#include "runtime/pack_validate.h"

namespace penumbra::runtime {

namespace {

const char* kTableNouns[pack::kScnhTableCount] = {"units", "environments", "objects", "parts"};

bool reservedZero(const unsigned char* p, std::size_t n) {
  for (std::size_t k = 0; k < n; ++k) {
    if (p[k] != 0) return false;
  }
  return true;
}

}  // namespace

core::Status PackParser::parseScene(PackView& view) {
  if (sceneChunk_ == SIZE_MAX) return core::Status::ok();
  const std::uint64_t h = chunks_[sceneChunk_].offset;
  const std::string who = "the scene manifest";
  chunks_[sceneChunk_].owner = who;
  const std::uint32_t layout = u32(h + pack::kScnhLayout);
  if (layout != pack::kScnhLayoutVersion) {
    return fail(who + " has layout version " + std::to_string(layout) + ", expected " +
                std::to_string(pack::kScnhLayoutVersion) + "; file corrupt");
  }
  SceneManifestView scene;
  if (core::Status s = readString(h + pack::kScnhName, false, who, "name", scene.name); !s) {
    return s;
  }
  scene.seed = u64(h + pack::kScnhSeed);
  const std::uint32_t counts[pack::kScnhTableCount] = {
      u32(h + pack::kScnhUnitCount), u32(h + pack::kScnhEnvironmentCount),
      u32(h + pack::kScnhObjectCount), u32(h + pack::kScnhPartCount)};
  std::uint64_t table[pack::kScnhTableCount] = {};
  for (std::size_t k = 0; k < pack::kScnhTableCount; ++k) {
    const std::uint32_t type = pack::kScnhTableTypes[k];
    std::size_t ci = 0;
    if (core::Status s = bindChunk(u32(h + pack::kScnhChunks + 4 * k), type, who, ci); !s) {
      return s;
    }
    // The chunk table tied each table's size to its count, so the counts bound every loop below
    // by the file size.
    if (chunks_[ci].count != counts[k]) {
      return fail(who + " lists " + std::to_string(counts[k]) + " " + kTableNouns[k] + " but its " +
                  typeName(type) + " chunk holds " + std::to_string(chunks_[ci].count) +
                  " records; file corrupt");
    }
    // Records are read below: a flipped byte in them must read as corruption, not as bad data.
    if (core::Status s = verifyCrc(ci); !s) return s;
    table[k] = chunks_[ci].offset;
  }
  if (!reservedZero(d_ + h + pack::kScnhReserved, pack::kScnhSize - pack::kScnhReserved)) {
    return fail(who + " has non-zero reserved header bytes; file corrupt");
  }

  scene.units.resize(counts[0]);
  for (std::size_t i = 0; i < scene.units.size(); ++i) {
    const std::uint64_t r = table[0] + i * pack::kSuntSize;
    const std::string rec = "scene unit " + std::to_string(i);
    SceneUnitRecord& u = scene.units[i];
    if (core::Status s = readString(r + pack::kSuntId, false, rec, "id", u.id); !s) return s;
    if (core::Status s = readString(r + pack::kSuntFile, false, rec, "file", u.file); !s) return s;
    u.kind = static_cast<SceneUnitKind>(u32(r + pack::kSuntKind));  // checked by validateScene
    u.headerCrc = u32(r + pack::kSuntHeaderCrc);
  }
  scene.environments.resize(counts[1]);
  for (std::size_t i = 0; i < scene.environments.size(); ++i) {
    const std::uint64_t r = table[1] + i * pack::kSenvSize;
    const std::string rec = "scene environment " + std::to_string(i);
    SceneEnvironmentRecord& e = scene.environments[i];
    if (core::Status s = readString(r + pack::kSenvName, false, rec, "name", e.name); !s) return s;
    if (core::Status s = readString(r + pack::kSenvSource, false, rec, "source", e.source); !s) {
      return s;
    }
    e.unit = u32(r + pack::kSenvUnit);
    if (!reservedZero(d_ + r + pack::kSenvReserved, pack::kSenvSize - pack::kSenvReserved)) {
      return fail(rec + " has non-zero reserved bytes; file corrupt");
    }
  }
  scene.objects.resize(counts[2]);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const std::uint64_t r = table[2] + i * pack::kSobjSize;
    const std::string rec = "scene object " + std::to_string(i);
    SceneObjectRecord& o = scene.objects[i];
    if (core::Status s = readString(r + pack::kSobjName, false, rec, "name", o.name); !s) return s;
    if (core::Status s =
            readString(r + pack::kSobjInstanceOf, false, rec, "prototype name", o.instanceOf);
        !s) {
      return s;
    }
    // Other flag bits are reserved for a newer minor version and ignored, as in object records.
    o.hero = (u32(r + pack::kSobjFlags) & pack::kSobjFlagHero) != 0;
    o.shUnit = u32(r + pack::kSobjShUnit);
    o.waveletUnit = u32(r + pack::kSobjWaveletUnit);
    o.meshUnit = u32(r + pack::kSobjMeshUnit);
    o.firstPart = u32(r + pack::kSobjFirstPart);
    o.partCount = u32(r + pack::kSobjPartCount);
    std::memcpy(o.bakedFromWorld, d_ + r + pack::kSobjBakedFromWorld, sizeof o.bakedFromWorld);
    if (!reservedZero(d_ + r + pack::kSobjReserved, pack::kSobjSize - pack::kSobjReserved)) {
      return fail(rec + " has non-zero reserved bytes; file corrupt");
    }
  }
  scene.parts.resize(counts[3]);
  for (std::size_t i = 0; i < scene.parts.size(); ++i) {
    const std::uint64_t r = table[3] + i * pack::kSprtSize;
    const std::string rec = "scene part " + std::to_string(i);
    ScenePartRecord& p = scene.parts[i];
    if (core::Status s = readString(r + pack::kSprtName, false, rec, "name", p.name); !s) return s;
    if (core::Status s =
            readString(r + pack::kSprtPackObject, false, rec, "pack object name", p.packObject);
        !s) {
      return s;
    }
    std::memcpy(p.worldFromObject, d_ + r + pack::kSprtWorldFromObject, sizeof p.worldFromObject);
  }
  if (core::Status s = pack::validateScene(scene); !s) return fail(s.message() + "; file corrupt");
  view.scene_ = std::move(scene);
  return core::Status::ok();
}

namespace pack {

namespace {

const char* unitKindName(SceneUnitKind k) {
  switch (k) {
    case SceneUnitKind::kEnvironment:
      return "an environment unit";
    case SceneUnitKind::kMesh:
      return "a mesh unit";
    case SceneUnitKind::kShadowed:
      return "a shadowed unit";
    case SceneUnitKind::kInterreflected:
      return "an interreflected unit";
    case SceneUnitKind::kWavelet:
      return "a wavelet unit";
  }
  return "a unit of unknown kind";
}

// Non-empty (when required) and free of NUL bytes, which no file name or C API would keep.
core::Status checkText(std::string_view s, bool required, const std::string& who,
                       const char* what) {
  if (required && s.empty()) return core::Status::invalid(who + " has an empty " + what);
  if (s.find('\0') != std::string_view::npos) {
    return core::Status::invalid(who + " has a NUL byte in its " + what);
  }
  return core::Status::ok();
}

// A name a record is known by in messages: 'name' when it has one, else its index.
std::string recordName(const char* table, std::size_t i, std::string_view name) {
  return name.empty() || name.find('\0') != std::string_view::npos
             ? std::string(table) + " " + std::to_string(i)
             : std::string(table) + " '" + std::string(name) + "'";
}

template <typename Record, typename Key>
std::string_view firstDuplicate(const std::vector<Record>& records, Key key) {
  std::vector<std::string_view> names;
  names.reserve(records.size());
  for (const Record& r : records) names.push_back(key(r));
  std::sort(names.begin(), names.end());
  const auto dup = std::adjacent_find(names.begin(), names.end());
  return dup == names.end() ? std::string_view() : *dup;
}

bool allFinite(const double* v, std::size_t n) {
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(v[k])) return false;
  }
  return true;
}

// Column-major 3×3 m: columns orthonormal (RᵀR = I) and det = +1, within 1e-6 (as BakedScene).
bool isProperRotation(const double* m) {
  const double* c[3] = {m, m + 3, m + 6};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double dot = c[i][0] * c[j][0] + c[i][1] * c[j][1] + c[i][2] * c[j][2];
      if (!(std::abs(dot - (i == j ? 1.0 : 0.0)) <= 1e-6)) return false;
    }
  }
  const double det = c[0][0] * (c[1][1] * c[2][2] - c[1][2] * c[2][1]) -
                     c[0][1] * (c[1][0] * c[2][2] - c[1][2] * c[2][0]) +
                     c[0][2] * (c[1][0] * c[2][1] - c[1][1] * c[2][0]);
  return std::abs(det - 1.0) <= 1e-6;
}

bool isPlainFileName(std::string_view f) {
  return !f.empty() && f.find('/') == std::string_view::npos &&
         f.find('\\') == std::string_view::npos && f != "." && f != "..";
}

}  // namespace

core::Status validateScene(const SceneManifestView& scene) {
  if (core::Status s = checkText(scene.name, false, "the scene manifest", "name"); !s) return s;
  const std::size_t unitCount = scene.units.size();
  for (std::size_t i = 0; i < unitCount; ++i) {
    const SceneUnitRecord& u = scene.units[i];
    const std::string who = recordName("scene unit", i, u.id);
    if (core::Status s = checkText(u.id, true, who, "id"); !s) return s;
    if (core::Status s = checkText(u.file, true, who, "file name"); !s) return s;
    if (static_cast<std::uint32_t>(u.kind) > static_cast<std::uint32_t>(SceneUnitKind::kWavelet)) {
      return core::Status::invalid(who + " has kind " +
                                   std::to_string(static_cast<std::uint32_t>(u.kind)) +
                                   ", expected 0..4 (environment, mesh, shadowed, "
                                   "interreflected, wavelet)");
    }
    if (!isPlainFileName(u.file)) {
      return core::Status::invalid(who + " names the file '" + std::string(u.file) +
                                   "', not a plain file name inside the scene directory");
    }
  }
  if (const auto d = firstDuplicate(scene.units, [](const SceneUnitRecord& u) { return u.id; });
      !d.empty()) {
    return core::Status::invalid("two scene units have the id '" + std::string(d) + "'");
  }
  // `index` names a unit of one of the kinds `ok` accepts; `role` and `expected` say which.
  const auto checkUnit = [&](const std::string& who, const char* role, std::uint32_t index,
                             bool (*ok)(SceneUnitKind), const char* expected) {
    if (index >= unitCount) {
      return core::Status::invalid(who + " has " + role + " unit " + std::to_string(index) +
                                   ", out of range (" + std::to_string(unitCount) + " units)");
    }
    const SceneUnitRecord& u = scene.units[index];
    if (!ok(u.kind)) {
      return core::Status::invalid(who + " has " + role + " unit '" + std::string(u.id) + "', " +
                                   unitKindName(u.kind) + ", expected " + expected);
    }
    return core::Status::ok();
  };

  for (std::size_t i = 0; i < scene.environments.size(); ++i) {
    const SceneEnvironmentRecord& e = scene.environments[i];
    const std::string who = recordName("scene environment", i, e.name);
    if (core::Status s = checkText(e.name, true, who, "name"); !s) return s;
    if (core::Status s = checkText(e.source, true, who, "source"); !s) return s;
    if (core::Status s = checkUnit(
            who, "its", e.unit, [](SceneUnitKind k) { return k == SceneUnitKind::kEnvironment; },
            "an environment unit");
        !s) {
      return s;
    }
  }
  if (const auto d = firstDuplicate(scene.environments,
                                    [](const SceneEnvironmentRecord& e) { return e.name; });
      !d.empty()) {
    return core::Status::invalid("two scene environments are named '" + std::string(d) + "'");
  }

  for (std::size_t i = 0; i < scene.parts.size(); ++i) {
    const ScenePartRecord& p = scene.parts[i];
    const std::string who = recordName("scene part", i, p.name);
    if (core::Status s = checkText(p.name, true, who, "name"); !s) return s;
    if (core::Status s = checkText(p.packObject, true, who, "pack object name"); !s) return s;
    if (!allFinite(p.worldFromObject, 16)) {
      return core::Status::invalid(who + " has a world transform that is not finite");
    }
  }

  std::uint64_t nextPart = 0;  // parts of the objects so far, in 64 bits: no sum wraps around
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObjectRecord& o = scene.objects[i];
    const std::string who = recordName("scene object", i, o.name);
    if (core::Status s = checkText(o.name, true, who, "name"); !s) return s;
    if (core::Status s = checkText(o.instanceOf, false, who, "prototype name"); !s) return s;
    if (o.shUnit == kNoSceneUnit && o.waveletUnit == kNoSceneUnit && o.meshUnit == kNoSceneUnit) {
      return core::Status::invalid(who + " names no unit (SH, wavelet or mesh)");
    }
    if (o.shUnit != kNoSceneUnit) {
      if (core::Status s = checkUnit(
              who, "SH", o.shUnit,
              [](SceneUnitKind k) {
                return k == SceneUnitKind::kShadowed || k == SceneUnitKind::kInterreflected;
              },
              "a shadowed or interreflected unit");
          !s) {
        return s;
      }
    }
    if (o.waveletUnit != kNoSceneUnit) {
      if (core::Status s = checkUnit(
              who, "wavelet", o.waveletUnit,
              [](SceneUnitKind k) { return k == SceneUnitKind::kWavelet; }, "a wavelet unit");
          !s) {
        return s;
      }
      if (!o.hero) return core::Status::invalid(who + " has a wavelet unit but is not a hero");
    }
    if (o.meshUnit != kNoSceneUnit) {
      if (core::Status s = checkUnit(
              who, "mesh", o.meshUnit, [](SceneUnitKind k) { return k == SceneUnitKind::kMesh; },
              "a mesh unit");
          !s) {
        return s;
      }
    }
    if (o.partCount == 0 || o.firstPart != nextPart ||
        std::uint64_t{o.firstPart} + o.partCount > scene.parts.size()) {
      return core::Status::invalid(
          who + " has parts " + std::to_string(o.firstPart) + "+" + std::to_string(o.partCount) +
          ", expected a non-empty range starting at " + std::to_string(nextPart) + " within " +
          std::to_string(scene.parts.size()) + " parts (each object's parts follow the last's)");
    }
    nextPart = std::uint64_t{o.firstPart} + o.partCount;
    if (!allFinite(o.bakedFromWorld, 9) || !isProperRotation(o.bakedFromWorld)) {
      return core::Status::invalid(who +
                                   " has a bakedFromWorld that is not a proper rotation "
                                   "(column-major 3×3, RᵀR = I and det = 1 within 1e-6, finite)");
    }
  }
  if (nextPart != scene.parts.size()) {
    return core::Status::invalid("the scene objects' parts cover " + std::to_string(nextPart) +
                                 " of " + std::to_string(scene.parts.size()) + " parts");
  }
  std::vector<std::string_view> names;
  names.reserve(scene.objects.size());
  for (const SceneObjectRecord& o : scene.objects) names.push_back(o.name);
  std::sort(names.begin(), names.end());
  if (const auto d = std::adjacent_find(names.begin(), names.end()); d != names.end()) {
    return core::Status::invalid("two scene objects are named '" + std::string(*d) + "'");
  }
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObjectRecord& o = scene.objects[i];
    if (o.instanceOf.empty()) continue;
    if (o.instanceOf == o.name || !std::binary_search(names.begin(), names.end(), o.instanceOf)) {
      return core::Status::invalid(recordName("scene object", i, o.name) + " is an instance of '" +
                                   std::string(o.instanceOf) + "', which is no other object");
    }
  }
  return core::Status::ok();
}

}  // namespace pack

}  // namespace penumbra::runtime
