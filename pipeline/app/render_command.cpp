#include "pipeline/app/render_command.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <memory>
#include <optional>

#include "pipeline/app/depth_visualization.hpp"
#include "pipeline/app/global_options.hpp"
#include "pipeline/app/output_set.hpp"
#include "pipeline/app_config.hpp"
#include "semex/io/depth_encoding.hpp"
#include "semex/io/image_file.hpp"
#include "semex/sim/domain_randomization.hpp"
#include "semex/sim/renderer.hpp"
#include "semex/sim/waypoint_file.hpp"

namespace semex::app {
namespace {

struct RenderOptions {
  std::string pose;
  std::string out_dir = "out/render";
  std::uint64_t seed = 1;
  std::optional<std::uint64_t> randomize;  // domain randomisation seed
};

void run_render(const GlobalOptions& global, const RenderOptions& opt) {
  AppConfig config = load_app_config(global.config_file, global.assignments);
  Waypoint pose = config.scene.default_viewpoint;
  if (!opt.pose.empty()) {
    try {
      pose = parse_pose_argument(opt.pose);
    } catch (const Error& e) {
      throw UsageError(std::string("--pose: ") + e.what());
    }
  }
  const Eigen::Isometry3d T_W_B =
      Eigen::Translation3d(pose.position) * Eigen::AngleAxisd(pose.yaw, Eigen::Vector3d::UnitZ());
  const Scene scene = opt.randomize
                          ? randomize_appearance(config.scene, config.randomization, *opt.randomize)
                          : config.scene;
  const Renderer renderer(scene, config.camera, config.sky_class);
  const RenderedImages images = renderer.render_body(T_W_B, opt.seed);

  const std::filesystem::path out(opt.out_dir);
  create_output_directory(out);
  write_png_atomically(out / "rgb.png", images.bgr);
  write_png_atomically(out / "depth.png", colourise_depth(images.depth, config.camera.min_range,
                                                          config.camera.max_range));
  write_png_atomically(out / "depth16.png", encode_depth(images.depth));
  write_png_atomically(out / "labels.png", config.classes.colourise(images.labels));
  spdlog::info("rendered pose ({:.2f}, {:.2f}, {:.2f}, yaw {:.1f} deg) of scene '{}' into {}",
               pose.position.x(), pose.position.y(), pose.position.z(), pose.yaw * 180.0 / M_PI,
               config.scene.name, out.string());
}

}  // namespace

void add_render_command(CLI::App& app, const GlobalOptions& global) {
  auto opt = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Render one view of the scene: rgb.png, depth.png (colour-mapped), depth16.png "
      "(16-bit, 5000 per metre, as TUM) and labels.png (class colours)");
  cmd->add_option("--pose", opt->pose,
                  "Body pose x,y,z,yaw_deg in the world frame (default: the scene's "
                  "default viewpoint)");
  cmd->add_option("--out", opt->out_dir, "Output directory")->capture_default_str();
  cmd->add_option("--seed", opt->seed, "Seed of the depth noise")->capture_default_str();
  cmd->add_option("--randomize", opt->randomize,
                  "Render a domain-randomised variant (materials, light, haze, exposure) with "
                  "this seed, per the domain_randomization config");
  cmd->callback([&global, opt] { run_render(global, *opt); });
}

}  // namespace semex::app
