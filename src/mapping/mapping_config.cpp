#include "semex/mapping/mapping_config.hpp"

#include <cmath>
#include <string>

#include "semex/core/config/config_reader.hpp"
#include "semex/core/errors.hpp"

namespace semex {

std::string_view to_string(FusionMode mode) {
  switch (mode) {
    case FusionMode::kOctomap:
      return "octomap";
    case FusionMode::kGeometric:
      return "geometric";
    case FusionMode::kSemantic:
      return "semantic";
  }
  return "semantic";
}

std::string_view to_string(RayEnd end) {
  return end == RayEnd::kNearestReturn ? "nearest_return" : "voxel_centre";
}

namespace {

bool in_open_unit(double p) { return std::isfinite(p) && p > 0.0 && p < 1.0; }

}  // namespace

void MappingConfig::validate() const {
  // Below 1 cm the octree's 16-bit keys span less than 655 m; above 10 m nothing is mapped.
  check_field(std::isfinite(resolution) && resolution >= 0.01 && resolution <= 10.0, "resolution",
              "must be in [0.01, 10] metres");
  check_field(in_open_unit(p_free) && p_free < 0.5, "p_free",
              "must be in (0, 0.5): a traversed voxel is evidence of free space");
  check_field(in_open_unit(p_hit_max) && p_hit_max > 0.5, "p_hit_max", "must be in (0.5, 1)");
  check_field(std::isfinite(depth_noise_lambda_a) && depth_noise_lambda_a >= 0.0 &&
                  depth_noise_lambda_a <= 1.0,
              "depth_noise_lambda_a", "must be in [0, 1]");
  check_field(std::isfinite(free_ray_margin_sigmas) && free_ray_margin_sigmas >= 0.0 &&
                  free_ray_margin_sigmas <= 10.0,
              "free_ray_margin_sigmas", "must be in [0, 10]");
  check_field(in_open_unit(octomap_prob_hit) && octomap_prob_hit > 0.5, "octomap_prob_hit",
              "must be in (0.5, 1)");
  check_field(in_open_unit(octomap_prob_miss) && octomap_prob_miss < 0.5, "octomap_prob_miss",
              "must be in (0, 0.5)");
  check_field(in_open_unit(clamp_min) && clamp_min < 0.5, "clamp_min", "must be in (0, 0.5)");
  check_field(in_open_unit(clamp_max) && clamp_max > 0.5, "clamp_max", "must be in (0.5, 1)");
  check_field(std::isfinite(occupied_threshold) && occupied_threshold > clamp_min &&
                  occupied_threshold < clamp_max,
              "occupied_threshold", "must lie strictly between clamp_min and clamp_max");
  // The floor must be below 1/K for every K <= 8 the tree allows; the fusion floors each
  // pixel's probabilities at its square, which must be a normal float.
  check_field(std::isfinite(class_probability_floor) && class_probability_floor >= 1e-12 &&
                  class_probability_floor < 0.1,
              "class_probability_floor", "must be in [1e-12, 0.1)");
  check_field(std::isfinite(class_measurement_mixing) && class_measurement_mixing >= 0.0 &&
                  class_measurement_mixing < 1.0,
              "class_measurement_mixing",
              "must be in [0, 1): at 1 a frame would say nothing about classes");
}

MappingConfig MappingConfig::from_config(const ConfigReader& root,
                                         double camera_depth_noise_lambda_a) {
  MappingConfig c;
  c.depth_noise_lambda_a = camera_depth_noise_lambda_a;
  ConfigReader r = root.child("mapping");
  std::string mode = std::string(to_string(c.mode));
  std::string ray_end = std::string(to_string(c.ray_end));
  r.get("resolution", c.resolution)
      .get("fusion_mode", mode)
      .get("p_free", c.p_free)
      .get("p_hit_max", c.p_hit_max)
      .get("free_ray_margin_sigmas", c.free_ray_margin_sigmas)
      .get("ray_end", ray_end)
      .get("keep_grazed", c.keep_grazed)
      .get("octomap_prob_hit", c.octomap_prob_hit)
      .get("octomap_prob_miss", c.octomap_prob_miss)
      .get("clamp_min", c.clamp_min)
      .get("clamp_max", c.clamp_max)
      .get("occupied_threshold", c.occupied_threshold)
      .get("class_probability_floor", c.class_probability_floor)
      .get("class_measurement_mixing", c.class_measurement_mixing);
  if (mode == "octomap") {
    c.mode = FusionMode::kOctomap;
  } else if (mode == "geometric") {
    c.mode = FusionMode::kGeometric;
  } else if (mode == "semantic") {
    c.mode = FusionMode::kSemantic;
  } else {
    r.fail("fusion_mode", "must be octomap, geometric or semantic, got '" + mode + "'");
  }
  if (ray_end == "voxel_centre") {
    c.ray_end = RayEnd::kVoxelCentre;
  } else if (ray_end == "nearest_return") {
    c.ray_end = RayEnd::kNearestReturn;
  } else {
    r.fail("ray_end", "must be voxel_centre or nearest_return, got '" + ray_end + "'");
  }
  r.finish();
  r.validate(c);
  return c;
}

}  // namespace semex
