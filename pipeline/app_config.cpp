#include "pipeline/app_config.hpp"

#include <cmath>

#include "semex/core/config/config_reader.hpp"
#include "semex/core/data_directory.hpp"
#include "semex/core/errors.hpp"
#include "semex/sim/scene_loader.hpp"

namespace semex::app {

std::filesystem::path default_config_path() {
  const std::filesystem::path local = "config/default.yaml";
  if (std::filesystem::exists(local)) return local;
  return data_file(std::filesystem::path("config") / "default.yaml");
}

AppConfig load_app_config(const std::filesystem::path& file,
                          const std::vector<std::string>& assignments) {
  AppConfig c{ConfigDocument::load(file), {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, 0, {}};
  c.document.set_all(assignments);
  const ConfigReader root = c.document.reader();
  c.classes = ClassSet::from_config(root);
  c.camera = CameraConfig::from_config(root);
  c.vehicle = VehicleConfig::from_config(root);
  c.scene = load_scene(root, c.classes);
  c.randomization = DomainRandomizationConfig::from_config(root);
  c.projection = ProjectionConfig::from_config(root);
  c.segmentation = SegmentationConfig::from_config(root);
  c.mapping = MappingConfig::from_config(root, c.camera.depth_noise_lambda_a);
  {
    // Without planner.bounds the vehicle may fly anywhere in the workspace where its box
    // (at any yaw) fits; without planner.start it starts at the scene's default viewpoint.
    const Eigen::Vector3d h = c.vehicle.body_half_extents;
    const Eigen::Vector3d inset(std::hypot(h.x(), h.y()), std::hypot(h.x(), h.y()), h.z());
    PlannerConfig::Defaults d;
    d.bounds_min = c.scene.workspace.min.cast<double>() + inset;
    d.bounds_max = c.scene.workspace.max.cast<double>() - inset;
    d.start_position = c.scene.default_viewpoint.position;
    d.start_yaw_deg = c.scene.default_viewpoint.yaw * 180.0 / M_PI;
    c.planner = PlannerConfig::from_config(root, c.classes.size(), d);
  }
  c.pipeline = pipeline::PipelineConfig::from_config(root);
  c.observability = ObservabilityConfig::from_config(root);
  root.finish();
  const Aabb& ws = c.scene.workspace;
  if ((c.planner.bounds_min.cast<float>().array() < ws.min.array()).any() ||
      (c.planner.bounds_max.cast<float>().array() > ws.max.array()).any()) {
    root.child("planner").fail("bounds", "must lie inside scene.workspace (the mapped volume)");
  }
  const auto sky = c.classes.find("sky");
  if (!sky) root.fail("classes", "a class named 'sky' is needed for pixels that hit nothing");
  c.sky_class = *sky;
  return c;
}

MissionConfig mission_config(const AppConfig& c) {
  return {c.classes,    c.camera,  c.vehicle, c.scene,     c.segmentation,
          c.projection, c.mapping, c.planner, c.sky_class, c.observability};
}

}  // namespace semex::app
