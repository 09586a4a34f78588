#include "pipeline/app/run_command.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <memory>

#include "pipeline/app/mission_watcher.hpp"
#include "pipeline/app/output_set.hpp"
#include "pipeline/app/run_report.hpp"
#include "pipeline/app/stop_signal.hpp"
#include "pipeline/app_config.hpp"
#include "pipeline/exploration_mission.hpp"
#include "pipeline/simulation/threaded_mission.hpp"
#include "semex/core/atomic_file.hpp"

namespace semex::app {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct RunOptions {
  std::string out_dir = "out/run";
  int iterations = -1;  // not given: planner.iterations from the config
  bool iterations_given = false;
  std::uint64_t seed = 0;
  std::string mode = "threaded";
  std::string pacing;        // empty: pipeline.pacing
  double checkpoint_s = 30;  // threaded: the map is saved this often while flying
};

// SIZE_MAX when there is no such class (the progress line then leaves it out).
std::size_t class_index(const ClassSet& classes, const char* name) {
  const auto id = classes.find(name);
  return id ? static_cast<std::size_t>(*id) : SIZE_MAX;
}

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

const char* kOutputs =
    "metrics.csv, trajectory.txt, summary.json, map.ot, map_color.ot, map.ply, map.png, "
    "coverage.png, entropy.png";

void log_end(const char* mode, Termination termination, const IterationRecord& last, double wall_s,
             std::size_t vessel, const std::string& out) {
  spdlog::info(
      "mission ({}) ended ({}) after {} iterations, {:.0f} m, {:.0f} s simulated, {:.0f} s wall: "
      "coverage {:.3f} (vessel {:.3f}); wrote {} to {}",
      mode, to_string(termination), last.iteration, last.path_length_m, last.sim_time_s, wall_s,
      last.coverage_total,
      vessel < last.coverage_per_class.size() ? last.coverage_per_class[vessel] : 0.0, kOutputs,
      out);
}

// The sequential mission's iterations until its end, the limit or a stop request.
void fly_sequential(ExplorationMission& mission, const StopSignal& stop,
                    std::vector<IterationRecord>& records, int iterations, Clock::time_point t0) {
  records.push_back(mission.start());
  const std::size_t vessel = class_index(mission.config().classes, "vessel");
  const bool tty = isatty(fileno(stdout)) != 0;
  auto progress = [&](const IterationRecord& r) {
    const double wall = seconds_since(t0);
    const double vessel_cov =
        vessel < r.coverage_per_class.size() ? r.coverage_per_class[vessel] : 0.0;
    spdlog::info(
        "iteration {:4d}/{}: coverage {:.3f} (vessel {:.3f}), path {:.0f} m, planning {:.1f} ms, "
        "mapping {:.0f} ms ({} frames), {:.1f} it/s",
        r.iteration, iterations, r.coverage_total, vessel_cov, r.path_length_m, r.planning_ms,
        r.mapping_ms, r.frames, wall > 0.0 ? r.iteration / wall : 0.0);
  };
  progress(records.back());
  for (int i = 1; i <= iterations; ++i) {
    if (stop.requested()) {
      spdlog::warn("stop requested: writing the outputs of {} iterations", i - 1);
      mission.finish(Termination::kStopped);
      break;
    }
    records.push_back(mission.iterate());
    const IterationRecord& r = records.back();
    if (mission.termination() != Termination::kRunning) break;
    if (i % (tty ? 10 : 25) == 0) progress(r);
  }
  mission.finish(Termination::kIterations);
}

void run_sequential(const AppConfig& config, const RunOptions& opt, int iterations) {
  // First, so a signal during the setup is a clean stop too, not the default kill.
  const StopSignal stop;
  const auto t0 = Clock::now();
  prepare_output_directory(opt.out_dir);
  ExplorationMission mission(mission_config(config), opt.seed);
  std::vector<IterationRecord> records;
  try {
    fly_sequential(mission, stop, records, iterations, t0);
  } catch (...) {
    save_map_after_failure(mission.map(), opt.out_dir);  // what was mapped before it
    throw;
  }
  RunInfo info;
  info.seed = opt.seed;
  info.wall_s = seconds_since(t0);
  info.mode = "sequential";
  write_run_outputs(outcome_of(mission), records, info, opt.out_dir);
  log_end("sequential", mission.termination(), records.back(), info.wall_s,
          class_index(config.classes, "vessel"), opt.out_dir);
}

void run_threaded(const AppConfig& config, const RunOptions& opt, int iterations) {
  // First, so a signal during the setup is a clean stop too, not the default kill.
  const StopSignal stop;
  const auto t0 = Clock::now();
  pipeline::PipelineConfig pc = config.pipeline;
  if (!opt.pacing.empty()) {
    const auto pacing = pipeline::capture_pacing_from_string(opt.pacing);
    if (!pacing) throw UsageError("--pacing must be real_time or fast, got '" + opt.pacing + "'");
    pc.pacing = *pacing;
  }
  prepare_output_directory(opt.out_dir);
  pipeline::ThreadedMissionOptions options;
  options.iterations = iterations;
  pipeline::ThreadedMission mission(mission_config(config), pc, opt.seed, options);
  spdlog::info("threaded pipeline: five stage threads, {} pacing at {:.1f} Hz",
               to_string(pc.pacing), config.camera.rate_hz);
  pipeline::ThreadedMissionResult result;
  {
    MissionWatcher watcher(mission, stop, fs::path(opt.out_dir) / "map.ot", opt.checkpoint_s);
    try {
      result = mission.run();
    } catch (...) {
      watcher.finish();
      save_map_after_failure(mission.map(), opt.out_dir);  // what was mapped before it
      throw;
    }
  }
  if (stop.requested()) result.termination = Termination::kStopped;
  RunInfo info;
  info.seed = opt.seed;
  info.wall_s = seconds_since(t0);
  info.mode = "threaded";
  info.pipeline = mission.report(result);
  const std::vector<StampedPose> trajectory = mission.trajectory();
  const std::vector<IterationRecord>& records = mission.records();
  mission.map().read([&](const SemanticOcTree& tree) {
    const MissionOutcome outcome{mission.config(),
                                 tree,
                                 trajectory,
                                 result.termination,
                                 static_cast<std::size_t>(result.pipeline.counts.completed),
                                 mission.rejected(),
                                 mission.stuck_events()};
    write_run_outputs(outcome, records, info, opt.out_dir);
  });
  if (!result.pipeline.check.balanced) {
    throw Error("frame accounting unbalanced: " + result.pipeline.check.description);
  }
  spdlog::info("frames: {}; capture {:.1f} Hz achieved", result.pipeline.check.description,
               result.rate_hz_achieved);
  log_end("threaded", result.termination, records.back(), info.wall_s,
          class_index(config.classes, "vessel"), opt.out_dir);
}

void run_mission(const GlobalOptions& global, const RunOptions& opt) {
  const AppConfig config = load_app_config(global.config_file, global.assignments);
  if (opt.iterations < -1 || (opt.iterations == -1 && opt.iterations_given)) {
    throw UsageError("--iterations must be >= 0");
  }
  if (opt.mode != "threaded" && opt.mode != "sequential") {
    throw UsageError("--mode must be threaded or sequential, got '" + opt.mode + "'");
  }
  if (!opt.pacing.empty() && !pipeline::capture_pacing_from_string(opt.pacing)) {
    throw UsageError("--pacing must be real_time or fast, got '" + opt.pacing + "'");
  }
  if (!(opt.checkpoint_s >= 0.0)) throw UsageError("--checkpoint-s must be >= 0");
  const int iterations = opt.iterations >= 0 ? opt.iterations : config.planner.iterations;
  spdlog::info("exploring {} with the {} gain, weights [{}], {} iterations at most, seed {}, {}",
               config.scene.name, to_string(config.planner.gain),
               fmt::join(config.planner.class_weights, ", "), iterations, opt.seed, opt.mode);
  if (opt.mode == "sequential") {
    run_sequential(config, opt, iterations);
  } else {
    run_threaded(config, opt, iterations);
  }
}

}  // namespace

void add_run_command(CLI::App& app, const GlobalOptions& global) {
  auto opt = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Fly the exploration mission in the simulator: plan next-best views (planner.gain, "
      "planner.class_weights), map, and write metrics.csv, trajectory.txt, summary.json, the map "
      "(map.ot, map_color.ot, map.ply) and map.png, coverage.png, entropy.png");
  cmd->add_option("--out", opt->out_dir, "Output directory")->capture_default_str();
  cmd->add_option("--iterations", opt->iterations,
                  "Planning iterations at most (default: planner.iterations)")
      ->each([opt](const std::string&) { opt->iterations_given = true; });
  cmd->add_option("--seed", opt->seed, "Seed of the planner, the depth noise and the oracle")
      ->capture_default_str();
  cmd->add_option("--mode", opt->mode,
                  "threaded: the five stage threads of the onboard runtime; sequential: the "
                  "deterministic loop, one stage call after another")
      ->capture_default_str();
  cmd->add_option("--pacing", opt->pacing,
                  "threaded: real_time (the camera at camera.rate_hz on the wall clock) or fast "
                  "(as fast as the pipeline takes frames); default pipeline.pacing");
  cmd->add_option("--checkpoint-s", opt->checkpoint_s,
                  "threaded: save map.ot this often while flying (0: only at the end)")
      ->capture_default_str();
  cmd->callback([&global, opt] { run_mission(global, *opt); });
}

}  // namespace semex::app
