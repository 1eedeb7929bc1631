// STL reader (3D Systems, "StereoLithography Interface Specification", 1989): binary (80-byte
// header, uint32 facet count, 50 bytes per facet) and ASCII (solid / facet / outer loop / vertex).
#include "mesh_readers.h"
#include "mesh_text.h"

#include <cstring>
#include <limits>

namespace penumbra::bake::detail {
namespace {

using core::Status;

Status readBinary(const std::string& path, const std::vector<unsigned char>& bytes,
                  std::uint32_t count, MeshObject& mesh) {
  if (std::uint64_t(count) * 3 > std::numeric_limits<std::uint32_t>::max())
    return Status::invalid(path + ": too many facets for 32-bit indices");
  mesh.positions.resize(std::size_t(count) * 3);
  mesh.indices.resize(std::size_t(count) * 3);
  for (std::size_t f = 0; f < count; ++f) {
    const unsigned char* facet = bytes.data() + 84 + 50 * f;
    for (int k = 0; k < 3; ++k) {
      float xyz[3];
      std::memcpy(xyz, facet + 12 + 12 * k, 12);  // after the facet normal
      mesh.positions[3 * f + std::size_t(k)] = glm::vec3(xyz[0], xyz[1], xyz[2]);
      mesh.indices[3 * f + std::size_t(k)] = std::uint32_t(3 * f + std::size_t(k));
    }
  }
  return Status::ok();
}

Status readAscii(const std::string& path, const std::vector<unsigned char>& bytes, MeshObject& mesh,
                 MeshReadResult& result) {
  TextCursor in(bytes.data(), bytes.data() + bytes.size());
  if (in.anyWord() != "solid") return Status::invalid(path + ": ASCII STL must start with 'solid'");
  in.nextLine();  // the solid's name
  std::vector<std::uint32_t> corners;
  bool inFacet = false;
  for (std::string_view w = in.anyWord(); !w.empty(); w = in.anyWord()) {
    if (w == "facet") {
      inFacet = true;
      corners.clear();
      in.nextLine();  // "normal nx ny nz": preparation computes normals
    } else if (w == "vertex") {
      double c[3];
      for (double& x : c)
        if (!in.number(&x))
          return Status::invalid(path + ": line " + std::to_string(in.line()) +
                                 ": 'vertex' needs three numbers");
      if (mesh.positions.size() >= std::numeric_limits<std::uint32_t>::max())
        return Status::invalid(path + ": too many vertices for 32-bit indices");
      corners.push_back(std::uint32_t(mesh.positions.size()));
      mesh.positions.emplace_back(float(c[0]), float(c[1]), float(c[2]));
    } else if (w == "endfacet") {
      if (!inFacet || corners.size() < 3)
        ++result.dropped;
      else
        appendFan(corners, mesh);
      inFacet = false;
      corners.clear();
    } else if (w == "endsolid") {
      break;
    } else if (w != "outer" && w != "loop" && w != "endloop") {
      return Status::invalid(path + ": line " + std::to_string(in.line()) + ": unexpected word '" +
                             std::string(w.substr(0, 40)) + "' in ASCII STL");
    }
  }
  if (inFacet) return Status::invalid(path + ": truncated ASCII STL (a facet is not closed)");
  return Status::ok();
}

}  // namespace

Status readStl(const std::string& path, const std::vector<unsigned char>& bytes, MeshObject& mesh,
               MeshReadResult& result) {
  if (bytes.size() >= 84) {
    std::uint32_t count;
    std::memcpy(&count, bytes.data() + 80, 4);
    if (84 + 50 * std::uint64_t(count) == bytes.size()) return readBinary(path, bytes, count, mesh);
  }
  const bool solid = bytes.size() >= 5 && std::memcmp(bytes.data(), "solid", 5) == 0;
  if (solid) return readAscii(path, bytes, mesh, result);
  if (bytes.size() < 84) return Status::invalid(path + ": too short for an STL file");
  std::uint32_t count;
  std::memcpy(&count, bytes.data() + 80, 4);
  return Status::invalid(path + ": truncated binary STL: the header declares " +
                         std::to_string(count) + " facets (" +
                         std::to_string(84 + 50 * std::uint64_t(count)) + " bytes), the file has " +
                         std::to_string(bytes.size()));
}

}  // namespace penumbra::bake::detail
