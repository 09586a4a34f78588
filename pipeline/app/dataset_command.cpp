#include "pipeline/app/dataset_command.hpp"

#include <spdlog/spdlog.h>

#include <chrono>

#include "pipeline/app/global_options.hpp"
#include "pipeline/app/output_set.hpp"
#include "pipeline/app/stop_signal.hpp"
#include "pipeline/app_config.hpp"
#include "semex/core/config/config_reader.hpp"
#include "semex/core/errors.hpp"
#include "semex/io/image_file.hpp"
#include "semex/sim/segmentation_dataset.hpp"

namespace semex::app {
namespace {

struct DatasetOptions {
  std::string out_dir;
  int count = 0;
  std::string split = "train";
  std::uint64_t seed = 0;
  std::string scene_file;
  int png = 0;  // also write the first N samples as PNG files for people
};

void run_dataset(const GlobalOptions& global, const DatasetOptions& opt) {
  if (opt.count <= 0) throw UsageError("--count must be positive");
  DatasetSplit split;
  try {
    split = parse_dataset_split(opt.split);
  } catch (const Error& e) {
    throw UsageError(std::string("--split: ") + e.what());
  }
  const AppConfig config = load_app_config(global.config_file, global.assignments);
  const DatasetSampler sampler =
      make_dataset_sampler(config, global.config_file, split, opt.seed, opt.scene_file);
  SegmentationDatasetInfo info;
  info.split = opt.split;
  info.scene = dataset_scene_file(global.config_file, split, opt.scene_file).string();
  info.seed = opt.seed;
  info.width = config.camera.width;
  info.height = config.camera.height;
  for (const auto& c : config.classes.all()) info.class_names.push_back(c.name);
  const std::filesystem::path out(opt.out_dir);
  create_output_directory(out);
  if (opt.png > 0) {
    std::error_code ec;
    std::filesystem::create_directories(out / "png", ec);
    if (ec) throw IoError(out / "png", "cannot create directory: " + ec.message());
  }
  SegmentationDatasetWriter writer(out, info);
  const StopSignal stop;
  const auto start = std::chrono::steady_clock::now();
  int rendered = 0;
  for (int i = 0; i < opt.count; ++i) {
    if (stop.requested()) {
      spdlog::warn("stop requested after {} of {} samples", i, opt.count);
      break;
    }
    const DatasetSample sample = sampler.render(i);
    writer.append(sample);
    rendered = i + 1;
    if (i < opt.png) {
      const std::string stem = fmt::format("{:06d}", i);
      write_png_atomically(out / "png" / (stem + "_rgb.png"), sample.bgr);
      write_png_atomically(out / "png" / (stem + "_labels.png"),
                           config.classes.colourise(sample.labels));
    }
    if ((i + 1) % 100 == 0 || i + 1 == opt.count) {
      const double s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      spdlog::info("dataset {}: {}/{} samples ({:.1f} s)", opt.split, i + 1, opt.count, s);
    }
  }
  if (rendered == 0) {
    // An empty set would replace whatever `out` held with nothing.
    spdlog::warn("no sample rendered: {} is left as it was", out.string());
    return;
  }
  // Stopped or not, the samples rendered are a valid set: sample i depends only on the seed
  // and i, so a later render with a larger --count extends it image for image.
  const SegmentationDatasetInfo& done = writer.finish();
  std::string fractions;
  std::uint64_t total = 0;
  for (auto n : done.class_pixels) total += n;
  for (std::size_t k = 0; k < done.class_pixels.size(); ++k) {
    fractions += fmt::format("{}{} {:.3f}", k ? ", " : "", done.class_names[k],
                             total ? static_cast<double>(done.class_pixels[k]) / total : 0.0);
  }
  spdlog::info("wrote {} {} samples of scene {} to {} (pixels: {})", done.count, opt.split,
               done.scene, out.string(), fractions);
}

}  // namespace

std::filesystem::path dataset_scene_file(const std::filesystem::path& config_file,
                                         DatasetSplit split,
                                         const std::filesystem::path& scene_file) {
  if (!scene_file.empty()) return scene_file;
  if (split != DatasetSplit::kTest) return config_file;
  return config_file.parent_path() / "scenes" / "shipyard_test.yaml";
}

DatasetSampler make_dataset_sampler(const AppConfig& config,
                                    const std::filesystem::path& config_file, DatasetSplit split,
                                    std::uint64_t seed, const std::filesystem::path& scene_file) {
  const bool randomize = split != DatasetSplit::kTest;
  if (randomize && scene_file.empty()) {
    return DatasetSampler(config.document, config.classes, config.camera, config.randomization,
                          true, split, seed);
  }
  const auto file = dataset_scene_file(config_file, split, scene_file);
  ConfigDocument doc = ConfigDocument::load(file);
  {
    // Keys beside `scene` fail here; the sampler loads (and checks) the scene itself, once,
    // before any rendering.
    const ConfigReader root = doc.reader();
    root.skip("scene");
    root.finish();
  }
  return DatasetSampler(std::move(doc), config.classes, config.camera, config.randomization,
                        randomize, split, seed);
}

void add_dataset_command(CLI::App& app, const GlobalOptions& global) {
  auto opt = std::make_shared<DatasetOptions>();
  CLI::App* cmd = app.add_subcommand(
      "dataset",
      "Render a segmentation dataset split (BGR + labels from random poses, domain-randomised "
      "for train and val; the separate test scene, as written, for test) into DIR: dataset.json, "
      "rgb.u8, labels.u8");
  cmd->add_option("--out", opt->out_dir, "Output directory")->required();
  cmd->add_option("--count", opt->count, "Number of samples")->required();
  cmd->add_option("--split", opt->split, "train, val or test")->capture_default_str();
  cmd->add_option("--seed", opt->seed, "Base seed (with the split, decides every sample)")
      ->capture_default_str();
  cmd->add_option("--scene", opt->scene_file,
                  "Scene file to render (a `scene` map, as config/scenes/*.yaml; default: the "
                  "configured scene for train and val, scenes/shipyard_test.yaml beside the root "
                  "config for test). Train and val randomise it; test renders it as written");
  cmd->add_option("--png", opt->png, "Also write the first N samples as PNG files under png/")
      ->capture_default_str();
  cmd->callback([&global, opt] { run_dataset(global, *opt); });
}

}  // namespace semex::app
