// semex_bench_seg: runs the configured ONNX segmentation network (OpenCV DNN, backend OPENCV,
// target CPU) on 512 x 288 frames rendered along the benchmarks' fixed loop around the
// vessel, and prints one JSON object: median and p95 ms per frame of the network alone
// (`median_ms`, `p95_ms`) and of the whole segment() call with the probability planes
// (`segment_median_ms`), with the pixel accuracy against the rendered labels.
//
//   ./build/profiling/semex_bench_seg [--frames 100] [--threads 2] [--model FILE] [--config FILE]

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>
#include <vector>

#include "bench_support.hpp"
#include "pipeline/app/app_config.hpp"
#include "semex/core/errors.hpp"
#include "semex/segmentation/confusion_matrix.hpp"
#include "semex/segmentation/onnx_segmenter.hpp"
#include "semex/sim/renderer.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Segmentation benchmark: ms per 512 x 288 frame of the ONNX network"};
  int frames = 100, warmup = 5, threads = 2;
  std::string model;
  std::string config_file = semex::app::default_config_path().string();
  app.add_option("--frames", frames, "Timed frames")->check(CLI::PositiveNumber);
  app.add_option("--warmup", warmup, "Untimed frames first")->check(CLI::NonNegativeNumber);
  app.add_option("--threads", threads, "OpenCV threads")->check(CLI::PositiveNumber);
  app.add_option("--model", model, "ONNX model (default: segmentation.onnx.model)");
  app.add_option("--config", config_file, "Root configuration file");
  CLI11_PARSE(app, argc, argv);

  try {
    const auto config = semex::app::load_app_config(config_file, {});
    semex::OnnxConfig onnx = config.segmentation.onnx;
    if (!model.empty()) onnx.model = model;
    onnx.threads = threads;
    semex::OnnxSegmenter segmenter(onnx, config.classes);
    semex::CameraConfig camera = config.camera;
    camera.width = segmenter.input_width();
    camera.height = segmenter.input_height();
    const semex::Renderer renderer(config.scene, camera, config.sky_class);

    std::vector<double> net_ms, segment_ms;
    semex::ConfusionMatrix confusion(config.classes.size());
    for (int i = 0; i < warmup + frames; ++i) {
      semex::Frame frame;
      frame.id = static_cast<std::uint64_t>(i);
      renderer.render_frame(semex::bench::loop_pose(config.scene.workspace, i, warmup + frames), 1,
                            frame);
      const auto t0 = std::chrono::steady_clock::now();
      const std::vector<cv::Mat> planes = segmenter.infer(frame.bgr);
      const auto t1 = std::chrono::steady_clock::now();
      const semex::SegmentationResult result = segmenter.segment(frame);
      const auto t2 = std::chrono::steady_clock::now();
      if (!result.ok()) throw semex::Error("segment() rejected a rendered frame: " + result.detail);
      if (i < warmup) continue;
      net_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      segment_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
      confusion.add(frame.labels, semex::argmax_labels(planes));
    }
    std::sort(net_ms.begin(), net_ms.end());
    std::sort(segment_ms.begin(), segment_ms.end());
    nlohmann::json out;
    out["benchmark"] = "segmentation";
    out["model"] = onnx.model;
    out["width"] = segmenter.input_width();
    out["height"] = segmenter.input_height();
    out["threads"] = threads;
    out["frames"] = frames;
    out["median_ms"] = semex::bench::percentile(net_ms, 0.5);
    out["p95_ms"] = semex::bench::percentile(net_ms, 0.95);
    out["segment_median_ms"] = semex::bench::percentile(segment_ms, 0.5);
    out["segment_p95_ms"] = semex::bench::percentile(segment_ms, 0.95);
    out["pixel_accuracy"] = confusion.overall_accuracy();
    out["miou"] = confusion.mean_iou();
    std::cout << out.dump(2) << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "semex_bench_seg: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
