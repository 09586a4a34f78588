// Map exports: the ColorOcTree .ot reads back through OctoMap with the same occupancy and
// structure and class colours; the PLY file parses back with the documented header and
// values; unwritable paths throw IoError naming the file.

#include "semex/mapping/map_export.hpp"

#include <gtest/gtest.h>
#include <octomap/AbstractOcTree.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "semex/core/errors.hpp"
#include "semex/core/number_text.hpp"
#include "semex/mapping/sensor_model.hpp"
#include "support/class_log_probs.hpp"
#include "support/file_text.hpp"
#include "support/temp_dir.hpp"

namespace semex {
namespace {

using test::log_of;

namespace fs = std::filesystem;

const ClassColours kColours = {{10, 20, 30}, {200, 100, 50}, {0, 255, 128}};

// K = 3, 0.1 m: a pruned occupied block [0, 0.2)^3 of class 1, an occupied voxel of class 2
// (P = 0.6), an occupied never-observed voxel, a free voxel of class 0.
SemanticOcTree make_tree() {
  SemanticOcTree tree(0.1, 3);
  tree.setOccupancyThres(0.7);
  for (unsigned i = 0; i < 8; ++i) {
    const octomap::OcTreeKey key(32768 + (i & 1u), 32768 + ((i >> 1) & 1u),
                                 32768 + ((i >> 2) & 1u));
    tree.setNodeValue(key, log_odds(0.9));
    EXPECT_TRUE(tree.integrate_class_log_likelihood(key, log_of({0.1f, 0.8f, 0.1f})));
  }
  const auto a = tree.coordToKey(1.05, 0.05, 0.05);
  tree.setNodeValue(a, log_odds(0.8));
  EXPECT_TRUE(tree.integrate_class_log_likelihood(a, log_of({0.1f, 0.3f, 0.6f})));
  tree.setNodeValue(tree.coordToKey(-0.55, 0.35, 1.25), log_odds(0.75));
  const auto f = tree.coordToKey(0.55, 0.05, 0.05);
  tree.setNodeValue(f, log_odds(0.2));
  EXPECT_TRUE(tree.integrate_class_log_likelihood(f, log_of({0.5f, 0.3f, 0.2f})));
  return tree;
}

void expect_io_error_naming(const fs::path& file, const std::function<void()>& write) {
  try {
    write();
    ADD_FAILURE() << "no IoError for " << file;
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
}

class MapExportTest : public ::testing::Test {
 protected:
  test::TempDir temp_;
};

TEST_F(MapExportTest, ColorOcTreeReadsBackWithSameOccupancyAndClassColours) {
  const SemanticOcTree tree = make_tree();
  const fs::path file = temp_.path() / "map_colour.ot";
  export_color_octree(tree, kColours, file);

  std::unique_ptr<octomap::AbstractOcTree> read(octomap::AbstractOcTree::read(file.string()));
  ASSERT_NE(read, nullptr);
  ASSERT_EQ(read->getTreeType(), "ColorOcTree");
  const auto* colour = dynamic_cast<const octomap::ColorOcTree*>(read.get());
  ASSERT_NE(colour, nullptr);
  EXPECT_DOUBLE_EQ(colour->getResolution(), 0.1);
  EXPECT_EQ(colour->size(), tree.size());
  EXPECT_EQ(colour->getNumLeafNodes(), tree.getNumLeafNodes());

  // Every node, inner ones included, at the same key and depth: log-odds bit for bit and
  // the colour of the node's most likely class.
  std::size_t nodes = 0;
  for (auto it = tree.begin_tree(), end = tree.end_tree(); it != end; ++it, ++nodes) {
    // search() reads depth 0 as "full depth", so the root is taken directly.
    const octomap::ColorOcTreeNode* node =
        it.getDepth() == 0 ? colour->getRoot() : colour->search(it.getKey(), it.getDepth());
    ASSERT_NE(node, nullptr) << "depth " << it.getDepth();
    EXPECT_EQ(node->getLogOdds(), it->getLogOdds());
    const RgbColour want = kColours[static_cast<std::size_t>(it->most_likely(3))];
    EXPECT_EQ(node->getColor(), octomap::ColorOcTreeNode::Color(want.r, want.g, want.b));
    EXPECT_EQ(colour->nodeHasChildren(node), tree.nodeHasChildren(&*it));
  }
  EXPECT_EQ(nodes, tree.size());

  // Spot checks by hand: the pruned block is one depth-15 leaf of class 1, the voxel at
  // x = 1.05 is class 2, the never-observed one class 0.
  const octomap::ColorOcTreeNode* block = colour->search(0.15, 0.05, 0.15);
  ASSERT_NE(block, nullptr);
  EXPECT_FALSE(colour->nodeHasChildren(block));
  EXPECT_FLOAT_EQ(block->getLogOdds(), log_odds(0.9));
  EXPECT_EQ(block->getColor(), octomap::ColorOcTreeNode::Color(200, 100, 50));
  EXPECT_EQ(colour->search(1.05, 0.05, 0.05)->getColor(),
            octomap::ColorOcTreeNode::Color(0, 255, 128));
  EXPECT_EQ(colour->search(-0.55, 0.35, 1.25)->getColor(),
            octomap::ColorOcTreeNode::Color(10, 20, 30));
}

TEST_F(MapExportTest, ColorOcTreeCopiesThresholdsInMemory) {
  const SemanticOcTree tree = make_tree();
  const auto colour = to_color_octree(tree, kColours);
  EXPECT_DOUBLE_EQ(colour->getOccupancyThres(), tree.getOccupancyThres());
  EXPECT_TRUE(colour->isNodeOccupied(colour->search(1.05, 0.05, 0.05)));
  EXPECT_FALSE(colour->isNodeOccupied(colour->search(0.55, 0.05, 0.05)));
}

TEST_F(MapExportTest, EmptyTreeExportsAnEmptyColorOcTree) {
  const SemanticOcTree tree(0.2, 3);
  const fs::path file = temp_.path() / "empty.ot";
  export_color_octree(tree, kColours, file);
  std::unique_ptr<octomap::AbstractOcTree> read(octomap::AbstractOcTree::read(file.string()));
  ASSERT_NE(read, nullptr);
  EXPECT_EQ(read->size(), 0u);
  EXPECT_DOUBLE_EQ(read->getResolution(), 0.2);
}

// -- PLY --------------------------------------------------------------------------------------

struct Vertex {
  float x, y, z;
  int r, g, b, class_id;
  float confidence, occupancy, size;
};

const std::vector<std::string> kPropertyLines = {"property float x",
                                                 "property float y",
                                                 "property float z",
                                                 "property uchar red",
                                                 "property uchar green",
                                                 "property uchar blue",
                                                 "property uchar class_id",
                                                 "property float confidence",
                                                 "property float occupancy",
                                                 "property float size",
                                                 "end_header"};

// Splits the header off, checks it line by line and parses the vertices.
std::vector<Vertex> parse_ply(const std::string& bytes, const std::string& format) {
  std::istringstream in(bytes);
  std::string line;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    header.push_back(line);
    if (line == "end_header") break;
  }
  EXPECT_GE(header.size(), 4u + kPropertyLines.size());
  if (header.size() < 4u + kPropertyLines.size()) return {};
  EXPECT_EQ(header[0], "ply");
  EXPECT_EQ(header[1], "format " + format + " 1.0");
  EXPECT_EQ(header[2].rfind("comment ", 0), 0u);
  EXPECT_EQ(header[3].rfind("element vertex ", 0), 0u);
  const auto count = parse_integer(header[3].substr(std::strlen("element vertex ")));
  EXPECT_TRUE(count.has_value());
  EXPECT_EQ(std::vector<std::string>(header.begin() + 4, header.end()), kPropertyLines);

  std::vector<Vertex> out(static_cast<std::size_t>(count.value_or(0)));
  if (format == "ascii") {
    for (Vertex& v : out) {
      EXPECT_TRUE(std::getline(in, line));
      std::istringstream ls(line);
      std::string t[10];
      for (auto& s : t) ls >> s;
      auto f = [](const std::string& s) { return static_cast<float>(*parse_double(s)); };
      auto i = [](const std::string& s) { return static_cast<int>(*parse_integer(s)); };
      v = {f(t[0]), f(t[1]), f(t[2]), i(t[3]), i(t[4]),
           i(t[5]), i(t[6]), f(t[7]), f(t[8]), f(t[9])};
    }
    EXPECT_FALSE(std::getline(in, line)) << "trailing text: " << line;
    return out;
  }
  const std::size_t offset = static_cast<std::size_t>(in.tellg());
  EXPECT_EQ(bytes.size() - offset, out.size() * 28u);
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + offset);
  auto get_float = [&p] {
    const std::uint32_t u =
        p[0] | (p[1] << 8) | (p[2] << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
    p += 4;
    float f = 0.0f;
    std::memcpy(&f, &u, 4);
    return f;
  };
  for (Vertex& v : out) {
    v.x = get_float();
    v.y = get_float();
    v.z = get_float();
    v.r = *p++;
    v.g = *p++;
    v.b = *p++;
    v.class_id = *p++;
    v.confidence = get_float();
    v.occupancy = get_float();
    v.size = get_float();
  }
  return out;
}

// By centre, rounded to mm, so the test does not depend on OctoMap's leaf order.
std::map<std::tuple<int, int, int>, Vertex> by_centre(const std::vector<Vertex>& vs) {
  std::map<std::tuple<int, int, int>, Vertex> m;
  for (const Vertex& v : vs) {
    m[{static_cast<int>(std::lround(v.x * 1000)), static_cast<int>(std::lround(v.y * 1000)),
       static_cast<int>(std::lround(v.z * 1000))}] = v;
  }
  return m;
}

void expect_occupied_vertices(const std::map<std::tuple<int, int, int>, Vertex>& m) {
  ASSERT_TRUE(m.count({100, 100, 100}));  // the pruned block: centre of [0, 0.2)^3
  const Vertex& block = m.at({100, 100, 100});
  EXPECT_FLOAT_EQ(block.x, 0.1f);
  EXPECT_FLOAT_EQ(block.size, 0.2f);
  EXPECT_EQ(std::tie(block.r, block.g, block.b, block.class_id), std::make_tuple(200, 100, 50, 1));
  EXPECT_NEAR(block.confidence, 0.8f, 1e-6f);
  EXPECT_NEAR(block.occupancy, 0.9f, 1e-6f);

  ASSERT_TRUE(m.count({1050, 50, 50}));
  const Vertex& a = m.at({1050, 50, 50});
  EXPECT_EQ(std::tie(a.r, a.g, a.b, a.class_id), std::make_tuple(0, 255, 128, 2));
  EXPECT_NEAR(a.confidence, 0.6f, 1e-6f);
  EXPECT_NEAR(a.occupancy, 0.8f, 1e-6f);
  EXPECT_FLOAT_EQ(a.size, 0.1f);

  ASSERT_TRUE(m.count({-550, 350, 1250}));
  const Vertex& never = m.at({-550, 350, 1250});
  EXPECT_EQ(never.class_id, 0);
  EXPECT_NEAR(never.confidence, 1.0f / 3.0f, 1e-6f);
  EXPECT_NEAR(never.occupancy, 0.75f, 1e-6f);
}

TEST_F(MapExportTest, BinaryPlyHoldsOccupiedLeafCentres) {
  const SemanticOcTree tree = make_tree();
  const fs::path file = temp_.path() / "map.ply";
  export_ply(tree, kColours, file);
  const auto vertices = parse_ply(test::read_bytes(file), "binary_little_endian");
  ASSERT_EQ(vertices.size(), 3u);  // the free voxel is left out
  expect_occupied_vertices(by_centre(vertices));
}

TEST_F(MapExportTest, AsciiPlyWithFreeLeavesRoundTripsValues) {
  const SemanticOcTree tree = make_tree();
  const fs::path file = temp_.path() / "map_all.ply";
  export_ply(tree, kColours, file, /*occupied_only=*/false, PlyFormat::kAscii);
  const auto m = by_centre(parse_ply(test::read_bytes(file), "ascii"));
  ASSERT_EQ(m.size(), 4u);
  expect_occupied_vertices(m);
  ASSERT_TRUE(m.count({550, 50, 50}));
  const Vertex& free_voxel = m.at({550, 50, 50});
  EXPECT_EQ(free_voxel.class_id, 0);
  EXPECT_EQ(std::tie(free_voxel.r, free_voxel.g, free_voxel.b), std::make_tuple(10, 20, 30));
  EXPECT_NEAR(free_voxel.confidence, 0.5f, 1e-6f);
  EXPECT_NEAR(free_voxel.occupancy, 0.2f, 1e-6f);
  // Shortest round-trip text: the centre reads back as exactly the float OctoMap computed.
  EXPECT_EQ(free_voxel.x, tree.keyToCoord(tree.coordToKey(0.55, 0.05, 0.05)).x());
}

TEST_F(MapExportTest, ClassBeyondThePaletteIsMagenta) {
  const SemanticOcTree tree = make_tree();
  const fs::path file = temp_.path() / "short_palette.ply";
  export_ply(tree, {{1, 2, 3}, {4, 5, 6}}, file);  // no colour for class 2
  const auto m = by_centre(parse_ply(test::read_bytes(file), "binary_little_endian"));
  ASSERT_TRUE(m.count({1050, 50, 50}));
  const Vertex& a = m.at({1050, 50, 50});
  EXPECT_EQ(std::tie(a.r, a.g, a.b, a.class_id), std::make_tuple(255, 0, 255, 2));
}

TEST_F(MapExportTest, UnwritablePathThrowsIoErrorNamingTheFile) {
  const SemanticOcTree tree = make_tree();
  const fs::path ot = temp_.path() / "missing_dir" / "map.ot";
  const fs::path ply = temp_.path() / "missing_dir" / "map.ply";
  expect_io_error_naming(ot, [&] { export_color_octree(tree, kColours, ot); });
  expect_io_error_naming(ply, [&] { export_ply(tree, kColours, ply); });
  EXPECT_FALSE(fs::exists(temp_.path() / "missing_dir"));
}

TEST(ClassColoursTest, ConvertsClassSetToRgb) {
  const ClassColours c = class_colours(ClassSet::shipyard_default());
  ASSERT_EQ(c.size(), 5u);
  // vessel: BGR {40, 40, 220} in the class set, RGB {220, 40, 40} here.
  EXPECT_EQ(c[2], (RgbColour{220, 40, 40}));
  EXPECT_EQ(colour_of(c, 5), kMissingClassColour);
  EXPECT_EQ(colour_of(c, -1), kMissingClassColour);
}

}  // namespace
}  // namespace semex
