// Mesh preparation before baking: make a MeshObject safe to trace (no unreferenced vertices, no
// degenerate faces, finite positions, unit normals everywhere) and optionally denser.
//
// Works on the indexed triangle list directly, so non-manifold input (complex edges, fins, pinched
// vertices) is kept as it is: nothing here needs half-edge connectivity.
#pragma once

#include <penumbra/bake/scene_mesh.h>
#include <penumbra/core/status.h>

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace penumbra::bake {

struct PrepOptions {
  // Welding merges vertices whose positions lie within weldTolerance × (bounding-box diagonal) of
  // each other, but only when their normals differ by at most weldNormalAngleDeg degrees, or when
  // the mesh has no normals: seams (a cube's hard edges, UV-less split normals) survive.
  bool weld = true;
  double weldTolerance = 1e-6;
  double weldNormalAngleDeg = 30.0;
  // A face is degenerate when two of its indices are equal or its area is at most
  // degenerateAreaTolerance × (bounding-box diagonal)².
  double degenerateAreaTolerance = 1e-12;
  // Midpoint (1-to-4, flat) subdivision is repeated until vertexCount() >= subdivideToVertices;
  // 0 disables it. maxSubdivisionSteps bounds the work (each step ~4× the triangles).
  std::size_t subdivideToVertices = 0;
  std::size_t maxSubdivisionSteps = 6;
};

// Cleans `mesh` in place, in this order: validate (indices in range, finite positions), drop
// degenerate faces, drop unreferenced vertices, weld, drop faces that welding collapsed (and
// vertices they alone used), generate normals where missing/zero/non-finite, subdivide.
//
// Generated normals are ANGLE-weighted averages of the incident face normals (Thürmer & Wüthrich
// 1998: independent of how a surface is tessellated), computed in double; a vertex whose weighted
// sum cancels falls back to its first face's normal. Given normals are renormalised.
//
// Subdivision splits every edge at its midpoint (positions averaged, normals averaged and
// renormalised), so the surface is unchanged: only the sampling density grows. Edges are keyed by
// vertex indices, so seam vertices stay split.
//
// Returns Status::invalid (naming mesh.name) for out-of-range indices, an index count that is not a
// multiple of 3, normals whose count differs from the positions', or NaN/Inf positions. Zero faces
// left is NOT an error here (importScene reports it). `stats` may be null. Deterministic.
core::Status prepareMesh(MeshObject& mesh, const PrepOptions& options, MeshPrepStats* stats);

// MeshObject::vertexAlbedo of a textured mesh: albedo × the base-colour texture averaged (in
// linear light, trilinear over the mip chain) over the texture-space area the vertex stands for —
// a third of each adjacent face's, a footprint √area texels wide. Clears it for untextured meshes.
void computeVertexAlbedo(MeshObject& mesh);

// Splits every listed edge (vertex index pairs, either order, duplicates ignored) at its midpoint —
// position and texture coordinate averaged, normal averaged and renormalised — and retriangulates
// each face with one, two or three split edges into two, three or four (counter-clockwise kept,
// no T-junctions). Returns the vertices added. vertexAlbedo is not updated (computeVertexAlbedo).
std::size_t splitEdges(MeshObject& mesh,
                       const std::vector<std::pair<std::uint32_t, std::uint32_t>>& edges);

}  // namespace penumbra::bake
