// The triangle meshes every bake stage works on: what the importers produce and the integrators,
// the pack writer and penumbra-render consume.
//
// Frame: glTF's (right-handed, +Y up, metres). Positions and normals are stored in the object's
// own (mesh) coordinates exactly as the file gives them; `worldFromObject` is the node's world
// transform (identity for PLY/OBJ/OFF/STL). Bakes trace in world space: world position =
// worldFromObject · position, world normal = normalize(inverse-transpose · normal).
#pragma once

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace penumbra::bake {

struct MeshObject {
  std::string name;                    // unique within a scene: glTF node name (or mesh name,
                                       // "node<i>" when unnamed, "#<p>" suffix per primitive), or
                                       // the file stem for PLY/OBJ/OFF/STL
  glm::dmat4 worldFromObject{1.0};     // node world transform
  std::vector<glm::vec3> positions;    // object space
  std::vector<glm::vec3> normals;      // object space, unit length, one per position
  std::vector<std::uint32_t> indices;  // triangle list, 3 per face, every index < positions.size()
  glm::vec3 albedo{0.8f};              // linear diffuse reflectance ρ in [0, 1] per channel
  int sourceMesh = -1;                 // glTF mesh index it came from (-1 for other formats)
  int sourcePrimitive = -1;            // primitive index within that mesh (-1 for other formats)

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
  std::vector<std::string> warnings;  // non-fatal notes (faces a reader dropped, objects emptied)
};

}  // namespace penumbra::bake
