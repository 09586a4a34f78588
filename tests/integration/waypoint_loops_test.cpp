// The waypoint loops shipped in config/waypoints/ (the README's and the model card's `semex
// map` flights) fly clear of their dock: every pose of the flight inside the planner's bounds
// and outside every solid of the scene, the flight finished. The test dock's root config
// (config/test_dock.yaml) loads with its own scene and bounds.

#include <gtest/gtest.h>

#include <ostream>
#include <string>

#include "pipeline/app/waypoint_flight.hpp"
#include "pipeline/app_config.hpp"

namespace semex::app {
namespace {

struct WaypointLoop {
  std::string root_config;  // under config/
  std::string waypoints;    // under config/waypoints/
  std::string scene_name;
  friend void PrintTo(const WaypointLoop& loop, std::ostream* os) {
    *os << loop.root_config << " + " << loop.waypoints;
  }
};

class WaypointLoopTest : public ::testing::TestWithParam<WaypointLoop> {};

TEST_P(WaypointLoopTest, FliesClearOfEverySolidAndInsideTheBounds) {
  const WaypointLoop& loop = GetParam();
  const AppConfig config =
      load_app_config(std::string(SEMEX_SOURCE_DIR) + "/config/" + loop.root_config, {});
  EXPECT_EQ(config.scene.name, loop.scene_name);
  const WaypointFlight flown = fly_waypoint_file(
      config, std::string(SEMEX_SOURCE_DIR) + "/config/waypoints/" + loop.waypoints);
  ASSERT_TRUE(flown.flight.done);
  ASSERT_GT(flown.flight.poses.size(), 100u);
  EXPECT_GT(flown.path_length, 150.0);  // a loop round a 62 m (or longer) vessel
  const Eigen::Vector3d lo = config.planner.bounds_min;
  const Eigen::Vector3d hi = config.planner.bounds_max;
  for (std::size_t i = 0; i < flown.flight.poses.size(); ++i) {
    const Eigen::Vector3d p = flown.flight.poses[i].T_W_B.translation();
    ASSERT_TRUE((p.array() >= lo.array()).all() && (p.array() <= hi.array()).all())
        << "pose " << i << " at " << p.transpose() << " is outside the bounds";
    ASSERT_FALSE(config.scene.inside_solid(p.cast<float>()))
        << "pose " << i << " at " << p.transpose() << " is inside a solid";
  }
}

INSTANTIATE_TEST_SUITE_P(
    ShippedLoops, WaypointLoopTest,
    ::testing::Values(WaypointLoop{"default.yaml", "vessel_loop.txt", "shipyard"},
                      WaypointLoop{"test_dock.yaml", "test_dock_loop.txt", "shipyard_test"},
                      WaypointLoop{"validation_tanker.yaml", "tanker_dock_loop.txt", "dock_tanker"},
                      WaypointLoop{"validation_trawler.yaml", "trawler_dock_loop.txt",
                                   "dock_trawler"}),
    [](const ::testing::TestParamInfo<WaypointLoop>& info) { return info.param.scene_name; });

TEST(TestDockConfig, HasTheTestDocksBoundsInsideItsWorkspace) {
  const AppConfig config =
      load_app_config(std::string(SEMEX_SOURCE_DIR) + "/config/test_dock.yaml", {});
  EXPECT_EQ(config.planner.bounds_max, Eigen::Vector3d(119.5, 27.5, 7.5));
  EXPECT_TRUE(
      (config.planner.bounds_max.array() < config.scene.workspace.max.cast<double>().array())
          .all());
}

}  // namespace
}  // namespace semex::app
