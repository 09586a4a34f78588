// The threaded closed loop on the real shipyard (small camera, oracle segmentation, a few
// iterations): under fast pacing with `block` edges it flies the sequential mission's
// trajectory and builds its map; under real-time pacing it ends on the iteration limit with
// balanced accounting and capture -> plan recorded; a stop from another thread ends it
// promptly with the frames in flight counted; a lossy fusion_to_planning edge costs grid
// rebuilds, not the mission. Synchronisation by hooks, latches and condition variables only.

#include "pipeline/simulation/threaded_mission.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <iostream>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "pipeline/app_config.hpp"
#include "pipeline/exploration_mission.hpp"
#include "pipeline/planning_stage.hpp"
#include "semex/mapping/map_fuser.hpp"

namespace semex::pipeline {
namespace {

using Clock = std::chrono::steady_clock;

MissionConfig small_mission(std::vector<std::string> sets = {}) {
  sets.push_back("camera.width=128");
  sets.push_back("camera.height=72");
  sets.push_back("segmentation.backend=oracle");
  return app::mission_config(app::load_app_config(app::default_config_path(), sets));
}

// A mission that flies quickly in wall time (real-time pacing flies in wall time): a vehicle
// three times as fast and turning four times as fast, so the initial turn takes 2 s (longer
// than replan_lead_s, so the first plan sees the first second of it).
MissionConfig quick_mission(std::vector<std::string> sets = {}) {
  sets.push_back("planner.initial_turn_deg=360");
  sets.push_back("vehicle.v_max=3.0");
  sets.push_back("vehicle.a_max=3.0");
  sets.push_back("vehicle.yaw_rate_max_deg=180");
  return small_mission(std::move(sets));
}

std::string tree_bytes(const SemanticOcTree& tree) {
  std::ostringstream out;
  tree.write(out);
  return out.str();
}

void expect_balanced(const ThreadedMissionResult& r) {
  const FrameCounts& c = r.pipeline.counts;
  EXPECT_TRUE(r.pipeline.check.balanced) << r.pipeline.check.description;
  EXPECT_EQ(c.captured, c.completed + c.dropped_total() + c.rejected_total() + c.in_flight_at_stop)
      << r.pipeline.check.description;
}

// -- (a) the sequential reference --------------------------------------------------------------

struct Flown {
  std::vector<StampedPose> trajectory;
  std::vector<IterationRecord> records;
  std::string map;
};

Flown fly_sequential(const MissionConfig& c, std::uint64_t seed, int iterations) {
  ExplorationMission m(c, seed);
  Flown f;
  f.records.push_back(m.start());
  for (int i = 0; i < iterations && m.termination() == Termination::kRunning; ++i) {
    f.records.push_back(m.iterate());
  }
  f.trajectory = m.trajectory();
  f.map = tree_bytes(m.map());
  return f;
}

// The planner's grid is refreshed per frame in the sequential mission and in batches (sorted
// voxels) in the threaded one; its state does not depend on the refresh order, so the gains
// agree exactly.
void expect_same_mission(const MissionConfig& c, std::uint64_t seed, int iterations) {
  const Flown seq = fly_sequential(c, seed, iterations);

  PipelineConfig pc;  // block on every edge
  pc.pacing = CapturePacing::kFast;
  ThreadedMissionOptions options;
  options.iterations = iterations;
  ThreadedMission threaded(c, pc, seed, options);
  const ThreadedMissionResult result = threaded.run();
  expect_balanced(result);
  EXPECT_EQ(result.pipeline.counts.in_flight_at_stop, 0u);
  EXPECT_EQ(result.pipeline.counts.dropped_total(), 0u);
  EXPECT_EQ(result.grid_rebuilds, 0u);
  const bool sequential_ended =
      seq.records.back().action == "complete" || seq.records.back().action == "stuck";
  if (!sequential_ended) {
    EXPECT_EQ(result.termination, Termination::kIterations);
  }

  // The same poses, frame for frame (stamps agree up to the rounding of the clock: the
  // sequential vehicle puts them on the frame grid, the controller sums periods).
  const std::vector<StampedPose> traj = threaded.trajectory();
  ASSERT_EQ(traj.size(), seq.trajectory.size());
  std::size_t first_difference = traj.size();
  for (std::size_t i = 0; i < traj.size(); ++i) {
    EXPECT_NEAR(traj[i].stamp, seq.trajectory[i].stamp, 1e-9) << i;
    const bool same = traj[i].T_W_B.matrix() == seq.trajectory[i].T_W_B.matrix();
    if (!same && first_difference == traj.size()) first_difference = i;
  }
  EXPECT_EQ(first_difference, traj.size()) << "the poses differ from frame " << first_difference;
  EXPECT_EQ(result.pipeline.counts.completed, traj.size());

  // The same map, byte for byte.
  const std::string map =
      threaded.map().read([](const SemanticOcTree& t) { return tree_bytes(t); });
  EXPECT_EQ(map.size(), seq.map.size());
  EXPECT_TRUE(map == seq.map) << "the maps differ";

  // The same records: iteration, action, frames, and the map measured after each flight.
  const std::vector<IterationRecord>& recs = threaded.records();
  ASSERT_EQ(recs.size(), seq.records.size());
  for (std::size_t i = 0; i < recs.size(); ++i) {
    SCOPED_TRACE("record " + std::to_string(i));
    EXPECT_EQ(recs[i].iteration, seq.records[i].iteration);
    EXPECT_EQ(recs[i].action, seq.records[i].action);
    EXPECT_EQ(recs[i].frames, seq.records[i].frames);
    EXPECT_EQ(recs[i].nodes, seq.records[i].nodes);
    EXPECT_EQ(recs[i].occupied_total, seq.records[i].occupied_total);
    EXPECT_DOUBLE_EQ(recs[i].coverage_total, seq.records[i].coverage_total);
    EXPECT_DOUBLE_EQ(recs[i].best_gain, seq.records[i].best_gain);
    EXPECT_NEAR(recs[i].sim_time_s, seq.records[i].sim_time_s, 1e-6);
    EXPECT_NEAR(recs[i].path_length_m, seq.records[i].path_length_m, 1e-9);
  }
}

TEST(ThreadedMissionTest, FastPacingWithBlockEdgesFliesTheSequentialMission) {
  expect_same_mission(small_mission(), 3, 4);
}

TEST(ThreadedMissionTest, FastPacingFliesTheSequentialMissionThroughGlobalRepositioning) {
  // A local tree confined to 0.6 m finds nothing above 30 voxels after the initial turn:
  // the global step plans and flies its path an edge an iteration, in both loops alike.
  expect_same_mission(small_mission({"planner.gain=semantic_frontier", "planner.sample_radius=0.6",
                                     "planner.max_nodes=30", "planner.initial_nodes=10",
                                     "planner.gain_threshold=30"}),
                      3, 6);
}

TEST(ThreadedMissionTest, FastPacingFliesTheSequentialMissionWithTheOccupancyGain) {
  expect_same_mission(small_mission({"planner.gain=occupancy"}), 5, 4);
}

// -- (b) real-time pacing -----------------------------------------------------------------------

PipelineConfig real_time_pacing() {
  PipelineConfig pc;
  pc.pacing = CapturePacing::kRealTime;
  return pc;
}

// Two plans, the camera at 50 Hz.
ThreadedMissionOptions two_plans_at_50_hz() {
  ThreadedMissionOptions options;
  options.iterations = 2;
  options.rate_hz = 50.0;
  return options;
}

TEST(ThreadedMissionTest, RealTimePacingEndsOnTheIterationLimit) {
  ThreadedMission mission(quick_mission(), real_time_pacing(), 2, two_plans_at_50_hz());
  const ThreadedMissionResult result = mission.run();
  EXPECT_EQ(result.termination, Termination::kIterations);
  expect_balanced(result);
  EXPECT_EQ(result.pipeline.counts.in_flight_at_stop, 0u);
  EXPECT_FALSE(result.pipeline.stopped);
  EXPECT_GT(result.pipeline.counts.completed, 10u);
  EXPECT_DOUBLE_EQ(result.rate_hz_requested, 50.0);
  EXPECT_GT(result.rate_hz_achieved, 0.0);
  EXPECT_LE(result.rate_hz_achieved, 50.0 * 1.05);  // never early
  // Records: the initial turn, then the two plans.
  const std::vector<IterationRecord>& recs = mission.records();
  ASSERT_EQ(recs.size(), 3u);
  EXPECT_EQ(recs.front().action, "turn");
  EXPECT_EQ(recs.back().iteration, 2);
  EXPECT_EQ(mission.pipeline().recorder().report().capture_to_plan.count, 2u);
  EXPECT_EQ(mission.pipeline()
                .recorder()
                .report()
                .stages[static_cast<int>(Stage::kPlanning)]
                .service.count,
            2u);
  const nlohmann::json report = mission.report(result);
  EXPECT_EQ(report["termination"], "iterations");
  EXPECT_EQ(report["pacing"], "real_time");
  EXPECT_GT(report["planning"]["notices"].get<std::uint64_t>(), 0u);
  EXPECT_GT(report["latency"]["end_to_end"]["capture_to_plan"]["count"].get<std::uint64_t>(), 0u);
  // Sim time is frames / rate: the vehicle's clock matches the frames rendered.
  const std::vector<StampedPose> traj = mission.trajectory();
  ASSERT_FALSE(traj.empty());
  EXPECT_NEAR(traj.back().stamp, static_cast<double>(traj.size() - 1) / 50.0, 1e-6);
}

// The stress run's planning stall: before_plan runs on the planning thread at each plan, in
// order, inside the plan's timed span, and the camera goes on while the planner is held.
TEST(ThreadedMissionTest, BeforePlanHookRunsAtEachPlanInsideItsServiceTime) {
  ThreadedMissionOptions options = two_plans_at_50_hz();
  std::vector<int> calls;  // the planning thread's only; read after run() has joined it
  std::vector<std::uint64_t> completed_at_call;
  ThreadedMission* running = nullptr;
  options.before_plan = [&](int iteration) {
    calls.push_back(iteration);
    completed_at_call.push_back(running->pipeline().accounting().counts().completed);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
  };
  ThreadedMission mission(quick_mission(), real_time_pacing(), 2, options);
  running = &mission;
  const ThreadedMissionResult result = mission.run();
  EXPECT_EQ(result.termination, Termination::kIterations);
  expect_balanced(result);
  EXPECT_EQ(calls, (std::vector<int>{1, 2}));
  const auto report = mission.pipeline().recorder().report();  // a copy: service refers into it
  const auto& service = report.stages[static_cast<int>(Stage::kPlanning)].service;
  EXPECT_EQ(service.count, 2u);
  EXPECT_GE(service.min_ns, 300'000'000);
  // While plan 1 was held, the vehicle flew its initial turn on and frames were mapped.
  ASSERT_EQ(completed_at_call.size(), 2u);
  EXPECT_GT(completed_at_call[1], completed_at_call[0]);
}

// -- (c) a stop or a finish from another thread ------------------------------------------------

// A fast-paced mission whose fusion holds frame `hold_at` until frames up to `queued_to` are
// captured (the initial turn has ~80 at 10 Hz), then `act` runs on another thread, and the
// held frame goes on once it has returned: none of the queued frames is fused before it.
struct ActedMission {
  std::unique_ptr<ThreadedMission> mission;
  ThreadedMissionResult result;
  std::uint64_t captured_when_acted = 0;  // 0: `act` never ran
  Clock::time_point acted{};
  Clock::time_point returned{};
};

ActedMission run_acting_while_fusion_holds(std::uint64_t hold_at, std::uint64_t queued_to,
                                           const std::function<void(ThreadedMission&)>& act) {
  std::mutex m;
  std::condition_variable cv;
  std::uint64_t captured_id = 0;
  bool act_wanted = false;
  bool act_done = false;
  PipelineHooks hooks;
  hooks.after_stage[static_cast<int>(Stage::kCapture)] = [&](std::uint64_t id, FrameOutcome) {
    {
      const std::lock_guard lock(m);
      captured_id = std::max(captured_id, id);
    }
    cv.notify_all();
  };
  hooks.after_stage[static_cast<int>(Stage::kFusion)] = [&](std::uint64_t id, FrameOutcome) {
    if (id != hold_at) return;
    std::unique_lock lock(m);
    cv.wait_for(lock, std::chrono::seconds(10), [&] { return captured_id >= queued_to; });
    act_wanted = true;
    cv.notify_all();
    cv.wait_for(lock, std::chrono::seconds(10), [&] { return act_done; });
  };
  PipelineConfig pc;
  pc.pacing = CapturePacing::kFast;
  ThreadedMissionOptions options;
  options.iterations = 300;
  options.hooks = hooks;
  ActedMission out;
  out.mission = std::make_unique<ThreadedMission>(small_mission(), pc, 4, options);
  std::thread actor([&] {
    std::unique_lock lock(m);
    if (!cv.wait_for(lock, std::chrono::seconds(30), [&] { return act_wanted; })) return;
    out.captured_when_acted = captured_id;
    lock.unlock();
    out.acted = Clock::now();
    act(*out.mission);
    lock.lock();
    act_done = true;
    cv.notify_all();
  });
  out.result = out.mission->run();
  out.returned = Clock::now();
  actor.join();
  return out;
}

TEST(ThreadedMissionTest, RequestStopFromAnotherThreadEndsPromptlyAndCountsInFlight) {
  constexpr std::uint64_t kStopAt = 20;    // fusion holds this frame until the stop
  constexpr std::uint64_t kQueuedTo = 26;  // frames captured beyond it before the stop
  const ActedMission run = run_acting_while_fusion_holds(
      kStopAt, kQueuedTo, [](ThreadedMission& mission) { mission.request_stop(); });
  const ThreadedMissionResult& result = run.result;

  ASSERT_GE(run.captured_when_acted, kQueuedTo) << "the stop was never requested";
  EXPECT_LT(std::chrono::duration<double>(run.returned - run.acted).count(), 1.0);
  EXPECT_EQ(result.termination, Termination::kStopped);
  EXPECT_TRUE(result.pipeline.stopped);
  EXPECT_FALSE(result.pipeline.stop_timed_out);
  expect_balanced(result);
  const FrameCounts& c = result.pipeline.counts;
  EXPECT_EQ(c.completed, kStopAt + 1);  // frames 0..20
  EXPECT_GE(c.captured, kQueuedTo + 1);
  EXPECT_EQ(c.in_flight_at_stop, c.captured - c.completed - c.dropped_total() - c.rejected_total());
  EXPECT_GE(c.in_flight_at_stop, kQueuedTo - kStopAt);
  // The mission was still in its initial turn: one open record, measured at the end.
  const std::vector<IterationRecord>& records = run.mission->records();
  ASSERT_FALSE(records.empty());
  EXPECT_EQ(records.front().action, "turn");
  // Frames 0..20 were fused; the planner may have stopped before taking the last notices.
  EXPECT_GT(records.front().frames, 0u);
  EXPECT_LE(records.front().frames, kStopAt + 1);
}

TEST(ThreadedMissionTest, RequestFinishFusesEveryFrameCapturedBeforeIt) {
  // As above, but a signal's request: the camera stops and the frames queued behind frame 20
  // are still fused, none counted in flight.
  const ActedMission run = run_acting_while_fusion_holds(
      20, 26, [](ThreadedMission& mission) { mission.request_finish(); });
  const ThreadedMissionResult& result = run.result;

  ASSERT_GE(run.captured_when_acted, 26u) << "the finish was never requested";
  EXPECT_EQ(result.termination, Termination::kStopped);
  EXPECT_TRUE(result.pipeline.stopped);
  EXPECT_FALSE(result.pipeline.stop_timed_out);
  // From the request to the last stage's end: within the run, not since the clock's epoch.
  EXPECT_GT(result.pipeline.stop_latency.count(), 0);
  EXPECT_LT(std::chrono::duration<double>(result.pipeline.stop_latency).count(),
            std::chrono::duration<double>(run.returned - run.acted).count() + 1e-3);
  expect_balanced(result);
  const FrameCounts& c = result.pipeline.counts;
  EXPECT_EQ(c.in_flight_at_stop, 0u);
  EXPECT_EQ(c.completed, c.captured - c.dropped_total() - c.rejected_total());
  EXPECT_GT(c.completed, run.captured_when_acted);  // ids from 0: 0..captured_when_acted
}

// -- (d) a lossy fusion_to_planning edge --------------------------------------------------------

// The planning stage on its own, its edge filled before it runs: the drops are deterministic.
class PlanningStageEdgeTest : public ::testing::Test {
 protected:
  PlanningStageEdgeTest()
      : config_(small_mission()),
        loop_config_(closed_loop_config(config_)),
        map_(make_semantic_octree(config_.mapping, config_.classes.size())),
        recorder_(budgets()),
        trace_(profiling::steady_now_ns()),
        flight_(config_.vehicle, mission_start_pose(config_.planner), 10.0) {}

  std::array<std::chrono::nanoseconds, kStageCount> budgets() const {
    std::array<std::chrono::nanoseconds, kStageCount> b{};
    for (int s = 0; s < kStageCount; ++s) b[s] = pipeline_.budget(static_cast<Stage>(s));
    return b;
  }

  // Runs the stage until its first plan has acted (extended or ended the flight).
  void run_one_plan(PlanningStage& stage) {
    std::thread planner([&] { stage.run(); });
    const bool acted = flight_.wait_for_path(std::chrono::seconds(30)) || flight_.ended();
    stage.stop();
    planner.join();
    EXPECT_TRUE(acted) << "the stage never planned";
  }

  MissionConfig config_;
  ClosedLoopConfig loop_config_;
  PipelineConfig pipeline_;
  SharedMap map_;
  FrameAccounting accounting_;
  profiling::StageRecorder recorder_;
  profiling::ChromeTrace trace_;
  FlightController flight_;
};

TEST_F(PlanningStageEdgeTest, DroppedNoticesMakeTheGridRebuild) {
  pipeline_.pacing = CapturePacing::kFast;
  pipeline_.edges[static_cast<int>(Edge::kFusionToPlanning)] = {1, QueuePolicy::kDropNewest};
  PlanningStageOptions options;
  options.iterations = 1;
  PlanningStage stage(loop_config_, pipeline_, flight_, map_, accounting_, recorder_, trace_, 1,
                      options);
  for (int i = 0; i < 3; ++i) (void)stage.updates().push(std::make_unique<MapUpdate>());
  ASSERT_EQ(stage.updates().stats().dropped_full, 2u);
  run_one_plan(stage);
  EXPECT_EQ(stage.notices(), 1u);
  EXPECT_EQ(stage.grid_rebuilds(), 1u);
}

TEST_F(PlanningStageEdgeTest, SupersededNoticesMakeTheGridRebuild) {
  pipeline_.pacing = CapturePacing::kFast;
  pipeline_.edges[static_cast<int>(Edge::kFusionToPlanning)] = {4, QueuePolicy::kLatest};
  PlanningStageOptions options;
  options.iterations = 1;
  PlanningStage stage(loop_config_, pipeline_, flight_, map_, accounting_, recorder_, trace_, 1,
                      options);
  for (int i = 0; i < 3; ++i) (void)stage.updates().push(std::make_unique<MapUpdate>());
  run_one_plan(stage);
  EXPECT_EQ(stage.updates().stats().dropped_superseded, 2u);
  EXPECT_EQ(stage.notices(), 1u);
  EXPECT_EQ(stage.grid_rebuilds(), 1u);
}

TEST_F(PlanningStageEdgeTest, NoLostNoticeNoRebuild) {
  pipeline_.pacing = CapturePacing::kFast;
  PlanningStageOptions options;
  options.iterations = 1;
  PlanningStage stage(loop_config_, pipeline_, flight_, map_, accounting_, recorder_, trace_, 1,
                      options);
  for (int i = 0; i < 3; ++i) (void)stage.updates().push(std::make_unique<MapUpdate>());
  run_one_plan(stage);
  EXPECT_EQ(stage.notices(), 3u);
  EXPECT_EQ(stage.grid_rebuilds(), 0u);
}

// Frames the fusion stage completed, for a planner stalled until some more are fused.
struct FusedFrames {
  std::mutex mutex;
  std::condition_variable fused_cv;
  std::uint64_t fused = 0;
};

// The whole mission with a lossy edge: under real-time pacing the planner plans while frames
// keep arriving, so a one-slot edge drops notices whenever a plan takes longer than a frame.
// The first plan is held until three more frames are fused (counted, not timed), so notices
// are lost on any machine.
void expect_lossy_mission_completes(QueuePolicy policy, std::uint64_t seed) {
  PipelineConfig pc;
  pc.pacing = CapturePacing::kRealTime;
  pc.edges[static_cast<int>(Edge::kFusionToPlanning)] = {1, policy};
  ThreadedMissionOptions options;
  options.iterations = 2;
  options.rate_hz = 100.0;
  auto frames = std::make_shared<FusedFrames>();
  options.hooks.after_stage[static_cast<int>(Stage::kFusion)] = [frames](std::uint64_t,
                                                                         FrameOutcome outcome) {
    if (outcome != FrameOutcome::kCompleted) return;
    {
      const std::lock_guard lock(frames->mutex);
      ++frames->fused;
    }
    frames->fused_cv.notify_all();
  };
  options.before_plan = [frames](int iteration) {
    if (iteration != 1) return;
    std::unique_lock lock(frames->mutex);
    const std::uint64_t from = frames->fused;
    // The bound only keeps a broken run from hanging; the assertions below then fail.
    frames->fused_cv.wait_for(lock, std::chrono::seconds(20),
                              [&] { return frames->fused >= from + 3; });
  };
  ThreadedMission mission(quick_mission(), pc, seed, options);
  const ThreadedMissionResult result = mission.run();
  EXPECT_EQ(result.termination, Termination::kIterations);
  expect_balanced(result);
  // Notices are not frames: every frame is still mapped.
  EXPECT_EQ(result.pipeline.counts.dropped_total(), 0u);
  EXPECT_EQ(result.pipeline.counts.completed, result.pipeline.counts.captured);
  ASSERT_EQ(mission.records().size(), 3u);
  const nlohmann::json q = mission.report(result)["planning"]["queue"];
  std::uint64_t lost = 0;
  for (const auto& [reason, n] : q["dropped"].items()) lost += n.get<std::uint64_t>();
  EXPECT_GT(lost, 0u) << to_string(policy);
  EXPECT_GT(result.grid_rebuilds, 0u) << lost << " notices lost, no rebuild";
}

// The wall-clock limit: the camera stops when it passes, the stages drain what they hold,
// and the mission ends kTimeLimit with every captured frame fused, long before its
// iteration cap.
TEST(ThreadedMissionTest, TimeLimitEndsTheMissionAndDrainsThePipeline) {
  PipelineConfig pc;
  pc.pacing = CapturePacing::kRealTime;
  ThreadedMissionOptions options;
  options.iterations = 300;
  options.duration_s = 1.0;
  options.rate_hz = 30.0;
  ThreadedMission mission(quick_mission(), pc, 3, options);
  const ThreadedMissionResult result = mission.run();
  EXPECT_EQ(result.termination, Termination::kTimeLimit);
  EXPECT_GE(result.wall_s, 1.0);
  expect_balanced(result);
  EXPECT_GT(result.pipeline.counts.captured, 0u);
  EXPECT_EQ(result.pipeline.counts.completed, result.pipeline.counts.captured);
  EXPECT_EQ(result.pipeline.counts.in_flight_at_stop, 0u);
  EXPECT_LT(mission.records().size(), 300u);
}

TEST(ThreadedMissionTest, DropNewestPlanningEdgeStillCompletes) {
  expect_lossy_mission_completes(QueuePolicy::kDropNewest, 6);
}

TEST(ThreadedMissionTest, LatestPlanningEdgeStillCompletes) {
  expect_lossy_mission_completes(QueuePolicy::kLatest, 7);
}

}  // namespace
}  // namespace semex::pipeline
