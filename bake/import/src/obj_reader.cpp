// Wavefront OBJ reader (Wavefront Technologies, "Object Files (.obj)", Advanced Visualizer manual,
// appendix B1): geometric vertices, vertex normals and faces; the rest of the statements are
// skipped. Faces are read as they come, so memory stays a small multiple of the file's size.
#include "mesh_readers.h"
#include "mesh_text.h"

#include <charconv>
#include <limits>

namespace penumbra::bake::detail {
namespace {

using core::Status;

// One face corner "v", "v/t", "v/t/n" or "v//n" as 1-based (negative: relative) numbers; 0 when a
// part is absent. False when the word is not a corner.
bool parseCorner(std::string_view w, std::int64_t* v, std::int64_t* n) {
  *v = 0;
  *n = 0;
  std::int64_t part[3] = {0, 0, 0};
  int k = 0;
  const char* p = w.data();
  const char* end = w.data() + w.size();
  while (k < 3) {
    if (p < end && *p != '/') {
      if (*p == '+') ++p;
      const auto r = std::from_chars(p, end, part[k]);
      if (r.ec != std::errc() || part[k] == 0) return false;
      p = r.ptr;
    }
    ++k;
    if (p == end) break;
    if (*p != '/') return false;
    ++p;
  }
  if (p != end || part[0] == 0) return false;
  *v = part[0];
  *n = part[2];
  return true;
}

// 1-based or negative (relative to the `count` read so far) to 0-based; -1 when out of range.
std::int64_t resolve(std::int64_t i, std::size_t count) {
  const std::int64_t c = static_cast<std::int64_t>(count);
  const std::int64_t z = i > 0 ? i - 1 : c + i;
  return z >= 0 && z < c ? z : -1;
}

}  // namespace

Status readObj(const std::string& path, const std::vector<unsigned char>& bytes, MeshObject& mesh,
               MeshReadResult& result) {
  TextCursor in(bytes.data(), bytes.data() + bytes.size());
  std::vector<glm::vec3> fileNormals;
  struct Corner {
    std::int64_t v, n;
  };
  std::vector<std::uint32_t> corners;
  std::vector<Corner> pending;  // faces' corners, resolved once all vertices are known
  std::vector<std::size_t> faceEnds;
  while (!in.atEnd()) {
    const std::size_t line = in.line();
    const std::string_view key = in.word();
    if (key == "v" || key == "vn") {
      double xyz[3];
      for (double& c : xyz)
        if (!in.number(&c))
          return Status::invalid(path + ": line " + std::to_string(line) + ": '" +
                                 std::string(key) + "' needs three numbers");
      const glm::vec3 p{float(xyz[0]), float(xyz[1]), float(xyz[2])};
      if (key == "v")
        mesh.positions.push_back(p);
      else
        fileNormals.push_back(p);
    } else if (key == "f") {
      // Relative indices count back from the vertices read so far (the OBJ rule), so they are
      // resolved now; positive ones may name vertices defined later and are checked at the end.
      for (std::string_view w = in.word(); !w.empty(); w = in.word()) {
        std::int64_t v, vn;
        if (!parseCorner(w, &v, &vn))
          return Status::invalid(path + ": line " + std::to_string(line) + ": bad face corner '" +
                                 std::string(w.substr(0, 40)) + "'");
        if (v < 0) v = static_cast<std::int64_t>(mesh.positions.size()) + v + 1;
        if (vn < 0) vn = static_cast<std::int64_t>(fileNormals.size()) + vn + 1;
        pending.push_back({v <= 0 ? std::numeric_limits<std::int64_t>::max() : v, vn});
      }
      faceEnds.push_back(pending.size());
    }
    in.nextLine();
  }

  // Corners to faces; a vertex takes the first normal a corner gives it.
  const std::size_t count = mesh.positions.size();
  std::vector<std::int64_t> vertexNormal(fileNormals.empty() ? 0 : count, -1);
  std::size_t begin = 0;
  for (const std::size_t end : faceEnds) {
    corners.clear();
    bool ok = end - begin >= 3;
    for (std::size_t c = begin; c < end && ok; ++c) {
      const std::int64_t v = resolve(pending[c].v, count);
      if (v < 0) {
        ok = false;
        break;
      }
      corners.push_back(std::uint32_t(v));
      if (!vertexNormal.empty() && pending[c].n != 0 && vertexNormal[std::size_t(v)] < 0)
        vertexNormal[std::size_t(v)] = resolve(pending[c].n, fileNormals.size());
    }
    if (ok)
      appendFan(corners, mesh);
    else
      ++result.dropped;
    begin = end;
  }
  bool anyNormal = false;
  for (std::int64_t n : vertexNormal) anyNormal = anyNormal || n >= 0;
  if (anyNormal) {
    // Vertices no corner gave a normal keep a zero one, which preparation generates.
    mesh.normals.assign(count, glm::vec3(0.0f));
    for (std::size_t v = 0; v < count; ++v)
      if (vertexNormal[v] >= 0) mesh.normals[v] = fileNormals[std::size_t(vertexNormal[v])];
  }
  return Status::ok();
}

}  // namespace penumbra::bake::detail
