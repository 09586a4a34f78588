#include "semex/sim/obj_reader.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "semex/core/errors.hpp"
#include "semex/sim/text_lines.hpp"

namespace semex {
namespace {

// Statements of the OBJ spec that carry nothing a triangle mesh needs (texture coordinates,
// grouping, materials, smoothing groups, free-form geometry, lines and points).
constexpr auto kIgnoredStatements = std::to_array<std::string_view>(
    {"vt",       "vp",       "o",      "g",          "s",         "usemtl", "mtllib", "l",
     "p",        "cstype",   "deg",    "bmat",       "step",      "curv",   "curv2",  "surf",
     "parm",     "trim",     "hole",   "scrv",       "sp",        "end",    "con",    "mg",
     "lod",      "usemap",   "maplib", "shadow_obj", "trace_obj", "ctech",  "stech",  "bevel",
     "c_interp", "d_interp", "call",   "csh"});

// A unit vector stays bit-identical through load_mesh(write_ply(...)): only normals that are
// clearly not unit length get normalised.
constexpr float kObjUnitTolerance = 1e-6F;

struct Corner {
  int vertex = 0;
  int normal = -1;  // -1: the corner names no normal
};

class ObjParser {
 public:
  ObjParser(std::string_view text, const std::filesystem::path& file) : lines_(text), file_(file) {}

  TriangleMesh parse() {
    std::string_view line;
    while (lines_.next(line)) {
      if (const auto hash = line.find('#'); hash != std::string_view::npos) {
        line = line.substr(0, hash);
      }
      std::string_view rest = line;
      const std::string_view keyword = next_token(rest);
      if (keyword.empty()) continue;
      if (keyword == "v") {
        parse_vertex(rest);
      } else if (keyword == "f") {
        parse_face(rest);
      } else if (keyword == "vn") {
        parse_normal(rest);
      } else if (std::find(kIgnoredStatements.begin(), kIgnoredStatements.end(), keyword) ==
                 kIgnoredStatements.end()) {
        fail("unknown OBJ statement '" + std::string(keyword) + "'");
      }
    }
    if (mesh_.triangles.empty()) {
      throw IoError(file_, "no triangles: the file has " + std::to_string(mesh_.vertices.size()) +
                               " vertices and no faces");
    }
    // Scene::build drops degenerate triangles; a mesh of nothing else would load as an
    // invisible object.
    if (!has_nondegenerate_triangle(mesh_)) {
      throw IoError(file_, "no non-degenerate triangles: each of its " +
                               std::to_string(mesh_.triangles.size()) +
                               " triangles has repeated or collinear corners");
    }
    fill_normals();
    return std::move(mesh_);
  }

 private:
  [[noreturn]] void fail(const std::string& message) const {
    throw IoError(file_, lines_.line_number(), message);
  }

  // A finite coordinate that also fits a float (1e300 would become inf after the cast).
  float coordinate(std::string_view token, const char* statement) const {
    const std::optional<double> value = parse_double(token);
    if (!value) {
      fail(std::string("malformed '") + statement + "' line: '" + std::string(token) +
           "' is not a number");
    }
    if (!std::isfinite(*value) || std::abs(*value) > std::numeric_limits<float>::max()) {
      fail(std::string("'") + statement + "' coordinate '" + std::string(token) +
           "' is not a finite float");
    }
    return static_cast<float>(*value);
  }

  void parse_vertex(std::string_view rest) {
    Eigen::Vector3f v;
    for (int i = 0; i < 3; ++i) {
      const std::string_view token = next_token(rest);
      if (token.empty()) fail("malformed 'v' line: expected 'v x y z [w]'");
      v[i] = coordinate(token, "v");
    }
    // w, or the r g b colours some exporters append: numbers we do not use.
    int extra = 0;
    for (std::string_view token = next_token(rest); !token.empty(); token = next_token(rest)) {
      if (++extra > 4 || !parse_double(token)) {
        fail("malformed 'v' line: unexpected '" + std::string(token) + "' after x y z");
      }
    }
    if (mesh_.vertices.size() >= static_cast<std::size_t>(std::numeric_limits<int>::max())) {
      fail("too many vertices for 32-bit indices");
    }
    mesh_.vertices.push_back(v);
  }

  void parse_normal(std::string_view rest) {
    Eigen::Vector3f n;
    for (int i = 0; i < 3; ++i) {
      const std::string_view token = next_token(rest);
      const std::optional<double> value = parse_double(token);
      if (!value) fail("malformed 'vn' line: expected 'vn x y z'");
      // Non-finite normals are not fatal: fill_normals() falls back to flat shading.
      n[i] = static_cast<float>(*value);
    }
    if (!next_token(rest).empty()) fail("malformed 'vn' line: expected 'vn x y z'");
    if (normals_.size() >= static_cast<std::size_t>(std::numeric_limits<int>::max())) {
      fail("too many normals for 32-bit indices");
    }
    normals_.push_back(n);
  }

  // Resolves a 1-based or negative (relative to the end so far) OBJ index to a 0-based one.
  int resolve(long long index, std::size_t defined, const char* what, const char* plural) const {
    const auto count = static_cast<long long>(defined);
    if (index == 0) fail(std::string(what) + " index 0 is invalid: OBJ indices start at 1");
    // Not -index > count: negating LLONG_MIN overflows, and the result would pass.
    if (index > count || index < -count) {
      fail("face refers to " + std::string(what) + " " + std::to_string(index) + ", but only " +
           std::to_string(count) + " " + plural + " are defined above it");
    }
    return static_cast<int>(index > 0 ? index - 1 : count + index);
  }

  // `i`, `i/j`, `i//k` or `i/j/k`.
  Corner parse_corner(std::string_view token) const {
    const char* p = token.data();
    const char* const end = p + token.size();
    const auto malformed = [&] {
      fail("malformed face corner '" + std::string(token) +
           "': expected v, v/vt, v//vn or v/vt/vn");
    };
    const auto integer = [&](long long& out) {
      const auto [ptr, ec] = std::from_chars(p, end, out);
      if (ec != std::errc()) malformed();
      p = ptr;
    };
    long long v = 0;
    long long n = 0;
    bool has_normal = false;
    integer(v);
    if (p != end && *p == '/') {
      ++p;
      if (p == end || *p != '/') {
        long long texture = 0;  // ignored, like vt lines
        integer(texture);
      }
      if (p != end && *p == '/') {
        ++p;
        integer(n);
        has_normal = true;
      }
    }
    if (p != end) malformed();
    Corner corner;
    corner.vertex = resolve(v, mesh_.vertices.size(), "vertex", "vertices");
    if (has_normal) corner.normal = resolve(n, normals_.size(), "normal", "normals");
    return corner;
  }

  void parse_face(std::string_view rest) {
    corners_.clear();
    for (std::string_view token = next_token(rest); !token.empty(); token = next_token(rest)) {
      corners_.push_back(parse_corner(token));
    }
    if (corners_.size() < 3) {
      fail("face has " + std::to_string(corners_.size()) + " vertices; at least 3 are needed");
    }
    track_normals();
    // Fan around the first corner keeps the polygon's winding (exact for convex polygons).
    for (std::size_t k = 1; k + 1 < corners_.size(); ++k) {
      mesh_.triangles.emplace_back(corners_[0].vertex, corners_[k].vertex, corners_[k + 1].vertex);
    }
  }

  // Smooth normals need exactly one normal per vertex; the first corner that breaks this
  // turns them off for the whole mesh.
  void track_normals() {
    if (!normals_usable_) return;
    vertex_normal_.resize(mesh_.vertices.size(), -1);
    for (const Corner& c : corners_) {
      int& assigned = vertex_normal_[static_cast<std::size_t>(c.vertex)];
      if (c.normal < 0) {
        normals_usable_ = false;
      } else if (assigned < 0) {
        assigned = c.normal;
      } else if (assigned != c.normal && normals_[static_cast<std::size_t>(assigned)] !=
                                             normals_[static_cast<std::size_t>(c.normal)]) {
        normals_usable_ = false;
      }
      if (!normals_usable_) {
        std::vector<int>().swap(vertex_normal_);
        return;
      }
    }
  }

  void fill_normals() {
    if (!normals_usable_) return;
    vertex_normal_.resize(mesh_.vertices.size(), -1);
    std::vector<Eigen::Vector3f> normals(mesh_.vertices.size(), Eigen::Vector3f::Zero());
    for (std::size_t v = 0; v < normals.size(); ++v) {
      if (vertex_normal_[v] < 0) continue;  // no face uses this vertex
      Eigen::Vector3f n = normals_[static_cast<std::size_t>(vertex_normal_[v])];
      const float squared = n.squaredNorm();
      if (!std::isfinite(squared) || squared == 0.0F) return;  // unusable: flat shading
      if (std::abs(squared - 1.0F) > kObjUnitTolerance) n /= std::sqrt(squared);
      normals[v] = n;
    }
    mesh_.normals = std::move(normals);
  }

  TextLines lines_;
  const std::filesystem::path& file_;
  TriangleMesh mesh_;
  std::vector<Eigen::Vector3f> normals_;  // the vn lines
  std::vector<int> vertex_normal_;        // vn index per vertex, -1 = none yet
  bool normals_usable_ = true;            // every corner so far names a consistent normal
  std::vector<Corner> corners_;           // of the face being parsed, reused
};

}  // namespace

TriangleMesh parse_obj(std::string_view text, const std::filesystem::path& file) {
  return ObjParser(text, file).parse();
}

}  // namespace semex
