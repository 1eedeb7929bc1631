// Small glTF 2.0 files written by tests (JSON with base64 data-URI buffers and PNG images), so each
// material case is a file a test controls to the byte: what the importer, the bake and the
// renderer are then checked against.
#pragma once

#include <stb_image_write.h>
#include <nlohmann/json.hpp>

#include <glm/common.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace penumbra::test {

inline std::string base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t v = std::uint32_t(std::uint8_t(bytes[i])) << 16 |
                            std::uint32_t(std::uint8_t(bytes[i + 1])) << 8 |
                            std::uint8_t(bytes[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out += k[(v >> s) & 63];
  }
  if (i < bytes.size()) {
    std::uint32_t v = std::uint32_t(std::uint8_t(bytes[i])) << 16;
    if (i + 1 < bytes.size()) v |= std::uint32_t(std::uint8_t(bytes[i + 1])) << 8;
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? k[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

// RGBA8 pixels (row 0 the top) as PNG bytes.
inline std::string pngBytes(int w, int h, const std::vector<std::uint8_t>& rgba) {
  std::string out;
  stbi_write_png_to_func(
      [](void* c, void* d, int n) {
        static_cast<std::string*>(c)->append(static_cast<char*>(d), n);
      },
      &out, w, h, 4, rgba.data(), w * 4);
  return out;
}

// One primitive's data; empty arrays are left out of the file.
struct GltfPrimitive {
  std::vector<glm::vec3> positions, normals;
  std::vector<glm::vec2> texcoords;
  std::vector<std::uint32_t> indices;
  std::vector<glm::vec4> joints, weights;  // JOINTS_0 (written as unsigned short), WEIGHTS_0
  int material = -1;
};

// Builds a glTF document: add buffers' bytes as accessors, meshes, nodes, materials, images.
class GltfWriter {
 public:
  nlohmann::json doc = {{"asset", {{"version", "2.0"}}},
                        {"scene", 0},
                        {"scenes", {{{"nodes", nlohmann::json::array()}}}}};

  int accessor(const void* data, std::size_t bytes, std::size_t count, int componentType,
               const char* type) {
    while (bin_.size() % 4) bin_.push_back('\0');
    const std::size_t offset = bin_.size();
    bin_.append(static_cast<const char*>(data), bytes);
    doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}});
    doc["accessors"].push_back({{"bufferView", doc["bufferViews"].size() - 1},
                                {"componentType", componentType},
                                {"count", count},
                                {"type", type}});
    return int(doc["accessors"].size()) - 1;
  }

  int mesh(const GltfPrimitive& p) {
    nlohmann::json attributes;
    const int a =
        accessor(p.positions.data(), p.positions.size() * 12, p.positions.size(), 5126, "VEC3");
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const glm::vec3& v : p.positions) {
      lo = glm::min(lo, v);
      hi = glm::max(hi, v);
    }
    doc["accessors"][a]["min"] = {lo.x, lo.y, lo.z};
    doc["accessors"][a]["max"] = {hi.x, hi.y, hi.z};
    attributes["POSITION"] = a;
    if (!p.normals.empty())
      attributes["NORMAL"] =
          accessor(p.normals.data(), p.normals.size() * 12, p.normals.size(), 5126, "VEC3");
    if (!p.texcoords.empty())
      attributes["TEXCOORD_0"] =
          accessor(p.texcoords.data(), p.texcoords.size() * 8, p.texcoords.size(), 5126, "VEC2");
    if (!p.joints.empty()) {
      std::vector<std::uint16_t> j;
      for (const glm::vec4& v : p.joints)
        for (int c = 0; c < 4; ++c) j.push_back(std::uint16_t(v[c]));
      attributes["JOINTS_0"] = accessor(j.data(), j.size() * 2, p.joints.size(), 5123, "VEC4");
      attributes["WEIGHTS_0"] =
          accessor(p.weights.data(), p.weights.size() * 16, p.weights.size(), 5126, "VEC4");
    }
    nlohmann::json prim = {{"attributes", attributes}};
    prim["indices"] =
        accessor(p.indices.data(), p.indices.size() * 4, p.indices.size(), 5125, "SCALAR");
    if (p.material >= 0) prim["material"] = p.material;
    doc["meshes"].push_back({{"primitives", {prim}}});
    return int(doc["meshes"].size()) - 1;
  }

  // A node (in the scene when `root`), its mesh (or -1) and optional TRS.
  int node(int mesh, bool root = true, const nlohmann::json& extra = nlohmann::json::object()) {
    nlohmann::json n = extra;
    if (mesh >= 0) n["mesh"] = mesh;
    doc["nodes"].push_back(n);
    const int index = int(doc["nodes"].size()) - 1;
    if (root) doc["scenes"][0]["nodes"].push_back(index);
    return index;
  }

  int material(const nlohmann::json& m) {
    doc["materials"].push_back(m);
    return int(doc["materials"].size()) - 1;
  }

  // A texture on a PNG image; returns the texture index.
  int texture(int w, int h, const std::vector<std::uint8_t>& rgba) {
    doc["images"].push_back({{"uri", "data:image/png;base64," + base64(pngBytes(w, h, rgba))}});
    doc["textures"].push_back({{"source", doc["images"].size() - 1}});
    return int(doc["textures"].size()) - 1;
  }

  void write(const std::string& path) {
    doc["buffers"] = {{{"byteLength", bin_.size()},
                       {"uri", "data:application/octet-stream;base64," + base64(bin_)}}};
    std::ofstream(path) << doc.dump(1);
  }

 private:
  std::string bin_;
};

// A square of side `size` at height y, normal +Y (counter-clockwise seen from above) or −Y, split
// into n×n cells; UV (0,0) at its −x −z corner, (1,1) at +x +z.
inline GltfPrimitive gridQuad(float size, float y, int n, bool up = true) {
  GltfPrimitive p;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const float u = float(i) / n, v = float(j) / n;
      p.positions.emplace_back((u - 0.5f) * size, y, (v - 0.5f) * size);
      p.normals.emplace_back(0.0f, up ? 1.0f : -1.0f, 0.0f);
      p.texcoords.emplace_back(u, v);
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const std::uint32_t a = std::uint32_t(j * (n + 1) + i), b = a + 1,
                          c = a + std::uint32_t(n + 1), d = c + 1;
      // +z is "down" in UV; seen from +Y, (a, c, b) runs counter-clockwise.
      if (up)
        p.indices.insert(p.indices.end(), {a, c, b, b, c, d});
      else
        p.indices.insert(p.indices.end(), {a, b, c, b, d, c});
    }
  return p;
}

}  // namespace penumbra::test
