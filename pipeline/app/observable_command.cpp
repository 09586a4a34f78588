#include "pipeline/app/observable_command.hpp"

#include <spdlog/spdlog.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "pipeline/app/global_options.hpp"
#include "pipeline/app/output_set.hpp"
#include "pipeline/app_config.hpp"
#include "semex/core/atomic_file.hpp"
#include "semex/core/config/config_reader.hpp"
#include "semex/core/json_number.hpp"
#include "semex/metrics/observability_config.hpp"
#include "semex/sim/observable_surface.hpp"
#include "semex/sim/scene_loader.hpp"

namespace semex::app {
namespace {

struct ObservableOptions {
  std::string out_dir = "out/observable";
  std::string scene_file;
};

nlohmann::json vec_json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

void run_observable(const GlobalOptions& global, const ObservableOptions& opt) {
  const AppConfig config = load_app_config(global.config_file, global.assignments);
  Scene scene = config.scene;
  Eigen::Vector3d bounds_min = config.planner.bounds_min;
  Eigen::Vector3d bounds_max = config.planner.bounds_max;
  if (!opt.scene_file.empty()) {
    // Another scene file (a training dock): its own workspace sets the bounds, as
    // config/planner.yaml's are set for the default dock: 0.5 m clear of the walls and of
    // the top, 1 m above the floor.
    const ConfigDocument doc = ConfigDocument::load(opt.scene_file);
    const ConfigReader root = doc.reader();
    scene = load_scene(root, config.classes);
    root.finish();
    const Eigen::Vector3d lo = scene.workspace.min.cast<double>();
    const Eigen::Vector3d hi = scene.workspace.max.cast<double>();
    bounds_min = lo + Eigen::Vector3d(0.5, 0.5, 1.0);
    bounds_max = hi - Eigen::Vector3d(0.5, 0.5, 0.5);
  }
  const double res = config.mapping.resolution;
  const ObservabilityParams params = make_observability_params(
      config.observability, config.camera, config.vehicle.body_half_extents,
      config.planner.safety_margin, bounds_min, bounds_max, res);
  const ObservableLoad load = load_or_compute_observable_surface(
      scene, res, params, config.observability.cache_directory());

  const int k = config.classes.size();
  const auto all = load.result.surface.count_per_class(k);
  const auto seen = load.result.observable_per_class(k);
  nlohmann::json classes = nlohmann::json::object();
  for (const SemanticClass& c : config.classes.all()) {
    const auto i = static_cast<std::size_t>(c.id);
    classes[c.name] = {{"surface_voxels", all[i]},
                       {"observable_voxels", seen[i]},
                       {"observable_fraction",
                        number_or_null<nlohmann::json>(all[i] > 0 ? static_cast<double>(seen[i]) /
                                                                        static_cast<double>(all[i])
                                                                  : std::nan(""))}};
  }
  const std::size_t total = load.result.surface.voxels.size();
  const std::size_t total_seen = load.result.observable_count();
  nlohmann::json report{
      {"scene", scene.name},
      {"scene_file", opt.scene_file.empty() ? global.config_file : opt.scene_file},
      {"resolution", res},
      {"bounds", {{"min", vec_json(bounds_min)}, {"max", vec_json(bounds_max)}}},
      {"max_range", params.max_range},
      {"min_incidence_deg", params.min_incidence_deg},
      {"pose_spacing", params.pose_spacing},
      {"samples_per_face", params.samples_per_face},
      {"cache_file", load.file.string()},
      {"from_cache", load.from_cache},
      {"compute_s", load.compute_s},
      {"surface_voxels", total},
      {"observable_voxels", total_seen},
      {"observable_fraction",
       number_or_null<nlohmann::json>(total > 0 ? static_cast<double>(total_seen) /
                                                      static_cast<double>(total)
                                                : std::nan(""))},
      {"classes", classes}};
  const std::filesystem::path out(opt.out_dir);
  create_output_directory(out);
  write_file_atomically(out / "observable.json", report.dump(2) + "\n");
  spdlog::info("scene '{}': {} of {} surface voxels observable ({}; {:.1f} s); wrote {}",
               scene.name, total_seen, total, load.from_cache ? "from the cache" : "computed",
               load.compute_s, (out / "observable.json").string());
  for (const SemanticClass& c : config.classes.all()) {
    const auto i = static_cast<std::size_t>(c.id);
    if (all[i] == 0) continue;
    spdlog::info("  {:12s} {:7d} of {:7d} ({:.3f})", c.name, seen[i], all[i],
                 static_cast<double>(seen[i]) / static_cast<double>(all[i]));
  }
}

}  // namespace

void add_observable_command(CLI::App& app, const GlobalOptions& global) {
  auto opt = std::make_shared<ObservableOptions>();
  CLI::App* cmd = app.add_subcommand(
      "observable",
      "Which ground-truth surface voxels some pose inside planner.bounds sees (box free, in the "
      "camera's view at some yaw, within the occupied-marking range, line of sight, incidence "
      ">= metrics.observable.min_incidence_deg): observable.json with per-class counts and "
      "fractions. Cached per scene and configuration");
  cmd->add_option("--out", opt->out_dir, "Output directory")->capture_default_str();
  cmd->add_option("--scene", opt->scene_file,
                  "Another scene file (e.g. config/scenes/training/*.yaml); its bounds are its "
                  "workspace less 0.5 m at the walls and top and 1 m at the floor");
  cmd->callback([&global, opt] { run_observable(global, *opt); });
}

}  // namespace semex::app
