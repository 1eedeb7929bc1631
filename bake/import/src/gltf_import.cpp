// glTF 2.0 import (Khronos glTF 2.0 specification, §3.6 accessors, §3.5 node hierarchy, §3.7.2
// primitive modes) through tinygltf, with KHR_draco_mesh_compression decoded by tinygltf + Draco.
#include "gltf_guard.h"
#include "importers.h"
#include "tinygltf_config.h"

#include <penumbra/bake/input_file.h>

#include <draco/compression/decode.h>
#include <draco/core/decoder_buffer.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

namespace penumbra::bake::detail {
namespace {

using core::Status;
using Json = nlohmann::json;

std::string primitiveWhere(const std::string& path, const tinygltf::Model& model, int mesh,
                           int prim) {
  std::ostringstream s;
  s << path << ": mesh " << mesh;
  if (!model.meshes[mesh].name.empty()) s << " ('" << model.meshes[mesh].name << "')";
  s << " primitive " << prim;
  return s.str();
}

// The GLB container (glTF 2.0 §4.4): 12-byte header, then a JSON chunk and an optional BIN chunk.
// tinygltf checks less than this (and reads past a short file's end in some versions), so the
// container is validated here first.
Status extractGlbJson(const std::string& path, const std::vector<unsigned char>& bytes,
                      std::string& json, std::string& bin) {
  auto u32 = [&](std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, bytes.data() + at, 4);
    return v;
  };
  if (bytes.size() < 20)
    return Status::invalid(path + ": truncated GLB (" + std::to_string(bytes.size()) + " bytes)");
  if (std::memcmp(bytes.data(), "glTF", 4) != 0)
    return Status::invalid(path + ": not a GLB file (magic is not 'glTF')");
  if (u32(4) != 2)
    return Status::invalid(path + ": GLB version " + std::to_string(u32(4)) + ", expected 2");
  const std::uint64_t total = u32(8);
  if (total > bytes.size())
    return Status::invalid(path + ": truncated GLB: header says " + std::to_string(total) +
                           " bytes, file has " + std::to_string(bytes.size()));
  const std::uint64_t jsonLength = u32(12);
  if (u32(16) != 0x4E4F534Au) return Status::invalid(path + ": GLB's first chunk is not JSON");
  if (20 + jsonLength > total)
    return Status::invalid(path + ": truncated GLB: JSON chunk of " + std::to_string(jsonLength) +
                           " bytes runs past the end of the file");
  std::uint64_t at = 20 + ((jsonLength + 3) & ~std::uint64_t{3});
  if (at < total) {
    if (at + 8 > total) return Status::invalid(path + ": truncated GLB: BIN chunk header cut off");
    const std::uint64_t binLength = u32(at);
    if (at + 8 + binLength > total)
      return Status::invalid(path + ": truncated GLB: BIN chunk of " + std::to_string(binLength) +
                             " bytes runs past the end of the file");
    bin.assign(reinterpret_cast<const char*>(bytes.data()) + at + 8, binLength);
  }
  json.assign(reinterpret_cast<const char*>(bytes.data()) + 20, jsonLength);
  return Status::ok();
}

bool isIndex(const Json& v, std::size_t size) {
  return v.is_number_integer() && v.get<long long>() >= 0 &&
         static_cast<std::size_t>(v.get<long long>()) < size;
}

std::string decodeBase64(const std::string& in) {
  std::string out;
  std::uint32_t acc = 0;
  int bits = 0;
  for (char ch : in) {
    int v;
    if (ch >= 'A' && ch <= 'Z')
      v = ch - 'A';
    else if (ch >= 'a' && ch <= 'z')
      v = ch - 'a' + 26;
    else if (ch >= '0' && ch <= '9')
      v = ch - '0' + 52;
    else if (ch == '+' || ch == '-')
      v = 62;
    else if (ch == '/' || ch == '_')
      v = 63;
    else
      continue;
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((acc >> bits) & 0xFF));
    }
  }
  return out;
}

// The bytes of buffer `b` (GLB BIN chunk, data URI or external file); empty when unavailable.
std::string bufferBytes(const Json& buffer, const std::filesystem::path& base,
                        const std::string& glbBin) {
  if (!buffer.is_object() || !buffer.contains("uri") || !buffer["uri"].is_string()) return glbBin;
  const std::string uri = buffer["uri"].get<std::string>();
  if (uri.rfind("data:", 0) == 0) {
    const std::size_t comma = uri.find(',');
    return comma == std::string::npos ? std::string() : decodeBase64(uri.substr(comma + 1));
  }
  std::string bytes;
  if (!readInputFile((base / decodeUriPercent(uri)).string(), &bytes)) bytes.clear();
  return bytes;
}

// tinygltf 2.7.0 dereferences a null attribute when an extension's attribute id is not in the
// Draco stream, and reports a failed decode only as a later accessor error. Decode once here to
// give a clear message (costs a second decode of each Draco primitive).
Status checkDracoStream(const std::string& where, const std::string& data, const Json& attributes) {
  draco::DecoderBuffer buffer;
  buffer.Init(data.data(), data.size());
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok())
    return Status::invalid(where + "Draco decoding failed: " + decoded.status().error_msg_string());
  const std::unique_ptr<draco::Mesh>& mesh = decoded.value();
  for (const auto& [name, id] : attributes.items())
    if (mesh->GetAttributeByUniqueId(id.get<std::uint32_t>()) == nullptr)
      return Status::invalid(where + "Draco attribute '" + name + "' id " +
                             std::to_string(id.get<long long>()) + " is not in the Draco stream");
  return Status::ok();
}

// tinygltf 2.7.0 indexes bufferViews/buffers/accessors from a Draco extension without bounds
// checks, and reports a missing external buffer only as text. Check both on the JSON before handing
// over.
Status precheckJson(const std::string& path, const std::string& text, const std::string& glbBin) {
  Json doc;
  try {
    doc = Json::parse(text);
  } catch (const Json::exception& e) {
    return Status::invalid(path + ": malformed JSON: " + e.what());
  }
  if (!doc.is_object()) return Status::invalid(path + ": the glTF JSON is not an object");
  auto array = [&](const char* key) -> const Json& {
    static const Json kEmpty = Json::array();
    auto it = doc.find(key);
    return (it != doc.end() && it->is_array()) ? *it : kEmpty;
  };
  const Json& buffers = array("buffers");
  const Json& views = array("bufferViews");
  const Json& accessors = array("accessors");
  const Json& meshes = array("meshes");
  const std::filesystem::path base = std::filesystem::path(path).parent_path();
  for (std::size_t b = 0; b < buffers.size(); ++b) {
    const Json& buffer = buffers[b];
    if (!buffer.is_object() || !buffer.contains("uri") || !buffer["uri"].is_string()) continue;
    const std::string uri = buffer["uri"].get<std::string>();
    if (uri.rfind("data:", 0) == 0) continue;
    const auto file = base / decodeUriPercent(uri);
    if (!std::filesystem::exists(file))
      return Status::io(path + ": buffer " + std::to_string(b) + " refers to '" + uri +
                        "', which does not exist (looked for " + file.string() + ")");
    if (Status s = checkInputFile(file.string()); !s)
      return Status(s.errorClass(), path + ": buffer " + std::to_string(b) + ": " + s.message());
  }
  // Images are optional to tinygltf (a failed read is only a warning), so a URI outside the
  // confinement root is reported here rather than silently dropped.
  for (const Json& image : array("images")) {
    if (!image.is_object() || !image.contains("uri") || !image["uri"].is_string()) continue;
    const std::string uri = image["uri"].get<std::string>();
    if (uri.rfind("data:", 0) == 0) continue;
    if (Status s = checkConfined((base / decodeUriPercent(uri)).string()); !s)
      return Status::invalid(path + ": image '" + uri + "': " + s.message());
  }
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    if (!meshes[m].is_object() || !meshes[m].contains("primitives") ||
        !meshes[m]["primitives"].is_array())
      continue;
    const Json& prims = meshes[m]["primitives"];
    for (std::size_t p = 0; p < prims.size(); ++p) {
      const Json& prim = prims[p];
      if (!prim.is_object() || !prim.contains("extensions") || !prim["extensions"].is_object())
        continue;
      auto ext = prim["extensions"].find("KHR_draco_mesh_compression");
      if (ext == prim["extensions"].end()) continue;
      const std::string where =
          path + ": mesh " + std::to_string(m) + " primitive " + std::to_string(p) + ": ";
      if (!ext->is_object() || !ext->contains("bufferView") ||
          !isIndex((*ext)["bufferView"], views.size()))
        return Status::invalid(where + "KHR_draco_mesh_compression has no valid bufferView");
      const Json& view = views[(*ext)["bufferView"].get<std::size_t>()];
      if (!view.is_object() || !view.contains("buffer") || !isIndex(view["buffer"], buffers.size()))
        return Status::invalid(where + "Draco bufferView names no valid buffer");
      const Json& buffer = buffers[view["buffer"].get<std::size_t>()];
      const double offset = view.value("byteOffset", 0.0);
      const double length = view.value("byteLength", 0.0);
      const double bufferLength =
          buffer.is_object() && buffer.contains("byteLength") && buffer["byteLength"].is_number()
              ? buffer["byteLength"].get<double>()
              : 0.0;
      if (offset < 0 || length <= 0 || offset + length > bufferLength)
        return Status::invalid(where + "Draco bufferView lies outside its buffer");
      if (!ext->contains("attributes") || !(*ext)["attributes"].is_object() ||
          !prim.contains("attributes") || !prim["attributes"].is_object())
        return Status::invalid(where + "KHR_draco_mesh_compression has no attributes");
      for (const auto& [name, id] : (*ext)["attributes"].items()) {
        if (!id.is_number_integer())
          return Status::invalid(where + "Draco attribute '" + name + "' id is not an integer");
        auto a = prim["attributes"].find(name);
        if (a == prim["attributes"].end() || !isIndex(*a, accessors.size()))
          return Status::invalid(where + "Draco attribute '" + name +
                                 "' has no matching primitive accessor");
      }
      if (prim.contains("indices") && !isIndex(prim["indices"], accessors.size()))
        return Status::invalid(where + "indices accessor out of range");
      for (const auto& [name, id] : (*ext)["attributes"].items())
        if (id.get<long long>() < 0)
          return Status::invalid(where + "Draco attribute '" + name + "' id is negative");
      const std::string data = bufferBytes(buffer, base, glbBin);
      if (offset + length > data.size())
        return Status::invalid(where + "Draco bufferView lies outside the buffer's bytes");
      if (Status s = checkDracoStream(
              where,
              data.substr(static_cast<std::size_t>(offset), static_cast<std::size_t>(length)),
              (*ext)["attributes"]);
          !s)
        return s;
    }
  }
  return Status::ok();
}

// A checked window onto an accessor's elements.
struct AccessorView {
  const unsigned char* data = nullptr;
  std::size_t count = 0;
  std::size_t stride = 0;
  int componentType = 0;
  int components = 0;
  bool normalized = false;
};

Status viewAccessor(const tinygltf::Model& model, int index, const std::string& where,
                    const char* what, AccessorView& out) {
  const std::string w = where + ": " + what + " accessor " + std::to_string(index);
  if (index < 0 || static_cast<std::size_t>(index) >= model.accessors.size())
    return Status::invalid(w + " does not exist");
  const tinygltf::Accessor& acc = model.accessors[index];
  if (acc.sparse.isSparse) return Status::invalid(w + " is sparse (not supported)");
  if (acc.bufferView < 0 || static_cast<std::size_t>(acc.bufferView) >= model.bufferViews.size())
    return Status::invalid(w + " has no valid bufferView");
  const tinygltf::BufferView& view = model.bufferViews[acc.bufferView];
  if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model.buffers.size())
    return Status::invalid(w + ": its bufferView names no valid buffer");
  const tinygltf::Buffer& buffer = model.buffers[view.buffer];
  const int componentSize = tinygltf::GetComponentSizeInBytes(acc.componentType);
  const int components = tinygltf::GetNumComponentsInType(acc.type);
  if (componentSize <= 0 || components <= 0)
    return Status::invalid(w + " has an invalid component type or element type");
  const std::size_t element = static_cast<std::size_t>(componentSize) * components;
  const std::size_t stride = view.byteStride ? view.byteStride : element;
  if (stride < element)
    return Status::invalid(w + ": byteStride " + std::to_string(stride) +
                           " is smaller than an element (" + std::to_string(element) + " bytes)");
  if (view.byteOffset > buffer.data.size() ||
      view.byteLength > buffer.data.size() - view.byteOffset)
    return Status::invalid(w + ": bufferView (offset " + std::to_string(view.byteOffset) +
                           ", length " + std::to_string(view.byteLength) +
                           ") lies outside its buffer of " + std::to_string(buffer.data.size()) +
                           " bytes");
  if (acc.count > 0) {
    const std::size_t available =
        acc.byteOffset > view.byteLength ? 0 : view.byteLength - acc.byteOffset;
    if (available < element || (acc.count - 1) > (available - element) / stride)
      return Status::invalid(w + ": " + std::to_string(acc.count) + " elements at offset " +
                             std::to_string(acc.byteOffset) + " run past its bufferView (" +
                             std::to_string(view.byteLength) + " bytes)");
  }
  out.data = buffer.data.data() + view.byteOffset + acc.byteOffset;
  out.count = acc.count;
  out.stride = stride;
  out.componentType = acc.componentType;
  out.components = components;
  out.normalized = acc.normalized;
  return Status::ok();
}

// One component as double, with glTF's normalisation rules for integer types (§3.11).
double readComponent(const unsigned char* p, int type, bool normalized) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_DOUBLE: {
      double v;
      std::memcpy(&v, p, 8);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      std::int8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
      std::uint8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? v / 255.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_INT: {
      std::int32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    default:
      return 0.0;
  }
}

Status readVec3(const tinygltf::Model& model, int index, const std::string& where, const char* what,
                std::vector<glm::vec3>& out) {
  AccessorView v;
  if (Status s = viewAccessor(model, index, where, what, v); !s) return s;
  if (v.components != 3)
    return Status::invalid(where + ": " + what + " accessor " + std::to_string(index) +
                           " is not VEC3");
  const int size = tinygltf::GetComponentSizeInBytes(v.componentType);
  out.resize(v.count);
  for (std::size_t i = 0; i < v.count; ++i) {
    const unsigned char* e = v.data + i * v.stride;
    for (int c = 0; c < 3; ++c)
      out[i][c] = static_cast<float>(readComponent(e + c * size, v.componentType, v.normalized));
  }
  return Status::ok();
}

// VEC2 texture coordinates: float, or normalized unsigned byte/short (glTF 2.0 §3.7.2.1; also
// what KHR_mesh_quantization allows).
Status readVec2(const tinygltf::Model& model, int index, const std::string& where, const char* what,
                std::vector<glm::vec2>& out) {
  AccessorView v;
  if (Status s = viewAccessor(model, index, where, what, v); !s) return s;
  if (v.components != 2)
    return Status::invalid(where + ": " + what + " accessor " + std::to_string(index) +
                           " is not VEC2");
  const int size = tinygltf::GetComponentSizeInBytes(v.componentType);
  out.resize(v.count);
  for (std::size_t i = 0; i < v.count; ++i) {
    const unsigned char* e = v.data + i * v.stride;
    for (int c = 0; c < 2; ++c)
      out[i][c] = static_cast<float>(readComponent(e + c * size, v.componentType, v.normalized));
  }
  return Status::ok();
}

// VEC4 per vertex as double (JOINTS_0 integers, WEIGHTS_0 floats or normalized integers).
Status readVec4(const tinygltf::Model& model, int index, const std::string& where, const char* what,
                std::vector<glm::dvec4>& out) {
  AccessorView v;
  if (Status s = viewAccessor(model, index, where, what, v); !s) return s;
  if (v.components != 4)
    return Status::invalid(where + ": " + what + " accessor " + std::to_string(index) +
                           " is not VEC4");
  const int size = tinygltf::GetComponentSizeInBytes(v.componentType);
  out.resize(v.count);
  for (std::size_t i = 0; i < v.count; ++i) {
    const unsigned char* e = v.data + i * v.stride;
    for (int c = 0; c < 4; ++c)
      out[i][c] = readComponent(e + c * size, v.componentType, v.normalized);
  }
  return Status::ok();
}

Status readIndices(const tinygltf::Model& model, int index, const std::string& where,
                   std::vector<std::uint32_t>& out) {
  AccessorView v;
  if (Status s = viewAccessor(model, index, where, "indices", v); !s) return s;
  if (v.components != 1 || (v.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
                            v.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                            v.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
    return Status::invalid(where + ": indices accessor " + std::to_string(index) +
                           " must be SCALAR unsigned byte/short/int");
  out.resize(v.count);
  for (std::size_t i = 0; i < v.count; ++i)
    out[i] =
        static_cast<std::uint32_t>(readComponent(v.data + i * v.stride, v.componentType, false));
  return Status::ok();
}

glm::dmat4 localTransform(const tinygltf::Node& node) {
  if (node.matrix.size() == 16) return glm::make_mat4(node.matrix.data());  // column-major
  glm::dmat4 m(1.0);
  if (node.translation.size() == 3)
    m = glm::translate(m,
                       glm::dvec3(node.translation[0], node.translation[1], node.translation[2]));
  if (node.rotation.size() == 4)  // glTF stores (x, y, z, w); glm's constructor takes w first
    m = m * glm::mat4_cast(
                glm::dquat(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]));
  if (node.scale.size() == 3)
    m = glm::scale(m, glm::dvec3(node.scale[0], node.scale[1], node.scale[2]));
  return m;
}

// KHR_texture_transform on a texture reference: uv' = T(offset)·R(rotation)·S(scale)·uv, and its
// optional texCoord set override.
struct UvTransform {
  glm::dmat3 matrix{1.0};
  int texCoord = 0;
};

double numberOr(const tinygltf::Value& v, const char* key, double fallback) {
  if (!v.IsObject() || !v.Has(key)) return fallback;
  const tinygltf::Value& x = v.Get(key);
  return x.IsNumber() ? x.GetNumberAsDouble() : fallback;
}

UvTransform uvTransformOf(const tinygltf::TextureInfo& info) {
  UvTransform t;
  t.texCoord = info.texCoord;
  const auto ext = info.extensions.find("KHR_texture_transform");
  if (ext == info.extensions.end() || !ext->second.IsObject()) return t;
  const tinygltf::Value& e = ext->second;
  glm::dvec2 offset(0.0), scale(1.0);
  if (e.Has("offset") && e.Get("offset").IsArray() && e.Get("offset").ArrayLen() == 2)
    offset = {e.Get("offset").Get(0).GetNumberAsDouble(),
              e.Get("offset").Get(1).GetNumberAsDouble()};
  if (e.Has("scale") && e.Get("scale").IsArray() && e.Get("scale").ArrayLen() == 2)
    scale = {e.Get("scale").Get(0).GetNumberAsDouble(), e.Get("scale").Get(1).GetNumberAsDouble()};
  const double r = numberOr(e, "rotation", 0.0);
  const double c = std::cos(r), sn = std::sin(r);
  // Column-major glm: columns are the images of the u, v and 1 axes.
  const glm::dmat3 translation(1, 0, 0, 0, 1, 0, offset.x, offset.y, 1);
  const glm::dmat3 rotation(c, -sn, 0, sn, c, 0, 0, 0, 1);
  const glm::dmat3 scaling(scale.x, 0, 0, 0, scale.y, 0, 0, 0, 1);
  t.matrix = translation * rotation * scaling;
  if (e.Has("texCoord") && e.Get("texCoord").IsInt())
    t.texCoord = e.Get("texCoord").GetNumberAsInt();
  return t;
}

class GltfWalker {
 public:
  GltfWalker(const std::string& path, const tinygltf::Model& model, ImportedScene& scene)
      : path_(path), model_(model), scene_(scene), onPath_(model.nodes.size(), false) {}

  Status walk(int node, const glm::dmat4& parent, int depth) {
    if (node < 0 || static_cast<std::size_t>(node) >= model_.nodes.size())
      return Status::invalid(path_ + ": node index " + std::to_string(node) + " does not exist");
    if (onPath_[node])
      return Status::invalid(path_ + ": node " + std::to_string(node) +
                             " is its own ancestor (cycle in the node hierarchy)");
    if (depth > 1024) return Status::invalid(path_ + ": node hierarchy deeper than 1024 levels");
    onPath_[node] = true;
    const tinygltf::Node& n = model_.nodes[node];
    const glm::dmat4 world = parent * localTransform(n);
    if (n.mesh >= 0) {
      if (static_cast<std::size_t>(n.mesh) >= model_.meshes.size())
        return Status::invalid(path_ + ": node " + std::to_string(node) + " names mesh " +
                               std::to_string(n.mesh) + ", which does not exist");
      if (n.skin < 0)  // a skin places its mesh itself (§3.7.3); the node transform is unused
        if (Status s = checkMeshTransform(path_, node, world); !s) return s;
      if (Status s = emitMesh(node, world); !s) return s;
    }
    for (int child : n.children)
      if (Status s = walk(child, world, depth + 1); !s) return s;
    onPath_[node] = false;
    return Status::ok();
  }

 private:
  Status emitMesh(int nodeIndex, const glm::dmat4& world) {
    const tinygltf::Node& node = model_.nodes[nodeIndex];
    const tinygltf::Mesh& mesh = model_.meshes[node.mesh];
    std::string base = !node.name.empty()   ? node.name
                       : !mesh.name.empty() ? mesh.name
                                            : "node" + std::to_string(nodeIndex);
    for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
      const tinygltf::Primitive& prim = mesh.primitives[p];
      const std::string where = primitiveWhere(path_, model_, node.mesh, static_cast<int>(p));
      if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
          prim.mode != TINYGLTF_MODE_TRIANGLE_FAN) {
        ++scene_.skippedPrimitives;
        continue;
      }
      MeshObject obj;
      obj.name = mesh.primitives.size() > 1 ? base + "#" + std::to_string(p) : base;
      obj.worldFromObject = world;
      obj.sourceMesh = node.mesh;
      obj.sourcePrimitive = static_cast<int>(p);
      const bool draco = prim.extensions.count("KHR_draco_mesh_compression") > 0;
      auto pos = prim.attributes.find("POSITION");
      if (pos == prim.attributes.end()) return Status::invalid(where + ": no POSITION attribute");
      if (draco &&
          (pos->second < 0 || static_cast<std::size_t>(pos->second) >= model_.accessors.size() ||
           model_.accessors[pos->second].bufferView < 0))
        return Status::invalid(where + ": KHR_draco_mesh_compression data failed to decode");
      if (Status s = readVec3(model_, pos->second, where, "POSITION", obj.positions); !s) return s;
      auto nrm = prim.attributes.find("NORMAL");
      if (nrm != prim.attributes.end()) {
        if (Status s = readVec3(model_, nrm->second, where, "NORMAL", obj.normals); !s) return s;
        if (obj.normals.size() != obj.positions.size())
          return Status::invalid(where + ": NORMAL has " + std::to_string(obj.normals.size()) +
                                 " elements, POSITION " + std::to_string(obj.positions.size()));
      }
      std::vector<std::uint32_t> order;
      if (prim.indices >= 0) {
        if (Status s = readIndices(model_, prim.indices, where, order); !s) return s;
        for (std::size_t i = 0; i < order.size(); ++i)
          if (order[i] >= obj.positions.size())
            return Status::invalid(where + ": index " + std::to_string(i) + " = " +
                                   std::to_string(order[i]) + " is out of range (" +
                                   std::to_string(obj.positions.size()) + " vertices)");
      } else {
        order.resize(obj.positions.size());
        for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::uint32_t>(i);
      }
      toTriangleList(prim.mode, order, obj.indices);
      UvTransform uvt;
      if (Status s = materialFor(prim.material, where, obj, &uvt); !s) return s;
      if (obj.material.baseColorTexture) {
        const auto tc = prim.attributes.find("TEXCOORD_" + std::to_string(uvt.texCoord));
        if (tc == prim.attributes.end()) {
          scene_.warnings.push_back(where + ": base-colour texture without TEXCOORD_" +
                                    std::to_string(uvt.texCoord) + "; the texture is ignored");
          obj.material.baseColorTexture.reset();
        } else {
          if (Status s = readVec2(model_, tc->second, where, "TEXCOORD", obj.texcoords); !s)
            return s;
          if (obj.texcoords.size() != obj.positions.size())
            return Status::invalid(where + ": TEXCOORD has " +
                                   std::to_string(obj.texcoords.size()) + " elements, POSITION " +
                                   std::to_string(obj.positions.size()));
          for (glm::vec2& uv : obj.texcoords) {
            const glm::dvec3 t = uvt.matrix * glm::dvec3(uv, 1.0);
            uv = glm::vec2(float(t.x), float(t.y));
          }
        }
      }
      if (node.skin >= 0)
        if (Status s = applySkin(node.skin, prim, where, obj); !s) return s;
      scene_.objects.push_back(std::move(obj));
    }
    return Status::ok();
  }

  // Strips and fans per glTF 2.0 §3.7.2.1, so winding stays counter-clockwise.
  static void toTriangleList(int mode, const std::vector<std::uint32_t>& v,
                             std::vector<std::uint32_t>& out) {
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      out.assign(v.begin(), v.begin() + (v.size() / 3) * 3);
      return;
    }
    for (std::size_t i = 0; i + 2 < v.size(); ++i) {
      if (mode == TINYGLTF_MODE_TRIANGLE_STRIP)
        out.insert(out.end(), {v[i], v[i + 1 + i % 2], v[i + 2 - i % 2]});
      else
        out.insert(out.end(), {v[i + 1], v[i + 2], v[0]});
    }
  }

  // glTF 2.0 §3.9: doubleSided, alphaMode/alphaCutoff, baseColorFactor and baseColorTexture,
  // KHR_materials_transmission's factor. albedo = baseColorFactor.rgb (a texture's colour is
  // applied per vertex by the bake and per fragment by the runtime).
  Status materialFor(int material, const std::string& where, MeshObject& obj, UvTransform* uvt) {
    if (material < 0) {
      // glTF's default material (§3.9.6) is single-sided; its white is not a ρ, so the albedo
      // stays MeshObject's default.
      obj.material.doubleSided = false;
      return Status::ok();
    }
    if (static_cast<std::size_t>(material) >= model_.materials.size())
      return Status::invalid(where + ": material " + std::to_string(material) + " does not exist");
    const tinygltf::Material& m = model_.materials[material];
    const tinygltf::PbrMetallicRoughness& pbr = m.pbrMetallicRoughness;
    SurfaceMaterial& sm = obj.material;
    sm.doubleSided = m.doubleSided;
    sm.alphaMode = m.alphaMode == "MASK"    ? AlphaMode::kMask
                   : m.alphaMode == "BLEND" ? AlphaMode::kBlend
                                            : AlphaMode::kOpaque;
    sm.alphaCutoff = float(m.alphaCutoff);
    if (!(sm.alphaCutoff >= 0.0f) || !std::isfinite(sm.alphaCutoff))
      return Status::invalid(where + ": material " + std::to_string(material) +
                             " alphaCutoff must be a finite number >= 0");
    if (pbr.baseColorFactor.size() == 4)
      sm.baseColorFactor = glm::vec4(pbr.baseColorFactor[0], pbr.baseColorFactor[1],
                                     pbr.baseColorFactor[2], pbr.baseColorFactor[3]);
    for (int c = 0; c < 4; ++c)
      if (!(sm.baseColorFactor[c] >= 0.0f && sm.baseColorFactor[c] <= 1.0f))
        return Status::invalid(where + ": material " + std::to_string(material) +
                               " baseColorFactor outside [0, 1]");
    sm.metallic = float(pbr.metallicFactor);
    sm.roughness = float(pbr.roughnessFactor);
    if (!(sm.metallic >= 0.0f && sm.metallic <= 1.0f && sm.roughness >= 0.0f &&
          sm.roughness <= 1.0f))
      return Status::invalid(where + ": material " + std::to_string(material) +
                             " metallicFactor or roughnessFactor outside [0, 1]");
    sm.metallicRoughness = true;
    const auto tr = m.extensions.find("KHR_materials_transmission");
    if (tr != m.extensions.end())
      sm.transmission =
          float(std::clamp(numberOr(tr->second, "transmissionFactor", 0.0), 0.0, 1.0));
    obj.albedo = glm::vec3(sm.baseColorFactor);
    const int texture = pbr.baseColorTexture.index;
    if (texture >= 0 && static_cast<std::size_t>(texture) < model_.textures.size()) {
      const int image = model_.textures[texture].source;
      if (image >= 0 && static_cast<std::size_t>(image) < model_.images.size()) {
        sm.baseColorTexture = textureOf(image);
        if (!sm.baseColorTexture)
          scene_.warnings.push_back(where + ": base-colour image " + std::to_string(image) +
                                    " has no pixels; albedo uses baseColorFactor only");
        *uvt = uvTransformOf(pbr.baseColorTexture);
      }
    }
    return Status::ok();
  }

  // The image as 8-bit sRGB RGBA, shared by every primitive that uses it; null without pixels.
  std::shared_ptr<const Texture> textureOf(int index) {
    auto it = textures_.find(index);
    if (it != textures_.end()) return it->second;
    const tinygltf::Image& img = model_.images[index];
    const int bytesPerChannel = img.bits == 16 ? 2 : 1;
    const std::size_t pixels = static_cast<std::size_t>(std::max(img.width, 0)) *
                               static_cast<std::size_t>(std::max(img.height, 0));
    std::shared_ptr<Texture> t;
    if (pixels > 0 && img.component >= 1 && img.component <= 4 &&
        (img.bits == 8 || img.bits == 16) &&
        img.image.size() >= pixels * img.component * bytesPerChannel) {
      t = std::make_shared<Texture>();
      t->name = !img.name.empty()                          ? img.name
                : !img.uri.empty() && img.uri.size() < 256 ? img.uri
                                                           : "image " + std::to_string(index);
      t->width = img.width;
      t->height = img.height;
      t->srgba8.resize(pixels * 4);
      for (std::size_t i = 0; i < pixels; ++i) {
        const unsigned char* px = img.image.data() + i * img.component * bytesPerChannel;
        auto channel = [&](int c) -> std::uint8_t {
          return bytesPerChannel == 2 ? px[c * 2 + 1] : px[c];  // 16-bit little-endian: high byte
        };
        const bool grey = img.component <= 2;
        for (int c = 0; c < 3; ++c) t->srgba8[i * 4 + c] = channel(grey ? 0 : c);
        t->srgba8[i * 4 + 3] = img.component == 2   ? channel(1)
                               : img.component == 4 ? channel(3)
                                                    : 255;
      }
    }
    textures_[index] = t;
    return t;
  }

  // glTF 2.0 §3.7.3 skins, in the pose the file's nodes give (no animation sampled): world
  // position = Σ_i w_i · jointWorld_i · inverseBind_i · p, normals by the blended matrix's
  // inverse transpose; the mesh node's own transform does not apply (the skin places the mesh).
  Status applySkin(int skinIndex, const tinygltf::Primitive& prim, const std::string& where,
                   MeshObject& obj) {
    if (static_cast<std::size_t>(skinIndex) >= model_.skins.size())
      return Status::invalid(where + ": skin " + std::to_string(skinIndex) + " does not exist");
    const tinygltf::Skin& skin = model_.skins[skinIndex];
    const auto ja = prim.attributes.find("JOINTS_0"), wa = prim.attributes.find("WEIGHTS_0");
    if (ja == prim.attributes.end() || wa == prim.attributes.end()) return Status::ok();
    std::vector<glm::dvec4> joints, weights;
    if (Status s = readVec4(model_, ja->second, where, "JOINTS_0", joints); !s) return s;
    if (Status s = readVec4(model_, wa->second, where, "WEIGHTS_0", weights); !s) return s;
    if (joints.size() != obj.positions.size() || weights.size() != obj.positions.size())
      return Status::invalid(where + ": JOINTS_0/WEIGHTS_0 counts differ from POSITION's");
    std::vector<glm::dmat4> inverseBind(skin.joints.size(), glm::dmat4(1.0));
    if (skin.inverseBindMatrices >= 0) {
      AccessorView v;
      if (Status s =
              viewAccessor(model_, skin.inverseBindMatrices, where, "inverseBindMatrices", v);
          !s)
        return s;
      if (v.components != 16 || v.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT ||
          v.count < skin.joints.size())
        return Status::invalid(where + ": skin " + std::to_string(skinIndex) +
                               " inverseBindMatrices must be one float MAT4 per joint");
      for (std::size_t j = 0; j < skin.joints.size(); ++j)
        for (int k = 0; k < 16; ++k)
          glm::value_ptr(inverseBind[j])[k] =
              readComponent(v.data + j * v.stride + k * 4, v.componentType, false);
    }
    std::vector<glm::dmat4> jointMatrix(skin.joints.size());
    for (std::size_t j = 0; j < skin.joints.size(); ++j) {
      const int node = skin.joints[j];
      if (node < 0 || static_cast<std::size_t>(node) >= nodeWorld_.size() || !nodeSeen_[node])
        return Status::invalid(where + ": skin " + std::to_string(skinIndex) + " joint " +
                               std::to_string(j) + " is not a node of the scene");
      jointMatrix[j] = nodeWorld_[node] * inverseBind[j];
    }
    for (std::size_t v = 0; v < obj.positions.size(); ++v) {
      glm::dmat4 m(0.0);
      double total = 0;
      for (int k = 0; k < 4; ++k) {
        const double w = weights[v][k];
        if (w == 0.0) continue;
        const double j = joints[v][k];
        if (!(j >= 0) || j >= double(jointMatrix.size()))
          return Status::invalid(where + ": vertex " + std::to_string(v) + " names joint " +
                                 std::to_string(j) + " of a skin with " +
                                 std::to_string(jointMatrix.size()));
        m += w * jointMatrix[std::size_t(j)];
        total += w;
      }
      if (!(total > 0)) m = glm::dmat4(1.0);  // unweighted: left where it is
      obj.positions[v] = glm::vec3(m * glm::dvec4(glm::dvec3(obj.positions[v]), 1.0));
      if (v < obj.normals.size())
        obj.normals[v] =
            glm::vec3(glm::transpose(glm::inverse(glm::dmat3(m))) * glm::dvec3(obj.normals[v]));
    }
    obj.worldFromObject = glm::dmat4(1.0);
    obj.skinned = true;
    return Status::ok();
  }

  const std::string& path_;
  const tinygltf::Model& model_;
  ImportedScene& scene_;
  std::vector<bool> onPath_;
  std::map<int, std::shared_ptr<const Texture>> textures_;

 public:
  // Every scene node's world matrix (first path to it), for skin joints.
  void computeWorlds(const std::vector<int>& roots) {
    nodeWorld_.assign(model_.nodes.size(), glm::dmat4(1.0));
    nodeSeen_.assign(model_.nodes.size(), false);
    std::vector<std::pair<int, glm::dmat4>> stack;
    for (int r : roots) stack.push_back({r, glm::dmat4(1.0)});
    while (!stack.empty()) {
      auto [n, parent] = stack.back();
      stack.pop_back();
      if (n < 0 || static_cast<std::size_t>(n) >= model_.nodes.size() || nodeSeen_[n]) continue;
      nodeSeen_[n] = true;
      nodeWorld_[n] = parent * localTransform(model_.nodes[n]);
      for (int c : model_.nodes[n].children) stack.push_back({c, nodeWorld_[n]});
    }
  }

 private:
  std::vector<glm::dmat4> nodeWorld_;
  std::vector<bool> nodeSeen_;
};

}  // namespace

Status importGltf(const std::string& path, const std::vector<unsigned char>& bytes, bool binary,
                  ImportedScene& scene) {
  std::string json;
  std::string glbBin;
  if (binary) {
    if (Status s = extractGlbJson(path, bytes, json, glbBin); !s) return s;
  } else {
    json.assign(bytes.begin(), bytes.end());
  }
  if (Status s = checkJsonDepth(path, json); !s) return s;
  if (Status s = precheckJson(path, json, glbBin); !s) return s;
  if (bytes.size() > 0xFFFFFFFFu) return Status::invalid(path + ": larger than 4 GiB");

  tinygltf::Model model;
  std::string err;
  std::string warn;
  const std::string baseDir = std::filesystem::path(path).parent_path().string();
  bool ok = false;
  try {
    tinygltf::TinyGLTF loader;
    guardLoader(loader, &baseDir);
    ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(),
                                              static_cast<unsigned int>(bytes.size()), baseDir)
                : loader.LoadASCIIFromString(&model, &err, &warn, json.data(),
                                             static_cast<unsigned int>(json.size()), baseDir);
  } catch (const std::exception& e) {
    return Status::invalid(path + ": glTF parser failed: " + e.what());
  }
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    return Status::invalid(path + ": " + (err.empty() ? std::string("glTF parsing failed") : err));
  }
  if (!warn.empty()) scene.warnings.push_back(path + ": " + warn);

  scene.sourceMeshes = model.meshes.size();
  scene.sourcePrimitives = 0;
  for (const auto& m : model.meshes) scene.sourcePrimitives += m.primitives.size();

  std::vector<int> roots;
  if (!model.scenes.empty()) {
    const int sceneIndex = model.defaultScene >= 0 ? model.defaultScene : 0;
    if (static_cast<std::size_t>(sceneIndex) >= model.scenes.size())
      return Status::invalid(path + ": default scene " + std::to_string(sceneIndex) +
                             " does not exist");
    roots = model.scenes[sceneIndex].nodes;
  } else {
    // No scene: every node that is nobody's child is a root.
    std::vector<bool> isChild(model.nodes.size(), false);
    for (const auto& n : model.nodes)
      for (int c : n.children)
        if (c >= 0 && static_cast<std::size_t>(c) < isChild.size()) isChild[c] = true;
    for (std::size_t i = 0; i < model.nodes.size(); ++i)
      if (!isChild[i]) roots.push_back(static_cast<int>(i));
  }
  if (Status s = checkNodeForest(path, model, roots); !s) return s;
  GltfWalker walker(path, model, scene);
  walker.computeWorlds(roots);
  for (int root : roots)
    if (Status s = walker.walk(root, glm::dmat4(1.0), 0); !s) return s;
  return Status::ok();
}

}  // namespace penumbra::bake::detail
