#pragma once
// Triangle meshes from and to files, so users can bring a real vessel model into the scene.
//
//   TriangleMesh hull = load_mesh("models/hull.ply");   // or .obj
//   write_ply("out/hull_copy.ply", hull);
//
// Formats and their limits are described in obj_reader.hpp and ply_reader.hpp.

#include <filesystem>

#include "semex/sim/triangle_mesh.hpp"

namespace semex {

// Reads an OBJ or PLY file, chosen by extension (.obj / .ply, case-insensitive). Polygons are
// fan-triangulated, keeping the file's winding (counter-clockwise = outside). Normals are
// filled only when the file gives each vertex that a triangle uses one usable normal (they
// come back normalised; a vertex no triangle uses may get a zero one), else left empty for
// flat shading. Throws IoError naming the file (and, for text, the 1-based line) when the
// file is missing or unreadable, the extension unknown, the content malformed or truncated,
// or the mesh has no triangles with an area (degenerate ones are kept but do not count).
[[nodiscard]] TriangleMesh load_mesh(const std::filesystem::path& file);

// Writes `mesh` as binary little-endian PLY (float x y z [nx ny nz], uchar/int faces). The
// file appears atomically: the data goes to a temporary file in the same directory, which is
// then renamed over `file`, so readers never see half a mesh. Throws IoError when the mesh
// is inconsistent (index out of range, non-finite vertex, normals of the wrong count) or the
// file cannot be written.
void write_ply(const std::filesystem::path& file, const TriangleMesh& mesh);

}  // namespace semex
