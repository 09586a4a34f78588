#include "semex/sim/mesh_loader.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <system_error>

#include "semex/core/atomic_file.hpp"
#include "semex/core/errors.hpp"
#include "semex/sim/obj_reader.hpp"
#include "semex/sim/ply_reader.hpp"

namespace semex {
namespace {

namespace fs = std::filesystem;

std::string lower_extension(const fs::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// The whole file in memory: both parsers scan it in one pass, and a 1M-triangle mesh is only
// tens of MB.
std::string read_file(const fs::path& file) {
  std::error_code ec;
  const fs::file_status status = fs::status(file, ec);
  if (ec || !fs::exists(status)) throw IoError(file, "cannot read: no such file");
  if (fs::is_directory(status)) throw IoError(file, "cannot read: it is a directory");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw IoError(file, std::string("cannot open for reading: ") + std::strerror(errno));
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  if (size < 0) throw IoError(file, "cannot read: the size is unknown");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), size);
  if (in.gcount() != size) throw IoError(file, "cannot read: read failed");
  return bytes;
}

void check_writable(const fs::path& file, const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) throw IoError(file, "cannot write: the mesh has no triangles");
  if (mesh.vertices.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw IoError(file, "cannot write: too many vertices for 32-bit indices");
  }
  if (!mesh.normals.empty() && mesh.normals.size() != mesh.vertices.size()) {
    throw IoError(file, "cannot write: the mesh has " + std::to_string(mesh.normals.size()) +
                            " normals for " + std::to_string(mesh.vertices.size()) + " vertices");
  }
  // load_mesh rejects these, so writing them would produce a file nobody can read back.
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!mesh.vertices[i].allFinite()) {
      throw IoError(file, "cannot write: vertex " + std::to_string(i) + " is not finite");
    }
  }
  const int n = static_cast<int>(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Eigen::Vector3i& t = mesh.triangles[i];
    if ((t.array() < 0).any() || (t.array() >= n).any()) {
      throw IoError(file, "cannot write: triangle " + std::to_string(i) +
                              " refers to a vertex outside 0.." + std::to_string(n - 1));
    }
  }
}

// Little-endian bytes independent of the host's byte order.
void put_u32(std::string& out, std::uint32_t value) {
  for (int shift = 0; shift < 32; shift += 8) out.push_back(static_cast<char>(value >> shift));
}
void put_float(std::string& out, float value) { put_u32(out, std::bit_cast<std::uint32_t>(value)); }
void put_int(std::string& out, int value) { put_u32(out, static_cast<std::uint32_t>(value)); }

std::string encode_ply(const TriangleMesh& mesh) {
  const bool with_normals = !mesh.normals.empty();
  std::string out =
      "ply\nformat binary_little_endian 1.0\ncomment written by semex\nelement vertex " +
      std::to_string(mesh.vertices.size()) +
      "\nproperty float x\nproperty float y\nproperty float z\n";
  if (with_normals) out += "property float nx\nproperty float ny\nproperty float nz\n";
  out += "element face " + std::to_string(mesh.triangles.size()) +
         "\nproperty list uchar int vertex_indices\nend_header\n";
  out.reserve(out.size() + mesh.vertices.size() * (with_normals ? 24 : 12) +
              mesh.triangles.size() * 13);
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) put_float(out, mesh.vertices[i][k]);
    if (with_normals) {
      for (int k = 0; k < 3; ++k) put_float(out, mesh.normals[i][k]);
    }
  }
  for (const Eigen::Vector3i& t : mesh.triangles) {
    out.push_back(3);
    for (int k = 0; k < 3; ++k) put_int(out, t[k]);
  }
  return out;
}

}  // namespace

TriangleMesh load_mesh(const fs::path& file) {
  const std::string ext = lower_extension(file);
  if (ext != ".obj" && ext != ".ply") {
    throw IoError(
        file, "unknown mesh format '" + file.extension().string() + "' (expected .obj or .ply)");
  }
  const std::string bytes = read_file(file);
  return ext == ".obj" ? parse_obj(bytes, file) : parse_ply(bytes, file);
}

void write_ply(const fs::path& file, const TriangleMesh& mesh) {
  check_writable(file, mesh);
  const std::string bytes = encode_ply(mesh);
  write_file_atomically(file, bytes);
}

}  // namespace semex
