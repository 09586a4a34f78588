// semex_bench_seg: runs the configured ONNX segmentation network (OpenCV DNN, backend OPENCV,
// target CPU) on 512 x 288 frames rendered along the benchmarks' fixed loop around the
// vessel, and prints one JSON object: median and p95 ms per frame of the network alone
// (`median_ms`, `p95_ms`) and of the whole segment() call with the probability planes
// (`segment_median_ms`), with the pixel accuracy against the rendered labels.
//
// --baseline OTHER.onnx times a second network on the same frames, frame by frame in turn
// (which of the two goes first alternates): on these shared machines the speed drifts by up
// to 2x within an hour, and pairing the two on each frame cancels the drift. The JSON then
// also holds `baseline` (its figures), `ratio_of_medians`, `paired_ratio_median` (the median
// over frames of model / baseline time) and `max_probability_difference` between the two
// networks' outputs (zero up to float rounding when one is an exact rewrite of the other).
//
// --layers N adds OpenCV's per-layer profile of the model (cv::dnn::Net::getPerfProfile,
// the mean over the timed frames): `layers`, its N slowest layers with their type, mean ms and
// share of the layers' total, and `layer_types`, the mean ms per layer type.
//
//   ./build/profiling/semex_bench_seg [--frames 100] [--threads 2] [--model FILE]
//       [--baseline FILE] [--layers N] [--config FILE]

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "bench_support.hpp"
#include "pipeline/app_config.hpp"
#include "semex/core/errors.hpp"
#include "semex/core/sample_statistics.hpp"
#include "semex/segmentation/confusion_matrix.hpp"
#include "semex/segmentation/onnx_segmenter.hpp"
#include "semex/sim/renderer.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double ms_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// One network's timings and accuracy over the benchmark's frames.
struct Timed {
  Timed(const semex::OnnxConfig& onnx, const semex::ClassSet& classes)
      : segmenter(onnx, classes), confusion(classes.size()) {}
  semex::OnnxSegmenter segmenter;
  std::vector<double> net_ms, segment_ms;
  semex::ConfusionMatrix confusion;
  std::vector<cv::Mat> last_planes;
  std::vector<semex::LayerTime> layer_sums;  // summed over the timed frames (with --layers)
  bool profile_layers = false;

  void run(semex::Frame& frame, bool timed) {
    const auto t0 = Clock::now();
    last_planes = segmenter.infer(frame.bgr);
    const auto t1 = Clock::now();
    const semex::SegmentationResult result = segmenter.segment(frame);
    const auto t2 = Clock::now();
    if (!result.ok()) throw semex::Error("segment() rejected a rendered frame: " + result.detail);
    if (!timed) return;
    net_ms.push_back(ms_between(t0, t1));
    segment_ms.push_back(ms_between(t1, t2));
    confusion.add(frame.labels, semex::argmax_labels(last_planes));
    if (profile_layers) add_layer_times(segmenter.last_layer_times());
  }

  void add_layer_times(const std::vector<semex::LayerTime>& layers) {
    if (layer_sums.empty()) {
      layer_sums = layers;
      return;
    }
    if (layers.size() != layer_sums.size()) throw semex::Error("the network's layers changed");
    for (std::size_t i = 0; i < layers.size(); ++i) layer_sums[i].ms += layers[i].ms;
  }

  // The `slowest` slowest layers (mean ms over the timed frames) and the mean ms per type.
  [[nodiscard]] nlohmann::json layer_profile(std::size_t slowest) const {
    const double frames = static_cast<double>(net_ms.size());
    std::vector<semex::LayerTime> mean = layer_sums;
    double total = 0.0;
    std::map<std::string, double> per_type;
    for (auto& l : mean) {
      l.ms /= frames;
      total += l.ms;
      per_type[l.type] += l.ms;
    }
    std::sort(mean.begin(), mean.end(), [](const auto& a, const auto& b) { return a.ms > b.ms; });
    nlohmann::json layers = nlohmann::json::array();
    for (std::size_t i = 0; i < std::min(slowest, mean.size()); ++i) {
      layers.push_back({{"name", mean[i].name},
                        {"type", mean[i].type},
                        {"mean_ms", mean[i].ms},
                        {"share", total > 0.0 ? mean[i].ms / total : 0.0}});
    }
    nlohmann::json out;
    out["layers"] = layers;
    out["layer_types"] = per_type;
    out["layers_total_ms"] = total;
    out["layer_count"] = mean.size();
    return out;
  }

  [[nodiscard]] nlohmann::json figures() const {
    std::vector<double> net = net_ms, seg = segment_ms;
    std::sort(net.begin(), net.end());
    std::sort(seg.begin(), seg.end());
    nlohmann::json out;
    out["median_ms"] = semex::percentile_of_sorted(net, 0.5);
    out["p95_ms"] = semex::percentile_of_sorted(net, 0.95);
    out["segment_median_ms"] = semex::percentile_of_sorted(seg, 0.5);
    out["segment_p95_ms"] = semex::percentile_of_sorted(seg, 0.95);
    out["pixel_accuracy"] = confusion.overall_accuracy();
    out["miou"] = confusion.mean_iou();
    return out;
  }
};

double max_difference(const std::vector<cv::Mat>& a, const std::vector<cv::Mat>& b) {
  if (a.size() != b.size()) throw semex::Error("the two networks output different class counts");
  double worst = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k)
    worst = std::max(worst, cv::norm(a[k], b[k], cv::NORM_INF));
  return worst;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Segmentation benchmark: ms per 512 x 288 frame of the ONNX network"};
  int frames = 100, warmup = 5, threads = 2, layers = 0;
  std::string model, baseline;
  std::string config_file = semex::app::default_config_path().string();
  app.add_option("--frames", frames, "Timed frames")->check(CLI::PositiveNumber);
  app.add_option("--warmup", warmup, "Untimed frames first")->check(CLI::NonNegativeNumber);
  app.add_option("--threads", threads, "OpenCV threads")->check(CLI::PositiveNumber);
  app.add_option("--model", model, "ONNX model (default: segmentation.onnx.model)");
  app.add_option("--baseline", baseline,
                 "A second ONNX model timed on the same frames, in turn with the first");
  app.add_option("--layers", layers, "Also report OpenCV's profile of the N slowest layers")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--config", config_file, "Root configuration file");
  CLI11_PARSE(app, argc, argv);

  try {
    const auto config = semex::app::load_app_config(config_file, {});
    semex::OnnxConfig onnx = config.segmentation.onnx;
    if (!model.empty()) onnx.model = model;
    onnx.threads = threads;
    Timed subject(onnx, config.classes);
    subject.profile_layers = layers > 0;
    std::unique_ptr<Timed> other;
    if (!baseline.empty()) {
      semex::OnnxConfig base = onnx;
      base.model = baseline;
      other = std::make_unique<Timed>(base, config.classes);
      if (other->segmenter.input_width() != subject.segmenter.input_width() ||
          other->segmenter.input_height() != subject.segmenter.input_height()) {
        throw semex::Error("--baseline " + baseline + " takes another input size than " +
                           onnx.model);
      }
    }
    semex::CameraConfig camera = config.camera;
    camera.width = subject.segmenter.input_width();
    camera.height = subject.segmenter.input_height();
    const semex::Renderer renderer(config.scene, camera, config.sky_class);

    double max_diff = 0.0;
    std::vector<double> paired;
    semex::profiling::MachineLoadMeter load;
    for (int i = 0; i < warmup + frames; ++i) {
      semex::Frame frame;
      frame.id = static_cast<std::uint64_t>(i);
      renderer.render_frame(semex::bench::loop_pose(config.scene.workspace, i, warmup + frames), 1,
                            frame);
      const bool timed = i >= warmup;
      if (other && i % 2 == 1) other->run(frame, timed);
      subject.run(frame, timed);
      if (other && i % 2 == 0) other->run(frame, timed);
      if (other && timed) {
        max_diff = std::max(max_diff, max_difference(subject.last_planes, other->last_planes));
        paired.push_back(subject.net_ms.back() / other->net_ms.back());
      }
    }
    nlohmann::json out;
    out["benchmark"] = "segmentation";
    out["model"] = onnx.model;
    out["width"] = subject.segmenter.input_width();
    out["height"] = subject.segmenter.input_height();
    out["threads"] = threads;
    out["frames"] = frames;
    out.update(subject.figures());
    out["machine_load"] = semex::bench::machine_load_json(load);
    if (layers > 0) out.update(subject.layer_profile(static_cast<std::size_t>(layers)));
    if (other) {
      nlohmann::json b = other->figures();
      b["model"] = baseline;
      out["ratio_of_medians"] = out["median_ms"].get<double>() / b["median_ms"].get<double>();
      std::sort(paired.begin(), paired.end());
      out["paired_ratio_median"] = semex::percentile_of_sorted(paired, 0.5);
      out["paired_ratio_p25"] = semex::percentile_of_sorted(paired, 0.25);
      out["paired_ratio_p75"] = semex::percentile_of_sorted(paired, 0.75);
      out["max_probability_difference"] = max_diff;
      out["baseline"] = b;
    }
    std::cout << out.dump(2) << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "semex_bench_seg: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
