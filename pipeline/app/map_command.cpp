#include "pipeline/app/map_command.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "pipeline/app/global_options.hpp"
#include "pipeline/app/mission_watcher.hpp"
#include "pipeline/app/output_set.hpp"
#include "pipeline/app/scoring_segmenter.hpp"
#include "pipeline/app/stop_signal.hpp"
#include "pipeline/app/stop_watcher.hpp"
#include "pipeline/app/waypoint_flight.hpp"
#include "pipeline/app_config.hpp"
#include "pipeline/frame_source.hpp"
#include "pipeline/staged_pipeline.hpp"
#include "semex/core/atomic_file.hpp"
#include "semex/core/class_colours.hpp"
#include "semex/core/errors.hpp"
#include "semex/core/json_number.hpp"
#include "semex/core/number_text.hpp"
#include "semex/io/tum_sequence_reader.hpp"
#include "semex/mapping/map_export.hpp"
#include "semex/mapping/map_picture.hpp"
#include "semex/mapping/map_statistics.hpp"
#include "semex/metrics/fusion_versus_frames.hpp"
#include "semex/metrics/map_metrics.hpp"
#include "semex/metrics/surface_coverage.hpp"
#include "semex/segmentation/segmentation_config.hpp"
#include "semex/sim/depth_noise.hpp"
#include "semex/sim/ground_truth.hpp"
#include "semex/sim/renderer.hpp"

namespace semex::app {
namespace {

namespace fs = std::filesystem;

struct MapOptions {
  std::string sequence;
  std::string waypoints;
  std::string out_dir;
  std::uint64_t seed = 1;
  std::optional<float> confidence;  // oracle backend only
  bool no_ground_truth = false;
  std::string mode = "threaded";      // threaded | sequential
  std::optional<std::string> pacing;  // --sequence only: fast | stamps
  std::optional<double> rate;         // --pacing stamps only
};

// What the reader left out of a recorded sequence, said and reported: an entry of rgb.txt
// that becomes no frame would otherwise vanish from the replay without a word. No frame at
// all is an error, not an empty map.
nlohmann::json account_for_sequence(const fs::path& dir, const TumSequenceReader& reader,
                                    double tolerance_s) {
  const TumReadStats& s = reader.stats();
  if (s.skipped() > 0) {
    spdlog::warn(
        "{}: {} of the {} entries of rgb.txt are not replayed: {} without a depth image within "
        "{} s, {} without a labels image within {} s, {} outside the ground truth's time span",
        dir.string(), s.skipped(), s.rgb_entries, s.skipped_no_depth, tolerance_s,
        s.skipped_no_labels, tolerance_s, s.skipped_no_pose);
  }
  if (s.dropped_unterminated_lines > 0) {
    spdlog::warn(
        "{}: {} index file(s) end in a line without a newline (an interrupted recording?); "
        "that line is ignored",
        dir.string(), s.dropped_unterminated_lines);
  }
  if (reader.size() == 0) {
    throw IoError(dir, fmt::format("no frame to replay: none of the {} entries of rgb.txt has a "
                                   "depth image{} within {} s and a pose",
                                   s.rgb_entries, reader.has_labels() ? ", a labels image" : "",
                                   tolerance_s));
  }
  return {{"rgb_entries", s.rgb_entries},
          {"frames", reader.size()},
          {"skipped_no_depth", s.skipped_no_depth},
          {"skipped_no_labels", s.skipped_no_labels},
          {"skipped_no_pose", s.skipped_no_pose},
          {"unterminated_lines_ignored", s.dropped_unterminated_lines}};
}

// The replay options of --pacing / --rate; UsageError naming the option for a bad value or
// one that does not apply.
pipeline::ReplayOptions replay_options(const MapOptions& opt, bool require_labels) {
  pipeline::ReplayOptions options;
  options.require_labels = require_labels;
  const std::string pacing = opt.pacing.value_or("fast");
  if (pacing == "fast") {
    options.pacing = pipeline::ReplayPacing::kAsFastAsPossible;
  } else if (pacing == "stamps") {
    options.pacing = pipeline::ReplayPacing::kRealTime;
  } else {
    throw UsageError("--pacing must be fast or stamps, got '" + pacing + "'");
  }
  if (opt.rate) {
    if (!(std::isfinite(*opt.rate) && *opt.rate >= pipeline::kMinReplayRate &&
          *opt.rate <= pipeline::kMaxReplayRate)) {
      throw UsageError(fmt::format("--rate must be in [{}, {}], got {}", pipeline::kMinReplayRate,
                                   pipeline::kMaxReplayRate, *opt.rate));
    }
    if (options.pacing != pipeline::ReplayPacing::kRealTime) {
      throw UsageError("--rate is the replay speed of --pacing stamps; add --pacing stamps");
    }
    options.rate = *opt.rate;
  }
  return options;
}

// The simulated camera along a waypoint flight, as `semex record` renders it: frame i is
// pose i of the flight, with depth noise seeded by (seed, i).
std::unique_ptr<pipeline::GeneratorSource> flight_source(const AppConfig& config,
                                                         WaypointFlight flown, std::uint64_t seed) {
  struct Flight {
    Renderer renderer;
    WaypointFlight flight;
    std::uint64_t seed;
    std::size_t index = 0;
  };
  auto state = std::make_shared<Flight>(
      Flight{Renderer(config.scene, config.camera, config.sky_class), std::move(flown), seed});
  const std::size_t size = state->flight.flight.poses.size();
  const PinholeCamera camera = state->renderer.camera();
  // Called by the capture stage only (one thread).
  auto generate = [state]() -> std::unique_ptr<Frame> {
    if (state->index >= state->flight.flight.poses.size()) return nullptr;
    const std::size_t i = state->index++;
    const StampedPose& pose = state->flight.flight.poses[i];
    auto frame = std::make_unique<Frame>();
    frame->id = i;
    frame->stamp = pose.stamp;
    state->renderer.render_frame(pose.T_W_B, frame_noise_seed(state->seed, i), *frame);
    return frame;
  };
  return std::make_unique<pipeline::GeneratorSource>(camera, std::move(generate), size);
}

// Coverage along a waypoint flight (coverage.csv): one row per waypoint of the file, the
// first one being the start, measured on the map once the frame of the pose at which the
// vehicle reached it is fused, so the path length of a row is the distance flown to see
// what it reports. A row whose frame never reaches the map (dropped, rejected, a stop) is
// measured on the final map by finish(); the row says how many frames were fused by then.
class CoverageTrack {
 public:
  CoverageTrack(const ClassSet& classes, const MissionGroundTruth& gt, double occupied_threshold,
                const WaypointFlight& flown)
      : classes_(classes), gt_(gt), occupied_threshold_(occupied_threshold) {
    const std::vector<StampedPose>& poses = flown.flight.poses;
    if (poses.empty()) return;
    marks_.push_back({1, 0, 0.0, poses.front().stamp});
    for (std::size_t i = 0; i < flown.flight.reached.size(); ++i) {
      const WaypointReached& r = flown.flight.reached[i];
      marks_.push_back({i + 2, r.pose, r.path_length, poses.at(r.pose).stamp});
    }
  }

  // After frame `id` is fused (the fusion thread; `tree` is the map, read-locked).
  void after_frame(std::size_t id, const SemanticOcTree& tree) {
    ++fused_;
    while (next_ < marks_.size() && marks_[next_].pose <= id) add_row(tree);
  }
  [[nodiscard]] bool wants(std::size_t id) const {
    return next_ < marks_.size() && marks_[next_].pose <= id;
  }
  void count_frame() { ++fused_; }

  // The rows still missing, on the final map.
  void finish(const SemanticOcTree& tree) {
    while (next_ < marks_.size()) add_row(tree);
  }

  // x,y,z (voxel centre, m), class name of every observable voxel the map does not cover:
  // where a survey falls short.
  [[nodiscard]] std::string uncovered_csv(const SemanticOcTree& tree) const {
    std::ostringstream s;
    s << "x,y,z,class\n";
    for (const SurfaceVoxel& v : gt_.observable.voxels) {
      const Eigen::Vector3d c = gt_.observable.centre(v);
      const SemanticOcTreeNode* node = tree.search(c.x(), c.y(), c.z());
      if (node != nullptr && node->getOccupancy() > occupied_threshold_) continue;
      s << format_double(c.x()) << ',' << format_double(c.y()) << ',' << format_double(c.z()) << ','
        << classes_.at(v.class_id).name << '\n';
    }
    return s.str();
  }

  // waypoint, path_length_m, sim_time_s, frames (fused so far), coverage_observable_total,
  // coverage_observable_<class>..., coverage_total, coverage_<class>...; NaN is "nan".
  [[nodiscard]] std::string csv() const {
    std::ostringstream s;
    s << "waypoint,path_length_m,sim_time_s,frames,coverage_observable_total";
    for (const SemanticClass& c : classes_.all()) s << ",coverage_observable_" << c.name;
    s << ",coverage_total";
    for (const SemanticClass& c : classes_.all()) s << ",coverage_" << c.name;
    s << '\n' << rows_.str();
    return s.str();
  }

 private:
  struct Mark {
    std::size_t waypoint;  // 1-based line of the file's waypoints
    std::size_t pose;      // index of the flight's pose (the frame id)
    double path_length;
    double stamp;
  };

  void add_row(const SemanticOcTree& tree) {
    const Mark& m = marks_[next_++];
    const SurfaceCoverage obs = compute_surface_coverage(tree, gt_.observable, occupied_threshold_);
    const SurfaceCoverage raw = compute_surface_coverage(tree, gt_.surface, occupied_threshold_);
    rows_ << m.waypoint << ',' << format_double(m.path_length) << ',' << format_double(m.stamp)
          << ',' << fused_ << ',' << format_double(obs.coverage);
    for (double c : obs.coverage_per_class) rows_ << ',' << format_double(c);
    rows_ << ',' << format_double(raw.coverage);
    for (double c : raw.coverage_per_class) rows_ << ',' << format_double(c);
    rows_ << '\n';
  }

  const ClassSet& classes_;
  const MissionGroundTruth& gt_;
  double occupied_threshold_;
  std::vector<Mark> marks_;
  std::size_t next_ = 0;
  std::size_t fused_ = 0;
  std::ostringstream rows_;
};

// The report's "rejected": frames rejected by a stage, by reason (summed over stages), as
// before the pipeline; the frames the source could not read are "unreadable" instead. The
// per-stage breakdown is in "pipeline".
std::map<std::string, std::uint64_t> rejected_by_reason(const pipeline::FrameCounts& counts) {
  std::map<std::string, std::uint64_t> out;
  for (const auto& [key, n] : counts.rejected) {
    if (key.first == "capture" && key.second == "unreadable") continue;
    out[key.second] += n;
  }
  return out;
}

// The options run_map refuses before it reads anything. Throws UsageError.
void check_map_options(const MapOptions& opt) {
  if (opt.sequence.empty() == opt.waypoints.empty()) {
    throw UsageError("give exactly one of --sequence DIR or --waypoints FILE");
  }
  if (opt.mode != "threaded" && opt.mode != "sequential") {
    throw UsageError("--mode must be threaded or sequential, got '" + opt.mode + "'");
  }
  if (!opt.waypoints.empty() && (opt.pacing || opt.rate)) {
    throw UsageError(
        "--pacing and --rate replay a recorded --sequence; a --waypoints flight is rendered as "
        "fast as the pipeline takes it");
  }
}

// The configured segmentation, with --confidence applied to the oracle.
SegmentationConfig map_segmentation(const AppConfig& config, const MapOptions& opt) {
  SegmentationConfig seg_config = config.segmentation;
  if (opt.confidence) {
    if (seg_config.backend != "oracle") {
      throw UsageError("--confidence sets the oracle's confidence; the backend is '" +
                       seg_config.backend + "' (--set segmentation.backend=oracle)");
    }
    if (!(*opt.confidence >= 1.0f / static_cast<float>(config.classes.size()) &&
          *opt.confidence <= 1.0f)) {
      throw UsageError("--confidence must be in [1/K, 1]");
    }
    seg_config.oracle.confidence = *opt.confidence;
  }
  return seg_config;
}

// The frames a map is fused from: a recorded --sequence or a rendered --waypoints flight.
struct MapSource {
  std::unique_ptr<pipeline::FrameSource> source;
  nlohmann::json sequence_report;       // --sequence only
  std::optional<WaypointFlight> flown;  // --waypoints only
  std::string pacing = "fast";
};

MapSource open_map_source(const AppConfig& config, const MapOptions& opt,
                          const SegmentationConfig& seg_config) {
  MapSource m;
  if (!opt.sequence.empty()) {
    const pipeline::ReplayOptions options = replay_options(opt, seg_config.backend == "oracle");
    auto replay = std::make_unique<pipeline::ReplaySource>(opt.sequence, options);
    m.sequence_report =
        account_for_sequence(opt.sequence, replay->reader(), options.read.max_time_difference);
    m.source = std::move(replay);
    if (options.pacing == pipeline::ReplayPacing::kRealTime) {
      m.pacing = fmt::format("stamps x{}", options.rate);
    }
  } else {
    m.flown = fly_waypoint_file(config, opt.waypoints);
    m.source = flight_source(config, *m.flown, opt.seed);
  }
  return m;
}

// map_report.json's figures of the run itself; write_map_outputs adds the map's.
nlohmann::json map_run_report(const AppConfig& config, const MapOptions& opt,
                              const SegmentationConfig& seg_config, const MapSource& m,
                              pipeline::StagedPipeline& pipeline,
                              const pipeline::PipelineResult& result,
                              const ScoringSegmenter& scores) {
  const pipeline::FrameCounts& counts = result.counts;
  nlohmann::json report;
  report["frames"] = m.source->size().value_or(counts.captured);
  if (!m.sequence_report.is_null()) report["sequence"] = m.sequence_report;
  report["mode"] = opt.mode;
  report["fused"] = counts.completed;
  report["unreadable"] = result.unreadable;
  report["rejected"] = rejected_by_reason(counts);
  report["dropped"] = counts.dropped_total();
  report["stopped"] = result.stopped;
  report["fusion_mode"] = to_string(config.mapping.mode);
  report["resolution"] = config.mapping.resolution;
  // The fusion stage's service time (prepare + apply, every frame that reached it).
  const profiling::RecorderReport latency = pipeline.recorder().report();
  const profiling::LatencySummary& fuse = latency.stages[static_cast<int>(Stage::kFusion)].service;
  report["fuse_median_ms"] = number_or_null<nlohmann::json>(fuse.p50_ns * 1e-6);
  const ConfusionMatrix& pixels_all = scores.all_pixels();
  const ConfusionMatrix& pixels_returned = scores.pixels_with_return();
  report["segmentation"] = {
      {"backend", seg_config.backend},
      {"pixel_accuracy", number_or_null<nlohmann::json>(pixels_all.overall_accuracy())},
      {"pixel_accuracy_with_return",
       number_or_null<nlohmann::json>(pixels_returned.overall_accuracy())},
      {"pixel_miou", number_or_null<nlohmann::json>(pixels_all.mean_iou())}};
  report["pipeline"] = result.to_json();
  return report;
}

// The maps, pictures, metrics and map_report.json. Everything writes atomically (temp file +
// rename), so an interrupted run never leaves a half-written map; the map first, and an output
// that fails costs none of the others (all are reported at the end). The run has ended: the
// read lock is uncontended.
void write_map_outputs(const AppConfig& config, const MapOptions& opt, const fs::path& out,
                       pipeline::StagedPipeline& pipeline,
                       const std::optional<MissionGroundTruth>& ground_truth,
                       const FrameVoteTally& frame_votes, std::optional<CoverageTrack>& track,
                       nlohmann::json& report) {
  const double p_occ = config.mapping.occupied_threshold;
  OutputSet outputs(out);
  pipeline.map().read([&](const SemanticOcTree& tree) {
    outputs.write("map.ot", [&] {
      const StopSignal::ExitDeferral whole_map;
      tree.save(out / "map.ot");
    });
    const ClassColours colours = class_colours(config.classes);
    outputs.write("map_color.ot",
                  [&] { export_color_octree(tree, colours, out / "map_color.ot"); });
    outputs.write("map.ply", [&] { export_ply(tree, colours, out / "map.ply"); });
    const Aabb& ws = config.scene.workspace;
    outputs.write("map_perspective.png, map_top.png", [&] {
      write_map_pictures(tree, colours, Eigen::AlignedBox3f(ws.min, ws.max), out);
    });
    report["nodes"] = tree.size();
    report["bytes"] = tree.memoryUsage();
    if (opt.no_ground_truth) {
      report["metrics"] = compute_map_statistics(tree, ws, p_occ).to_json();
    } else {
      // Raw coverage and, beside it, the coverage of the voxels some pose inside
      // planner.bounds sees (cached per scene and configuration).
      const MissionGroundTruth& gt = *ground_truth;
      report["metrics"] = compute_map_metrics(tree, ws, gt.surface, gt.observable, p_occ).to_json();
      report["fusion_versus_frames"] =
          compare_fusion_with_frames(frame_votes, tree, gt.surface, p_occ).to_json();
      if (track) {
        track->finish(tree);
        outputs.write("coverage.csv",
                      [&] { write_file_atomically(out / "coverage.csv", track->csv()); });
        outputs.write("uncovered_observable.csv", [&] {
          write_file_atomically(out / "uncovered_observable.csv", track->uncovered_csv(tree));
        });
      }
    }
  });
  if (!outputs.failures().empty()) report["outputs_failed"] = outputs.failures();
  outputs.write("map_report.json",
                [&] { write_file_atomically(out / "map_report.json", report.dump(2) + "\n"); });
  outputs.finish();
}

// The run's summary in the log: frames, occupied voxels and, with the ground truth, coverage
// and class accuracy beside the segmentation's own.
void log_map_summary(const nlohmann::json& report, const pipeline::PipelineResult& result,
                     const fs::path& out, const ScoringSegmenter& scores) {
  const pipeline::FrameCounts& counts = result.counts;
  const ConfusionMatrix& pixels_all = scores.all_pixels();
  const ConfusionMatrix& pixels_returned = scores.pixels_with_return();
  const auto& m = report["metrics"];
  spdlog::info(
      "fused {} of {} frames in {:.2f} s ({}); {} occupied voxels; wrote map.ot, map_color.ot, "
      "map.ply, map_perspective.png, map_top.png, map_report.json to {}",
      counts.completed, report["frames"].get<std::uint64_t>(),
      std::chrono::duration<double>(result.wall).count(), result.check.description,
      m["occupied"].get<std::uint64_t>(), out.string());
  if (m.contains("coverage") && m["coverage"].is_number()) {
    spdlog::info(
        "ground-truth surface coverage {:.3f}, class accuracy of the mapped voxels {:.4f} "
        "(per-pixel accuracy of the segmentation {:.4f}, {:.4f} on pixels with a return)",
        m["coverage"].get<double>(),
        m["class_accuracy"].is_number() ? m["class_accuracy"].get<double>() : 0.0,
        pixels_all.overall_accuracy(), pixels_returned.overall_accuracy());
    if (m.contains("coverage_observable_total") && m["coverage_observable_total"].is_number()) {
      spdlog::info("coverage of the observable surface {:.3f} ({} voxels some allowed pose sees)",
                   m["coverage_observable_total"].get<double>(),
                   m["observable_voxels"].get<std::uint64_t>());
    }
    const auto& f = report["fusion_versus_frames"];
    if (f["fused_accuracy"].is_number()) {
      spdlog::info(
          "on the {} mapped surface voxels a frame classified: one frame's class right {:.4f} "
          "(mean per voxel), majority of the frames {:.4f}, fused {:.4f}",
          f["voxels"].get<std::uint64_t>(), f["single_frame_accuracy"].get<double>(),
          f["majority_vote_accuracy"].get<double>(), f["fused_accuracy"].get<double>());
    }
  }
}

// Runs the pipeline over `source`, a StopWatcher turning a signal into a clean finish. A
// stage that fails leaves the map fused before the failure in `out`, then rethrows.
pipeline::PipelineResult fuse_frames(pipeline::StagedPipeline& pipeline,
                                     pipeline::FrameSource& source, const StopSignal& stop,
                                     bool threaded, const fs::path& out) {
  StopWatcher watcher(pipeline, stop, source.size());
  try {
    return threaded ? pipeline.run(source) : pipeline.run_sequential(source);
  } catch (...) {
    save_map_after_failure(pipeline.map(), out);
    throw;
  }
}

void run_map(const GlobalOptions& global, const MapOptions& opt) {
  // First, so a signal during the setup is a clean stop too, not the default kill.
  const StopSignal stop;
  const AppConfig config = load_app_config(global.config_file, global.assignments);
  check_map_options(opt);
  const SegmentationConfig seg_config = map_segmentation(config, opt);
  MapSource m = open_map_source(config, opt, seg_config);
  std::unique_ptr<pipeline::FrameSource>& source = m.source;
  // The ground truth, before the run when a waypoint flight measures its coverage along the
  // way (coverage.csv).
  std::optional<MissionGroundTruth> ground_truth;
  if (!opt.no_ground_truth) ground_truth = load_mission_ground_truth(mission_config(config));
  const double p_occ = config.mapping.occupied_threshold;
  std::optional<CoverageTrack> track;
  if (m.flown && ground_truth) track.emplace(config.classes, *ground_truth, p_occ, *m.flown);

  const pipeline::MappingChainConfig chain{config.classes, seg_config, config.projection,
                                           config.mapping, opt.seed};
  pipeline::MappingComponents components =
      pipeline::MappingComponents::make(chain, source->camera());
  // Per-pixel scores of the segmentation where labels exist: over all pixels, and over the
  // pixels with a depth return (the ones that reach the map), to set beside the map's own
  // class accuracy. The pipeline owns the scorer; this pointer observes it for the report.
  auto scoring = std::make_unique<ScoringSegmenter>(std::move(components.segmenter));
  const ScoringSegmenter* scores = scoring.get();
  components.segmenter = std::move(scoring);
  pipeline::StagedPipeline pipeline(config.pipeline, std::move(components));
  // Each frame's own class for each voxel it updated, to set beside the fused map's on the
  // same voxels (fusion_versus_frames in the report). The listener runs in the fusion
  // thread; the tally is read after the run has joined it.
  FrameVoteTally frame_votes(static_cast<int>(config.classes.size()));
  // The coverage rows are measured here too: the listener runs after the write lock is
  // released, in the only thread that writes the map, so the map it reads is this frame's.
  if (!opt.no_ground_truth) {
    pipeline.set_fusion_listener([&frame_votes, &pipeline, &track](
                                     const Frame& frame, std::span<const VoxelUpdate> updates) {
      frame_votes.add_frame(updates, pipeline.fuser().last_applied_class_rows());
      if (!track) return;
      if (!track->wants(frame.id)) {
        track->count_frame();
        return;
      }
      pipeline.map().read([&](const SemanticOcTree& tree) { track->after_frame(frame.id, tree); });
    });
  }

  const fs::path out(opt.out_dir);
  prepare_output_directory(out);
  const bool threaded = opt.mode == "threaded";
  spdlog::info("fusing {} frames ({} pipeline, {} pacing, {} mode, {} m voxels, {} segmentation)",
               source->size() ? std::to_string(*source->size()) : std::string("?"), opt.mode,
               m.pacing, to_string(config.mapping.mode), config.mapping.resolution, scores->name());
  const pipeline::PipelineResult result = fuse_frames(pipeline, *source, stop, threaded, out);
  const pipeline::FrameCounts& counts = result.counts;
  if (result.stopped) {
    spdlog::warn("stopped: writing the map of the {} frames fused so far", counts.completed);
  }

  nlohmann::json report = map_run_report(config, opt, seg_config, m, pipeline, result, *scores);
  write_map_outputs(config, opt, out, pipeline, ground_truth, frame_votes, track, report);
  if (!result.check.balanced) {
    throw Error("frame accounting unbalanced (the outputs in " + out.string() +
                " were written): " + result.check.description);
  }
  log_map_summary(report, result, out, *scores);
}

}  // namespace

void add_map_command(CLI::App& app, const GlobalOptions& global) {
  auto opt = std::make_shared<MapOptions>();
  CLI::App* cmd = app.add_subcommand(
      "map",
      "Fuse a recorded TUM sequence (--sequence; open loop, mapping only) or a simulated flight "
      "along waypoints (--waypoints) into the semantic octree on the staged pipeline's stage "
      "threads; write map.ot, map_color.ot (octovis), map.ply (MeshLab, CloudCompare), "
      "map_perspective.png, map_top.png and map_report.json (with the frame accounting); a "
      "--waypoints flight also writes coverage.csv (coverage after each waypoint, against the "
      "path length) and uncovered_observable.csv (the observable voxels it missed). "
      "Ctrl-C stops and writes the map fused so far");
  cmd->add_option("--sequence", opt->sequence, "Recorded sequence directory (with labels/)");
  cmd->add_option("--waypoints", opt->waypoints, "Waypoint file to fly in the simulator");
  cmd->add_option("--out", opt->out_dir, "Output directory")->required();
  cmd->add_option("--mode", opt->mode,
                  "threaded (capture, segmentation, projection, fusion threads joined by the "
                  "pipeline.edges queues) or sequential (the same stages in order on one "
                  "thread); with policy block on every edge (the default) both build the same "
                  "map")
      ->capture_default_str();
  cmd->add_option("--pacing", opt->pacing,
                  "--sequence only: fast (each frame as soon as the pipeline takes it, the "
                  "default) or stamps (each frame at its recorded stamp, in real time)");
  cmd->add_option("--rate", opt->rate,
                  "--pacing stamps only: replay speed, a multiplier of real time in [0.001, 1000] "
                  "(2 = twice as fast as recorded; default 1)");
  cmd->add_option("--seed", opt->seed,
                  "Seed of the simulated depth noise and of the oracle's confusion")
      ->capture_default_str();
  cmd->add_option("--confidence", opt->confidence,
                  "Oracle backend: probability given to the labelled class (default: "
                  "segmentation.oracle.confidence)");
  cmd->add_flag("--no-ground-truth", opt->no_ground_truth,
                "Skip the coverage and class accuracy against the scene's surfaces");
  cmd->callback([&global, opt] { run_map(global, *opt); });
}

}  // namespace semex::app
