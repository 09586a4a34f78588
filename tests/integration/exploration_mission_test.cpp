// The sequential mission's endings on the real shipyard (small camera, a few iterations):
// stuck handling backs off (turning on the spot when there is no flown path) and ends the
// mission after max_stuck attempts; a local tree that finds nothing hands over to global
// re-positioning, flown an edge an iteration; a mission with nothing worth seeing anywhere
// ends "complete".

#include "pipeline/exploration_mission.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "pipeline/app_config.hpp"

namespace semex {
namespace {

MissionConfig small_sequential_mission(std::vector<std::string> sets) {
  sets.push_back("camera.width=128");
  sets.push_back("camera.height=72");
  // The planner and the loop are under test here, not the network: ground truth is faster.
  sets.push_back("segmentation.backend=oracle");
  return app::mission_config(app::load_app_config(app::default_config_path(), sets));
}

TEST(ExplorationMissionTest, StuckBacksOffThenEndsAfterMaxStuckAttempts) {
  // A body 8 m tall cannot fit between the floor and the top of the map anywhere: every
  // plan is stuck.
  MissionConfig c =
      small_sequential_mission({"planner.max_stuck=3", "vehicle.body_half_extents=[0.3,0.3,4.0]"});
  c.planner.max_nodes = c.planner.initial_nodes;  // keep the stuck plans short
  ExplorationMission m(c, 1);
  const IterationRecord first = m.start();
  EXPECT_EQ(first.action, "turn");
  EXPECT_GT(first.frames, 30u);  // the 360-degree turn at 45 deg/s and 10 Hz
  std::vector<std::string> actions;
  for (int i = 0; i < 10 && m.termination() == Termination::kRunning; ++i) {
    actions.push_back(m.iterate().action);
  }
  // No flown path to retrace: each back-off is a turn on the spot.
  EXPECT_EQ(actions, (std::vector<std::string>{"backoff", "backoff", "backoff", "stuck"}));
  EXPECT_EQ(m.termination(), Termination::kStuck);
  EXPECT_EQ(m.stuck_events(), 4);
  // After the end, iterate() changes nothing.
  const std::size_t frames = m.frames_fused();
  EXPECT_EQ(m.iterate().action, "stuck");
  EXPECT_EQ(m.frames_fused(), frames);
}

TEST(ExplorationMissionTest, NothingWorthSeeingIsComplete) {
  MissionConfig c = small_sequential_mission({});
  c.planner.gain_threshold = 1e9;
  // A small tree that surely grows to its cutoff (samples near the vehicle): "done" needs a
  // full-grown tree.
  c.planner.initial_nodes = 10;
  c.planner.max_nodes = 10;
  c.planner.sample_radius = 2.0;
  ExplorationMission m(c, 1);
  (void)m.start();
  const IterationRecord r = m.iterate();
  EXPECT_EQ(r.action, "complete");
  EXPECT_EQ(m.termination(), Termination::kComplete);
  EXPECT_GT(r.nodes, 1u);
}

// A local tree confined to 0.6 m around the vehicle sees nothing new after the initial
// turn, and a threshold of 30 voxels is beyond it: the global step takes over.
std::vector<std::string> confined_local_tree() {
  return {"planner.sample_radius=0.6", "planner.max_nodes=30", "planner.initial_nodes=10",
          "planner.gain_threshold=30"};
}

TEST(ExplorationMissionTest, ALocalTreeThatFindsNothingRepositionsGloballyAnEdgeAnIteration) {
  const MissionConfig c = small_sequential_mission(confined_local_tree());
  ExplorationMission m(c, 3);
  IterationRecord last = m.start();
  std::vector<std::string> actions;
  for (int i = 0; i < 6; ++i) {
    const IterationRecord r = m.iterate();
    actions.push_back(r.action);
    if (r.action == "global") {
      EXPECT_GT(r.frames, 0u);
      EXPECT_GT(r.view_gain, c.planner.gain_threshold);  // the goal's
      EXPECT_LE(r.path_length_m - last.path_length_m, c.planner.extension_range + 1e-6);
    }
    last = r;
  }
  EXPECT_EQ(actions.front(), "global");
  EXPECT_GE(std::count(actions.begin(), actions.end(), "global"), 3);
  EXPECT_EQ(m.termination(), Termination::kRunning);
}

TEST(ExplorationMissionTest, PlannedIterationsFlyAndMapAndRecordTheirCost) {
  ExplorationMission m(small_sequential_mission({}), 2);
  const IterationRecord start = m.start();
  const IterationRecord r = m.iterate();
  ASSERT_EQ(r.action, "planned");
  EXPECT_GT(r.frames, 0u);
  EXPECT_GT(r.planning_ms, 0.0);
  EXPECT_GT(r.mapping_ms, 0.0);
  EXPECT_GT(r.view_gain, 0.0);
  EXPECT_GT(r.path_length_m, start.path_length_m);
  EXPECT_LE(r.path_length_m - start.path_length_m, m.config().planner.extension_range + 1e-6);
  EXPECT_GE(r.occupied_total, start.occupied_total / 2);
  EXPECT_EQ(r.occupied_per_class.size(), 5u);
  EXPECT_EQ(r.coverage_per_class.size(), 5u);
  EXPECT_TRUE(m.rejected().empty());
}

}  // namespace
}  // namespace semex
