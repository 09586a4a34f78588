#include "pipeline/app/run_command.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <memory>

#include "pipeline/app/app_config.hpp"
#include "pipeline/app/run_report.hpp"
#include "pipeline/app/stop_signal.hpp"
#include "pipeline/exploration_mission.hpp"

namespace semex::app {
namespace {

struct RunOptions {
  std::string out_dir = "out/run";
  int iterations = -1;  // not given: planner.iterations from the config
  bool iterations_given = false;
  std::uint64_t seed = 0;
};

// SIZE_MAX when there is no such class (the progress line then leaves it out).
std::size_t class_index(const ClassSet& classes, const char* name) {
  const auto id = classes.find(name);
  return id ? static_cast<std::size_t>(*id) : SIZE_MAX;
}

void run_mission(const GlobalOptions& global, const RunOptions& opt) {
  const AppConfig config = load_app_config(global.config_file, global.assignments);
  if (opt.iterations < -1 || (opt.iterations == -1 && opt.iterations_given)) {
    throw UsageError("--iterations must be >= 0");
  }
  const int iterations = opt.iterations >= 0 ? opt.iterations : config.planner.iterations;
  const auto t0 = std::chrono::steady_clock::now();
  spdlog::info("exploring {} with the {} gain, weights [{}], {} iterations at most, seed {}",
               config.scene.name, to_string(config.planner.gain),
               fmt::join(config.planner.class_weights, ", "), iterations, opt.seed);
  ExplorationMission mission(mission_config(config), opt.seed);
  const StopSignal stop;
  std::vector<IterationRecord> records;
  records.push_back(mission.start());
  const std::size_t vessel = class_index(config.classes, "vessel");
  const bool tty = isatty(fileno(stdout)) != 0;
  auto progress = [&](const IterationRecord& r) {
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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
  RunInfo info;
  info.seed = opt.seed;
  info.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_run_outputs(mission, records, info, opt.out_dir);
  const IterationRecord& last = records.back();
  spdlog::info(
      "mission ended ({}) after {} iterations, {:.0f} m, {:.0f} s simulated, {:.0f} s wall: "
      "coverage {:.3f} (vessel {:.3f}); wrote metrics.csv, trajectory.txt, summary.json, map.ot, "
      "map_color.ot, map.ply, map.png, coverage.png, entropy.png to {}",
      to_string(mission.termination()), last.iteration, last.path_length_m, last.sim_time_s,
      info.wall_s, last.coverage_total,
      vessel < last.coverage_per_class.size() ? last.coverage_per_class[vessel] : 0.0, opt.out_dir);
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
  cmd->callback([&global, opt] { run_mission(global, *opt); });
}

}  // namespace semex::app
