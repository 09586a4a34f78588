#include "pipeline/app/map_command.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "pipeline/app/app_config.hpp"
#include "pipeline/app/global_options.hpp"
#include "pipeline/app/json_number.hpp"
#include "pipeline/app/stop_signal.hpp"
#include "pipeline/app/waypoint_flight.hpp"
#include "semex/core/atomic_file.hpp"
#include "semex/core/errors.hpp"
#include "semex/io/tum_sequence_reader.hpp"
#include "semex/mapping/class_colours.hpp"
#include "semex/mapping/map_export.hpp"
#include "semex/mapping/map_fuser.hpp"
#include "semex/mapping/map_picture.hpp"
#include "semex/metrics/map_metrics.hpp"
#include "semex/metrics/map_statistics.hpp"
#include "semex/projection/cloud_projector.hpp"
#include "semex/segmentation/confusion_matrix.hpp"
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
};

// Frames one at a time, from a recorded sequence or rendered along a flight. next() returns
// nullptr at the end; a frame that cannot be read is logged and skipped (counted).
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  [[nodiscard]] virtual std::unique_ptr<Frame> next() = 0;
  [[nodiscard]] virtual std::size_t size() const = 0;
  [[nodiscard]] virtual PinholeCamera camera() const = 0;
  std::size_t unreadable = 0;
};

class SequenceSource : public FrameSource {
 public:
  SequenceSource(const std::string& dir, bool need_labels) : reader_(TumSequenceReader::open(dir)) {
    if (need_labels && !reader_.has_labels()) {
      throw IoError(dir,
                    "has no labels/: the oracle segmenter (segmentation.backend=oracle) fuses "
                    "ground-truth labels; use the network (backend onnx) for unlabelled data");
    }
  }
  std::unique_ptr<Frame> next() override {
    while (index_ < reader_.size()) {
      const std::size_t i = index_++;
      try {
        return reader_.read(i);
      } catch (const IoError& e) {
        spdlog::warn("skipping frame {}: {}", i, e.what());
        ++unreadable;
      }
    }
    return nullptr;
  }
  std::size_t size() const override { return reader_.size(); }
  PinholeCamera camera() const override { return reader_.camera(); }

 private:
  TumSequenceReader reader_;
  std::size_t index_ = 0;
};

class FlightSource : public FrameSource {
 public:
  FlightSource(const AppConfig& config, const std::string& waypoints, std::uint64_t seed)
      : renderer_(config.scene, config.camera, config.sky_class),
        flight_(fly_waypoint_file(config, waypoints)),
        seed_(seed) {}
  std::unique_ptr<Frame> next() override {
    if (index_ >= flight_.flight.poses.size()) return nullptr;
    const StampedPose& pose = flight_.flight.poses[index_];
    auto frame = std::make_unique<Frame>();
    frame->id = index_;
    frame->stamp = pose.stamp;
    renderer_.render_frame(pose.T_W_B, frame_noise_seed(seed_, index_), *frame);
    ++index_;
    return frame;
  }
  std::size_t size() const override { return flight_.flight.poses.size(); }
  PinholeCamera camera() const override { return renderer_.camera(); }

 private:
  Renderer renderer_;
  WaypointFlight flight_;
  std::uint64_t seed_;
  std::size_t index_ = 0;
};

void score_pixels(const Frame& frame, ConfusionMatrix& all, ConfusionMatrix& returned) {
  if (frame.labels.empty() || frame.labels.type() != CV_8UC1) return;
  const cv::Mat predicted = argmax_labels(frame.class_probs);
  if (predicted.size() != frame.labels.size()) return;
  all.add(frame.labels, predicted);
  if (frame.depth.type() == CV_32FC1 && frame.depth.size() == frame.labels.size()) {
    // NaN compares false, so it is not a return either.
    cv::Mat mask = frame.depth > 0.0f;
    returned.add(frame.labels, predicted, mask);
  }
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void run_map(const GlobalOptions& global, const MapOptions& opt) {
  const AppConfig config = load_app_config(global.config_file, global.assignments);
  if (opt.sequence.empty() == opt.waypoints.empty()) {
    throw UsageError("give exactly one of --sequence DIR or --waypoints FILE");
  }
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
  const auto segmenter = make_segmenter(seg_config, config.classes, opt.seed);
  std::unique_ptr<FrameSource> source;
  if (!opt.sequence.empty()) {
    source = std::make_unique<SequenceSource>(opt.sequence, seg_config.backend == "oracle");
  } else {
    source = std::make_unique<FlightSource>(config, opt.waypoints, opt.seed);
  }
  const int K = config.classes.size();
  const CloudProjector projector(config.projection, source->camera(), K);
  MapFuser fuser(config.mapping, K);
  auto tree = make_semantic_octree(config.mapping, K);
  const fs::path out(opt.out_dir);
  fs::create_directories(out);

  spdlog::info("fusing {} frames ({} mode, {} m voxels, {} segmentation)", source->size(),
               to_string(config.mapping.mode), config.mapping.resolution, segmenter->name());
  // Per-pixel scores of the segmentation where labels exist: over all pixels, and over the
  // pixels with a depth return (the ones that reach the map), to set beside the map's own
  // class accuracy.
  ConfusionMatrix pixels_all(K), pixels_returned(K);
  const StopSignal stop;
  std::size_t fused = 0;
  std::map<std::string, std::size_t> rejected;
  std::vector<double> fuse_ms;
  bool stopped = false;
  while (auto frame = source->next()) {
    if (stop.requested()) {
      spdlog::warn("stop requested: writing the map of the {} frames fused so far", fused);
      stopped = true;
      break;
    }
    const SegmentationResult seg = segmenter->segment(*frame);
    if (!seg.ok()) {
      spdlog::warn("rejected {}", seg.detail);
      ++rejected[std::string(to_string(seg.reason))];
      continue;
    }
    score_pixels(*frame, pixels_all, pixels_returned);
    const ProjectionResult projected = projector.project(*frame);
    if (!projected.ok()) {
      spdlog::warn("rejected {}", projected.detail);
      ++rejected[std::string(to_string(projected.reason))];
      continue;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const FusionResult fusion = fuser.fuse(projected.cloud, *tree);
    fuse_ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    if (!fusion.ok()) {
      spdlog::warn("rejected {}", fusion.detail);
      ++rejected[std::string(to_string(fusion.reason))];
      continue;
    }
    ++fused;
    if (fused % 50 == 0) spdlog::info("fused {} / {} frames", fused, source->size());
  }

  // Everything below writes atomically (temp file + rename), so an interrupted run never
  // leaves a half-written map.
  tree->save(out / "map.ot");
  const ClassColours colours = class_colours(config.classes);
  export_color_octree(*tree, colours, out / "map_color.ot");
  export_ply(*tree, colours, out / "map.ply");
  const Aabb& ws = config.scene.workspace;
  write_map_pictures(*tree, colours, Eigen::AlignedBox3f(ws.min, ws.max), out);

  nlohmann::json report;
  report["frames"] = source->size();
  report["fused"] = fused;
  report["unreadable"] = source->unreadable;
  report["rejected"] = rejected;
  report["stopped"] = stopped;
  report["fusion_mode"] = to_string(config.mapping.mode);
  report["resolution"] = config.mapping.resolution;
  report["fuse_median_ms"] = median(fuse_ms);
  report["segmentation"] = {
      {"backend", seg_config.backend},
      {"pixel_accuracy", number_or_null(pixels_all.overall_accuracy())},
      {"pixel_accuracy_with_return", number_or_null(pixels_returned.overall_accuracy())},
      {"pixel_miou", number_or_null(pixels_all.mean_iou())}};
  report["nodes"] = tree->size();
  report["bytes"] = tree->memoryUsage();
  const double p_occ = config.mapping.occupied_threshold;
  if (opt.no_ground_truth) {
    report["metrics"] = compute_map_statistics(*tree, ws, p_occ).to_json();
  } else {
    const GroundTruthSurface gt = compute_surface_voxels(config.scene, config.mapping.resolution);
    report["metrics"] = compute_map_metrics(*tree, ws, gt, p_occ).to_json();
  }
  write_file_atomically(out / "map_report.json", report.dump(2) + "\n");
  const auto& m = report["metrics"];
  spdlog::info(
      "fused {} of {} frames; {} occupied voxels; wrote map.ot, map_color.ot, map.ply, "
      "map_perspective.png, map_top.png, map_report.json to {}",
      fused, source->size(), m["occupied"].get<std::uint64_t>(), out.string());
  if (m.contains("coverage") && m["coverage"].is_number()) {
    spdlog::info(
        "ground-truth surface coverage {:.3f}, class accuracy of the mapped voxels {:.4f} "
        "(per-pixel accuracy of the segmentation {:.4f}, {:.4f} on pixels with a return)",
        m["coverage"].get<double>(),
        m["class_accuracy"].is_number() ? m["class_accuracy"].get<double>() : 0.0,
        pixels_all.overall_accuracy(), pixels_returned.overall_accuracy());
  }
}

}  // namespace

void add_map_command(CLI::App& app, const GlobalOptions& global) {
  auto opt = std::make_shared<MapOptions>();
  CLI::App* cmd = app.add_subcommand(
      "map",
      "Fuse a recorded TUM sequence (--sequence) or a simulated flight along waypoints "
      "(--waypoints) into the semantic octree; write map.ot, map_color.ot (octovis), map.ply "
      "(MeshLab, CloudCompare), map_perspective.png, map_top.png and map_report.json");
  cmd->add_option("--sequence", opt->sequence, "Recorded sequence directory (with labels/)");
  cmd->add_option("--waypoints", opt->waypoints, "Waypoint file to fly in the simulator");
  cmd->add_option("--out", opt->out_dir, "Output directory")->required();
  cmd->add_option("--seed", opt->seed, "Seed of the simulated depth noise")->capture_default_str();
  cmd->add_option("--confidence", opt->confidence,
                  "Oracle backend: probability given to the labelled class (default: "
                  "segmentation.oracle.confidence)");
  cmd->add_flag("--no-ground-truth", opt->no_ground_truth,
                "Skip the coverage and class accuracy against the scene's surfaces");
  cmd->callback([&global, opt] { run_map(global, *opt); });
}

}  // namespace semex::app
