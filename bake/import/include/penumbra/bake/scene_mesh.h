// The triangle meshes every bake stage works on: what the importers produce and the integrators,
// the pack writer and penumbra-render consume.
//
// Frame: glTF's (right-handed, +Y up, metres). Positions and normals are stored in the object's
// own (mesh) coordinates exactly as the file gives them; `worldFromObject` is the node's world
// transform (identity for PLY/OBJ/OFF/STL). Bakes trace in world space: world position =
// worldFromObject · position, world normal = normalize(inverse-transpose · normal).
#pragma once

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace penumbra::bake {

// A base-colour texture as the file holds it: 8-bit sRGB-encoded RGB + linear alpha per texel,
// row 0 the top row (glTF's v = 0), width·height·4 bytes. sample() decodes sRGB and filters.
struct Texture {
  std::string name;  // the image's name or URI, for messages
  int width = 0, height = 0;
  std::vector<std::uint8_t> srgba8;
  // Linear RGBA mip chain (level 0 = the image, each level a 2×2 box of the one above, down to
  // 1×1), built once on first use (thread-safe); a level-k texel covers 2^k level-0 texels.
  // uv wraps (glTF's default REPEAT), bilinear within a level, `footprint` = the width in level-0
  // texels of the area to average (≥ 1 picks the matching level, trilinear between two).
  glm::vec4 sample(const glm::vec2& uv, double footprint = 1.0) const;
  glm::vec4 texel(int x, int y) const;  // linear RGBA of level 0, wrapped

 private:
  struct Level {
    int width = 0, height = 0;
    std::vector<glm::vec4> rgba;
  };
  mutable std::vector<Level> levels_;
  mutable std::once_flag built_;  // bakes sample from many threads
  void build() const;
  void buildLevels() const;
  glm::vec4 bilinear(const Level& l, const glm::vec2& uv) const;
};

// The surface properties the bake and the runtime honour (glTF 2.0 §3.9 materials). Meshes from
// PLY/OBJ/OFF/STL carry the default: double-sided, opaque, no texture.
enum class AlphaMode { kOpaque, kMask, kBlend };
const char* alphaModeName(AlphaMode m);  // "OPAQUE", "MASK", "BLEND" (glTF's spelling)

struct SurfaceMaterial {
  // false: back faces are culled when drawn, and a ray reaching the surface from behind (along
  // its counter-clockwise face normal) passes through it.
  bool doubleSided = true;
  AlphaMode alphaMode = AlphaMode::kOpaque;
  float alphaCutoff = 0.5f;  // kMask: α < cutoff is a hole
  // Linear base colour factor; its alpha times the texture's is α (kMask, kBlend).
  glm::vec4 baseColorFactor{1.0f};
  // KHR_materials_transmission's factor t: light passes with probability max(t, 1 − α) where it
  // is not cut out (thin-walled: no refraction).
  float transmission = 0.0f;
  std::shared_ptr<const Texture> baseColorTexture;  // null: none
  // pbrMetallicRoughness's metallicFactor and roughnessFactor (glTF's defaults 1 and 1), for the
  // glossy lobes of the triple product bake; `metallicRoughness` false when the file has no glTF
  // material for the object (PLY, OBJ, glTF's default material). Their textures are not read.
  float metallic = 1.0f;
  float roughness = 1.0f;
  bool metallicRoughness = false;

  // The fraction of light a ray passing through the surface at texture coordinate uv lets
  // through: 0 opaque, 1 a hole (MASK below the cutoff), 1 − α for BLEND, max(t, ·) with
  // transmission.
  float transmittance(const glm::vec2& uv) const;
  bool occludesFully() const {  // no ray can pass through anywhere (the fast path)
    return alphaMode == AlphaMode::kOpaque && transmission <= 0.0f;
  }
};

struct MeshObject {
  std::string name;                    // unique within a scene: glTF node name (or mesh name,
                                       // "node<i>" when unnamed, "#<p>" suffix per primitive), or
                                       // the file stem for PLY/OBJ/OFF/STL
  glm::dmat4 worldFromObject{1.0};     // node world transform
  std::vector<glm::vec3> positions;    // object space
  std::vector<glm::vec3> normals;      // object space, unit length, one per position
  std::vector<std::uint32_t> indices;  // triangle list, 3 per face, every index < positions.size()
  glm::vec3 albedo{0.8f};              // linear diffuse reflectance ρ in [0, 1] per channel: the
                                       // whole ρ, or with a base-colour texture its factor only
  int sourceMesh = -1;                 // glTF mesh index it came from (-1 for other formats)
  int sourcePrimitive = -1;            // primitive index within that mesh (-1 for other formats)
  SurfaceMaterial material;
  // The base-colour texture's coordinates (KHR_texture_transform applied), one per position;
  // empty without a texture.
  std::vector<glm::vec2> texcoords;
  // Per-vertex ρ: albedo × the texture averaged over the area the vertex stands for
  // (importScene fills it for textured objects); empty: `albedo` everywhere.
  std::vector<glm::vec3> vertexAlbedo;
  // glTF skins: positions and normals are the skin applied in the file's node pose (no animation
  // sampled), in world space; worldFromObject is then the identity.
  bool skinned = false;

  // ρ of vertex v.
  glm::vec3 albedoAt(std::size_t v) const {
    return vertexAlbedo.empty() ? albedo : vertexAlbedo[v];
  }
  // The receiver's own ρ varies within a face (a texture): bakes leave it out of the transfer and
  // the runtime multiplies it per fragment.
  bool albedoPerFragment() const { return material.baseColorTexture != nullptr; }
  std::size_t vertexCount() const { return positions.size(); }
  std::size_t triangleCount() const { return indices.size() / 3; }
};

// What preparation did, for reports ("what was skipped" and "what was dropped").
struct MeshPrepStats {
  std::size_t inputVertices = 0;
  std::size_t inputTriangles = 0;
  std::size_t weldedVertices = 0;        // removed by welding duplicate positions
  std::size_t unreferencedVertices = 0;  // dropped: used by no face (the bunny has some)
  std::size_t degenerateTriangles = 0;   // dropped: zero area or repeated index
  std::size_t generatedNormals = 0;      // vertices whose normal was computed (missing/zero)
  std::size_t subdivisionSteps = 0;
};

struct ImportedScene {
  std::vector<MeshObject> objects;
  std::vector<MeshPrepStats> prep;    // one per object, same order
  std::string source;                 // the file it came from
  std::size_t sourceMeshes = 0;       // meshes the file defines (glTF meshes; 1 for other formats)
  std::size_t sourcePrimitives = 0;   // primitives over those meshes (1 per file for other formats)
  std::size_t skippedPrimitives = 0;  // instanced primitives not imported (points, lines)
  std::size_t droppedFaces = 0;       // PLY/OBJ/OFF/STL faces dropped (bad index, < 3 corners)
  std::vector<std::string> warnings;  // non-fatal notes (faces a reader dropped, objects emptied)
};

}  // namespace penumbra::bake
