// Internal: Penumbra's own readers of PLY, OBJ, OFF and STL. They replaced OpenMesh's, which trust
// their headers: a vertex count that wraps when multiplied by the record size, a face list of
// length −5 or 2³¹−1, an OFF header claiming 3·10⁸ faces or a 2·10⁹-vertex polygon hung them or
// made them allocate gigabytes before failing.
//
// Every count a file states is checked, overflow-free, against the bytes actually left after it
// (at the least bytes one record can take) before anything is allocated, so memory is bounded by
// a small multiple of the file's size. Polygons are fanned into triangles (v0, vi, vi+1); a face
// naming a vertex index out of range, or with fewer than three vertices, is dropped and counted in
// `dropped` (the importer reports it). Faces with repeated indices are kept for preparation to
// drop and count as degenerate. Positions (and normals, when the file gives one for every vertex)
// are taken as given; non-finite values are left to preparation to reject.
#pragma once

#include <penumbra/bake/scene_mesh.h>
#include <penumbra/core/status.h>

#include <cstddef>
#include <string>
#include <vector>

namespace penumbra::bake::detail {

struct MeshReadResult {
  std::size_t dropped = 0;  // faces dropped (index out of range, fewer than 3 vertices)
};

// PLY 1.0 (ascii, binary_little_endian, binary_big_endian): element "vertex" (x, y, z; nx, ny, nz
// when present), element "face" (list vertex_indices or vertex_index); other elements and
// properties are skipped by their declared types.
core::Status readPly(const std::string& path, const std::vector<unsigned char>& bytes,
                     MeshObject& mesh, MeshReadResult& result);

// Wavefront OBJ: v, vn and f (v, v/t, v/t/n, v//n; negative indices count back); every other
// statement is ignored. A vertex's normal is the first one a face corner gives it; normals are
// kept only when every vertex got one.
core::Status readObj(const std::string& path, const std::vector<unsigned char>& bytes,
                     MeshObject& mesh, MeshReadResult& result);

// OFF, COFF, NOFF, CNOFF, STOFF (ASCII): the vertex line's first three numbers are the position,
// the next three the normal for N variants; colours and texture coordinates are ignored.
core::Status readOff(const std::string& path, const std::vector<unsigned char>& bytes,
                     MeshObject& mesh, MeshReadResult& result);

// STL: binary when the file is exactly 84 + 50·count bytes, else ASCII ("solid ..."). Facet
// normals are ignored (preparation computes vertex normals); every facet has its own vertices.
core::Status readStl(const std::string& path, const std::vector<unsigned char>& bytes,
                     MeshObject& mesh, MeshReadResult& result);

// Appends the fan of `corners` (vertex indices, already range-checked) to mesh.indices.
void appendFan(const std::vector<std::uint32_t>& corners, MeshObject& mesh);

}  // namespace penumbra::bake::detail
