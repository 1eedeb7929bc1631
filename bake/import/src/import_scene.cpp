// importScene(): reads the file, picks the format by extension and confirms it by magic bytes,
// runs the format's importer, then prepares each object and applies albedo overrides.
#include <penumbra/bake/import.h>
#include <penumbra/bake/input_file.h>

#include "importers.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>

namespace penumbra::bake {
namespace {

using core::Status;
using detail::MeshFormat;

MeshFormat formatFromExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".gltf") return MeshFormat::kGltfJson;
  if (ext == ".glb") return MeshFormat::kGlb;
  if (ext == ".ply") return MeshFormat::kPly;
  if (ext == ".obj") return MeshFormat::kObj;
  if (ext == ".off") return MeshFormat::kOff;
  if (ext == ".stl") return MeshFormat::kStl;
  return MeshFormat::kUnknown;
}

bool startsWith(const std::vector<unsigned char>& b, const char* s) {
  const std::size_t n = std::strlen(s);
  return b.size() >= n && std::memcmp(b.data(), s, n) == 0;
}

std::size_t firstNonSpace(const std::vector<unsigned char>& b) {
  std::size_t i = 0;
  // Skip a UTF-8 byte-order mark, then whitespace.
  if (b.size() >= 3 && b[0] == 0xEF && b[1] == 0xBB && b[2] == 0xBF) i = 3;
  while (i < b.size() && std::isspace(b[i])) ++i;
  return i;
}

bool looksLikeText(const std::vector<unsigned char>& b) {
  const std::size_t n = std::min<std::size_t>(b.size(), 4096);
  for (std::size_t i = 0; i < n; ++i)
    if (b[i] == 0) return false;
  return true;
}

// What the bytes say the file is (kUnknown when they say nothing conclusive).
MeshFormat formatFromMagic(const std::vector<unsigned char>& b) {
  if (startsWith(b, "glTF")) return MeshFormat::kGlb;
  if (startsWith(b, "ply")) return MeshFormat::kPly;
  const std::size_t i = firstNonSpace(b);
  if (i < b.size() && b[i] == '{') return MeshFormat::kGltfJson;
  // OFF variants: OFF, COFF, NOFF, CNOFF, STOFF, 4OFF...
  std::string head(b.begin() + i, b.begin() + std::min(b.size(), i + 8));
  const std::size_t off = head.find("OFF");
  if (off != std::string::npos && off <= 4) return MeshFormat::kOff;
  if (startsWith(b, "solid")) return MeshFormat::kStl;
  // Binary STL: 80-byte header, triangle count, 50 bytes per triangle.
  if (b.size() >= 84) {
    std::uint32_t count;
    std::memcpy(&count, b.data() + 80, 4);
    if (84 + 50ull * count == b.size()) return MeshFormat::kStl;
  }
  return MeshFormat::kUnknown;
}

const char* formatName(MeshFormat f) {
  switch (f) {
    case MeshFormat::kGltfJson:
      return "glTF JSON";
    case MeshFormat::kGlb:
      return "GLB";
    case MeshFormat::kPly:
      return "PLY";
    case MeshFormat::kObj:
      return "OBJ";
    case MeshFormat::kOff:
      return "OFF";
    case MeshFormat::kStl:
      return "STL";
    default:
      return "unknown";
  }
}

// Extension and content must agree; OBJ has no magic, so any text file named .obj is taken.
core::Expected<MeshFormat> detect(const std::string& path, const std::vector<unsigned char>& b) {
  const MeshFormat byName = formatFromExtension(path);
  const MeshFormat byMagic = formatFromMagic(b);
  if (b.empty()) return Status::invalid(path + ": file is empty");
  if (byName == MeshFormat::kUnknown) {
    if (byMagic == MeshFormat::kUnknown)
      return Status::invalid(path +
                             ": unrecognised mesh format (supported: .gltf .glb .ply "
                             ".obj .off .stl)");
    return byMagic;
  }
  if (byName == MeshFormat::kObj) {
    if (!looksLikeText(b)) return Status::invalid(path + ": named .obj but is not a text file");
    return byName;
  }
  if (byName == MeshFormat::kStl) {
    // "solid" or the binary-size rule; binary STL headers may contain anything.
    if (byMagic != MeshFormat::kStl && b.size() < 84)
      return Status::invalid(path + ": too short for an STL file");
    return byName;
  }
  if (byMagic != byName) {
    std::string expect = byName == MeshFormat::kGlb        ? "the magic 'glTF'"
                         : byName == MeshFormat::kGltfJson ? "a JSON object ('{')"
                         : byName == MeshFormat::kPly      ? "'ply'"
                                                           : "'OFF'";
    return Status::invalid(path + ": wrong magic: a " + formatName(byName) +
                           " file must start with " + expect +
                           (byMagic != MeshFormat::kUnknown
                                ? std::string(", but this looks like ") + formatName(byMagic)
                                : std::string()));
  }
  return byName;
}

// Regular files only, read once (bake/io: no device, FIFO or directory is ever opened).
Status readAll(const std::string& path, std::vector<unsigned char>& out) {
  return readInputFile(path, &out);
}

}  // namespace

core::Expected<ImportedScene> importScene(const std::string& path, const ImportOptions& options) {
  try {
    std::vector<unsigned char> bytes;
    if (Status s = readAll(path, bytes); !s) return s;
    auto format = detect(path, bytes);
    if (!format) return format.status();

    ImportedScene scene;
    scene.source = path;
    Status s;
    if (*format == MeshFormat::kGltfJson || *format == MeshFormat::kGlb)
      s = detail::importGltf(path, bytes, *format == MeshFormat::kGlb, scene);
    else
      s = detail::importMeshFile(path, bytes, *format, scene);
    if (!s) return s;

    // Names are unique within a scene: later duplicates (one mesh under several same-named
    // nodes) get "~2", "~3"...
    std::set<std::string> used;
    for (auto& obj : scene.objects) {
      std::string name = obj.name;
      for (int k = 2; used.count(name); ++k) name = obj.name + "~" + std::to_string(k);
      obj.name = name;
      used.insert(name);
    }

    std::vector<MeshObject> kept;
    for (auto& obj : scene.objects) {
      MeshPrepStats stats;
      if (options.prepare) {
        if (Status p = prepareMesh(obj, options.prep, &stats); !p)
          return Status::invalid(path + ": " + p.message());
        if (obj.triangleCount() == 0) {
          scene.warnings.push_back(path + ": object '" + obj.name +
                                   "' has no triangles left after preparation; dropped");
          continue;
        }
      } else {
        stats.inputVertices = obj.vertexCount();
        stats.inputTriangles = obj.triangleCount();
      }
      // An override replaces the whole ρ: the texture's colour goes with it.
      auto named = options.albedoByName.find(obj.name);
      if (options.albedoOverride || named != options.albedoByName.end()) {
        obj.albedo = named != options.albedoByName.end() ? named->second : *options.albedoOverride;
        obj.material.baseColorTexture.reset();
        obj.texcoords.clear();
      }
      computeVertexAlbedo(obj);
      kept.push_back(std::move(obj));
      scene.prep.push_back(stats);
    }
    scene.objects = std::move(kept);
    std::size_t triangles = 0;
    for (const auto& obj : scene.objects) triangles += obj.triangleCount();
    if (triangles == 0)
      return Status::invalid(
          path + ": no triangles to bake" +
          (options.prepare ? std::string(" after preparation") : "") +
          (scene.skippedPrimitives
               ? " (" + std::to_string(scene.skippedPrimitives) + " point/line primitives skipped)"
               : std::string()));
    return scene;
  } catch (const std::exception& e) {
    return Status::internal(path + ": import failed: " + e.what());
  }
}

}  // namespace penumbra::bake
