#include "pipeline/app/stress_command.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "pipeline/app/output_set.hpp"
#include "pipeline/app/stop_signal.hpp"
#include "pipeline/app_config.hpp"
#include "pipeline/faults/bad_probs_segmenter.hpp"
#include "pipeline/faults/fault_plan.hpp"
#include "pipeline/faults/faulty_source.hpp"
#include "pipeline/faults/stall_injector.hpp"
#include "pipeline/frame_validator.hpp"
#include "pipeline/simulation/threaded_mission.hpp"
#include "pipeline/stress/stress_checks.hpp"
#include "pipeline/stress/stress_config.hpp"
#include "pipeline/stress/stress_monitor.hpp"
#include "semex/core/atomic_file.hpp"
#include "semex/core/config/config_document.hpp"
#include "semex/core/config/config_reader.hpp"
#include "semex/core/data_directory.hpp"
#include "semex/core/errors.hpp"

namespace semex::app {
namespace {

namespace fs = std::filesystem;
using pipeline::FaultKind;
using Clock = std::chrono::steady_clock;

struct StressOptions {
  double duration_s = 20.0;
  // Stop once this many frames were captured (the duration still bounds the run): a run that
  // sees the same frames on a fast machine and a slow one. 0: the duration alone.
  std::uint64_t frames = 0;
  double rate_multiplier = 1.0;
  std::string faults = "all";
  std::string out_dir;
  std::optional<int> stall_ms;
  std::string stress_config;
  std::uint64_t seed = 1;
};

constexpr std::array<Stage, 4> kStages = {Stage::kCapture, Stage::kSegmentation, Stage::kProjection,
                                          Stage::kFusion};
constexpr std::array<pipeline::Edge, 4> kEdges = {
    pipeline::Edge::kCaptureToSegmentation, pipeline::Edge::kSegmentationToProjection,
    pipeline::Edge::kProjectionToFusion, pipeline::Edge::kFusionToPlanning};

// The simulated camera with the plan's frame faults, owning the camera it wraps.
class FaultyCamera final : public pipeline::FrameSource {
 public:
  FaultyCamera(std::unique_ptr<pipeline::FrameSource> camera, const pipeline::FaultPlan& plan,
               pipeline::FaultCounts& counts)
      : camera_(std::move(camera)), faulty_(*camera_, plan, counts) {}
  [[nodiscard]] std::unique_ptr<Frame> next() override { return faulty_.next(); }
  [[nodiscard]] PinholeCamera camera() const override { return faulty_.camera(); }
  [[nodiscard]] std::uint64_t unreadable() const override { return faulty_.unreadable(); }
  void request_stop() override { faulty_.request_stop(); }
  [[nodiscard]] const pipeline::FaultySource& faults() const { return faulty_; }

 private:
  std::unique_ptr<pipeline::FrameSource> camera_;
  pipeline::FaultySource faulty_;
};

// A file beside the root config if it is there, else the data directory's.
fs::path beside_config(const std::string& config_file, const fs::path& relative) {
  const fs::path local = fs::path(config_file).parent_path() / relative;
  if (fs::exists(local)) return local;
  return data_file(fs::path("config") / relative);
}

// `--set stress.*` belongs to config/stress.yaml, every other one to the root config.
void split_assignments(const std::vector<std::string>& all, std::vector<std::string>& app,
                       std::vector<std::string>& stress) {
  for (const std::string& a : all) {
    (a.rfind("stress.", 0) == 0 ? stress : app).push_back(a);
  }
}

pipeline::StressConfig load_stress_config(const StressOptions& opt, const GlobalOptions& global,
                                          const std::vector<std::string>& assignments) {
  const fs::path file = opt.stress_config.empty() ? beside_config(global.config_file, "stress.yaml")
                                                  : fs::path(opt.stress_config);
  ConfigDocument doc = ConfigDocument::load(file);
  doc.set_all(assignments);
  const ConfigReader root = doc.reader();
  pipeline::StressConfig c = pipeline::StressConfig::from_config(root);
  root.finish();
  return c;
}

// Reads the edge queues from the recorder (max depth over every push: exact), at most
// every 250 ms: the report copies the latency samples, which grow with the run.
class RecorderQueueProbe {
 public:
  RecorderQueueProbe(const pipeline::StagedPipeline& p) : pipeline_(p) {}
  std::vector<pipeline::QueueSample> operator()() {
    const auto now = Clock::now();
    if (!cache_.empty() && now - last_ < std::chrono::milliseconds(250)) return cache_;
    last_ = now;
    const profiling::RecorderReport report = pipeline_.recorder().report();
    cache_.clear();
    for (const pipeline::Edge e : kEdges) {
      pipeline::QueueSample s;
      s.name = std::string(pipeline::edge_name(e));
      s.capacity = static_cast<std::size_t>(pipeline_.config().edge(e).capacity);
      for (const profiling::QueueDepthReport& q : report.queues) {
        if (q.name != s.name) continue;
        s.high_water = q.max_depth;
        if (!q.series.empty()) s.depth = q.series.back().depth;
      }
      cache_.push_back(std::move(s));
    }
    return cache_;
  }

 private:
  const pipeline::StagedPipeline& pipeline_;
  Clock::time_point last_{};
  std::vector<pipeline::QueueSample> cache_;
};

// Why the Stopper asked for the stop.
enum class StopReason { kNone, kDuration, kFrames, kSignal };

// Requests the stop at the deadline, once `frames` frames were captured (when not 0), or on
// SIGINT/SIGTERM, from its own thread, so the stop latency is that of the pipeline and not of
// this loop.
class Stopper {
 public:
  Stopper(pipeline::ThreadedMission& mission, pipeline::StressMonitor& monitor,
          pipeline::StallInjector& stalls, const StopSignal& signal, Clock::duration duration,
          std::uint64_t frames)
      : mission_(mission), monitor_(monitor), stalls_(stalls), signal_(signal), frames_(frames) {
    thread_ = std::thread([this, duration] { loop(duration); });
  }
  ~Stopper() { finish(); }
  // The run returned: ends the thread (without a stop if none came).
  void finish() {
    {
      const std::lock_guard lock(mutex_);
      done_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
  }
  [[nodiscard]] std::optional<Clock::time_point> requested_at() const { return requested_at_; }
  [[nodiscard]] StopReason reason() const { return reason_; }

 private:
  void loop(Clock::duration duration) {
    const auto deadline = Clock::now() + duration;
    std::unique_lock lock(mutex_);
    while (!done_) {
      // StopSignal is a flag a handler sets: polled in slices.
      const auto wake = std::min(deadline, Clock::now() + std::chrono::milliseconds(10));
      cv_.wait_until(lock, wake, [this] { return done_; });
      if (done_) return;
      if (signal_.requested()) {
        reason_ = StopReason::kSignal;
      } else if (frames_ > 0 && mission_.pipeline().accounting().counts().captured >= frames_) {
        reason_ = StopReason::kFrames;
      } else if (Clock::now() >= deadline) {
        reason_ = StopReason::kDuration;
      }
      if (reason_ != StopReason::kNone) break;
    }
    if (done_) return;
    requested_at_ = Clock::now();
    lock.unlock();
    if (reason_ == StopReason::kSignal) spdlog::warn("stop requested by a signal");
    monitor_.on_stop_requested(*requested_at_);
    stalls_.stop();
    mission_.request_stop();
  }

  pipeline::ThreadedMission& mission_;
  pipeline::StressMonitor& monitor_;
  pipeline::StallInjector& stalls_;
  const StopSignal& signal_;
  std::uint64_t frames_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool done_ = false;
  StopReason reason_ = StopReason::kNone;
  std::optional<Clock::time_point> requested_at_;
  std::thread thread_;
};

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

const char* stop_reason_text(StopReason r) {
  switch (r) {
    case StopReason::kDuration:
      return "duration";
    case StopReason::kFrames:
      return "frames";
    case StopReason::kSignal:
      return "signal";
    case StopReason::kNone:
      break;
  }
  return "end of source";
}

void print_summary(const std::vector<pipeline::Invariant>& invariants,
                   const pipeline::FrameCounts& counts, const pipeline::FaultCounts& injected,
                   double achieved_hz, double requested_hz, const fs::path& out) {
  std::cout << "semex stress: " << counts.captured << " frames captured, " << counts.completed
            << " fused, " << counts.rejected_total() << " rejected, " << counts.dropped_total()
            << " dropped, " << counts.in_flight_at_stop << " in flight at stop; capture "
            << achieved_hz << " Hz of " << requested_hz << " Hz requested\n";
  std::cout << "  faults injected:";
  for (const FaultKind k : pipeline::kAllFaultKinds) {
    if (injected.get(k) > 0) std::cout << " " << to_string(k) << "=" << injected.get(k);
  }
  std::cout << (injected.total() == 0 ? " none\n" : "\n");
  for (const auto& [key, n] : counts.rejected) {
    std::cout << "  rejected by " << key.first << " (" << key.second << "): " << n << "\n";
  }
  for (const pipeline::Invariant& i : invariants) {
    std::cout << "  " << (i.ok ? "ok  " : "FAIL") << " " << i.name << ": " << i.value << " (bound "
              << i.bound << ") " << i.detail << "\n";
  }
  std::cout << "  wrote " << (out / "stress.json").string() << " and " << (out / "map.ot").string()
            << std::endl;
}

// The options run_stress refuses before it reads anything. Throws UsageError.
void check_stress_options(const StressOptions& opt) {
  if (!(std::isfinite(opt.duration_s) && opt.duration_s > 0.0 && opt.duration_s <= 86400.0)) {
    throw UsageError("--duration must be in (0, 86400] seconds");
  }
  if (!(std::isfinite(opt.rate_multiplier) && opt.rate_multiplier > 0.0 &&
        opt.rate_multiplier <= 100.0)) {
    throw UsageError("--rate-multiplier must be in (0, 100]");
  }
}

// --stall-ms over stress.faults.stall_ms. Throws UsageError for a bad value.
void apply_stall_override(const StressOptions& opt, pipeline::StressConfig& stress) {
  if (opt.stall_ms) {
    stress.faults.stall_ms = *opt.stall_ms;
    try {
      stress.faults.validate();
    } catch (const InvalidField& e) {
      throw UsageError(std::string("--stall-ms: ") + e.what());
    }
  }
}

// The capture rate: the camera's times --rate-multiplier. Throws UsageError below 0.01 Hz;
// warns when the pose_jump fault would stay within the validator's speed bound.
double stress_rate_hz(const AppConfig& config, const StressOptions& opt,
                      const pipeline::StressConfig& stress, const pipeline::FaultPlan& plan) {
  const double rate_hz = config.camera.rate_hz * opt.rate_multiplier;
  if (rate_hz < 0.01) {
    throw UsageError(
        fmt::format("--rate-multiplier {} gives {} Hz: the capture rate must be at "
                    "least 0.01 Hz",
                    opt.rate_multiplier, rate_hz));
  }
  if (plan.enabled(FaultKind::kPoseJump) &&
      stress.faults.pose_jump_m * rate_hz <= config.pipeline.capture_checks.max_speed_mps) {
    spdlog::warn("pose_jump: {} m at {} Hz is within the validator's speed bound",
                 stress.faults.pose_jump_m, rate_hz);
  }
  return rate_hz;
}

// The mission's hooks: the stall faults before each stage and plan, the monitor after each
// stage, the faulty camera around the source and the bad-probabilities segmenter. The
// references are the run's, which outlive the mission; `monitor` and `camera` are set once the
// mission exists.
pipeline::ThreadedMissionOptions stress_mission_options(const pipeline::FaultPlan& plan,
                                                        pipeline::FaultCounts& injected,
                                                        pipeline::StallInjector& stalls,
                                                        pipeline::StressMonitor*& monitor_ptr,
                                                        const FaultyCamera*& camera,
                                                        double rate_hz) {
  pipeline::ThreadedMissionOptions options;
  for (const Stage s : kStages) {
    if (plan.enabled(FaultKind::kStall)) {
      options.hooks.before_stage[static_cast<int>(s)] = [&stalls, s](const Frame& f) {
        stalls.before(s, f);
      };
    }
    options.hooks.after_stage[static_cast<int>(s)] =
        [&monitor_ptr, s](std::uint64_t, pipeline::FrameOutcome outcome) {
          monitor_ptr->on_after_stage(s, outcome);
        };
  }
  if (plan.enabled(FaultKind::kStall)) {
    options.before_plan = [&stalls](int iteration) { stalls.before_plan(iteration); };
  }
  options.wrap_source = [&plan, &injected, &camera](std::unique_ptr<pipeline::FrameSource> inner) {
    auto wrapped = std::make_unique<FaultyCamera>(std::move(inner), plan, injected);
    camera = wrapped.get();
    return std::unique_ptr<pipeline::FrameSource>(std::move(wrapped));
  };
  if (plan.enabled(FaultKind::kBadProbs)) {
    options.wrap_segmenter = [&plan, &injected](std::unique_ptr<Segmenter> inner) {
      return std::unique_ptr<Segmenter>(
          std::make_unique<pipeline::BadProbsSegmenter>(std::move(inner), plan, injected));
    };
  }
  // The closed loop as it flies: planning as often as the mission wants, until the stop.
  options.iterations = std::numeric_limits<int>::max();
  options.rate_hz = rate_hz;
  options.measure_each = false;
  return options;
}

// How the mission's run ended, as the stress report needs it.
struct StressRun {
  pipeline::ThreadedMissionResult mission_result;
  std::optional<Clock::time_point> stop_at;  // when the stop was requested, if it was
  StopReason stopped_by = StopReason::kNone;
  Clock::time_point returned;  // when run() returned
};

// Runs the mission until the Stopper ends it (the duration, or a signal). A failing run
// stops the monitor, leaves what was mapped before the failure on disk, and rethrows.
StressRun run_until_stopped(pipeline::ThreadedMission& mission, pipeline::StressMonitor& monitor,
                            pipeline::StallInjector& stalls, const StopSignal& signal,
                            const StressOptions& opt) {
  StressRun run;
  Stopper stopper(
      mission, monitor, stalls, signal,
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(opt.duration_s)),
      opt.frames);
  try {
    run.mission_result = mission.run();
  } catch (...) {
    stopper.finish();
    monitor.stop();
    save_map_after_failure(mission.map(), opt.out_dir);  // what was mapped before it
    throw;
  }
  run.returned = Clock::now();
  stopper.finish();
  run.stop_at = stopper.requested_at();
  run.stopped_by = stopper.reason();
  return run;
}

// Throws Error naming the invariants that failed, if any.
void fail_on_invariants(const std::vector<pipeline::Invariant>& invariants, bool ok,
                        const fs::path& out) {
  if (!ok) {
    std::string failed;
    for (const auto& i : invariants) {
      if (!i.ok) failed += (failed.empty() ? "" : ", ") + i.name;
    }
    throw Error("stress: invariant(s) failed: " + failed + " (see " +
                (out / "stress.json").string() + ")");
  }
}

// The run's invariants: the monitor's, then those of the saved map (map.ot, written here; its
// node count in `nodes`), the accounting, the queues' high water, the stop latency and the
// fault rejections.
std::vector<pipeline::Invariant> check_stress_run(
    const pipeline::StressMonitor& monitor, pipeline::StagedPipeline& pipe, const StressRun& run,
    const std::vector<pipeline::QueueStats>& queues, const pipeline::StressConfig& stress,
    const pipeline::FaultPlan& plan, const pipeline::FaultCounts& injected,
    const fs::path& map_file, std::size_t& nodes) {
  std::vector<pipeline::Invariant> invariants = monitor.invariants();
  pipe.map().read([&](const SemanticOcTree& tree) {
    const StopSignal::ExitDeferral whole_map;
    tree.save(map_file);  // atomic: a temporary beside it, renamed
    nodes = tree.size();
    invariants.push_back(pipeline::check_map_file(map_file, tree));
  });
  invariants.push_back(pipeline::check_accounting(run.mission_result.pipeline));
  invariants.push_back(pipeline::check_queue_high_water(queues));
  invariants.push_back(pipeline::check_stop_latency(
      run.stop_at ? run.returned - *run.stop_at : Clock::duration::zero(),
      run.mission_result.pipeline, stress.bounds.stop_latency_ms));
  invariants.push_back(
      pipeline::check_fault_rejections(plan, injected, run.mission_result.pipeline.counts));
  return invariants;
}

// stress.json: the invariants, faults, accounting, queues, rate, mission, run, monitor,
// latency and map.
nlohmann::json stress_report(const std::vector<pipeline::Invariant>& invariants, bool ok,
                             const StressOptions& opt, const AppConfig& config,
                             const pipeline::FaultPlan& plan, const pipeline::FaultCounts& injected,
                             const std::vector<pipeline::QueueStats>& queues, double rate_hz,
                             const FaultyCamera& camera, pipeline::ThreadedMission& mission,
                             const StressRun& run, Clock::duration wall,
                             const pipeline::StressMonitor& monitor, const fs::path& map_file,
                             std::size_t nodes) {
  const pipeline::ThreadedMissionResult& mission_result = run.mission_result;
  const pipeline::PipelineResult& result = mission_result.pipeline;
  const PinholeCamera cam = camera.camera();
  nlohmann::json enabled = nlohmann::json::array();
  for (const FaultKind k : plan.enabled_faults()) enabled.push_back(std::string(to_string(k)));
  const nlohmann::json pipeline_report = mission.pipeline().report(result);
  return {{"ok", ok},
          {"invariants", invariants},
          {"faults",
           {{"enabled", enabled},
            {"probability", plan.options().probability},
            {"seed", opt.seed},
            {"stall_ms", plan.options().stall_ms},
            {"injected", injected.to_json()},
            {"injected_total", injected.total()}}},
          {"accounting", result.to_json()["accounting"]},
          {"queues", queues},
          {"rate",
           {{"requested_hz", rate_hz},
            {"achieved_hz", mission_result.rate_hz_achieved},
            {"rendered", camera.faults().pulled()},
            {"source_delivered", camera.faults().delivered()},
            {"late_frames", mission_result.late_frames}}},
          {"mission",
           {{"termination", to_string(mission_result.termination)},
            {"plans", mission.records().empty() ? 0 : mission.records().back().iteration},
            {"grid_rebuilds", mission_result.grid_rebuilds}}},
          {"run",
           {{"duration_s", opt.duration_s},
            {"wall_s", seconds(wall)},
            {"frames", opt.frames},
            {"stopped_by", stop_reason_text(run.stopped_by)},
            {"stop_latency_ms", result.to_json()["stop_latency_ms"]},
            {"segmentation", config.segmentation.backend},
            {"camera", {cam.width, cam.height}},
            {"rate_multiplier", opt.rate_multiplier}}},
          {"monitor", monitor.to_json()},
          {"latency",
           {{"stages", pipeline_report["latency"]["stages"]},
            {"end_to_end", pipeline_report["latency"]["end_to_end"]}}},
          {"map", {{"file", map_file.filename().string()}, {"nodes", nodes}}}};
}

void run_stress(const GlobalOptions& global, const StressOptions& opt) {
  check_stress_options(opt);
  // From the start, so a signal during the setup is a clean stop too, not the default kill.
  const StopSignal signal;
  std::vector<FaultKind> kinds;
  try {
    kinds = pipeline::parse_fault_list(opt.faults);
  } catch (const pipeline::FaultListError& e) {
    throw UsageError(e.what());
  }
  std::vector<std::string> app_sets;
  std::vector<std::string> stress_sets;
  split_assignments(global.assignments, app_sets, stress_sets);
  const AppConfig config = load_app_config(global.config_file, app_sets);
  pipeline::StressConfig stress = load_stress_config(opt, global, stress_sets);
  apply_stall_override(opt, stress);
  std::optional<pipeline::FaultPlan> plan_storage;
  try {
    plan_storage.emplace(kinds, stress.faults, opt.seed);
  } catch (const InvalidField& e) {
    throw UsageError("stress.faults." + e.field() + ": " + e.what() + " (--faults " + opt.faults +
                     ")");
  }
  const pipeline::FaultPlan& plan = *plan_storage;

  const double rate_hz = stress_rate_hz(config, opt, stress, plan);
  pipeline::FaultCounts injected;

  // Declared before the mission, whose hooks use them: they outlive it.
  pipeline::StallInjector stalls(plan, injected);
  std::unique_ptr<pipeline::StressMonitor> monitor;
  pipeline::StressMonitor* monitor_ptr = nullptr;
  const FaultyCamera* camera = nullptr;
  pipeline::ThreadedMissionOptions options =
      stress_mission_options(plan, injected, stalls, monitor_ptr, camera, rate_hz);
  pipeline::PipelineConfig pc = config.pipeline;
  pc.pacing = pipeline::CapturePacing::kRealTime;
  prepare_output_directory(opt.out_dir);
  pipeline::ThreadedMission mission(mission_config(config), pc, opt.seed, std::move(options));
  pipeline::StagedPipeline& pipe = mission.pipeline();
  monitor = std::make_unique<pipeline::StressMonitor>(stress.bounds, RecorderQueueProbe(pipe));
  monitor_ptr = monitor.get();
  const PinholeCamera cam = camera->camera();

  spdlog::info(
      "stress: {} s at {} Hz ({}x the camera's {} Hz), faults {} (p = {} per frame "
      "each), {} segmentation, {}x{} camera",
      opt.duration_s, rate_hz, opt.rate_multiplier, config.camera.rate_hz, opt.faults,
      stress.faults.probability, config.segmentation.backend, cam.width, cam.height);
  monitor->start();
  const auto started = Clock::now();
  const StressRun run = run_until_stopped(mission, *monitor, stalls, signal, opt);
  const Clock::duration wall = run.returned - started;
  monitor->stop();
  const pipeline::PipelineResult& result = run.mission_result.pipeline;
  std::vector<pipeline::QueueStats> queues = result.queues;
  queues.push_back(run.mission_result.planning_queue);

  const fs::path out(opt.out_dir);
  create_output_directory(out);
  const fs::path map_file = out / "map.ot";
  std::size_t nodes = 0;
  const std::vector<pipeline::Invariant> invariants =
      check_stress_run(*monitor, pipe, run, queues, stress, plan, injected, map_file, nodes);
  const double achieved_hz = run.mission_result.rate_hz_achieved;
  bool ok = true;
  for (const auto& i : invariants) ok = ok && i.ok;
  const nlohmann::json report =
      stress_report(invariants, ok, opt, config, plan, injected, queues, rate_hz, *camera, mission,
                    run, wall, *monitor, map_file, nodes);
  write_file_atomically(out / "stress.json", report.dump(2) + "\n");
  print_summary(invariants, result.counts, injected, achieved_hz, rate_hz, out);

  fail_on_invariants(invariants, ok, out);
}

}  // namespace

void add_stress_command(CLI::App& app, const GlobalOptions& global) {
  auto opt = std::make_shared<StressOptions>();
  CLI::App* cmd = app.add_subcommand(
      "stress",
      "Fly the threaded closed loop (five stage threads, the planner too) with the camera at a "
      "multiple of its rate and injected faults, under a watchdog; write stress.json "
      "(invariants, faults, accounting, queues, rate) and map.ot; exit 1 if an invariant fails");
  cmd->add_option("--duration", opt->duration_s, "Seconds to run")->capture_default_str();
  cmd->add_option("--frames", opt->frames,
                  "Stop once this many frames were captured (0: the duration alone; the "
                  "duration still bounds the run)")
      ->capture_default_str();
  cmd->add_option("--rate-multiplier", opt->rate_multiplier,
                  "Capture rate as a multiple of camera.rate_hz")
      ->capture_default_str();
  cmd->add_option("--faults", opt->faults, "all, or a comma list of: " + pipeline::fault_names())
      ->capture_default_str();
  cmd->add_option("--out", opt->out_dir, "Output directory")->required();
  cmd->add_option("--stall-ms", opt->stall_ms,
                  "How long a stalled stage sleeps (default: stress.faults.stall_ms)");
  cmd->add_option("--stress-config", opt->stress_config,
                  "Stress bounds and fault parameters (default: stress.yaml beside the config)");
  cmd->add_option("--seed", opt->seed, "Seed of the faults, the depth noise and the oracle")
      ->capture_default_str();
  cmd->callback([&global, opt] { run_stress(global, *opt); });
}

}  // namespace semex::app
