#include "semex/sim/mesh_loader.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "semex/core/errors.hpp"
#include "support/temp_dir.hpp"

namespace semex {
namespace {

namespace fs = std::filesystem;

// The unit cube [0,1]^3: corner i has x = bit 0 of (0,1,1,0), y from (0,0,1,1), z = i / 4.
const std::array<Eigen::Vector3f, 8> kCubeVertices = {
    Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(1, 1, 0),
    Eigen::Vector3f(0, 1, 0), Eigen::Vector3f(0, 0, 1), Eigen::Vector3f(1, 0, 1),
    Eigen::Vector3f(1, 1, 1), Eigen::Vector3f(0, 1, 1)};

// 0-based quads, counter-clockwise seen from outside: bottom, top, front, back, left, right.
const std::array<std::array<int, 4>, 6> kCubeQuads = {
    {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {3, 7, 6, 2}, {0, 4, 7, 3}, {1, 2, 6, 5}}};

double signed_volume(const TriangleMesh& mesh) {
  double volume = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[static_cast<std::size_t>(t[0])].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[static_cast<std::size_t>(t[1])].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[static_cast<std::size_t>(t[2])].cast<double>();
    volume += a.dot(b.cross(c)) / 6.0;
  }
  return volume;
}

void expect_unit_cube(const TriangleMesh& mesh) {
  ASSERT_EQ(mesh.vertices.size(), 8U);
  ASSERT_EQ(mesh.triangles.size(), 12U);
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(mesh.vertices[i], kCubeVertices[i]) << i;
  EXPECT_DOUBLE_EQ(signed_volume(mesh), 1.0);
  // Every triangle faces away from the centre, not just the sum.
  const Eigen::Vector3f centre(0.5F, 0.5F, 0.5F);
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3f& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3f& b = mesh.vertices[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3f& c = mesh.vertices[static_cast<std::size_t>(t[2])];
    EXPECT_GT((b - a).cross(c - a).dot((a + b + c) / 3.0F - centre), 0.0F);
  }
}

std::string obj_cube_vertices() {
  std::string text;
  for (const Eigen::Vector3f& v : kCubeVertices) {
    text += "v " + std::to_string(v.x()) + " " + std::to_string(v.y()) + " " +
            std::to_string(v.z()) + "\n";
  }
  return text;
}

template <class T>
void put(std::string& out, T value, bool big_endian) {
  std::array<char, sizeof(T)> raw;
  std::memcpy(raw.data(), &value, sizeof(T));
  if (big_endian != (std::endian::native == std::endian::big)) {
    std::reverse(raw.begin(), raw.end());
  }
  out.append(raw.data(), raw.size());
}

enum class Format { kAscii, kLittle, kBig };

const char* format_line(Format format) {
  switch (format) {
    case Format::kAscii:
      return "format ascii 1.0\n";
    case Format::kLittle:
      return "format binary_little_endian 1.0\n";
    case Format::kBig:
      return "format binary_big_endian 1.0\n";
  }
  return "";
}

// Writes values of one PLY item in ascii (blank-separated, newline at end_item) or binary.
class PlyBody {
 public:
  explicit PlyBody(Format format) : format_(format) {}
  template <class T>
  PlyBody& value(T v) {
    if (format_ == Format::kAscii) {
      if (!line_start_) out_ += ' ';
      if constexpr (std::is_floating_point_v<T>) {
        out_ += std::to_string(v);
      } else {
        out_ += std::to_string(static_cast<long long>(v));
      }
      line_start_ = false;
    } else {
      put(out_, v, format_ == Format::kBig);
    }
    return *this;
  }
  PlyBody& end_item() {
    if (format_ == Format::kAscii) out_ += '\n';
    line_start_ = true;
    return *this;
  }
  [[nodiscard]] const std::string& bytes() const { return out_; }

 private:
  Format format_;
  std::string out_;
  bool line_start_ = true;
};

// The cube as quads; each encoding uses different property types so all of them get read.
std::string ply_cube(Format format) {
  std::string header = "ply\n" + std::string(format_line(format)) + "comment unit cube\n";
  PlyBody body(format);
  if (format == Format::kAscii) {
    header +=
        "element vertex 8\nproperty int x\nproperty short y\nproperty uchar z\n"
        "element face 6\nproperty list uchar int vertex_indices\n";
    for (const Eigen::Vector3f& v : kCubeVertices) {
      body.value(static_cast<int>(v.x()))
          .value(static_cast<std::int16_t>(v.y()))
          .value(static_cast<std::uint8_t>(v.z()))
          .end_item();
    }
    for (const auto& q : kCubeQuads)
      body.value(4).value(q[0]).value(q[1]).value(q[2]).value(q[3]).end_item();
  } else if (format == Format::kLittle) {
    header +=
        "element vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 6\nproperty list uchar int vertex_indices\n";
    for (const Eigen::Vector3f& v : kCubeVertices) body.value(v.x()).value(v.y()).value(v.z());
    for (const auto& q : kCubeQuads) {
      body.value(std::uint8_t{4});
      for (int i : q) body.value(static_cast<std::int32_t>(i));
    }
  } else {
    header +=
        "element vertex 8\nproperty float64 x\nproperty float32 y\nproperty int16 z\n"
        "element face 6\nproperty list uint16 uint32 vertex_index\n";
    for (const Eigen::Vector3f& v : kCubeVertices) {
      body.value(static_cast<double>(v.x())).value(v.y()).value(static_cast<std::int16_t>(v.z()));
    }
    for (const auto& q : kCubeQuads) {
      body.value(std::uint16_t{4});
      for (int i : q) body.value(static_cast<std::uint32_t>(i));
    }
  }
  return header + "end_header\n" + body.bytes();
}

// The cube wrapped in elements and properties the reader must skip: an element before the
// vertices, colours and a list on each vertex, a scalar before and a list after each face's
// indices, and an element after the faces.
std::string ply_cube_with_extras(Format format) {
  const std::string header = "ply\n" + std::string(format_line(format)) +
                             "comment extras everywhere\n"
                             "obj_info generated by the test\n"
                             "element material 2\n"
                             "property uchar shininess\n"
                             "property list uchar float weights\n"
                             "element vertex 8\n"
                             "property float x\n"
                             "property uchar red\n"
                             "property float y\n"
                             "property list uint8 double tags\n"
                             "property float z\n"
                             "property ushort green\n"
                             "element face 6\n"
                             "property char flags\n"
                             "property list uchar int vertex_indices\n"
                             "property list uchar float texcoord\n"
                             "element edge 3\n"
                             "property int vertex1\n"
                             "property int vertex2\n"
                             "end_header\n";
  PlyBody body(format);
  body.value(std::uint8_t{7}).value(std::uint8_t{2}).value(0.5F).value(0.25F).end_item();
  body.value(std::uint8_t{9}).value(std::uint8_t{0}).end_item();
  for (std::size_t i = 0; i < kCubeVertices.size(); ++i) {
    const Eigen::Vector3f& v = kCubeVertices[i];
    body.value(v.x()).value(std::uint8_t{200}).value(v.y());
    body.value(static_cast<std::uint8_t>(i % 3));
    for (std::size_t k = 0; k < i % 3; ++k) body.value(1.5 * static_cast<double>(k));
    body.value(v.z()).value(std::uint16_t{65535}).end_item();
  }
  for (const auto& q : kCubeQuads) {
    body.value(std::int8_t{-1}).value(std::uint8_t{4});
    for (int i : q) body.value(static_cast<std::int32_t>(i));
    body.value(std::uint8_t{8});
    for (int k = 0; k < 8; ++k) body.value(0.125F * static_cast<float>(k));
    body.end_item();
  }
  for (int i = 0; i < 3; ++i) body.value(std::int32_t{i}).value(std::int32_t{i + 1}).end_item();
  return header + body.bytes();
}

class MeshLoaderTest : public ::testing::Test {
 protected:
  fs::path write(const std::string& name, const std::string& bytes) const {
    const fs::path file = dir_ / name;
    std::ofstream out(file, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return file;
  }

  // The IoError message of loading `bytes` as `name`; a failure if nothing is thrown.
  std::string load_error(const std::string& name, const std::string& bytes) const {
    const fs::path file = write(name, bytes);
    return error_of(file);
  }

  static std::string error_of(const fs::path& file) {
    try {
      (void)load_mesh(file);
    } catch (const IoError& e) {
      return e.what();
    }
    ADD_FAILURE() << "load_mesh(" << file << ") did not throw IoError";
    return {};
  }

  test::TempDir temp_;  // removed with everything in it after the test
  const std::filesystem::path dir_ = temp_.path();
};

#define EXPECT_CONTAINS(text, part) \
  EXPECT_NE(std::string(text).find(part), std::string::npos) << "message: " << (text)

std::string obj_quads(const char* prefix, int offset) {
  std::string text;
  for (const auto& q : kCubeQuads) {
    text += prefix;
    for (int i : q) text += " " + std::to_string(i + offset);
    text += "\n";
  }
  return text;
}

TEST_F(MeshLoaderTest, LoadsObjCubeFromQuadsIgnoringCommentsGroupsAndMaterials) {
  const std::string text = "# a unit cube\nmtllib cube.mtl\no cube\n" + obj_cube_vertices() +
                           "g sides\nusemtl steel\ns off\n" + obj_quads("f", 1) +
                           "# trailing comment\n";
  expect_unit_cube(load_mesh(write("cube.obj", text)));
}

TEST_F(MeshLoaderTest, LoadsObjCubeWithNegativeIndices) {
  expect_unit_cube(load_mesh(write("cube.obj", obj_cube_vertices() + obj_quads("f", -8))));
}

TEST_F(MeshLoaderTest, LoadsObjCubeWithPerVertexNormalsIntoNormals) {
  std::string text = obj_cube_vertices();
  for (const Eigen::Vector3f& v : kCubeVertices) {
    const Eigen::Vector3f n = (v - Eigen::Vector3f::Constant(0.5F)) * 2.0F;  // not unit length
    text += "vn " + std::to_string(n.x()) + " " + std::to_string(n.y()) + " " +
            std::to_string(n.z()) + "\n";
  }
  for (const auto& q : kCubeQuads) {
    text += "f";
    for (int i : q) text += " " + std::to_string(i + 1) + "//" + std::to_string(i + 1);
    text += "\n";
  }
  const TriangleMesh mesh = load_mesh(write("cube.obj", text));
  expect_unit_cube(mesh);
  ASSERT_EQ(mesh.normals.size(), 8U);
  for (std::size_t i = 0; i < 8; ++i) {
    const Eigen::Vector3f expected =
        (kCubeVertices[i] - Eigen::Vector3f::Constant(0.5F)).normalized();
    EXPECT_TRUE(mesh.normals[i].isApprox(expected, 1e-6F)) << i;
  }
}

TEST_F(MeshLoaderTest, LeavesObjNormalsEmptyWhenAVertexGetsSeveralNormals) {
  // One normal per side: each corner sees three different ones, so shading must stay flat.
  std::string text =
      obj_cube_vertices() + "vn 0 0 -1\nvn 0 0 1\nvn 0 -1 0\nvn 0 1 0\n" + "vn -1 0 0\nvn 1 0 0\n";
  for (std::size_t side = 0; side < kCubeQuads.size(); ++side) {
    text += "f";
    for (int i : kCubeQuads[side])
      text += " " + std::to_string(i + 1) + "//" + std::to_string(side + 1);
    text += "\n";
  }
  const TriangleMesh mesh = load_mesh(write("cube.obj", text));
  expect_unit_cube(mesh);
  EXPECT_TRUE(mesh.normals.empty());
}

TEST_F(MeshLoaderTest, LeavesObjNormalsEmptyWhenSomeCornersHaveNone) {
  const std::string text = obj_cube_vertices() + "vn 1 0 0\n" + "f 1//1 4//1 3//1 2//1\n" +
                           obj_quads("f", 1).substr(obj_quads("f", 1).find('\n') + 1);
  const TriangleMesh mesh = load_mesh(write("cube.obj", text));
  expect_unit_cube(mesh);
  EXPECT_TRUE(mesh.normals.empty());
}

TEST_F(MeshLoaderTest, AcceptsObjTextureCornerFormsCrlfTabsAndVertexWeights) {
  const std::string text =
      "v 0 0 0 1.0\r\nv\t1 0 0 1.0 0.5 0.5 0.5\r\nv 0 1 0\r\nv +0 0 1\r\n"
      "vt 0 0\r\nvt 1 0\r\nvt 0 1\r\nvn 0 0 1\r\n"
      "  f 1/1 3/3 2/2\r\nf 1/1/1 2/2/1 4/3/1 # inline comment\r\nf 1 4 3\r\nf 2//1 3//1 4//1\r\n";
  const TriangleMesh mesh = load_mesh(write("tetra.obj", text));
  ASSERT_EQ(mesh.vertices.size(), 4U);
  ASSERT_EQ(mesh.triangles.size(), 4U);
  EXPECT_EQ(mesh.triangles[1], Eigen::Vector3i(0, 1, 3));
  EXPECT_NEAR(signed_volume(mesh), 1.0 / 6.0, 1e-9);
  EXPECT_TRUE(mesh.normals.empty());
}

TEST_F(MeshLoaderTest, FanTriangulatesObjPolygons) {
  const std::string text = "v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\nf 1 2 3 4 5\n";
  const TriangleMesh mesh = load_mesh(write("pentagon.obj", text));
  ASSERT_EQ(mesh.triangles.size(), 3U);
  EXPECT_EQ(mesh.triangles[0], Eigen::Vector3i(0, 1, 2));
  EXPECT_EQ(mesh.triangles[1], Eigen::Vector3i(0, 2, 3));
  EXPECT_EQ(mesh.triangles[2], Eigen::Vector3i(0, 3, 4));
}

TEST_F(MeshLoaderTest, LoadsAsciiPly) {
  expect_unit_cube(load_mesh(write("cube.ply", ply_cube(Format::kAscii))));
}

TEST_F(MeshLoaderTest, LoadsBinaryLittleEndianPly) {
  expect_unit_cube(load_mesh(write("cube.ply", ply_cube(Format::kLittle))));
}

TEST_F(MeshLoaderTest, LoadsBinaryBigEndianPly) {
  expect_unit_cube(load_mesh(write("cube.ply", ply_cube(Format::kBig))));
}

TEST_F(MeshLoaderTest, SkipsExtraPlyElementsAndPropertiesInAllEncodings) {
  for (Format format : {Format::kAscii, Format::kLittle, Format::kBig}) {
    SCOPED_TRACE(format_line(format));
    const TriangleMesh mesh = load_mesh(write("cube.ply", ply_cube_with_extras(format)));
    expect_unit_cube(mesh);
    EXPECT_TRUE(mesh.normals.empty());
  }
}

TEST_F(MeshLoaderTest, LoadsPlyNormalsFromNxNyNz) {
  for (Format format : {Format::kAscii, Format::kLittle, Format::kBig}) {
    SCOPED_TRACE(format_line(format));
    std::string text = "ply\n" + std::string(format_line(format)) +
                       "element vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
                       "property float nx\nproperty float ny\nproperty float nz\n"
                       "element face 6\nproperty list uchar int vertex_indices\nend_header\n";
    PlyBody body(format);
    for (const Eigen::Vector3f& v : kCubeVertices) {
      const Eigen::Vector3f n = v - Eigen::Vector3f::Constant(0.5F);  // length 0.87: normalised
      body.value(v.x()).value(v.y()).value(v.z()).value(n.x()).value(n.y()).value(n.z()).end_item();
    }
    for (const auto& q : kCubeQuads) {
      body.value(std::uint8_t{4});
      for (int i : q) body.value(static_cast<std::int32_t>(i));
      body.end_item();
    }
    const TriangleMesh mesh = load_mesh(write("cube.ply", text + body.bytes()));
    expect_unit_cube(mesh);
    ASSERT_EQ(mesh.normals.size(), 8U);
    for (std::size_t i = 0; i < 8; ++i) {
      const Eigen::Vector3f expected =
          (kCubeVertices[i] - Eigen::Vector3f::Constant(0.5F)).normalized();
      EXPECT_TRUE(mesh.normals[i].isApprox(expected, 1e-5F)) << i;
    }
  }
}

TEST_F(MeshLoaderTest, DropsPlyNormalsOnlyWhenAUsedVertexHasAnUnusableOne) {
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string used = "0 0 0 0 0 2\n1 0 0 0 0 1\n0 1 0 0 0 1\n";
  // Vertex 3 is in no triangle: its zero normal does not matter.
  const TriangleMesh kept = load_mesh(write("a.ply", header + used + "5 5 5 0 0 0\n3 0 1 2\n"));
  ASSERT_EQ(kept.normals.size(), 4U);
  EXPECT_EQ(kept.normals[0], Eigen::Vector3f(0, 0, 1));
  EXPECT_EQ(kept.normals[3], Eigen::Vector3f::Zero());
  // Vertex 3 in a triangle with a NaN normal: smooth shading is impossible.
  const TriangleMesh flat = load_mesh(write("b.ply", header + used + "5 5 5 nan 0 0\n3 0 1 3\n"));
  EXPECT_TRUE(flat.normals.empty());
}

TEST_F(MeshLoaderTest, ChoosesFormatByExtensionIgnoringCase) {
  expect_unit_cube(load_mesh(write("CUBE.OBJ", obj_cube_vertices() + obj_quads("f", 1))));
  expect_unit_cube(load_mesh(write("Cube.Ply", ply_cube(Format::kLittle))));
}

TriangleMesh random_mesh(bool with_normals) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> coordinate(-100.0F, 100.0F);
  TriangleMesh mesh;
  for (int i = 0; i < 500; ++i) {
    mesh.vertices.emplace_back(coordinate(rng), coordinate(rng), coordinate(rng));
    if (with_normals) {
      mesh.normals.push_back(
          Eigen::Vector3f(coordinate(rng), coordinate(rng), coordinate(rng)).normalized());
    }
  }
  std::uniform_int_distribution<int> index(0, 499);
  for (int i = 0; i < 900; ++i) mesh.triangles.emplace_back(index(rng), index(rng), index(rng));
  return mesh;
}

TEST_F(MeshLoaderTest, WritePlyThenLoadMeshRoundTripsIdentically) {
  for (bool with_normals : {false, true}) {
    const TriangleMesh mesh = random_mesh(with_normals);
    const fs::path file = dir_ / "random.ply";
    write_ply(file, mesh);
    const TriangleMesh loaded = load_mesh(file);
    EXPECT_EQ(loaded.vertices, mesh.vertices);
    EXPECT_EQ(loaded.triangles, mesh.triangles);
    EXPECT_EQ(loaded.normals, mesh.normals);
  }
}

TEST_F(MeshLoaderTest, WritePlyReplacesTheFileAndLeavesNoTemporary) {
  const fs::path file = dir_ / "cube.ply";
  write_ply(file, random_mesh(false));
  write_ply(file, load_mesh(write("cube.obj", obj_cube_vertices() + obj_quads("f", 1))));
  expect_unit_cube(load_mesh(file));
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir_))
    names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"cube.obj", "cube.ply"}));
}

TEST_F(MeshLoaderTest, WritePlyRejectsInconsistentMeshNamingTheFile) {
  TriangleMesh mesh = random_mesh(false);
  mesh.triangles.emplace_back(0, 1, 500);
  try {
    write_ply(dir_ / "bad.ply", mesh);
    ADD_FAILURE() << "no IoError";
  } catch (const IoError& e) {
    EXPECT_CONTAINS(e.what(), "bad.ply");
    EXPECT_CONTAINS(e.what(), "triangle 900");
  }
  EXPECT_FALSE(fs::exists(dir_ / "bad.ply"));
}

TEST_F(MeshLoaderTest, RejectsMissingFileNamingIt) {
  const std::string message = error_of(dir_ / "nowhere.obj");
  EXPECT_CONTAINS(message, "nowhere.obj");
  EXPECT_CONTAINS(message, "no such file");
}

TEST_F(MeshLoaderTest, RejectsUnreadableFileNamingIt) {
  fs::create_directory(dir_ / "folder.ply");
  const std::string message = error_of(dir_ / "folder.ply");
  EXPECT_CONTAINS(message, "folder.ply");
  EXPECT_CONTAINS(message, "directory");
}

TEST_F(MeshLoaderTest, RejectsUnknownExtension) {
  const std::string message = load_error("hull.stl", "solid hull\n");
  EXPECT_CONTAINS(message, "hull.stl");
  EXPECT_CONTAINS(message, "'.stl'");
  EXPECT_CONTAINS(error_of(dir_ / "no_extension"), "no_extension");
}

TEST_F(MeshLoaderTest, RejectsMalformedObjLinesWithLine) {
  EXPECT_CONTAINS(load_error("a.obj", "v 0 0 0\nv 1 0\nf 1 2 3\n"), "a.obj:2:");
  EXPECT_CONTAINS(load_error("b.obj", "v 0 0 0\n\nv 1 zero 0\n"), "b.obj:3: malformed 'v' line");
  EXPECT_CONTAINS(load_error("c.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/ 2 3\n"), "c.obj:4:");
  EXPECT_CONTAINS(load_error("d.obj", "v 0 0 0\nv 1 0 0 1 2 3 4 5\n"), "d.obj:2:");
  EXPECT_CONTAINS(load_error("e.obj", "# ok\nbinary junk\n"), "e.obj:2: unknown OBJ statement");
}

TEST_F(MeshLoaderTest, RejectsNonFiniteObjCoordinateWithLine) {
  EXPECT_CONTAINS(load_error("a.obj", "v 0 0 0\nv 1 nan 0\n"), "a.obj:2:");
  EXPECT_CONTAINS(load_error("b.obj", "v 0 0 0\nv 1 0 0\nv inf 0 0\n"), "b.obj:3:");
  // Finite as a double, infinite as the float the mesh stores.
  EXPECT_CONTAINS(load_error("c.obj", "v 1e39 0 0\n"), "c.obj:1: 'v' coordinate '1e39'");
}

TEST_F(MeshLoaderTest, RejectsFaceIndexOutOfRangeWithLine) {
  const std::string vertices = obj_cube_vertices();
  EXPECT_CONTAINS(load_error("a.obj", vertices + "f 1 2 9\n"), "a.obj:9: face refers to vertex 9");
  EXPECT_CONTAINS(load_error("b.obj", vertices + "f 1 2 3\nf -9 1 2\n"), "b.obj:10:");
  EXPECT_CONTAINS(load_error("c.obj", vertices + "f 0 1 2\n"), "c.obj:9: vertex index 0");
  EXPECT_CONTAINS(load_error("d.obj", vertices + "vn 0 0 1\nf 1//1 2//2 3//1\n"),
                  "d.obj:10: face refers to normal 2");
}

TEST_F(MeshLoaderTest, RejectsObjFaceWithTwoVerticesWithLine) {
  EXPECT_CONTAINS(load_error("a.obj", obj_cube_vertices() + "f 1 2\n"),
                  "a.obj:9: face has 2 vertices");
}

TEST_F(MeshLoaderTest, RejectsMeshWithNoTriangles) {
  EXPECT_CONTAINS(load_error("a.obj", obj_cube_vertices()), "a.obj: no triangles");
  EXPECT_CONTAINS(load_error("empty.obj", ""), "empty.obj: no triangles");
  const std::string cloud =
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n0 0 0\n";
  EXPECT_CONTAINS(load_error("cloud.ply", cloud), "cloud.ply: no triangles");
  const std::string no_faces =
      "ply\nformat binary_little_endian 1.0\nelement vertex 0\nproperty float x\n"
      "property float y\nproperty float z\nelement face 0\n"
      "property list uchar int vertex_indices\nend_header\n";
  EXPECT_CONTAINS(load_error("b.ply", no_faces), "b.ply: no triangles");
}

TEST_F(MeshLoaderTest, RejectsObjIndexOfLlongMinWithLine) {
  // -LLONG_MIN overflows when negated; a check that negates first takes it for "one past the
  // last vertex".
  const std::string triangle = "v 0 0 0\nv 10 0 0\nv 0 10 0\n";
  EXPECT_CONTAINS(load_error("a.obj", triangle + "f 1 2 -9223372036854775808\n"),
                  "a.obj:4: face refers to vertex -9223372036854775808, but only 3");
  EXPECT_CONTAINS(load_error("b.obj", triangle + "vn 0 0 1\nf 1//1 2//1 3//-9223372036854775808\n"),
                  "b.obj:5: face refers to normal -9223372036854775808, but only 1");
  // The most negative index that is in range still resolves to the first vertex.
  const fs::path ok = write("ok.obj", triangle + "f -3 -2 -1\n");
  EXPECT_EQ(load_mesh(ok).triangles.at(0), Eigen::Vector3i(0, 1, 2));
}

TEST_F(MeshLoaderTest, RejectsMeshWhoseTrianglesAreAllDegenerate) {
  // Collinear corners, and a repeated corner: Scene::build would drop both.
  EXPECT_CONTAINS(load_error("line.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 1 1 2\n"),
                  "line.obj: no non-degenerate triangles: each of its 2 triangles");
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 1 1\n2 2 2\n3 0 1 2\n";
  EXPECT_CONTAINS(load_error("line.ply", ply), "line.ply: no non-degenerate triangles");
  // One triangle with an area is enough; the degenerate ones stay in the mesh.
  const fs::path mixed =
      write("mixed.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\n");
  EXPECT_EQ(load_mesh(mixed).triangles.size(), 2U);
}

std::string cube_header_with(const std::string& replace, const std::string& by) {
  std::string text = ply_cube(Format::kAscii);
  const auto at = text.find(replace);
  EXPECT_NE(at, std::string::npos) << replace;
  return text.replace(at, replace.size(), by);
}

TEST_F(MeshLoaderTest, RejectsBadPlyHeaderWithLine) {
  EXPECT_CONTAINS(load_error("a.ply", "PLY\nformat ascii 1.0\n"), "a.ply:1: bad header");
  EXPECT_CONTAINS(load_error("b.ply", cube_header_with("ascii 1.0", "ascii 2.0")),
                  "b.ply:2: bad header");
  EXPECT_CONTAINS(load_error("c.ply", cube_header_with("format ascii", "format utf8")),
                  "c.ply:2: bad header: unknown format");
  EXPECT_CONTAINS(load_error("d.ply", cube_header_with("property short y", "property shrt y")),
                  "d.ply:6: bad header: unknown property type 'shrt'");
  EXPECT_CONTAINS(load_error("e.ply", cube_header_with("property uchar z", "property uchar w")),
                  "e.ply:4: bad header: element 'vertex' needs a scalar property 'z'");
  EXPECT_CONTAINS(load_error("f.ply", cube_header_with("vertex_indices", "corners")),
                  "f.ply:8: bad header: element 'face' needs");
  EXPECT_CONTAINS(load_error("g.ply", cube_header_with("end_header", "end_head")),
                  "g.ply:10: bad header: unknown line");
  EXPECT_CONTAINS(load_error("h.ply", "ply\nformat ascii 1.0\nelement vertex 3\n"),
                  "h.ply:3: bad header: the file ends before 'end_header'");
  EXPECT_CONTAINS(load_error("i.ply", cube_header_with("element vertex 8", "element vertex -8")),
                  "i.ply:4: bad header");
  EXPECT_CONTAINS(load_error("j.ply", cube_header_with("list uchar int", "list float int")),
                  "j.ply:9: bad header: a list count must have an integer type");
}

TEST_F(MeshLoaderTest, RejectsPlyFaceIndexOutOfRangeNamingFace) {
  std::string binary = ply_cube(Format::kLittle);
  binary[binary.size() - 4] = 8;  // last index of the last face (little endian int 5 -> 8)
  EXPECT_CONTAINS(load_error("a.ply", binary),
                  "a.ply: face 5 refers to vertex 8, but the file has 8 vertices");
  std::string ascii = ply_cube(Format::kAscii);
  ascii.replace(ascii.rfind("4 1 2 6 5"), 9, "4 1 2 6 -1");
  EXPECT_CONTAINS(load_error("b.ply", ascii), "b.ply:24: face 5 refers to vertex -1");
}

TEST_F(MeshLoaderTest, RejectsPlyFaceWithTwoVertices) {
  std::string ascii = ply_cube(Format::kAscii);
  ascii.replace(ascii.rfind("4 1 2 6 5"), 9, "2 1 2");
  EXPECT_CONTAINS(load_error("a.ply", ascii), "a.ply:24: face 5 has 2 vertices");
  std::string binary = ply_cube(Format::kLittle);
  binary[binary.size() - 6 * 17] = 1;  // count of the first face
  EXPECT_CONTAINS(load_error("b.ply", binary), "b.ply: face 0 has 1 vertices");
}

TEST_F(MeshLoaderTest, RejectsNonFinitePlyCoordinate) {
  std::string ascii =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 inf\n0 1 0\n3 0 1 2\n";
  EXPECT_CONTAINS(load_error("a.ply", ascii), "a.ply:11: vertex 1 has a non-finite coordinate");
  std::string binary = ply_cube(Format::kLittle);
  const std::size_t data = binary.find("end_header\n") + 11;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&binary[data + 2 * 12 + 4], &nan, 4);  // y of vertex 2
  EXPECT_CONTAINS(load_error("b.ply", binary), "b.ply: vertex 2 has a non-finite coordinate");
}

TEST_F(MeshLoaderTest, RejectsTruncatedBinaryPly) {
  const std::string binary = ply_cube(Format::kLittle);
  const std::size_t data = binary.find("end_header\n") + 11;
  // 3 whole vertices and half of the fourth.
  EXPECT_CONTAINS(load_error("a.ply", binary.substr(0, data + 3 * 12 + 6)),
                  "a.ply: file ends after 3 of 8 vertices");
  // All vertices, four faces and two bytes of the fifth.
  EXPECT_CONTAINS(load_error("b.ply", binary.substr(0, data + 8 * 12 + 4 * 17 + 2)),
                  "b.ply: file ends after 4 of 6 faces");
  const std::string big = ply_cube(Format::kBig);
  EXPECT_CONTAINS(load_error("c.ply", big.substr(0, big.size() - 1)),
                  "c.ply: file ends after 5 of 6 faces");
}

TEST_F(MeshLoaderTest, RejectsTruncatedOrMisalignedAsciiPlyWithLine) {
  const std::string ascii = ply_cube(Format::kAscii);
  EXPECT_CONTAINS(load_error("a.ply", ascii.substr(0, ascii.find("4 0 3 2 1"))),
                  "a.ply:18: file ends after 0 of 6 faces");
  std::string short_line = ascii;
  short_line.replace(short_line.find("1 1 0\n"), 6, "1 1\n");
  EXPECT_CONTAINS(load_error("b.ply", short_line), "b.ply:13: vertex 2 has fewer values");
  std::string long_line = ascii;
  long_line.replace(long_line.find("1 1 0\n"), 6, "1 1 0 7\n");
  EXPECT_CONTAINS(load_error("c.ply", long_line), "c.ply:13: vertex 2 has more values");
  EXPECT_CONTAINS(load_error("d.ply", ascii + "0 1 2\n"), "d.ply:25: unexpected data");
  std::string not_a_number = ascii;
  not_a_number.replace(not_a_number.find("1 1 0\n"), 6, "1 one 0\n");
  EXPECT_CONTAINS(load_error("e.ply", not_a_number), "e.ply:13: vertex 2: 'one' is not a number");
}

TEST_F(MeshLoaderTest, RejectsAbsurdPlyCountsBeforeAllocating) {
  // A ~200-byte file claiming two billion vertices (24 GB as floats), or four billion faces:
  // each must fail on the missing data without first reserving space for the claim.
  std::string vertices = ply_cube(Format::kLittle);  // 198 bytes of data: 16 vertices' worth
  vertices.replace(vertices.find("element vertex 8"), 16, "element vertex 2000000000");
  EXPECT_CONTAINS(load_error("a.ply", vertices),
                  "a.ply: file ends after 16 of 2000000000 vertices");
  std::string faces = ply_cube(Format::kLittle);
  faces.replace(faces.find("element face 6"), 14, "element face 4000000000");
  EXPECT_CONTAINS(load_error("b.ply", faces), "b.ply: file ends after 6 of 4000000000 faces");
  std::string ascii = ply_cube(Format::kAscii);
  ascii.replace(ascii.find("element face 6"), 14, "element face 4000000000");
  EXPECT_CONTAINS(load_error("c.ply", ascii), "c.ply:24: file ends after 6 of 4000000000 faces");
  std::string other = ply_cube(Format::kLittle);
  other.replace(other.find("end_header"), 10,
                "element junk 9000000000000000000\nproperty int a\nend_header");
  EXPECT_CONTAINS(load_error("d.ply", other),
                  "d.ply: file ends after 0 of 9000000000000000000 'junk' elements");
  std::string too_many = ply_cube(Format::kLittle);
  too_many.replace(too_many.find("element vertex 8"), 16, "element vertex 4000000000");
  EXPECT_CONTAINS(load_error("e.ply", too_many), "e.ply:4: bad header: 4000000000 vertices");
}

}  // namespace
}  // namespace semex
