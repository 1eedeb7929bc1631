// The 1.2 chunks of the .pnb writer (docs/PACK_FORMAT.md, "Environment lighting (1.2)" and "Scene
// manifest (1.2)"): PackBuilder::setEnvironment and setScene, which validate with the reader's own
// routines (runtime/pack_validate.h), and the ENVH and SCNH chunk groups built from what they kept.
#include <limits>
#include <utility>

#include "pack_chunks.h"
#include "runtime/pack_validate.h"

namespace penumbra::bake {

namespace pk = runtime::pack;
static_assert(sizeof(glm::dvec3) == pk::kShCoefficientBytes, "glm::dvec3 must be three doubles");

namespace {

bool fitsU32(std::size_t n) { return n <= std::numeric_limits<std::uint32_t>::max(); }

// The manifest as the reader will see it (views into `d`), parts numbered in object order.
runtime::SceneManifestView sceneView(const PackSceneDesc& d) {
  runtime::SceneManifestView v;
  v.name = d.name;
  v.seed = d.seed;
  for (const PackSceneUnit& u : d.units) v.units.push_back({u.id, u.kind, u.file, u.headerCrc});
  for (const PackSceneEnvironment& e : d.environments) {
    v.environments.push_back({e.name, e.source, e.unit});
  }
  for (const PackSceneObject& o : d.objects) {
    runtime::SceneObjectRecord r;
    r.name = o.name;
    r.instanceOf = o.instanceOf;
    r.hero = o.hero;
    for (int c = 0; c < 3; ++c) {
      for (int row = 0; row < 3; ++row) r.bakedFromWorld[3 * c + row] = o.bakedFromWorld[c][row];
    }
    r.shUnit = o.shUnit;
    r.waveletUnit = o.waveletUnit;
    r.meshUnit = o.meshUnit;
    r.firstPart = static_cast<std::uint32_t>(v.parts.size());
    r.partCount = static_cast<std::uint32_t>(o.parts.size());
    v.objects.push_back(r);
    for (const PackScenePart& p : o.parts) {
      runtime::ScenePartRecord pr;
      pr.name = p.name;
      pr.packObject = p.packObject;
      for (int c = 0; c < 4; ++c) {
        for (int row = 0; row < 4; ++row) {
          pr.worldFromObject[4 * c + row] = p.worldFromObject[c][row];
        }
      }
      v.parts.push_back(pr);
    }
  }
  return v;
}

}  // namespace

core::Status PackBuilder::setEnvironment(core::EnvironmentLighting lighting) {
  if (core::Status s = pk::validateEnvironment(lighting); !s) {
    return core::Status::invalid("pack " + s.message());
  }
  StoredEnvironment stored;
  stored.cube.reserve(6 * lighting.cube.faces[0].rgb.size());
  for (core::ImageRgb& f : lighting.cube.faces) {
    stored.cube.insert(stored.cube.end(), f.rgb.begin(), f.rgb.end());
    f.rgb.clear();  // kept once, in `cube`: write() streams without a second copy
    f.rgb.shrink_to_fit();
  }
  stored.lighting = std::move(lighting);
  environment_ = std::move(stored);
  return core::Status::ok();
}

core::Status PackBuilder::setScene(PackSceneDesc scene) {
  std::size_t parts = 0;
  for (const PackSceneObject& o : scene.objects) parts += o.parts.size();
  if (!fitsU32(scene.units.size()) || !fitsU32(scene.environments.size()) ||
      !fitsU32(scene.objects.size()) || !fitsU32(parts)) {
    return core::Status::invalid("pack scene manifest: more records than 32-bit counts hold");
  }
  if (core::Status s = pk::validateScene(sceneView(scene)); !s) {
    return core::Status::invalid("pack " + s.message());
  }
  scene_ = std::move(scene);
  return core::Status::ok();
}

namespace pack_chunks {

void StringTable::put(std::string& record, std::size_t field, std::string_view text) {
  std::uint32_t offset = 0;
  if (!text.empty()) {
    const auto it = offsets_.find(text);
    if (it != offsets_.end()) {
      offset = it->second;
    } else {
      // The caller refuses a STRS beyond 4 GiB before anything is written.
      offset = static_cast<std::uint32_t>(strs_.size());
      offsets_.emplace(std::string(text), offset);
      strs_ += text;
    }
  }
  put32(record, field + pk::kStringOffset, offset);
  put32(record, field + pk::kStringLength, static_cast<std::uint32_t>(text.size()));
}

nlohmann::json appendEnvironment(const core::EnvironmentLighting& l, const std::vector<float>& cube,
                                 StringTable& strings, std::string& header,
                                 std::vector<ChunkSpec>& chunks) {
  header.assign(pk::kEnvhSize, '\0');
  std::string& h = header;
  put32(h, pk::kEnvhLayout, pk::kEnvhLayoutVersion);
  strings.put(h, pk::kEnvhName, l.name);
  strings.put(h, pk::kEnvhSource, l.source);
  put32(h, pk::kEnvhOrder, static_cast<std::uint32_t>(l.order));
  put32(h, pk::kEnvhRadianceOrder, pk::kEnvironmentRadianceOrder);
  put32(h, pk::kEnvhWindowMode, static_cast<std::uint32_t>(l.window.mode));
  put32(h, pk::kEnvhWindowShape, static_cast<std::uint32_t>(l.window.shape));
  put32(h, pk::kEnvhCubeFaceSize, static_cast<std::uint32_t>(l.cube.cubeSize()));
  std::memcpy(&h[pk::kEnvhWindowWidth], &l.window.width, 8);
  std::memcpy(&h[pk::kEnvhMinIrradiance], &l.window.minIrradiance, 8);
  std::memcpy(&h[pk::kEnvhTotalEnergy], &l.totalEnergy, 8);
  chunks.push_back({pk::kChunkEnvironment, pk::ElementType::kBytes, 1, h.data(), h.size()});
  const struct {
    pk::ElementType element;
    std::size_t count;
    const void* data;
    std::size_t bytes;
  } arrays[pk::kEnvhArrayCount] = {
      {pk::ElementType::kFloat64, l.radiance.size(), l.radiance.data(),
       l.radiance.size() * pk::kShCoefficientBytes},
      {pk::ElementType::kFloat64, l.windowed.size(), l.windowed.data(),
       l.windowed.size() * pk::kShCoefficientBytes},
      {pk::ElementType::kFloat64, l.window.factors.size(), l.window.factors.data(),
       l.window.factors.size() * sizeof(double)},
      {pk::ElementType::kFloat32, cube.size() / 3, cube.data(), cube.size() * sizeof(float)}};
  for (std::size_t k = 0; k < pk::kEnvhArrayCount; ++k) {
    put32(h, pk::kEnvhChunks + 4 * k, static_cast<std::uint32_t>(chunks.size()));
    chunks.push_back({pk::kEnvhArrayTypes[k], arrays[k].element,
                      static_cast<std::uint32_t>(arrays[k].count), arrays[k].data,
                      arrays[k].bytes});
  }
  return {{"name", l.name},
          {"source", l.source},
          {"shOrder", l.order},
          {"window", core::shWindowName(l.window.shape)},
          {"cubeSize", l.cube.cubeSize()}};
}

nlohmann::json appendScene(const PackSceneDesc& scene, StringTable& strings,
                           std::array<std::string, 5>& storage, std::vector<ChunkSpec>& chunks) {
  const runtime::SceneManifestView v = sceneView(scene);
  std::string& h = storage[0];
  std::string& units = storage[1];
  std::string& environments = storage[2];
  std::string& objects = storage[3];
  std::string& parts = storage[4];
  h.assign(pk::kScnhSize, '\0');
  put32(h, pk::kScnhLayout, pk::kScnhLayoutVersion);
  strings.put(h, pk::kScnhName, v.name);
  put64(h, pk::kScnhSeed, v.seed);
  const std::size_t counts[pk::kScnhTableCount] = {v.units.size(), v.environments.size(),
                                                   v.objects.size(), v.parts.size()};
  put32(h, pk::kScnhUnitCount, static_cast<std::uint32_t>(counts[0]));
  put32(h, pk::kScnhEnvironmentCount, static_cast<std::uint32_t>(counts[1]));
  put32(h, pk::kScnhObjectCount, static_cast<std::uint32_t>(counts[2]));
  put32(h, pk::kScnhPartCount, static_cast<std::uint32_t>(counts[3]));

  units.assign(v.units.size() * pk::kSuntSize, '\0');
  for (std::size_t i = 0; i < v.units.size(); ++i) {
    const std::size_t r = i * pk::kSuntSize;
    strings.put(units, r + pk::kSuntId, v.units[i].id);
    put32(units, r + pk::kSuntKind, static_cast<std::uint32_t>(v.units[i].kind));
    strings.put(units, r + pk::kSuntFile, v.units[i].file);
    put32(units, r + pk::kSuntHeaderCrc, v.units[i].headerCrc);
  }
  environments.assign(v.environments.size() * pk::kSenvSize, '\0');
  for (std::size_t i = 0; i < v.environments.size(); ++i) {
    const std::size_t r = i * pk::kSenvSize;
    strings.put(environments, r + pk::kSenvName, v.environments[i].name);
    strings.put(environments, r + pk::kSenvSource, v.environments[i].source);
    put32(environments, r + pk::kSenvUnit, v.environments[i].unit);
  }
  objects.assign(v.objects.size() * pk::kSobjSize, '\0');
  for (std::size_t i = 0; i < v.objects.size(); ++i) {
    const runtime::SceneObjectRecord& o = v.objects[i];
    const std::size_t r = i * pk::kSobjSize;
    strings.put(objects, r + pk::kSobjName, o.name);
    put32(objects, r + pk::kSobjFlags, o.hero ? pk::kSobjFlagHero : 0u);
    strings.put(objects, r + pk::kSobjInstanceOf, o.instanceOf);
    put32(objects, r + pk::kSobjShUnit, o.shUnit);
    put32(objects, r + pk::kSobjWaveletUnit, o.waveletUnit);
    put32(objects, r + pk::kSobjMeshUnit, o.meshUnit);
    put32(objects, r + pk::kSobjFirstPart, o.firstPart);
    put32(objects, r + pk::kSobjPartCount, o.partCount);
    std::memcpy(&objects[r + pk::kSobjBakedFromWorld], o.bakedFromWorld, sizeof o.bakedFromWorld);
  }
  parts.assign(v.parts.size() * pk::kSprtSize, '\0');
  for (std::size_t i = 0; i < v.parts.size(); ++i) {
    const std::size_t r = i * pk::kSprtSize;
    strings.put(parts, r + pk::kSprtName, v.parts[i].name);
    strings.put(parts, r + pk::kSprtPackObject, v.parts[i].packObject);
    std::memcpy(&parts[r + pk::kSprtWorldFromObject], v.parts[i].worldFromObject,
                sizeof v.parts[i].worldFromObject);
  }

  chunks.push_back({pk::kChunkScene, pk::ElementType::kBytes, 1, h.data(), h.size()});
  for (std::size_t k = 0; k < pk::kScnhTableCount; ++k) {
    put32(h, pk::kScnhChunks + 4 * k, static_cast<std::uint32_t>(chunks.size()));
    chunks.push_back({pk::kScnhTableTypes[k], pk::ElementType::kBytes,
                      static_cast<std::uint32_t>(counts[k]), storage[k + 1].data(),
                      storage[k + 1].size()});
  }
  return {{"name", v.name},
          {"units", counts[0]},
          {"environments", counts[1]},
          {"objects", counts[2]},
          {"parts", counts[3]}};
}

}  // namespace pack_chunks

}  // namespace penumbra::bake
