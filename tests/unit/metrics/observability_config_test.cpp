// metrics.observable: read from the configuration with errors that name the key, and turned
// into the observable ground truth's params (range from the sensor model, the yaw-free box).

#include "semex/metrics/observability_config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "pipeline/app_config.hpp"
#include "semex/mapping/sensor_model.hpp"
#include "unit/core/config_test_support.hpp"

namespace semex {
namespace {

const std::filesystem::path kDefaultConfig =
    std::filesystem::path(SEMEX_SOURCE_DIR) / "config" / "default.yaml";

TEST(ObservabilityConfig, DefaultConfigReadsTheMetricsSection) {
  const app::AppConfig c = app::load_app_config(kDefaultConfig, {});
  EXPECT_DOUBLE_EQ(c.observability.min_incidence_deg, 10.0);
  EXPECT_DOUBLE_EQ(c.observability.pose_spacing, 0.5);
  EXPECT_EQ(c.observability.samples_per_face, 4);
  EXPECT_TRUE(c.observability.cache_dir.empty());
  const MissionConfig m = app::mission_config(c);
  EXPECT_DOUBLE_EQ(m.observability.min_incidence_deg, 10.0);
  const app::AppConfig other = app::load_app_config(
      kDefaultConfig,
      {"metrics.observable.min_incidence_deg=20", "metrics.observable.cache_dir=/x"});
  EXPECT_DOUBLE_EQ(other.observability.min_incidence_deg, 20.0);
  EXPECT_EQ(other.observability.cache_directory(), std::filesystem::path("/x"));
}

TEST(ObservabilityConfig, BadValuesNameTheKey) {
  EXPECT_TRUE(test::throws_config_error(
      [] {
        (void)app::load_app_config(kDefaultConfig, {"metrics.observable.min_incidence_deg=90"});
      },
      {"metrics.observable.min_incidence_deg", "[0, 90)"}));
  EXPECT_TRUE(test::throws_config_error(
      [] { (void)app::load_app_config(kDefaultConfig, {"metrics.observable.pose_spacing=0"}); },
      {"metrics.observable.pose_spacing"}));
  EXPECT_TRUE(test::throws_config_error(
      [] { (void)app::load_app_config(kDefaultConfig, {"metrics.observable.samples_per_face=0"}); },
      {"metrics.observable.samples_per_face"}));
  EXPECT_TRUE(test::throws_config_error(
      [] { (void)app::load_app_config(kDefaultConfig, {"metrics.observable.spacing=1"}); },
      {"metrics.observable.spacing", "unknown key"}));
}

TEST(ObservabilityConfig, OccupiedMarkingRangeIsWhereTheEndpointProbabilityFallsToOneHalf) {
  const double r = occupied_marking_range(0.005, 0.4);
  EXPECT_NEAR(r, 7.70, 0.01);
  EXPECT_GT(endpoint_in_voxel_probability(r * 0.999, 0.005, 0.4), 0.5);
  EXPECT_LE(endpoint_in_voxel_probability(r * 1.001, 0.005, 0.4), 0.5);
  EXPECT_TRUE(std::isinf(occupied_marking_range(0.0, 0.4)));  // exact depth: no limit
}

TEST(ObservabilityConfig, ParamsTakeTheYawFreeBoxAndTheShorterRange) {
  CameraConfig camera;
  ObservabilityConfig config;
  config.min_incidence_deg = 15.0;
  const ObservabilityParams p =
      make_observability_params(config, camera, {0.3, 0.4, 0.15}, 0.0, {0, 0, 1}, {10, 10, 5}, 0.4);
  EXPECT_DOUBLE_EQ(p.box_half_horizontal, 0.5);
  EXPECT_DOUBLE_EQ(p.box_half_vertical, 0.15);
  EXPECT_NEAR(p.max_range, 7.70, 0.01);  // the sensor model's, below the camera's 10 m
  EXPECT_DOUBLE_EQ(p.min_incidence_deg, 15.0);
  // The planner's safety margin grows the box on every side (0.5 + 0.2 across, 0.15 + 0.2 up).
  const ObservabilityParams m =
      make_observability_params(config, camera, {0.3, 0.4, 0.15}, 0.2, {0, 0, 1}, {10, 10, 5}, 0.4);
  EXPECT_DOUBLE_EQ(m.box_half_horizontal, 0.7);
  EXPECT_DOUBLE_EQ(m.box_half_vertical, 0.35);
  camera.max_range = 5.0;
  EXPECT_DOUBLE_EQ(
      make_observability_params(config, camera, {0.3, 0.4, 0.15}, 0.0, {0, 0, 1}, {10, 10, 5}, 0.4)
          .max_range,
      5.0);
  camera.depth_noise_lambda_a = 0.0;
  camera.max_range = 10.0;
  EXPECT_DOUBLE_EQ(
      make_observability_params(config, camera, {0.3, 0.4, 0.15}, 0.0, {0, 0, 1}, {10, 10, 5}, 0.4)
          .max_range,
      10.0);
}

}  // namespace
}  // namespace semex
