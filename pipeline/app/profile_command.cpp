#include "pipeline/app/profile_command.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <climits>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "pipeline/app/mission_watcher.hpp"
#include "pipeline/app/output_set.hpp"
#include "pipeline/app/stop_signal.hpp"
#include "pipeline/app/stop_watcher.hpp"
#include "pipeline/app_config.hpp"
#include "pipeline/frame_source.hpp"
#include "pipeline/simulation/threaded_mission.hpp"
#include "pipeline/staged_pipeline.hpp"
#include "profiling/recorder/machine_load.hpp"
#include "profiling/recorder/stage_names.hpp"
#include "profiling/recorder/thread_cpu.hpp"
#include "profiling/report/profile_report.hpp"
#include "semex/core/atomic_file.hpp"
#include "semex/core/errors.hpp"

namespace semex::app {
namespace {

namespace fs = std::filesystem;

struct ProfileOptions {
  std::string out_dir = "out/profile";
  std::string sequence;  // a recorded sequence: the open loop, without the simulator
  double duration_s = 60.0;
  double rate_hz = 0.0;  // 0: camera.rate_hz; with a sequence, the replay speed (0: 1)
  int iterations = INT_MAX;
  std::uint64_t seed = 0;
};

// The stage that reads an edge: its drops are that stage's input drops.
std::string consumer_of(std::string_view edge) {
  for (int i = 0; i < pipeline::kEdgeCount; ++i) {
    const auto e = static_cast<pipeline::Edge>(i);
    if (pipeline::edge_name(e) == edge) {
      return std::string(profiling::stage_name(static_cast<Stage>(i + 1)));
    }
  }
  throw Error("profile: unknown pipeline edge '" + std::string(edge) + "'");
}

nlohmann::json pipeline_settings(const pipeline::PipelineConfig& c) {
  nlohmann::json edges = nlohmann::json::object();
  for (int i = 0; i < pipeline::kEdgeCount; ++i) {
    const auto e = static_cast<pipeline::Edge>(i);
    edges[std::string(pipeline::edge_name(e))] = {
        {"capacity", c.edge(e).capacity}, {"policy", std::string(to_string(c.edge(e).policy))}};
  }
  nlohmann::json stages = nlohmann::json::object();
  for (int i = 0; i < kStageCount; ++i) {
    stages[std::string(profiling::stage_name(static_cast<Stage>(i)))] = {
        {"budget_ms", c.stages[i].budget_ms}, {"tbb_threads", c.stages[i].tbb_threads}};
  }
  return {{"edges", edges}, {"stages", stages}, {"pacing", "real_time"}};
}

// The report's figures of a pipeline run, the closed loop's and the open loop's alike.
profiling::ProfileInputs profile_inputs(const pipeline::StagedPipeline& p,
                                        const pipeline::PipelineResult& result,
                                        const AppConfig& config) {
  profiling::ProfileInputs in;
  in.recorder = p.recorder().report();
  in.origin_ns = p.origin_ns();
  const pipeline::FrameCounts& c = result.counts;
  in.captured = c.captured;
  in.completed = c.completed;
  in.dropped = c.dropped_total();
  in.rejected = c.rejected_total();
  in.in_flight = c.in_flight_at_stop;
  for (const auto& [key, n] : c.dropped) in.dropped_by_stage[consumer_of(key.first)] += n;
  in.segmentation_backend = config.segmentation.backend;
  in.thread_cpu_s = result.thread_cpu_s;
  in.process_cpu_s = static_cast<double>(profiling::process_cpu_time().count()) * 1e-9;
  return in;
}

// profile.json, profile.md, trace.json, the plots and map.ot into `out`.
void write_profile_outputs(const fs::path& out, const pipeline::StagedPipeline& p,
                           const profiling::ProfileInputs& in) {
  create_output_directory(out);
  // The map first; an output that fails costs none of the others (reported at the end).
  OutputSet outputs(out);
  outputs.write("map.ot", [&] {
    const StopSignal::ExitDeferral whole_map;
    p.map().read([&](const SemanticOcTree& tree) { tree.save(out / "map.ot"); });
  });
  outputs.write("profile.json", [&] {
    write_file_atomically(out / "profile.json", profiling::profile_json(in).dump(2) + "\n");
  });
  outputs.write("profile.md", [&] {
    write_file_atomically(out / "profile.md", profiling::profile_markdown(in));
  });
  outputs.write("trace.json", [&] { p.trace().write(out / "trace.json"); });
  outputs.write("plots", [&] { profiling::write_profile_plots(out, in); });
  outputs.finish();
}

// The open loop on a recorded sequence: the four mapping stages as onboard, frames released
// at their recorded stamps (times --rate), no rendering and no planner. The cost an onboard
// computer pays per frame, in the closed loop's report schema.
void run_sequence_profile(const ProfileOptions& opt, const AppConfig& config,
                          const StopSignal& stop) {
  if (!(opt.rate_hz == 0.0 ||
        (opt.rate_hz >= pipeline::kMinReplayRate && opt.rate_hz <= pipeline::kMaxReplayRate))) {
    throw UsageError("with --sequence, --rate is the replay speed, in [" +
                     std::to_string(pipeline::kMinReplayRate) + ", " +
                     std::to_string(pipeline::kMaxReplayRate) + "] (0 or absent: 1)");
  }
  pipeline::ReplayOptions replay;
  replay.pacing = pipeline::ReplayPacing::kRealTime;
  replay.rate = opt.rate_hz > 0.0 ? opt.rate_hz : 1.0;
  replay.require_labels = config.segmentation.backend == "oracle";
  pipeline::ReplaySource source(opt.sequence, replay);
  const std::size_t frames = source.reader().size();
  const double recorded_s =
      frames > 1 ? source.reader().stamp(frames - 1) - source.reader().stamp(0) : 0.0;
  prepare_output_directory(opt.out_dir);
  const pipeline::MappingChainConfig chain{config.classes, config.segmentation, config.projection,
                                           config.mapping, opt.seed};
  pipeline::StagedPipeline p(config.pipeline,
                             pipeline::MappingComponents::make(chain, source.camera()));
  spdlog::info(
      "profiling the open loop on {} ({} frames, {:.1f} s recorded) at {}x, "
      "segmentation {}",
      opt.sequence, frames, recorded_s, replay.rate, config.segmentation.backend);

  profiling::MachineLoadMeter load;
  pipeline::PipelineResult result;
  {
    StopWatcher watcher(p, stop, frames);
    result = p.run(source);
  }
  const std::optional<profiling::MachineLoad> machine_load = load.measure();
  if (!machine_load) spdlog::warn("machine load unknown: {}", load.reason().value_or("?"));

  profiling::ProfileInputs in = profile_inputs(p, result, config);
  const double wall_s = std::chrono::duration<double>(result.wall).count();
  in.rate_hz_requested =
      recorded_s > 0.0 ? static_cast<double>(frames - 1) / recorded_s * replay.rate : 0.0;
  in.rate_hz_achieved = wall_s > 0.0 ? static_cast<double>(result.counts.captured) / wall_s : 0.0;
  in.duration_s = wall_s;
  in.machine_load = machine_load;
  in.machine_load_unknown_because = load.reason().value_or("");
  nlohmann::json settings = pipeline_settings(config.pipeline);
  settings["pacing"] = "recorded_stamps";
  in.extra = {{"map_lock", p.map().lock_report()},
              {"pipeline", settings},
              {"accounting", result.to_json()["accounting"]},
              {"sequence",
               {{"dir", opt.sequence},
                {"frames", frames},
                {"recorded_s", recorded_s},
                {"replay_rate", replay.rate}}}};
  write_profile_outputs(opt.out_dir, p, in);

  const profiling::RecorderReport& r = in.recorder;
  spdlog::info(
      "profile: {} frames replayed at {:.2f} Hz (of {:.2f}), {} mapped, {} dropped, {} rejected, "
      "{} in flight; capture->map p50 {:.1f} ms p99 {:.1f} ms",
      result.counts.captured, in.rate_hz_achieved, in.rate_hz_requested, result.counts.completed,
      result.counts.dropped_total(), result.counts.rejected_total(),
      result.counts.in_flight_at_stop, r.capture_to_map.p50_ns * 1e-6,
      r.capture_to_map.p99_ns * 1e-6);
  spdlog::info("wrote profile.json, profile.md, trace.json, {} plots and map.ot to {}",
               profiling::profile_plot_names().size(), opt.out_dir);
  if (!result.check.balanced) {
    throw Error("frame accounting unbalanced: " + result.check.description);
  }
}

void run_profile(const GlobalOptions& global, const ProfileOptions& opt) {
  // First, so a signal during the setup is a clean stop too, not the default kill.
  const StopSignal stop;
  const AppConfig config = load_app_config(global.config_file, global.assignments);
  if (!opt.sequence.empty()) {
    run_sequence_profile(opt, config, stop);
    return;
  }
  if (!(opt.duration_s > 0.0) || opt.duration_s > 24 * 3600.0) {
    throw UsageError("--duration must be in (0, 86400] seconds");
  }
  if (!(opt.rate_hz == 0.0 || (opt.rate_hz >= 0.01 && opt.rate_hz <= 1000.0))) {
    throw UsageError("--rate must be in [0.01, 1000] Hz (0 or absent: camera.rate_hz)");
  }
  if (opt.iterations < 1) throw UsageError("--iterations must be >= 1");
  pipeline::PipelineConfig pc = config.pipeline;
  pc.pacing = pipeline::CapturePacing::kRealTime;  // a profile is of the real-time loop
  pipeline::ThreadedMissionOptions options;
  options.iterations = opt.iterations;
  options.duration_s = opt.duration_s;
  options.rate_hz = opt.rate_hz > 0.0 ? opt.rate_hz : config.camera.rate_hz;
  // Map metrics per iteration read the whole map under the reader lock: a cost of the report,
  // not of the runtime, so a profile leaves them out.
  options.measure_each = false;
  prepare_output_directory(opt.out_dir);
  pipeline::ThreadedMission mission(mission_config(config), pc, opt.seed, options);
  spdlog::info("profiling the threaded closed loop: {:.1f} Hz for {:.0f} s, segmentation {}",
               options.rate_hz, opt.duration_s, config.segmentation.backend);

  pipeline::ThreadedMissionResult result;
  profiling::MachineLoadMeter load;
  {
    // No checkpoints: a profile measures the loop, not the disk.
    MissionWatcher watcher(mission, stop, fs::path(opt.out_dir) / "map.ot", 0.0);
    try {
      result = mission.run();
    } catch (...) {
      watcher.finish();
      save_map_after_failure(mission.map(), opt.out_dir);  // what was mapped before it
      throw;
    }
  }
  const std::optional<profiling::MachineLoad> machine_load = load.measure();
  if (!machine_load) spdlog::warn("machine load unknown: {}", load.reason().value_or("?"));

  const pipeline::StagedPipeline& p = mission.pipeline();
  profiling::ProfileInputs in = profile_inputs(p, result.pipeline, config);
  const pipeline::FrameCounts& c = result.pipeline.counts;
  in.rate_hz_requested = result.rate_hz_requested;
  in.rate_hz_achieved = result.rate_hz_achieved;
  in.duration_s = result.wall_s;
  in.machine_load = machine_load;
  in.machine_load_unknown_because = load.reason().value_or("");
  const std::vector<IterationRecord>& records = mission.records();
  in.extra = {{"map_lock", p.map().lock_report()},
              {"pipeline", pipeline_settings(pc)},
              {"accounting", result.pipeline.to_json()["accounting"]},
              {"mission",
               {{"termination", to_string(result.termination)},
                {"iterations", records.empty() ? 0 : records.back().iteration},
                {"path_length_m", records.empty() ? 0.0 : records.back().path_length_m},
                {"late_frames", result.late_frames},
                {"grid_rebuilds", result.grid_rebuilds},
                {"seed", opt.seed}}}};

  write_profile_outputs(opt.out_dir, p, in);

  const profiling::RecorderReport& r = in.recorder;
  spdlog::info(
      "profile: {} frames captured at {:.2f} Hz (of {:.2f}), {} mapped, {} dropped, {} rejected, "
      "{} "
      "in flight; capture->map p50 {:.1f} ms p99 {:.1f} ms; planning p99 {:.1f} ms",
      c.captured, result.rate_hz_achieved, result.rate_hz_requested, c.completed, c.dropped_total(),
      c.rejected_total(), c.in_flight_at_stop, r.capture_to_map.p50_ns * 1e-6,
      r.capture_to_map.p99_ns * 1e-6,
      r.stages[static_cast<int>(Stage::kPlanning)].service.p99_ns * 1e-6);
  for (const profiling::TargetCheck& t : profiling::profile_targets(in)) {
    spdlog::info("  target {}: {} ({}): {}", t.name, t.requirement, t.measured,
                 t.met ? "met" : "NOT met");
  }
  if (machine_load) spdlog::info("  machine: {}", profiling::describe(*machine_load));
  spdlog::info("wrote profile.json, profile.md, trace.json, {} plots and map.ot to {}",
               profiling::profile_plot_names().size(), opt.out_dir);
  if (!result.pipeline.check.balanced) {
    throw Error("frame accounting unbalanced: " + result.pipeline.check.description);
  }
}

}  // namespace

void add_profile_command(CLI::App& app, const GlobalOptions& global) {
  auto opt = std::make_shared<ProfileOptions>();
  CLI::App* cmd = app.add_subcommand(
      "profile",
      "Latency profile of the threaded closed loop (camera in real time): profile.json, "
      "profile.md, trace.json (Perfetto), latency/queue plots, map.ot");
  cmd->add_option("--out", opt->out_dir, "Output directory")->capture_default_str();
  cmd->add_option("--duration", opt->duration_s, "Seconds of flight (wall clock)")
      ->capture_default_str();
  cmd->add_option("--rate", opt->rate_hz,
                  "Capture rate in Hz (default camera.rate_hz); with --sequence, the replay "
                  "speed (default 1: as recorded)");
  cmd->add_option("--sequence", opt->sequence,
                  "Profile the open loop (the four mapping stages, no simulator) on this recorded "
                  "TUM-layout sequence, its frames released at their stamps");
  cmd->add_option("--iterations", opt->iterations,
                  "Planning iterations at most (default: as many as the duration allows)");
  cmd->add_option("--seed", opt->seed, "Seed of the planner, the depth noise and the oracle")
      ->capture_default_str();
  cmd->callback([&global, opt] { run_profile(global, *opt); });
}

}  // namespace semex::app
