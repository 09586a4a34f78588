// `semex observable`: observable.json for a small scene file (--scene), computed once and then
// read from the cache directory.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/cli_test.hpp"
#include "support/file_text.hpp"

namespace semex {
namespace {

namespace fs = std::filesystem;

// A 10 x 10 x 5 m yard with a 2 m box whose top (z = 4.7) is above the bounds that --scene
// gives this workspace (z up to 4.5 m minus the 0.5 m margin: the camera at most 4 m high).
constexpr const char* kScene = R"(
scene:
  name: yard
  workspace: {min: [0, 0, 0], max: [10, 10, 5]}
  materials:
    grey: {base_colour: [128, 128, 128], texture: concrete}
  objects:
    - {name: ground, type: box, class: floor, material: grey, min: [-1, -1, -1], max: [11, 11, 0]}
    - {name: tower, type: box, class: vessel, material: grey, min: [4, 4, 0], max: [6, 6, 4.7]}
)";

class ObservableCommand : public test::CliTest {};

TEST_F(ObservableCommand, WritesPerClassFractionsAndReadsTheCacheTheSecondTime) {
  const fs::path scene = temp_.write("yard.yaml", kScene);
  const fs::path cache = dir_ / "cache";
  const std::string args = "--set metrics.observable.cache_dir=" + cache.string() +
                           " observable --scene " + scene.string() + " --out ";
  ASSERT_EQ(run(args + (dir_ / "a").string()), 0) << log();
  const nlohmann::json a = nlohmann::json::parse(test::read_text(dir_ / "a" / "observable.json"));
  EXPECT_EQ(a["scene"], "yard");
  EXPECT_FALSE(a["from_cache"].get<bool>());
  EXPECT_EQ(fs::path(a["cache_file"].get<std::string>()).parent_path(), cache);
  EXPECT_TRUE(a["classes"]["sky"]["observable_fraction"].is_null());
  EXPECT_DOUBLE_EQ(a["classes"]["floor"]["observable_fraction"].get<double>(), 1.0);
  // The tower's top is out of sight, its sides are not.
  const double vessel = a["classes"]["vessel"]["observable_fraction"].get<double>();
  EXPECT_GT(vessel, 0.5);
  EXPECT_LT(vessel, 1.0);
  EXPECT_EQ(a["bounds"]["max"][2].get<double>(), 4.5);
  EXPECT_GT(a["surface_voxels"].get<int>(), a["observable_voxels"].get<int>());

  ASSERT_EQ(run(args + (dir_ / "b").string()), 0) << log();
  const nlohmann::json b = nlohmann::json::parse(test::read_text(dir_ / "b" / "observable.json"));
  EXPECT_TRUE(b["from_cache"].get<bool>());
  EXPECT_EQ(b["observable_voxels"], a["observable_voxels"]);
  EXPECT_EQ(b["classes"], a["classes"]);
}

}  // namespace
}  // namespace semex
