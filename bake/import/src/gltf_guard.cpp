// Hostile-input guards of the glTF importer (glTF 2.0 §3.5.2 node hierarchy as disjoint strict
// trees, §2.8 URIs; tinygltf's FsCallbacks and image-loader hooks).
#include "gltf_guard.h"

#include <penumbra/bake/input_file.h>

#include <stb_image.h>

#include <glm/matrix.hpp>

#include <cmath>
#include <cstdio>

namespace penumbra::bake::detail {
namespace {

using core::Status;

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool fileExists(const std::string& path, void* user) {
  // tinygltf falls back to the current directory ("./uri") when the file is not beside the
  // asset; only the asset's own directory is searched here.
  const std::string& base = *static_cast<const std::string*>(user);
  if (!base.empty()) {
    const std::string prefix = base.back() == '/' ? base : base + "/";
    if (path.compare(0, prefix.size(), prefix) != 0) return false;
  }
  return checkInputFile(path).isOk();
}

std::string expandPath(const std::string& path, void*) {
  return path;  // tinygltf's default runs wordexp(3) on it
}

bool readWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                   void*) {
  const Status s = readInputFile(path, out);
  if (!s && err) *err = s.message();
  return s.isOk();
}

bool refuseWrite(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err = "the importer writes no files";
  return false;
}

bool loadImage(tinygltf::Image* image, const int index, std::string* err, std::string* warn,
               int reqWidth, int reqHeight, const unsigned char* bytes, int size, void* user) {
  int w = 0, h = 0, comp = 0;
  if (stbi_info_from_memory(bytes, size, &w, &h, &comp) &&
      static_cast<long long>(w) * h > kMaxGltfImagePixels) {
    if (err)
      *err += "image " + std::to_string(index) + " is " + std::to_string(w) + "x" +
              std::to_string(h) + ", more than the " + std::to_string(kMaxGltfImagePixels) +
              " pixels a base-colour image may have\n";
    return false;
  }
  return tinygltf::LoadImageData(image, index, err, warn, reqWidth, reqHeight, bytes, size, user);
}

}  // namespace

Status checkJsonDepth(const std::string& path, const std::string& json) {
  int depth = 0;
  bool inString = false;
  for (std::size_t i = 0; i < json.size(); ++i) {
    const char c = json[i];
    if (inString) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        inString = false;
    } else if (c == '"') {
      inString = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxGltfJsonDepth)
        return Status::invalid(path + ": JSON nests deeper than " +
                               std::to_string(kMaxGltfJsonDepth) + " levels (at byte " +
                               std::to_string(i) + ")");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return Status::ok();
}

std::string decodeUriPercent(const std::string& uri) {
  std::string out;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && hexValue(uri[i + 1]) >= 0 &&
        hexValue(uri[i + 2]) >= 0) {
      out += static_cast<char>(hexValue(uri[i + 1]) * 16 + hexValue(uri[i + 2]));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

void guardLoader(tinygltf::TinyGLTF& loader, const std::string* baseDir) {
  tinygltf::FsCallbacks fs;
  fs.FileExists = &fileExists;
  fs.ExpandFilePath = &expandPath;
  fs.ReadWholeFile = &readWholeFile;
  fs.WriteWholeFile = &refuseWrite;
  fs.user_data = const_cast<std::string*>(baseDir);
  loader.SetFsCallbacks(fs);
  loader.SetImageLoader(&loadImage, nullptr);
}

Status checkNodeForest(const std::string& path, const tinygltf::Model& model,
                       const std::vector<int>& roots) {
  std::vector<int> reached(model.nodes.size(), -1);  // the parent it was reached from (-2: root)
  std::vector<std::pair<int, int>> stack;            // (node, parent)
  for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.push_back({*it, -2});
  std::size_t instances = 0, vertices = 0;
  while (!stack.empty()) {
    const auto [node, parent] = stack.back();
    stack.pop_back();
    if (node < 0 || static_cast<std::size_t>(node) >= model.nodes.size())
      return Status::invalid(path + ": node index " + std::to_string(node) + " does not exist");
    if (reached[node] != -1) {
      const auto from = [](int p) {
        return p == -2 ? std::string("the scene's roots")
                       : "node " + std::to_string(p) + "'s children";
      };
      const std::string where = reached[node] == parent
                                    ? "listed twice among " + from(parent)
                                    : "in " + from(reached[node]) + " and in " + from(parent);
      return Status::invalid(path + ": node " + std::to_string(node) + " is reached twice (" +
                             where +
                             "); glTF node hierarchies must be trees (one parent per node, no "
                             "cycles)");
    }
    reached[node] = parent;
    const tinygltf::Node& n = model.nodes[node];
    if (n.mesh >= 0 && static_cast<std::size_t>(n.mesh) < model.meshes.size()) {
      for (const tinygltf::Primitive& prim : model.meshes[n.mesh].primitives) {
        ++instances;
        const auto pos = prim.attributes.find("POSITION");
        if (pos != prim.attributes.end() && pos->second >= 0 &&
            static_cast<std::size_t>(pos->second) < model.accessors.size())
          vertices += model.accessors[pos->second].count;
      }
      if (instances > kMaxGltfInstances || vertices > kMaxGltfInstancedVertices)
        return Status::invalid(
            path + ": the node hierarchy places more than " +
            (instances > kMaxGltfInstances
                 ? std::to_string(kMaxGltfInstances) + " mesh primitive instances"
                 : std::to_string(kMaxGltfInstancedVertices) + " vertices") +
            " (a bake's limit)");
    }
    for (auto c = n.children.rbegin(); c != n.children.rend(); ++c) stack.push_back({*c, node});
  }
  return Status::ok();
}

Status checkMeshTransform(const std::string& path, int node, const glm::dmat4& world) {
  const std::string who = path + ": node " + std::to_string(node);
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(world[c][r]))
        return Status::invalid(who + ": its world transform is not finite");
  const glm::dmat3 linear(world);
  // hypot: a length of 1e-300 must not underflow to 0 on the way.
  const auto length = [](const glm::dvec3& v) { return std::hypot(std::hypot(v.x, v.y), v.z); };
  const double l0 = length(linear[0]), l1 = length(linear[1]), l2 = length(linear[2]);
  for (double l : {l0, l1, l2})
    if (l != 0 && !(l >= 1e-30 && l <= 1e30)) {  // 0 is reported as singular below
      char scale[32];
      std::snprintf(scale, sizeof scale, "%g", l);
      return Status::invalid(who + ": its world transform scales by " + scale +
                             ", outside 1e-30..1e30 (positions would collapse or overflow as " +
                             "float)");
    }
  const double det = glm::determinant(linear);
  if (!(l0 > 0 && l1 > 0 && l2 > 0) || !(std::abs(det) > 1e-12 * l0 * l1 * l2))
    return Status::invalid(who + ": its world transform is singular (a scale of 0 or a matrix " +
                           "that collapses the mesh); the mesh would bake to zero transfer");
  return Status::ok();
}

}  // namespace penumbra::bake::detail
