#pragma once
// The whole configuration of a semex run, loaded and validated once at start: any unknown
// key, wrong type or out-of-range value anywhere is reported before anything runs.

#include <filesystem>
#include <string>
#include <vector>

#include "pipeline/exploration_mission.hpp"
#include "pipeline/pipeline_config.hpp"
#include "semex/core/camera_config.hpp"
#include "semex/core/class_set.hpp"
#include "semex/core/config/config_document.hpp"
#include "semex/mapping/mapping_config.hpp"
#include "semex/metrics/observability_config.hpp"
#include "semex/planning/planner_config.hpp"
#include "semex/projection/projection_config.hpp"
#include "semex/segmentation/segmentation_config.hpp"
#include "semex/sim/domain_randomization.hpp"
#include "semex/sim/scene.hpp"
#include "semex/sim/vehicle.hpp"

namespace semex::app {

struct AppConfig {
  ConfigDocument document;
  ClassSet classes;
  CameraConfig camera;
  VehicleConfig vehicle;
  Scene scene;
  DomainRandomizationConfig randomization;
  ProjectionConfig projection;
  SegmentationConfig segmentation;
  MappingConfig mapping;
  PlannerConfig planner;
  pipeline::PipelineConfig pipeline;
  int sky_class = 0;
  ObservabilityConfig observability;  // metrics.observable
};

// config/default.yaml of the working directory if there is one, else the data directory's
// (semex/core/data_directory.hpp: the installation's share/semex, or the build tree's).
[[nodiscard]] std::filesystem::path default_config_path();

// Loads `file`, applies the --set assignments, reads and validates every section.
// Throws ConfigError (file + key path) on any problem.
[[nodiscard]] AppConfig load_app_config(const std::filesystem::path& file,
                                        const std::vector<std::string>& assignments);

// The component configurations the exploration mission takes.
[[nodiscard]] MissionConfig mission_config(const AppConfig& config);

}  // namespace semex::app
