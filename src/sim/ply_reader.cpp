#include "semex/sim/ply_reader.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "semex/core/errors.hpp"
#include "semex/sim/text_lines.hpp"

namespace semex {
namespace {

enum class ScalarType { kInt8, kUInt8, kInt16, kUInt16, kInt32, kUInt32, kFloat32, kFloat64 };
enum class Encoding { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

struct TypeName {
  std::string_view name;
  ScalarType type;
};

// The PLY names of each type, the original ones and the sized aliases.
constexpr auto kTypeNames = std::to_array<TypeName>({
    {"char", ScalarType::kInt8},
    {"int8", ScalarType::kInt8},
    {"uchar", ScalarType::kUInt8},
    {"uint8", ScalarType::kUInt8},
    {"short", ScalarType::kInt16},
    {"int16", ScalarType::kInt16},
    {"ushort", ScalarType::kUInt16},
    {"uint16", ScalarType::kUInt16},
    {"int", ScalarType::kInt32},
    {"int32", ScalarType::kInt32},
    {"uint", ScalarType::kUInt32},
    {"uint32", ScalarType::kUInt32},
    {"float", ScalarType::kFloat32},
    {"float32", ScalarType::kFloat32},
    {"double", ScalarType::kFloat64},
    {"float64", ScalarType::kFloat64},
});

std::optional<ScalarType> type_from_name(std::string_view name) {
  for (const TypeName& t : kTypeNames) {
    if (t.name == name) return t.type;
  }
  return std::nullopt;
}

std::size_t size_of(ScalarType type) {
  switch (type) {
    case ScalarType::kInt8:
    case ScalarType::kUInt8:
      return 1;
    case ScalarType::kInt16:
    case ScalarType::kUInt16:
      return 2;
    case ScalarType::kInt32:
    case ScalarType::kUInt32:
    case ScalarType::kFloat32:
      return 4;
    case ScalarType::kFloat64:
      return 8;
  }
  return 0;
}

bool is_integral(ScalarType type) {
  return type != ScalarType::kFloat32 && type != ScalarType::kFloat64;
}

// What the reader does with a property of the vertex or face element.
enum class Role { kSkip, kX, kY, kZ, kNx, kNy, kNz, kIndices };

struct NamedRole {
  std::string_view name;
  Role role;
};

// The vertex properties the mesh uses; the normals only when all three are present.
constexpr auto kVertexRoles = std::to_array<NamedRole>({
    {"x", Role::kX},
    {"y", Role::kY},
    {"z", Role::kZ},
    {"nx", Role::kNx},
    {"ny", Role::kNy},
    {"nz", Role::kNz},
});

struct Property {
  std::string name;
  ScalarType type = ScalarType::kFloat32;  // of the values (a list's items)
  bool is_list = false;
  ScalarType count_type = ScalarType::kUInt8;  // lists only
  Role role = Role::kSkip;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
  std::size_t line = 0;  // of its header declaration

  [[nodiscard]] bool has_lists() const {
    return std::any_of(properties.begin(), properties.end(),
                       [](const Property& p) { return p.is_list; });
  }
  // Bytes of one item in binary, counting each list as empty: a lower bound on its size.
  [[nodiscard]] std::size_t min_binary_size() const {
    std::size_t size = 0;
    for (const Property& p : properties) size += size_of(p.is_list ? p.count_type : p.type);
    return size;
  }
};

struct Header {
  Encoding encoding = Encoding::kAscii;
  std::vector<Element> elements;
  std::size_t data_offset = 0;  // first byte after "end_header\n"
  std::size_t lines = 0;        // header lines, so ascii data lines get the right numbers
  std::size_t end_line = 0;     // of end_header
  int vertex_element = -1;
  int face_element = -1;
  bool has_normals = false;
};

// "3 vertices", "1 face", "2 'edge' elements": for truncation messages.
std::string count_of(std::uint64_t count, const Element& e) {
  std::string noun;
  if (e.name == "vertex") {
    noun = count == 1 ? "vertex" : "vertices";
  } else if (e.name == "face") {
    noun = count == 1 ? "face" : "faces";
  } else {
    noun = "'" + e.name + "' element" + (count == 1 ? "" : "s");
  }
  return std::to_string(count) + " " + noun;
}

// "vertex 5", "face 7", "'edge' element 3" (0-based, as PLY indices are).
std::string item_name(const Element& e, std::uint64_t index) {
  const bool known = e.name == "vertex" || e.name == "face";
  return (known ? e.name : "'" + e.name + "' element") + " " + std::to_string(index);
}

class HeaderParser {
 public:
  HeaderParser(std::string_view bytes, const std::filesystem::path& file)
      : lines_(bytes), file_(file) {}

  Header parse() {
    std::string_view line;
    std::string_view magic;
    if (lines_.next(line)) {
      std::string_view rest = line;
      magic = next_token(rest);
      if (!next_token(rest).empty()) magic = {};
    }
    if (magic != "ply") {
      fail("bad header: not a PLY file (the first line must be 'ply')");
    }
    bool has_format = false;
    while (true) {
      if (!lines_.next(line)) fail("bad header: the file ends before 'end_header'");
      std::string_view rest = line;
      const std::string_view keyword = next_token(rest);
      if (keyword == "end_header") break;
      if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
      if (keyword == "format") {
        if (has_format) fail("bad header: a second 'format' line");
        parse_format(rest);
        has_format = true;
      } else if (!has_format) {
        fail("bad header: '" + std::string(keyword) + "' before the 'format' line");
      } else if (keyword == "element") {
        parse_element(rest);
      } else if (keyword == "property") {
        parse_property(rest);
      } else {
        fail("bad header: unknown line '" + std::string(line) + "'");
      }
    }
    header_.data_offset = lines_.offset();
    header_.lines = lines_.line_number();
    header_.end_line = lines_.line_number();
    assign_roles();
    return std::move(header_);
  }

 private:
  [[noreturn]] void fail(const std::string& message) const {
    throw IoError(file_, lines_.line_number(), message);
  }

  void parse_format(std::string_view rest) {
    const std::string_view encoding = next_token(rest);
    const std::string_view version = next_token(rest);
    if (encoding == "ascii") {
      header_.encoding = Encoding::kAscii;
    } else if (encoding == "binary_little_endian") {
      header_.encoding = Encoding::kBinaryLittleEndian;
    } else if (encoding == "binary_big_endian") {
      header_.encoding = Encoding::kBinaryBigEndian;
    } else {
      fail("bad header: unknown format '" + std::string(encoding) +
           "' (expected ascii, binary_little_endian or binary_big_endian)");
    }
    if (version != "1.0" || !next_token(rest).empty()) {
      fail("bad header: expected 'format " + std::string(encoding) + " 1.0'");
    }
  }

  void parse_element(std::string_view rest) {
    Element e;
    e.name = std::string(next_token(rest));
    const std::optional<long long> count = parse_integer(next_token(rest));
    if (e.name.empty() || !count || *count < 0 || !next_token(rest).empty()) {
      fail("bad header: expected 'element <name> <count>'");
    }
    for (const Element& other : header_.elements) {
      if (other.name == e.name) fail("bad header: element '" + e.name + "' declared twice");
    }
    e.count = static_cast<std::uint64_t>(*count);
    e.line = lines_.line_number();
    header_.elements.push_back(std::move(e));
  }

  ScalarType type(std::string_view name) const {
    const std::optional<ScalarType> t = type_from_name(name);
    if (!t) fail("bad header: unknown property type '" + std::string(name) + "'");
    return *t;
  }

  void parse_property(std::string_view rest) {
    if (header_.elements.empty()) fail("bad header: 'property' before any 'element'");
    Property p;
    std::string_view first = next_token(rest);
    if (first == "list") {
      p.is_list = true;
      p.count_type = type(next_token(rest));
      if (!is_integral(p.count_type)) fail("bad header: a list count must have an integer type");
      first = next_token(rest);
    }
    p.type = type(first);
    p.name = std::string(next_token(rest));
    if (p.name.empty() || !next_token(rest).empty()) {
      fail(
          "bad header: expected 'property <type> <name>' or 'property list <count type> "
          "<type> <name>'");
    }
    Element& e = header_.elements.back();
    for (const Property& other : e.properties) {
      if (other.name == p.name) {
        fail("bad header: property '" + p.name + "' declared twice in element '" + e.name + "'");
      }
    }
    e.properties.push_back(std::move(p));
  }

  [[noreturn]] void fail_at(std::size_t line, const std::string& message) const {
    throw IoError(file_, line, message);
  }

  void assign_roles() {
    for (std::size_t i = 0; i < header_.elements.size(); ++i) {
      if (header_.elements[i].name == "vertex") header_.vertex_element = static_cast<int>(i);
      if (header_.elements[i].name == "face") header_.face_element = static_cast<int>(i);
    }
    if (header_.vertex_element < 0) fail_at(header_.end_line, "bad header: no 'vertex' element");
    Element& vertex = header_.elements[static_cast<std::size_t>(header_.vertex_element)];
    if (vertex.count > static_cast<std::uint64_t>(std::numeric_limits<int>::max())) {
      fail_at(vertex.line, "bad header: " + std::to_string(vertex.count) +
                               " vertices do not fit 32-bit indices");
    }
    int normals = 0;
    for (const NamedRole& wanted : kVertexRoles) {
      const auto it = std::find_if(vertex.properties.begin(), vertex.properties.end(),
                                   [&](const Property& p) { return p.name == wanted.name; });
      const Role role = wanted.role;
      const bool is_position = role == Role::kX || role == Role::kY || role == Role::kZ;
      if (it == vertex.properties.end() || it->is_list) {
        if (is_position) {
          fail_at(vertex.line, "bad header: element 'vertex' needs a scalar property '" +
                                   std::string(wanted.name) + "'");
        }
        continue;
      }
      it->role = role;
      if (!is_position) ++normals;
    }
    if (normals == 3) {
      header_.has_normals = true;
    } else {  // nx without ny and nz: nothing to shade with
      for (Property& p : vertex.properties) {
        if (p.role == Role::kNx || p.role == Role::kNy || p.role == Role::kNz) p.role = Role::kSkip;
      }
    }
    if (header_.face_element < 0) {
      throw IoError(file_, "no triangles: the file has no 'face' element (a point cloud?)");
    }
    Element& face = header_.elements[static_cast<std::size_t>(header_.face_element)];
    const auto indices =
        std::find_if(face.properties.begin(), face.properties.end(), [](const Property& p) {
          return p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index");
        });
    if (indices == face.properties.end()) {
      fail_at(face.line,
              "bad header: element 'face' needs 'property list <count type> <index "
              "type> vertex_indices'");
    }
    if (!is_integral(indices->type)) {
      fail_at(face.line, "bad header: vertex indices must have an integer type");
    }
    indices->role = Role::kIndices;
  }

  TextLines lines_;
  const std::filesystem::path& file_;
  Header header_;
};

// Thrown by a data source when the bytes or lines run out; the element loop turns it into an
// IoError saying how many items were complete.
struct EndOfData {};

// Binary element data of either byte order.
class BinarySource {
 public:
  BinarySource(std::string_view data, bool big_endian, const std::filesystem::path& file)
      : p_(data.data()),
        end_(data.data() + data.size()),
        swap_(big_endian != (std::endian::native == std::endian::big)),
        file_(file) {}

  void begin_item(const Element& /*element*/, std::uint64_t /*index*/) {}
  void end_item() {}

  double scalar(ScalarType type) {
    switch (type) {
      case ScalarType::kInt8:
        return read<std::int8_t>();
      case ScalarType::kUInt8:
        return read<std::uint8_t>();
      case ScalarType::kInt16:
        return read<std::int16_t>();
      case ScalarType::kUInt16:
        return read<std::uint16_t>();
      case ScalarType::kInt32:
        return read<std::int32_t>();
      case ScalarType::kUInt32:
        return read<std::uint32_t>();
      case ScalarType::kFloat32:
        return read<float>();
      case ScalarType::kFloat64:
        return read<double>();
    }
    return 0.0;
  }

  // Only called for integral types (the header parser checks).
  long long integer(ScalarType type) { return static_cast<long long>(scalar(type)); }

  void skip(ScalarType type) { skip_bytes(size_of(type)); }
  // A list of `count` items of `type`: checked against the bytes left before skipping.
  void skip_list(long long count, ScalarType type) {
    const std::size_t size = size_of(type);
    if (static_cast<unsigned long long>(count) > remaining() / size) throw EndOfData{};
    p_ += static_cast<std::size_t>(count) * size;
  }

  // Whole items of a list-free element that the rest of the data can hold.
  [[nodiscard]] std::uint64_t items_left(std::size_t item_size) const {
    return remaining() / item_size;
  }
  [[nodiscard]] std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }
  void skip_bytes(std::size_t n) {
    if (n > remaining()) throw EndOfData{};
    p_ += n;
  }
  [[nodiscard]] std::size_t min_item_bytes(const Element& e) const { return e.min_binary_size(); }

  [[noreturn]] void fail(const std::string& message) const { throw IoError(file_, message); }

 private:
  template <class T>
  T read() {
    if (remaining() < sizeof(T)) throw EndOfData{};
    std::array<char, sizeof(T)> raw;
    std::memcpy(raw.data(), p_, sizeof(T));
    p_ += sizeof(T);
    if (swap_) std::reverse(raw.begin(), raw.end());
    T value;
    std::memcpy(&value, raw.data(), sizeof(T));
    return value;
  }

  const char* p_;
  const char* end_;
  bool swap_;
  const std::filesystem::path& file_;
};

// Ascii element data: one item per line, values separated by blanks.
class AsciiSource {
 public:
  AsciiSource(std::string_view data, std::size_t lines_before, const std::filesystem::path& file)
      : lines_(data, lines_before), file_(file) {}

  void begin_item(const Element& element, std::uint64_t index) {
    element_ = &element;
    index_ = index;
    std::string_view line;
    do {
      if (!lines_.next(line)) throw EndOfData{};
      rest_ = line;
    } while (is_blank_line());
  }

  void end_item() {
    if (!next_token(rest_).empty()) {
      fail(item_name(*element_, index_) + " has more values than the header declares");
    }
  }

  double scalar(ScalarType /*type*/) {
    const std::string_view t = token();
    const std::optional<double> value = parse_double(t);
    if (!value) fail(item_name(*element_, index_) + ": '" + std::string(t) + "' is not a number");
    return *value;
  }

  long long integer(ScalarType /*type*/) {
    const std::string_view t = token();
    const std::optional<long long> value = parse_integer(t);
    if (!value) {
      fail(item_name(*element_, index_) + ": '" + std::string(t) + "' is not an integer");
    }
    return *value;
  }

  void skip(ScalarType /*type*/) { (void)token(); }
  void skip_list(long long count, ScalarType /*type*/) {
    for (long long i = 0; i < count; ++i) (void)token();
  }

  [[nodiscard]] std::size_t remaining() const { return lines_.remaining(); }
  // An ascii item is at least one character per value plus a blank or newline after each.
  [[nodiscard]] std::size_t min_item_bytes(const Element& e) const {
    return 2 * e.properties.size();
  }

  // Anything but blank lines after the last element means the header's counts are wrong.
  void finish() {
    std::string_view line;
    while (lines_.next(line)) {
      rest_ = line;
      if (!is_blank_line()) fail("unexpected data after the last element declared in the header");
    }
  }

  [[noreturn]] void fail(const std::string& message) const {
    throw IoError(file_, lines_.line_number(), message);
  }

 private:
  bool is_blank_line() const {
    return std::all_of(rest_.begin(), rest_.end(), [](char c) { return is_blank(c); });
  }

  std::string_view token() {
    const std::string_view t = next_token(rest_);
    if (t.empty())
      fail(item_name(*element_, index_) + " has fewer values than the header declares");
    return t;
  }

  TextLines lines_;
  const std::filesystem::path& file_;
  std::string_view rest_;
  const Element* element_ = nullptr;
  std::uint64_t index_ = 0;
};

template <class Source>
class BodyReader {
 public:
  BodyReader(Source& source, const Header& header) : source_(source), header_(header) {}

  TriangleMesh read() {
    for (std::size_t i = 0; i < header_.elements.size(); ++i) {
      const Element& e = header_.elements[i];
      if (e.properties.empty() || e.count == 0) continue;  // its items take no bytes at all
      if (static_cast<int>(i) == header_.vertex_element) {
        read_vertices(e);
      } else if (static_cast<int>(i) == header_.face_element) {
        read_faces(e);
      } else {
        skip_element(e);
      }
    }
    return std::move(mesh_);
  }

 private:
  // Never reserves more items than the remaining data could hold, so a corrupt count in a
  // small file cannot allocate gigabytes; a real shortage is reported when the data runs out.
  std::size_t reservation(const Element& e) const {
    const std::size_t fit =
        source_.remaining() / std::max<std::size_t>(1, source_.min_item_bytes(e));
    return static_cast<std::size_t>(std::min<std::uint64_t>(e.count, fit + 1));
  }

  [[noreturn]] void truncated(const Element& e, std::uint64_t complete) const {
    source_.fail("file ends after " + std::to_string(complete) + " of " + count_of(e.count, e));
  }

  // Binary items without lists have one size: a shortage shows before reading any of them.
  void check_fixed_size(const Element& e) {
    if constexpr (std::is_same_v<Source, BinarySource>) {
      if (!e.has_lists()) {
        const std::uint64_t fit = source_.items_left(e.min_binary_size());
        if (fit < e.count) truncated(e, fit);
      }
    }
  }

  void skip_element(const Element& e) {
    check_fixed_size(e);
    if constexpr (std::is_same_v<Source, BinarySource>) {
      if (!e.has_lists()) {
        source_.skip_bytes(static_cast<std::size_t>(e.count) * e.min_binary_size());
        return;
      }
    }
    for (std::uint64_t i = 0; i < e.count; ++i) {
      try {
        source_.begin_item(e, i);
        for (const Property& p : e.properties) skip_property(p);
      } catch (const EndOfData&) {
        truncated(e, i);
      }
      source_.end_item();
    }
  }

  void skip_property(const Property& p) {
    if (!p.is_list) {
      source_.skip(p.type);
      return;
    }
    const long long count = source_.integer(p.count_type);
    if (count < 0) source_.fail("negative list length " + std::to_string(count));
    source_.skip_list(count, p.type);
  }

  void read_vertices(const Element& e) {
    check_fixed_size(e);
    const std::size_t reserve = reservation(e);
    mesh_.vertices.reserve(reserve);
    if (header_.has_normals) mesh_.normals.reserve(reserve);
    std::array<double, 7> values{};  // indexed by Role
    for (std::uint64_t i = 0; i < e.count; ++i) {
      try {
        source_.begin_item(e, i);
        for (const Property& p : e.properties) {
          if (p.role == Role::kSkip) {
            skip_property(p);
          } else {
            values[static_cast<std::size_t>(p.role)] = source_.scalar(p.type);
          }
        }
      } catch (const EndOfData&) {
        truncated(e, i);
      }
      source_.end_item();
      const Eigen::Vector3d v(values[1], values[2], values[3]);
      if (!v.allFinite() || v.cwiseAbs().maxCoeff() > std::numeric_limits<float>::max()) {
        source_.fail(item_name(e, i) + " has a non-finite coordinate (" + std::to_string(v.x()) +
                     ", " + std::to_string(v.y()) + ", " + std::to_string(v.z()) + ")");
      }
      mesh_.vertices.push_back(v.cast<float>());
      if (header_.has_normals) {
        mesh_.normals.push_back(Eigen::Vector3d(values[4], values[5], values[6]).cast<float>());
      }
    }
  }

  void read_faces(const Element& e) {
    check_fixed_size(e);
    mesh_.triangles.reserve(reservation(e));
    const std::uint64_t vertex_count = vertex_element().count;
    for (std::uint64_t i = 0; i < e.count; ++i) {
      try {
        source_.begin_item(e, i);
        for (const Property& p : e.properties) {
          if (p.role == Role::kIndices) {
            read_polygon(e, i, p, vertex_count);
          } else {
            skip_property(p);
          }
        }
      } catch (const EndOfData&) {
        truncated(e, i);
      }
      source_.end_item();
    }
  }

  void read_polygon(const Element& e, std::uint64_t i, const Property& p,
                    std::uint64_t vertex_count) {
    const long long count = source_.integer(p.count_type);
    if (count < 3) {
      source_.fail(item_name(e, i) + " has " + std::to_string(count) +
                   " vertices; at least 3 are needed");
    }
    corners_.clear();
    for (long long k = 0; k < count; ++k) {
      const long long index = source_.integer(p.type);
      if (index < 0 || static_cast<std::uint64_t>(index) >= vertex_count) {
        source_.fail(item_name(e, i) + " refers to vertex " + std::to_string(index) +
                     ", but the file has " + count_of(vertex_count, vertex_element()));
      }
      corners_.push_back(static_cast<int>(index));
    }
    // Fan around the first corner keeps the polygon's winding (exact for convex polygons).
    for (std::size_t k = 1; k + 1 < corners_.size(); ++k) {
      mesh_.triangles.emplace_back(corners_[0], corners_[k], corners_[k + 1]);
    }
  }

  const Element& vertex_element() const {
    return header_.elements[static_cast<std::size_t>(header_.vertex_element)];
  }

  Source& source_;
  const Header& header_;
  TriangleMesh mesh_;
  std::vector<int> corners_;  // of the polygon being read, reused
};

// A unit vector stays bit-identical through load_mesh(write_ply(...)): only normals that are
// clearly not unit length get normalised.
constexpr float kPlyUnitTolerance = 1e-6F;

// Normals are all-or-nothing: one unusable (zero, non-finite) normal on a vertex a triangle
// uses means flat shading; on a vertex no triangle uses it is harmless and becomes zero.
void normalise_or_drop(TriangleMesh& mesh) {
  if (mesh.normals.empty()) return;
  std::vector<bool> used(mesh.vertices.size(), false);
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) used[static_cast<std::size_t>(t[k])] = true;
  }
  for (std::size_t i = 0; i < mesh.normals.size(); ++i) {
    Eigen::Vector3f& n = mesh.normals[i];
    const float squared = n.squaredNorm();
    if (!std::isfinite(squared) || squared == 0.0F) {
      if (used[i]) {
        mesh.normals.clear();
        return;
      }
      n.setZero();
    } else if (std::abs(squared - 1.0F) > kPlyUnitTolerance) {
      n /= std::sqrt(squared);
    }
  }
}

}  // namespace

TriangleMesh parse_ply(std::string_view bytes, const std::filesystem::path& file) {
  const Header header = HeaderParser(bytes, file).parse();
  const std::string_view data = bytes.substr(header.data_offset);
  TriangleMesh mesh;
  if (header.encoding == Encoding::kAscii) {
    AsciiSource source(data, header.lines, file);
    mesh = BodyReader<AsciiSource>(source, header).read();
    source.finish();
  } else {
    BinarySource source(data, header.encoding == Encoding::kBinaryBigEndian, file);
    mesh = BodyReader<BinarySource>(source, header).read();
  }
  if (mesh.triangles.empty()) {
    throw IoError(file, "no triangles: the file has " + std::to_string(mesh.vertices.size()) +
                            " vertices and no faces");
  }
  // Scene::build drops degenerate triangles; a mesh of nothing else would load as an
  // invisible object.
  if (!has_nondegenerate_triangle(mesh)) {
    throw IoError(file, "no non-degenerate triangles: each of its " +
                            std::to_string(mesh.triangles.size()) +
                            " triangles has repeated or collinear corners");
  }
  normalise_or_drop(mesh);
  return mesh;
}

}  // namespace semex
