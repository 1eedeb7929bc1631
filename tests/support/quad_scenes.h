// Small procedural scenes of flat quads for bake tests and benchmarks: each quad a grid of
// vertices with its own normal, boxes as six such quads (faces apart, so each face keeps its
// normal), and a room of boxes on a floor whose surfaces see each other (interreflection).
#pragma once

#include <penumbra/bake/scene_mesh.h>

#include <glm/geometric.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace penumbra::test {

// Appends an n×n-cell grid spanning origin + [0, 1]·u + [0, 1]·v, front side along normalize(u×v).
inline void appendQuad(bake::MeshObject& m, glm::vec3 origin, glm::vec3 u, glm::vec3 v, int n) {
  const glm::vec3 normal = glm::normalize(glm::cross(u, v));
  const auto base = static_cast<std::uint32_t>(m.positions.size());
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      m.positions.push_back(origin + u * (float(i) / n) + v * (float(j) / n));
      m.normals.push_back(normal);
    }
  const auto at = [&](int i, int j) { return base + std::uint32_t(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j),
                                         at(i + 1, j + 1), at(i, j + 1)});
}

inline bake::MeshObject quadObject(const std::string& name, glm::vec3 origin, glm::vec3 u,
                                   glm::vec3 v, int n, glm::vec3 albedo) {
  bake::MeshObject m;
  m.name = name;
  m.albedo = albedo;
  appendQuad(m, origin, u, v, n);
  return m;
}

// Axis-aligned box [lo, hi], faces outward, n×n cells per face.
inline bake::MeshObject boxObject(const std::string& name, glm::vec3 lo, glm::vec3 hi, int n,
                                  glm::vec3 albedo) {
  bake::MeshObject m;
  m.name = name;
  m.albedo = albedo;
  const glm::vec3 d = hi - lo;
  const glm::vec3 x(d.x, 0, 0), y(0, d.y, 0), z(0, 0, d.z);
  appendQuad(m, lo, y, x, n);      // -z (y × x = -z)
  appendQuad(m, lo + z, x, y, n);  // +z
  appendQuad(m, lo, z, y, n);      // -x (z × y = -x)
  appendQuad(m, lo + x, y, z, n);  // +x
  appendQuad(m, lo, x, z, n);      // -y (x × z = -y)
  appendQuad(m, lo + y, z, x, n);  // +y
  return m;
}

// A floor (y = 0, [-s, s]²) and a back wall (z = -s) with `count` boxes on a grid between them,
// albedos varied per object (grey unless `coloured`).
inline std::vector<bake::MeshObject> boxRoom(int count, int cells, bool coloured) {
  std::vector<bake::MeshObject> objects;
  int side = 1;
  while (side * side < count) ++side;
  const float s = 1.0f + float(side);
  objects.push_back(
      quadObject("floor", {-s, 0, s}, {2 * s, 0, 0}, {0, 0, -2 * s}, cells, glm::vec3(0.6f)));
  objects.push_back(quadObject("wall", {-s, 0, -s}, {2 * s, 0, 0}, {0, 2 * s, 0}, cells,
                               coloured ? glm::vec3(0.7f, 0.5f, 0.3f) : glm::vec3(0.5f)));
  for (int k = 0; k < count; ++k) {
    const float cx = -s + 1.5f + 2.0f * float(k % side), cz = -s + 1.5f + 2.0f * float(k / side);
    const float h = 0.6f + 0.15f * float(k % 5);
    const float a = 0.3f + 0.05f * float(k % 11);
    objects.push_back(boxObject("box" + std::to_string(k), {cx - 0.5f, 0.02f, cz - 0.5f},
                                {cx + 0.5f, h, cz + 0.5f}, 2,
                                coloured ? glm::vec3(a, 0.8f - a * 0.5f, 0.4f) : glm::vec3(a)));
  }
  return objects;
}

}  // namespace penumbra::test
