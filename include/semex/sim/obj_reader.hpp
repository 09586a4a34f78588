#pragma once
// Wavefront OBJ geometry: the subset meshes need.
//
// Read: `v x y z [w]` (w and trailing vertex colours ignored), `vn`, `f` with `i`, `i/j`,
// `i//k` and `i/j/k` corners, 1-based or negative (relative) indices, polygons fan-triangulated.
// Ignored: `#` comments, `vt`, `o`, `g`, `s`, `usemtl`, `mtllib`, and the other statements of
// the OBJ spec (lines, points, curves, surfaces). Anything else is an error, since it usually
// means the file is not OBJ at all. Indices may only refer to elements defined above the face.

#include <filesystem>
#include <string_view>

#include "semex/sim/triangle_mesh.hpp"

namespace semex {

// Parses OBJ `text`; `file` only names the source in IoError messages (with the 1-based line).
// Normals are filled only if every face corner names one and each vertex always gets the
// same one; otherwise they stay empty (flat shading).
[[nodiscard]] TriangleMesh parse_obj(std::string_view text, const std::filesystem::path& file);

}  // namespace semex
