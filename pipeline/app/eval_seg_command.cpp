#include "pipeline/app/eval_seg_command.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <sstream>

#include "pipeline/app/dataset_command.hpp"
#include "pipeline/app/global_options.hpp"
#include "pipeline/app/output_set.hpp"
#include "pipeline/app_config.hpp"
#include "semex/core/atomic_file.hpp"
#include "semex/core/json_number.hpp"
#include "semex/core/sample_statistics.hpp"
#include "semex/io/image_file.hpp"
#include "semex/segmentation/calibration.hpp"
#include "semex/segmentation/confusion_matrix.hpp"
#include "semex/sim/segmentation_dataset.hpp"

namespace semex::app {
namespace {

struct EvalOptions {
  std::string split = "val";
  int count = 200;
  std::string out_dir = "out/eval_seg";
  std::string data_dir;  // read this dataset instead of rendering
  std::uint64_t seed = 0;
  std::string scene_file;
  int examples = 6;
};

// The paper's Table II (BiSeNet on its validation and test sets).
nlohmann::json paper_table() {
  return {{"val", {{"overall_acc", 0.944}, {"mean_acc", 0.959}, {"miou", 0.922}}},
          {"test", {{"overall_acc", 0.977}, {"mean_acc", 0.965}, {"miou", 0.930}}}};
}

// Row-normalised confusion matrix as a picture: one cell per (truth, prediction), darker =
// larger share of the truth's pixels, with the percentage written in each cell.
cv::Mat confusion_picture(const ConfusionMatrix& m, const ClassSet& classes) {
  const int k = m.num_classes(), cell = 90, margin = 120;
  cv::Mat img(margin + k * cell + 10, margin + k * cell + 10, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int t = 0; t < k; ++t) {
    std::uint64_t row = 0;
    for (int p = 0; p < k; ++p) row += m.at(t, p);
    for (int p = 0; p < k; ++p) {
      const double share = row ? static_cast<double>(m.at(t, p)) / row : 0.0;
      const int shade = static_cast<int>(std::lround(255.0 * (1.0 - share)));
      const cv::Rect r(margin + p * cell, margin + t * cell, cell, cell);
      cv::rectangle(img, r, cv::Scalar(255, shade, shade), cv::FILLED);
      cv::rectangle(img, r, cv::Scalar(160, 160, 160), 1);
      char text[16];
      std::snprintf(text, sizeof text, "%.1f%%", 100.0 * share);
      cv::putText(img, text, {r.x + 12, r.y + cell / 2 + 6}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
                  share > 0.5 ? cv::Scalar(255, 255, 255) : cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    }
    const std::string name = classes.at(t).name.substr(0, 11);
    cv::putText(img, name, {4, margin + t * cell + cell / 2 + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    cv::putText(img, name, {margin + t * cell + 4, margin - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  cv::putText(img, "truth \\ prediction", {4, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  return img;
}

// The probabilities' reliability (semex/segmentation/calibration.hpp): ECE, NLL, Brier score
// and the reliability diagram's bins (confidence range, pixels, mean confidence, accuracy).
nlohmann::json calibration_json(const CalibrationStats& c) {
  nlohmann::json bins = nlohmann::json::array();
  for (const auto& b : c.bins()) {
    bins.push_back({{"lower", b.lower},
                    {"upper", b.upper},
                    {"pixels", b.pixels},
                    {"mean_confidence", number_or_null<nlohmann::json>(b.mean_confidence)},
                    {"accuracy", number_or_null<nlohmann::json>(b.accuracy)}});
  }
  return {{"pixels", c.pixels()},
          {"ece", number_or_null<nlohmann::json>(c.expected_calibration_error())},
          {"nll", number_or_null<nlohmann::json>(c.mean_nll())},
          {"brier", number_or_null<nlohmann::json>(c.brier_score())},
          {"bins", bins}};
}

std::string reliability_csv(const CalibrationStats& c) {
  std::string csv = "lower,upper,pixels,mean_confidence,accuracy\n";
  for (const auto& b : c.bins()) {
    csv += b.pixels ? fmt::format("{:.4f},{:.4f},{},{:.6f},{:.6f}\n", b.lower, b.upper, b.pixels,
                                  b.mean_confidence, b.accuracy)
                    : fmt::format("{:.4f},{:.4f},0,,\n", b.lower, b.upper);
  }
  return csv;
}

void run_eval(const GlobalOptions& global, const EvalOptions& opt) {
  if (opt.count <= 0) throw UsageError("--count must be positive");
  const AppConfig config = load_app_config(global.config_file, global.assignments);
  const int K = config.classes.size();
  auto segmenter = make_segmenter(config.segmentation, config.classes, opt.seed);

  std::optional<SegmentationDataset> dataset;
  std::optional<DatasetSampler> sampler;
  int count = opt.count;
  std::string source;
  if (!opt.data_dir.empty()) {
    dataset.emplace(opt.data_dir);
    if (dataset->info().count == 0) throw IoError(opt.data_dir, "the set holds no samples");
    count = std::min(count, dataset->info().count);
    std::vector<std::string> names;
    for (const auto& c : config.classes.all()) names.push_back(c.name);
    if (dataset->info().class_names != names) {
      throw IoError(opt.data_dir, "dataset classes differ from the configured classes");
    }
    source = opt.data_dir;
  } else {
    DatasetSplit split;
    try {
      split = parse_dataset_split(opt.split);
    } catch (const Error& e) {
      throw UsageError(std::string("--split: ") + e.what());
    }
    sampler.emplace(
        make_dataset_sampler(config, global.config_file, split, opt.seed, opt.scene_file));
    source = dataset_scene_file(global.config_file, split, opt.scene_file).string();
  }
  const std::filesystem::path out(opt.out_dir);
  create_output_directory(out);

  ConfusionMatrix confusion(K);
  CalibrationStats calibration(K);
  std::vector<double> ms;
  std::size_t rejected = 0;
  for (int i = 0; i < count; ++i) {
    Frame frame;
    frame.id = static_cast<std::uint64_t>(i);
    if (dataset) {
      dataset->read(i, frame.bgr, frame.labels);
    } else {
      DatasetSample s = sampler->render(i);
      frame.bgr = std::move(s.bgr);
      frame.labels = std::move(s.labels);
    }
    const auto t0 = std::chrono::steady_clock::now();
    const SegmentationResult r = segmenter->segment(frame);
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    if (!r.ok()) {
      spdlog::warn("sample {}: {}", i, r.detail);
      ++rejected;
      continue;
    }
    const cv::Mat predicted = argmax_labels(frame.class_probs);
    confusion.add(frame.labels, predicted);
    calibration.add(frame.class_probs, frame.labels);
    if (i < opt.examples) {
      cv::Mat row;
      cv::hconcat(std::vector<cv::Mat>{frame.bgr, config.classes.colourise(frame.labels),
                                       config.classes.colourise(predicted)},
                  row);
      std::filesystem::create_directories(out / "examples");
      write_png_atomically(out / "examples" / fmt::format("{:03d}.png", i), row);
    }
    if ((i + 1) % 50 == 0) {
      spdlog::info("eval-seg: {}/{} images, pixel accuracy so far {:.4f}", i + 1, count,
                   confusion.overall_accuracy());
    }
  }
  nlohmann::json j;
  const std::string split_name = dataset ? dataset->info().split : opt.split;
  j["split"] = split_name;
  j["source"] = source;
  j["count"] = count;
  j["rejected"] = rejected;
  j["backend"] = config.segmentation.backend;
  if (config.segmentation.backend == "onnx") j["model"] = config.segmentation.onnx.model;
  j["overall_acc"] = number_or_null<nlohmann::json>(confusion.overall_accuracy());
  j["mean_acc"] = number_or_null<nlohmann::json>(confusion.mean_accuracy());
  j["miou"] = number_or_null<nlohmann::json>(confusion.mean_iou());
  nlohmann::json per_class = nlohmann::json::object();
  std::vector<std::vector<std::uint64_t>> matrix(K, std::vector<std::uint64_t>(K));
  std::ostringstream csv;
  csv << "truth\\predicted";
  for (int k = 0; k < K; ++k) csv << "," << config.classes.at(k).name;
  csv << "\n";
  for (int t = 0; t < K; ++t) {
    per_class[config.classes.at(t).name] = number_or_null<nlohmann::json>(confusion.iou(t));
    csv << config.classes.at(t).name;
    for (int p = 0; p < K; ++p) {
      matrix[t][p] = confusion.at(t, p);
      csv << "," << confusion.at(t, p);
    }
    csv << "\n";
  }
  j["per_class_iou"] = per_class;
  j["calibration"] = calibration_json(calibration);
  j["confusion"] = matrix;
  j["segment_median_ms"] = number_or_null<nlohmann::json>(median_of(ms));
  j["paper_table_ii"] = paper_table();
  write_file_atomically(out / "seg_eval.json", j.dump(2) + "\n");
  write_file_atomically(out / "confusion.csv", csv.str());
  write_file_atomically(out / "reliability.csv", reliability_csv(calibration));
  write_png_atomically(out / "confusion.png", confusion_picture(confusion, config.classes));
  std::string ious;
  for (int k = 0; k < K; ++k) {
    ious += fmt::format("{}{} {:.3f}", k ? ", " : "", config.classes.at(k).name, confusion.iou(k));
  }
  spdlog::info(
      "eval-seg {} ({} images, {}): overall acc {:.4f}, mean acc {:.4f}, mIoU {:.4f} ({}); "
      "calibration: ECE {:.4f}, NLL {:.4f}, Brier {:.4f}; wrote seg_eval.json, confusion.csv, "
      "confusion.png, reliability.csv to {}",
      split_name, count, config.segmentation.backend, confusion.overall_accuracy(),
      confusion.mean_accuracy(), confusion.mean_iou(), ious,
      calibration.expected_calibration_error(), calibration.mean_nll(), calibration.brier_score(),
      out.string());
}

}  // namespace

void add_eval_seg_command(CLI::App& app, const GlobalOptions& global) {
  auto opt = std::make_shared<EvalOptions>();
  CLI::App* cmd = app.add_subcommand(
      "eval-seg",
      "Score the configured segmenter (segmentation.backend) on a split: overall and mean "
      "accuracy, mean IoU, per-class IoU, the confusion matrix and the probabilities' "
      "calibration (seg_eval.json, confusion.csv, confusion.png, reliability.csv, examples/)");
  cmd->add_option("--split", opt->split, "train, val or test (rendered)")->capture_default_str();
  cmd->add_option("--count", opt->count, "Number of images")->capture_default_str();
  cmd->add_option("--out", opt->out_dir, "Output directory")->capture_default_str();
  cmd->add_option("--data", opt->data_dir,
                  "Read a dataset written by `semex dataset` instead of rendering");
  cmd->add_option("--seed", opt->seed, "Base seed of the rendered split")->capture_default_str();
  cmd->add_option("--scene", opt->scene_file,
                  "Scene file to render (default: the configured scene for train and val, "
                  "scenes/shipyard_test.yaml for test)");
  cmd->add_option("--examples", opt->examples,
                  "Write the first N images as rgb | truth | prediction pictures")
      ->capture_default_str();
  cmd->callback([&global, opt] { run_eval(global, *opt); });
}

}  // namespace semex::app
