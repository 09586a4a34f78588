#pragma once
// The planning stage of the closed loop (the fifth stage thread): its own thread, its own
// ExplorationGrid (the planner's dense mirror of the map) and the ExplorationPlanner.
//
// Map access: the fusion stage tells it which voxels each frame changed (MapUpdate, on the
// fusion_to_planning edge); the stage re-reads those voxels from the shared map under the
// reader lock, a bounded chunk at a time (so the fusion stage's writer never waits for more
// than one chunk), into its grid. The plan itself then runs on the grid with no lock held.
// A notice the edge dropped (drop_newest / latest) marks the grid stale: it is rebuilt from
// the whole map before the next plan, so a lossy edge costs time, never correctness.
//
// When to plan: under real-time pacing, as soon as the vehicle is within replan_lead_s of
// the end of its path, from that end pose, so the next edge is appended before the vehicle
// stops; under fast pacing, once the vehicle hovers at the end of its path and every frame
// captured so far has been mapped (then the plan sees what the sequential mission would).
// Outcomes as ExplorationMission::iterate (one ExplorationPlanner step): planned or global
// (append the edge), complete (the mission ends), stuck (back off along the flown path, or turn on
// the spot; the mission ends after planner.max_stuck in a row). The iteration limit ends the
// mission too. Ending means VehicleLink::end() once the vehicle has flown its path: a camera
// paced by the vehicle stops, and the pipeline drains what it holds.
//
// The vehicle is any VehicleLink (vehicle_link.hpp). The flown path the stage backs off along
// is its own: every waypoint it gives the vehicle, in order, less what a back-off retraces.
//
// Records: record i (ExplorationMission's metrics.csv row) holds plan i's figures, the frames
// of the flight of its edge, and the map measured when that flight is over (at plan i + 1,
// or at the end), as the sequential mission measures after each iteration's flight. Under
// fast pacing with `block` edges every plan sees exactly the sequential mission's map, so
// both modes fly the same mission (an integration test checks it). The planner's grid is
// refreshed in batches, not per frame; its state does not depend on the refresh order.
// Under real-time pacing plan i + 1 starts replan_lead_s before edge i is flown, so record i
// misses that last second of frames (they count in record i + 1).
//
// Map figures: the runtime measures what needs no ground truth (entropies, occupied voxels);
// a mission that holds a ground truth (the simulator's) plugs in PlanningStageOptions::measure
// instead, which fills the coverage columns too.
//
// Profiling: per plan, service time (grid refresh excluded) and capture -> plan (capture of
// the newest frame the grid held when the plan began -> plan published) into the recorder;
// trace slices for plans and grid refreshes on the planning track.

#include <tbb/task_arena.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "pipeline/closed_loop_config.hpp"
#include "pipeline/frame_accounting.hpp"
#include "pipeline/frame_queue.hpp"
#include "pipeline/iteration_record.hpp"
#include "pipeline/pipeline_config.hpp"
#include "pipeline/stage_shared_map.hpp"
#include "pipeline/vehicle_link.hpp"
#include "profiling/recorder/chrome_trace.hpp"
#include "profiling/recorder/stage_recorder.hpp"
#include "semex/planning/exploration_grid.hpp"
#include "semex/planning/exploration_planner.hpp"

namespace semex::pipeline {

// What the fusion stage tells the planner about one fused frame.
struct MapUpdate {
  std::uint64_t frame_id = 0;
  std::int64_t captured_ns = 0;        // the frame's capture start
  double mapping_ms = 0.0;             // segmentation + projection + fusion service time
  double render_ms = 0.0;              // capture service time (the simulated camera)
  std::vector<std::uint64_t> mortons;  // voxels the frame changed (VoxelUpdate::morton)
  StageStamps planning;                // enqueued / started stamps on the planning edge
};

struct PlanningStageOptions {
  int iterations = 300;      // plans at most
  bool measure_each = true;  // map metrics (entropy, coverage) per iteration, under the read lock
  std::size_t refresh_chunk = 4096;  // voxels re-read per reader-lock hold
  // Called on the planning thread as each plan begins (its 1-based iteration), inside the
  // plan's timed span: the stress run's stall fault. Empty: none.
  std::function<void(int)> before_plan;
  // Fills a record's map figures from the map (under the reader lock, on the planning thread).
  // Empty: measure_map_statistics over the workspace (no coverage: the runtime has no ground
  // truth).
  std::function<void(const SemanticOcTree&, IterationRecord&)> measure;
  // Called on the planning thread once the mission is over and the vehicle ended (the
  // owner stops its frame source). Empty: nothing.
  std::function<void()> on_end;
};

class PlanningStage {
 public:
  // Everything referenced must outlive the stage. Throws InvalidField for a bad config.
  PlanningStage(const ClosedLoopConfig& config, const PipelineConfig& pipeline,
                VehicleLink& vehicle, const SharedMap& map, const FrameAccounting& accounting,
                profiling::StageRecorder& recorder, profiling::ChromeTrace& trace,
                std::uint64_t seed, PlanningStageOptions options);

  // Before run(), on the caller's thread: the initial turn on the spot where the vehicle
  // holds (planner.initial_turn_deg), so the first plan sees the surroundings.
  void start_turn();

  // The fusion_to_planning edge: the fusion thread pushes, this stage's thread pops.
  [[nodiscard]] FrameQueue<std::unique_ptr<MapUpdate>>& updates() { return updates_; }

  // The stage's thread body: until stop(). Exceptions propagate (the caller stops the run).
  void run();
  // Any thread: run() returns within one queue wait slice.
  void stop();

  // After run() returned (or under the caller's own synchronisation):
  [[nodiscard]] const std::vector<IterationRecord>& records() const { return records_; }
  [[nodiscard]] Termination termination() const { return termination_; }
  [[nodiscard]] int stuck_events() const { return stuck_events_; }
  [[nodiscard]] std::uint64_t grid_rebuilds() const { return rebuilds_; }
  [[nodiscard]] std::uint64_t notices() const { return notices_; }
  // Fills the record's sim time, path length and map metrics now (under the read lock).
  void measure(IterationRecord& record) const;
  // After run(): measures the open record (the last plan's, or the initial turn's when no
  // plan was made) and appends it, so a report always has its last row and at least one.
  void finish_records();

 private:
  void take(std::unique_ptr<MapUpdate> update);
  void refresh_grid();
  [[nodiscard]] bool plan_due() const;
  void plan();
  // Gives `path` to the vehicle; record_flown: it joins the flown path.
  void fly(const std::vector<Waypoint>& path, bool record_flown);
  // The mission ends once the vehicle is at the end of its path (ending_).
  void end_mission(Termination why);
  [[nodiscard]] static IterationRecord first_record();
  // Measures the open record and appends it to records_.
  void close_record();

  const ClosedLoopConfig& config_;
  PipelineConfig pipeline_;
  PlanningStageOptions options_;
  VehicleLink& vehicle_;
  const SharedMap& map_;
  const FrameAccounting& accounting_;
  profiling::StageRecorder& recorder_;
  profiling::ChromeTrace& trace_;
  ExplorationGrid grid_;
  ExplorationPlanner planner_;
  FrameQueue<std::unique_ptr<MapUpdate>> updates_;
  // The planner's parallel gain evaluation runs in an arena of stages.planning.tbb_threads.
  std::unique_ptr<tbb::task_arena> arena_;
  std::atomic<bool> stop_{false};

  // The stage thread's own state.
  std::vector<std::uint64_t> pending_;   // voxels to re-read
  bool stale_ = false;                   // a notice was lost: rebuild before planning
  std::int64_t newest_captured_ns_ = 0;  // of the frames the grid holds
  std::size_t trajectory_seen_ = 0;
  std::vector<Waypoint> flown_;  // the waypoints given to fly, oldest first (back-offs retrace)
  // The record of the edge being flown (iteration 0: the initial turn): frames and mapping
  // time accumulate in it; it is measured when the next plan starts (or at the end).
  IterationRecord open_ = first_record();
  bool open_closed_ = false;  // finish_records() ran
  bool ending_ = false;       // ended: waiting for the vehicle to reach its path's end
  std::vector<IterationRecord> records_;
  Termination termination_ = Termination::kRunning;
  int iteration_ = 0;
  int stuck_in_a_row_ = 0;
  int stuck_events_ = 0;
  std::uint64_t rebuilds_ = 0;
  std::uint64_t notices_ = 0;
};

}  // namespace semex::pipeline
