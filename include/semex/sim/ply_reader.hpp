#pragma once
// Stanford PLY meshes in all three encodings: ascii, binary_little_endian, binary_big_endian.
//
// Needs `element vertex` with scalar x, y, z of any numeric type (char/uchar/short/ushort/int/
// uint/float/double or int8/uint8/.../float32/float64), optionally nx, ny, nz (normals), and
// `element face` with `property list <count> <index> vertex_indices` (or vertex_index).
// Any other element or property is skipped. In ascii each element item is one line (as every
// writer does), so a short or long line is reported at that line instead of shifting the rest.

#include <filesystem>
#include <string_view>

#include "semex/sim/triangle_mesh.hpp"

namespace semex {

// Parses the bytes of a PLY file; `file` only names the source in IoError messages (with the
// line for ascii; items are numbered from 0 there, like PLY's vertex indices). Header
// counts are checked against the bytes present before anything is reserved, so a corrupt
// count cannot make it allocate more than a small multiple of the file size.
[[nodiscard]] TriangleMesh parse_ply(std::string_view bytes, const std::filesystem::path& file);

}  // namespace semex
