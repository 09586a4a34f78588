// SemanticOcTree save/load: the .ot round trip keeps occupancy, class data, K and the log
// floor; bad files throw IoError naming the file.

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "semex/core/errors.hpp"
#include "semex/mapping/semantic_octree.hpp"
#include "support/class_log_probs.hpp"
#include "support/file_text.hpp"
#include "support/temp_dir.hpp"

namespace semex {
namespace {

using test::log_of;

namespace fs = std::filesystem;

void write_bytes(const fs::path& file, const std::string& bytes) {
  std::ofstream(file, std::ios::binary) << bytes;
}

void expect_io_error_naming(const fs::path& file, int expected_classes) {
  try {
    (void)SemanticOcTree::load(file, expected_classes);
    ADD_FAILURE() << "no IoError for " << file;
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
}

class SemanticOcTreeIoTest : public ::testing::Test {
 protected:
  // K = 4: a pruned block of 8 equal voxels, occupied voxels of different classes, a free
  // voxel, an occupied voxel never given a class.
  static SemanticOcTree make_tree() {
    SemanticOcTree tree(0.2, 4, std::log(1e-2f));
    for (unsigned i = 0; i < 8; ++i) {
      const octomap::OcTreeKey key(100 + (i & 1u), 200 + ((i >> 1) & 1u), 300 + ((i >> 2) & 1u));
      tree.updateNode(key, true);
      EXPECT_TRUE(tree.integrate_class_log_likelihood(key, log_of({0.1f, 0.6f, 0.2f, 0.1f})));
    }
    const octomap::OcTreeKey a = tree.coordToKey(1.0, 1.0, 1.0);
    const octomap::OcTreeKey b = tree.coordToKey(-2.0, 3.0, 0.4);
    tree.updateNode(a, true);
    tree.updateNode(b, 1.2f);
    EXPECT_TRUE(tree.integrate_class_log_likelihood(a, log_of({0.25f, 0.25f, 0.4f, 0.1f})));
    EXPECT_TRUE(tree.integrate_class_log_likelihood(b, log_of({0.97f, 0.01f, 0.01f, 0.01f})));
    EXPECT_TRUE(tree.integrate_class_log_likelihood(b, log_of({0.97f, 0.01f, 0.01f, 0.01f})));
    tree.updateNode(tree.coordToKey(0.0, -1.0, 2.0), false);
    tree.updateNode(tree.coordToKey(5.0, 5.0, 5.0), true);
    return tree;
  }

  test::TempDir temp_;  // removed with everything in it after the test
  const std::filesystem::path dir_ = temp_.path();
};

TEST_F(SemanticOcTreeIoTest, RoundTripKeepsOccupancyAndClassDataAtEveryLeaf) {
  SemanticOcTree tree = make_tree();
  const fs::path file = dir_ / "map.ot";
  tree.save(file);
  const auto loaded = SemanticOcTree::load(file, 4);
  ASSERT_NE(loaded, nullptr);
  EXPECT_EQ(loaded->num_classes(), 4);
  EXPECT_FLOAT_EQ(loaded->log_floor(), std::log(1e-2f));
  EXPECT_DOUBLE_EQ(loaded->getResolution(), 0.2);
  EXPECT_EQ(loaded->size(), tree.size());
  EXPECT_EQ(loaded->getNumLeafNodes(), tree.getNumLeafNodes());
  std::size_t compared = 0;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    const SemanticOcTreeNode* other = loaded->search(it.getKey(), it.getDepth());
    ASSERT_NE(other, nullptr);
    EXPECT_TRUE(*other == *it) << "leaf at depth " << it.getDepth();
    EXPECT_EQ(other->getLogOdds(), it->getLogOdds());
    ++compared;
  }
  EXPECT_EQ(compared, tree.getNumLeafNodes());

  // Updating after load behaves exactly as updating the original.
  const octomap::OcTreeKey b = tree.coordToKey(-2.0, 3.0, 0.4);
  for (SemanticOcTree* t : {&tree, loaded.get()}) {
    ASSERT_TRUE(t->integrate_class_log_likelihood(b, log_of({0.01f, 0.01f, 0.01f, 0.97f})));
    t->updateNode(b, true);
  }
  EXPECT_TRUE(*loaded->search(b) == *tree.search(b));
  EXPECT_EQ(loaded->search(b)->most_likely(4), tree.search(b)->most_likely(4));
}

TEST_F(SemanticOcTreeIoTest, EmptyTreeKeepsItsClassCount) {
  // OctoMap's reader skips the payload of a size-0 tree; load() must still read K.
  const fs::path file = dir_ / "empty.ot";
  SemanticOcTree(0.1, 5).save(file);
  const auto loaded = SemanticOcTree::load(file, 5);
  EXPECT_EQ(loaded->num_classes(), 5);
  EXPECT_EQ(loaded->size(), 0u);
  expect_io_error_naming(file, 3);
}

TEST_F(SemanticOcTreeIoTest, MissingFileThrowsIoError) {
  expect_io_error_naming(dir_ / "does_not_exist.ot", 4);
}

TEST_F(SemanticOcTreeIoTest, TruncatedFileThrowsIoError) {
  const fs::path good = dir_ / "map.ot";
  make_tree().save(good);
  const std::string bytes = test::read_bytes(good);
  ASSERT_GT(bytes.size(), 100u);
  for (std::size_t keep : {bytes.size() - 1, bytes.size() - 7, bytes.size() / 2, std::size_t{60},
                           std::size_t{10}, std::size_t{0}}) {
    const fs::path cut = dir_ / ("cut_" + std::to_string(keep) + ".ot");
    write_bytes(cut, bytes.substr(0, keep));
    expect_io_error_naming(cut, 4);
  }
}

TEST_F(SemanticOcTreeIoTest, GarbageAndTrailingBytesThrowIoError) {
  const fs::path garbage = dir_ / "garbage.ot";
  write_bytes(garbage, std::string("not an octree at all\n\x01\x02\xff", 24));
  expect_io_error_naming(garbage, 4);

  const fs::path good = dir_ / "map.ot";
  make_tree().save(good);
  std::string bytes = test::read_bytes(good);
  const fs::path trailing = dir_ / "trailing.ot";
  write_bytes(trailing, bytes + "xyz");
  expect_io_error_naming(trailing, 4);

  // Corrupt our payload's magic (right after OctoMap's "data\n" line).
  const std::size_t payload = bytes.find("data\n") + 5;
  bytes[payload] = 'Q';
  const fs::path bad_magic = dir_ / "bad_magic.ot";
  write_bytes(bad_magic, bytes);
  expect_io_error_naming(bad_magic, 4);
}

TEST_F(SemanticOcTreeIoTest, ClassCountMismatchThrowsIoError) {
  const fs::path file = dir_ / "map.ot";
  make_tree().save(file);
  expect_io_error_naming(file, 5);
  expect_io_error_naming(file, 3);
}

TEST_F(SemanticOcTreeIoTest, OtherTreeTypeThrowsIoError) {
  octomap::OcTree plain(0.1);
  plain.updateNode(octomap::point3d(1.0f, 1.0f, 1.0f), true);
  const fs::path file = dir_ / "plain.ot";
  ASSERT_TRUE(plain.write(file.string()));
  expect_io_error_naming(file, 4);
}

TEST_F(SemanticOcTreeIoTest, ResolutionOutsideTheMappingConfigRangeThrowsIoError) {
  const fs::path good = dir_ / "map.ot";
  make_tree().save(good);
  const std::string bytes = test::read_bytes(good);
  const std::size_t at = bytes.find("\nres 0.2\n");
  ASSERT_NE(at, std::string::npos);
  for (const char* res : {"1e300", "1e-300", "0.001", "20", "-0.2", "inf"}) {
    std::string edited = bytes;
    edited.replace(at, 9, std::string("\nres ") + res + "\n");
    const fs::path file = dir_ / (std::string("res_") + res + ".ot");
    write_bytes(file, edited);
    expect_io_error_naming(file, 4);
  }
  // The ends of mapping.resolution's range [0.01, 10] still load.
  for (const double res : {0.01, 10.0}) {
    const fs::path file = dir_ / ("edge_" + std::to_string(res) + ".ot");
    SemanticOcTree(res, 4).save(file);
    EXPECT_DOUBLE_EQ(SemanticOcTree::load(file, 4)->getResolution(), res);
  }
}

TEST_F(SemanticOcTreeIoTest, SaveToMissingDirectoryThrowsIoError) {
  const fs::path file = dir_ / "no_such_dir" / "map.ot";
  EXPECT_THROW(make_tree().save(file), IoError);
  EXPECT_FALSE(fs::exists(file));
}

}  // namespace
}  // namespace semex
