// OFF reader (Geomview "OFF" object file format, ASCII): header keyword with its ST/C/N prefixes,
// vertex and face counts checked against the bytes present, one vertex per line, polygons of any
// size (mesh_readers.h).
#include "mesh_readers.h"
#include "mesh_text.h"

#include <limits>

namespace penumbra::bake::detail {
namespace {

using core::Status;

// Blank lines and '#' comments between records.
void skipComments(TextCursor& in) {
  for (;;) {
    in.skipBlanks(true);
    if (!in.take('#')) return;
    in.nextLine();
  }
}

}  // namespace

Status readOff(const std::string& path, const std::vector<unsigned char>& bytes, MeshObject& mesh,
               MeshReadResult& result) {
  TextCursor in(bytes.data(), bytes.data() + bytes.size());
  skipComments(in);
  std::string_view key = in.word();
  bool normals = false;
  if (key.size() < 3 || key.substr(key.size() - 3) != "OFF")
    return Status::invalid(path + ": wrong magic: an OFF file must start with 'OFF'");
  for (std::string_view prefix = key.substr(0, key.size() - 3); !prefix.empty();) {
    if (prefix.substr(0, 2) == "ST") {
      prefix.remove_prefix(2);
    } else if (prefix[0] == 'C') {
      prefix.remove_prefix(1);
    } else if (prefix[0] == 'N') {
      normals = true;
      prefix.remove_prefix(1);
    } else {
      return Status::invalid(path + ": unsupported OFF variant '" + std::string(key.substr(0, 16)) +
                             "' (4D and n-dimensional OFF are not meshes in 3D)");
    }
  }
  if (in.peekWord() == "BINARY")
    return Status::invalid(path + ": binary OFF is not supported (write it as ASCII OFF or PLY)");
  skipComments(in);
  std::int64_t nv = 0, nf = 0, ne = 0;
  if (!in.integer(&nv, true) || !in.integer(&nf, true) || nv < 0 || nf < 0)
    return Status::invalid(path + ": OFF header needs non-negative vertex and face counts");
  in.integer(&ne);  // the edge count is optional and unused
  in.nextLine();
  // At least "0 0 0\n" per vertex and "0\n" per face.
  const std::uint64_t left = in.remaining();
  if (std::uint64_t(nv) > left / 6 || std::uint64_t(nf) > (left - std::uint64_t(nv) * 6) / 2)
    return Status::invalid(path + ": truncated OFF: the header declares " + std::to_string(nv) +
                           " vertices and " + std::to_string(nf) + " faces, more than the " +
                           std::to_string(left) + " bytes after it can hold");
  if (std::uint64_t(nv) > std::numeric_limits<std::uint32_t>::max())
    return Status::invalid(path + ": too many vertices for 32-bit indices");

  mesh.positions.resize(std::size_t(nv));
  if (normals) mesh.normals.resize(std::size_t(nv));
  for (std::int64_t v = 0; v < nv; ++v) {
    skipComments(in);
    double c[6] = {0, 0, 0, 0, 0, 0};
    for (int k = 0; k < (normals ? 6 : 3); ++k)
      if (!in.number(&c[k]))
        return Status::invalid(path + ": truncated OFF: vertex " + std::to_string(v) + " of " +
                               std::to_string(nv) + " (line " + std::to_string(in.line()) +
                               ") is cut off or malformed");
    mesh.positions[std::size_t(v)] = glm::vec3(float(c[0]), float(c[1]), float(c[2]));
    if (normals) mesh.normals[std::size_t(v)] = glm::vec3(float(c[3]), float(c[4]), float(c[5]));
    in.nextLine();
  }
  std::vector<std::uint32_t> corners;
  for (std::int64_t f = 0; f < nf; ++f) {
    skipComments(in);
    std::int64_t k = 0;
    if (!in.integer(&k))
      return Status::invalid(path + ": truncated OFF: face " + std::to_string(f) + " of " +
                             std::to_string(nf) + " is cut off or malformed");
    // A polygon's indices take at least two bytes each.
    if (k < 0 || std::uint64_t(k) > in.remaining() / 2)
      return Status::invalid(path + ": OFF face " + std::to_string(f) + " declares " +
                             std::to_string(k) + " vertices, more than the file holds");
    corners.clear();
    bool inRange = true;
    for (std::int64_t i = 0; i < k; ++i) {
      std::int64_t v;
      if (!in.integer(&v, true))
        return Status::invalid(path + ": truncated OFF: face " + std::to_string(f) +
                               " is cut off or malformed");
      if (v < 0 || v >= nv)
        inRange = false;
      else
        corners.push_back(std::uint32_t(v));
    }
    if (!inRange || corners.size() < 3)
      ++result.dropped;
    else
      appendFan(corners, mesh);
    in.nextLine();  // a face colour may follow
  }
  return Status::ok();
}

}  // namespace penumbra::bake::detail
