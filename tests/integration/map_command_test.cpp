// `semex map` end to end: the real binary flies a short path, fuses it and writes a map that
// loads back with the configured classes, the exports, the pictures and the report; bad
// arguments fail with a message naming what is wrong.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "semex/mapping/semantic_octree.hpp"
#include "support/cli_test.hpp"

namespace semex {
namespace {

namespace fs = std::filesystem;

class MapCommand : public test::CliTest {
 protected:
  fs::path waypoints() const {
    const fs::path file = dir_ / "waypoints.txt";
    std::ofstream out(file);
    out << "# 3 m along the hull's south side\n30 4 3 90\n33 4 3 90\n";
    return file;
  }
};

TEST_F(MapCommand, FusesAFlightAndWritesMapExportsPicturesAndReport) {
  const fs::path out = dir_ / "map";
  ASSERT_EQ(run("--set segmentation.backend=oracle map --waypoints " + waypoints().string() +
                " --out " + out.string()),
            0)
      << log();
  for (const char* name : {"map.ot", "map_color.ot", "map.ply", "map_perspective.png",
                           "map_top.png", "map_report.json"}) {
    EXPECT_TRUE(fs::exists(out / name)) << name;
  }
  const auto tree = SemanticOcTree::load(out / "map.ot", 5);
  EXPECT_GT(tree->size(), 1000u);
  EXPECT_FALSE(cv::imread((out / "map_top.png").string()).empty());
  std::ifstream in(out / "map_report.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  EXPECT_GT(report["fused"].get<int>(), 10);
  EXPECT_EQ(report["fused"], report["frames"]);
  const auto& m = report["metrics"];
  EXPECT_GT(m["occupied"].get<double>(), 100.0);
  // The flight looks at the hull: vessel voxels are mapped and classified correctly.
  EXPECT_GT(m["coverage_per_class"][2].get<double>(), 0.0);
  EXPECT_GT(m["class_accuracy_per_class"][2].get<double>(), 0.95);
  EXPECT_EQ(report["segmentation"]["backend"], "oracle");
  EXPECT_DOUBLE_EQ(report["segmentation"]["pixel_accuracy"].get<double>(), 1.0);
}

TEST_F(MapCommand, FusesWithTheNetworkAndScoresItsPixelsAgainstTheLabels) {
  const fs::path out = dir_ / "map";
  ASSERT_EQ(run("--set camera.width=128 --set camera.height=72 map --waypoints " +
                waypoints().string() + " --out " + out.string()),
            0)
      << log();
  std::ifstream in(out / "map_report.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  EXPECT_EQ(report["segmentation"]["backend"], "onnx");
  EXPECT_GT(report["segmentation"]["pixel_accuracy"].get<double>(), 0.5);
  EXPECT_LE(report["segmentation"]["pixel_accuracy"].get<double>(), 1.0);
  EXPECT_GT(report["fused"].get<int>(), 10);
  // --confidence belongs to the oracle.
  EXPECT_EQ(
      run("map --confidence 0.9 --waypoints " + waypoints().string() + " --out " + out.string()),
      2);
}

TEST_F(MapCommand, NeedsExactlyOneSource) {
  EXPECT_EQ(run("map --out " + (dir_ / "m").string()), 2) << log();
  EXPECT_NE(log().find("exactly one of --sequence"), std::string::npos) << log();
  EXPECT_EQ(run("map --sequence x --waypoints y --out " + (dir_ / "m").string()), 2) << log();
}

TEST_F(MapCommand, MissingSequenceIsAnErrorNamingIt) {
  const fs::path missing = dir_ / "no_such_sequence";
  EXPECT_EQ(run("map --sequence " + missing.string() + " --out " + (dir_ / "m").string()), 1);
  EXPECT_NE(log().find("no_such_sequence"), std::string::npos) << log();
}

}  // namespace
}  // namespace semex
