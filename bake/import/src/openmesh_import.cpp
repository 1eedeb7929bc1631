// PLY / OBJ / OFF / STL import through OpenMesh IO (OpenMesh 9 readers). OpenMesh's importer
// drops faces with repeated or invalid vertex indices and re-adds non-manifold ("complex edge")
// faces on duplicated vertices; both are reported as warnings here.
#include "importers.h"

// MeshIO must come before the kernel headers (OpenMesh's documented include order).
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace penumbra::bake::detail {
namespace {

using core::Status;
using OmMesh = OpenMesh::TriMesh_ArrayKernelT<>;

const char* extensionFor(MeshFormat f) {
  switch (f) {
    case MeshFormat::kPly:
      return "ply";
    case MeshFormat::kObj:
      return "obj";
    case MeshFormat::kOff:
      return "off";
    case MeshFormat::kStl:
      return "stl";
    default:
      return "";
  }
}

struct PlyHeader {
  bool ascii = false;
  std::size_t vertices = 0;
  std::size_t faces = 0;
  std::size_t headerBytes = 0;
  std::size_t vertexBytes = 0;  // binary: bytes per vertex record (0 when it has a list)
};

std::size_t plyTypeSize(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32")
    return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

// Just enough of the PLY header to tell a truncated file from a complete one: OpenMesh's reader
// accepts a file that ends early and returns the vertices it got.
Status readPlyHeader(const std::string& path, const std::vector<unsigned char>& bytes,
                     PlyHeader& h) {
  const std::string text(bytes.begin(), bytes.begin() + std::min<std::size_t>(bytes.size(), 65536));
  const std::size_t end = text.find("end_header");
  if (end == std::string::npos) return Status::invalid(path + ": PLY header has no end_header");
  std::size_t eol = text.find('\n', end);
  h.headerBytes = eol == std::string::npos ? text.size() : eol + 1;
  std::istringstream in(text.substr(0, end));
  std::string line;
  std::string element;
  bool vertexHasList = false;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "format") {
      std::string f;
      ls >> f;
      h.ascii = f == "ascii";
    } else if (word == "element") {
      std::size_t n = 0;
      ls >> element >> n;
      if (element == "vertex") h.vertices = n;
      if (element == "face") h.faces = n;
    } else if (word == "property" && element == "vertex") {
      std::string type;
      ls >> type;
      if (type == "list") vertexHasList = true;
      h.vertexBytes += plyTypeSize(type);
    }
  }
  if (vertexHasList) h.vertexBytes = 0;
  return Status::ok();
}

Status checkPlyComplete(const std::string& path, const std::vector<unsigned char>& bytes,
                        const PlyHeader& h) {
  if (h.ascii) {
    std::size_t lines = 0;
    bool content = false;
    for (std::size_t i = h.headerBytes; i < bytes.size(); ++i) {
      if (bytes[i] == '\n') {
        lines += content;
        content = false;
      } else if (bytes[i] != ' ' && bytes[i] != '\t' && bytes[i] != '\r') {
        content = true;
      }
    }
    lines += content;
    if (lines < h.vertices + h.faces)
      return Status::invalid(path + ": truncated PLY: header declares " +
                             std::to_string(h.vertices) + " vertices and " +
                             std::to_string(h.faces) + " faces, file has " + std::to_string(lines) +
                             " data lines");
  } else if (h.vertexBytes > 0) {
    // Each face needs at least a 1-byte count and three 1-byte indices.
    const std::size_t need = h.headerBytes + h.vertices * h.vertexBytes + h.faces * 4;
    if (bytes.size() < need)
      return Status::invalid(path + ": truncated PLY: " + std::to_string(bytes.size()) +
                             " bytes, the header needs at least " + std::to_string(need));
  }
  return Status::ok();
}

}  // namespace

Status importOpenMesh(const std::string& path, const std::vector<unsigned char>& bytes,
                      MeshFormat format, ImportedScene& scene) {
  PlyHeader ply;
  if (format == MeshFormat::kPly) {
    if (Status s = readPlyHeader(path, bytes, ply); !s) return s;
    if (Status s = checkPlyComplete(path, bytes, ply); !s) return s;
  }
  OmMesh mesh;
  mesh.request_vertex_normals();
  // STL stores facet normals only; asking its reader for vertex normals yields values that are not
  // the file's, so STL normals are always generated.
  OpenMesh::IO::Options opt = format == MeshFormat::kStl ? OpenMesh::IO::Options::Default
                                                         : OpenMesh::IO::Options::VertexNormal;
  bool ok = false;
  // OpenMesh's readers chat on stderr ("Unsupported keyword" for every PLY comment word); a build
  // tool prints one line per failure and nothing else, so its streams are muted and the importer
  // reports what matters itself.
  omlog().disable();
  omout().disable();
  omerr().disable();
  try {
    const std::string ext = std::filesystem::path(path).extension().string();
    std::string lower = ext;
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (lower == std::string(".") + extensionFor(format)) {
      ok = OpenMesh::IO::read_mesh(mesh, path, opt);
    } else {
      // The name does not say the format: hand OpenMesh the bytes with the detected extension.
      std::ifstream in(path, std::ios::binary);
      ok = OpenMesh::IO::read_mesh(mesh, in, extensionFor(format), opt);
    }
  } catch (const std::exception& e) {
    return Status::invalid(path + ": mesh reader failed: " + e.what());
  }
  if (!ok)
    return Status::invalid(path + ": OpenMesh could not parse it as " +
                           std::string(extensionFor(format)));
  if (format == MeshFormat::kPly) {
    if (mesh.n_vertices() < ply.vertices)
      return Status::invalid(path + ": truncated PLY: read " + std::to_string(mesh.n_vertices()) +
                             " of " + std::to_string(ply.vertices) + " vertices");
    if (mesh.n_vertices() > ply.vertices)
      scene.warnings.push_back(path + ": " + std::to_string(mesh.n_vertices() - ply.vertices) +
                               " vertices duplicated by the reader for non-manifold faces");
  }

  MeshObject obj;
  obj.name = std::filesystem::path(path).stem().string();
  const bool hasNormals =
      format != MeshFormat::kStl && opt.check(OpenMesh::IO::Options::VertexNormal);
  obj.positions.reserve(mesh.n_vertices());
  for (const auto vh : mesh.vertices()) {
    const auto& p = mesh.point(vh);
    obj.positions.emplace_back(p[0], p[1], p[2]);
  }
  if (hasNormals) {
    obj.normals.reserve(mesh.n_vertices());
    for (const auto vh : mesh.vertices()) {
      const auto& n = mesh.normal(vh);
      obj.normals.emplace_back(n[0], n[1], n[2]);
    }
  }
  obj.indices.reserve(mesh.n_faces() * 3);
  for (const auto fh : mesh.faces())
    for (const auto vh : mesh.fv_range(fh))
      obj.indices.push_back(static_cast<std::uint32_t>(vh.idx()));
  if (format == MeshFormat::kPly && mesh.n_faces() < ply.faces)
    scene.warnings.push_back(path + ": the reader dropped " +
                             std::to_string(ply.faces - mesh.n_faces()) +
                             " faces (repeated or invalid vertex indices)");
  scene.sourceMeshes = 1;
  scene.sourcePrimitives = 1;
  scene.objects.push_back(std::move(obj));
  return Status::ok();
}

}  // namespace penumbra::bake::detail
