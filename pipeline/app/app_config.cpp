#include "pipeline/app/app_config.hpp"

#include "semex/core/config/config_reader.hpp"
#include "semex/core/errors.hpp"
#include "semex/sim/scene_loader.hpp"

namespace semex::app {

std::filesystem::path default_config_path() {
  const std::filesystem::path local = "config/default.yaml";
  if (std::filesystem::exists(local)) return local;
  return std::filesystem::path(SEMEX_SOURCE_DIR) / "config" / "default.yaml";
}

AppConfig load_app_config(const std::filesystem::path& file,
                          const std::vector<std::string>& assignments) {
  AppConfig c{ConfigDocument::load(file), {}, {}, {}, {}, {}, {}, {}, 0};
  c.document.set_all(assignments);
  const ConfigReader root = c.document.reader();
  c.classes = ClassSet::from_config(root);
  c.camera = CameraConfig::from_config(root);
  c.vehicle = VehicleConfig::from_config(root);
  c.scene = load_scene(root, c.classes);
  c.randomization = DomainRandomizationConfig::from_config(root);
  c.projection = ProjectionConfig::from_config(root);
  c.mapping = MappingConfig::from_config(root, c.camera.depth_noise_lambda_a);
  root.finish();
  const auto sky = c.classes.find("sky");
  if (!sky) root.fail("classes", "a class named 'sky' is needed for pixels that hit nothing");
  c.sky_class = *sky;
  return c;
}

}  // namespace semex::app
