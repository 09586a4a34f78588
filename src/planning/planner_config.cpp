#include "semex/planning/planner_config.hpp"

#include <cmath>
#include <numeric>
#include <string>

#include "semex/core/config/config_reader.hpp"
#include "semex/core/errors.hpp"

namespace semex {

std::string_view to_string(GainKind kind) {
  switch (kind) {
    case GainKind::kBircher:
      return "bircher";
    case GainKind::kOccupancy:
      return "occupancy";
    case GainKind::kSemantic:
      return "semantic";
    case GainKind::kSemanticFrontier:
      return "semantic_frontier";
  }
  return "semantic";
}

std::string_view to_string(YawMode mode) {
  switch (mode) {
    case YawMode::kRandom:
      return "random";
    case YawMode::kBestSector:
      return "best_sector";
    case YawMode::kBestNext:
      return "best_next";
  }
  return "random";
}

void PlannerConfig::validate() const {
  check_field(!class_weights.empty(), "class_weights", "must list one weight per class");
  for (double w : class_weights) {
    check_field(std::isfinite(w) && w >= 0.0, "class_weights", "weights must be >= 0");
  }
  const double sum = std::accumulate(class_weights.begin(), class_weights.end(), 0.0);
  check_field(std::fabs(sum - 1.0) <= 1e-6, "class_weights",
              "must sum to 1 (they sum to " + std::to_string(sum) + ")");
  check_field(bounds_min.allFinite() && bounds_max.allFinite() &&
                  (bounds_max.array() > bounds_min.array()).all(),
              "bounds", "max must be finite and greater than min on every axis");
  check_field(is_positive_finite(extension_range) && extension_range <= 20.0, "extension_range",
              "must be in (0, 20] metres");
  check_field(initial_nodes >= 1 && initial_nodes <= 10000, "initial_nodes",
              "must be in [1, 10000]");
  check_field(max_nodes >= initial_nodes && max_nodes <= 100000, "max_nodes",
              "must be in [initial_nodes, 100000]");
  check_field(std::isfinite(sample_radius) && sample_radius >= 0.0, "sample_radius",
              "must be >= 0 (0: the whole bounds)");
  check_field(is_positive_finite(gain_range) && gain_range <= 50.0, "gain_range",
              "must be in (0, 50] metres");
  check_field(std::isfinite(degressive_lambda) && degressive_lambda >= 0.0, "degressive_lambda",
              "must be >= 0");
  check_field(std::isfinite(gain_threshold) && gain_threshold >= 0.0, "gain_threshold",
              "must be >= 0");
  check_field(std::isfinite(safety_margin) && safety_margin >= 0.0 && safety_margin <= 5.0,
              "safety_margin", "must be in [0, 5] metres");
  check_field(yaw_sectors >= 1 && yaw_sectors <= 360, "yaw_sectors", "must be in [1, 360]");
  check_field(
      std::isfinite(initial_turn_deg) && initial_turn_deg >= 0.0 && initial_turn_deg <= 720.0,
      "initial_turn_deg", "must be in [0, 720]");
  check_field(std::isfinite(backoff_distance) && backoff_distance >= 0.0, "backoff_distance",
              "must be >= 0");
  check_field(max_stuck >= 1 && max_stuck <= 1000, "max_stuck", "must be in [1, 1000]");
  check_field(surface_radius >= 0 && surface_radius <= 8, "surface_radius", "must be in [0, 8]");
  check_field(global.cluster_size >= 0.1 && global.cluster_size <= 50.0, "global.cluster_size",
              "must be in [0.1, 50] metres");
  check_field(!global.standoffs.empty(), "global.standoffs", "must list at least one distance");
  for (double d : global.standoffs) {
    check_field(std::isfinite(d) && d >= 0.0 && d <= gain_range, "global.standoffs",
                "distances must be in [0, gain_range]");
  }
  check_field(global.azimuths >= 1 && global.azimuths <= 64, "global.azimuths",
              "must be in [1, 64]");
  check_field(!global.height_offsets.empty(), "global.height_offsets",
              "must list at least one offset (0: the cluster's height)");
  for (double h : global.height_offsets) {
    check_field(std::isfinite(h) && std::fabs(h) <= 50.0, "global.height_offsets",
                "offsets must be in [-50, 50] metres");
  }
  check_field(global.clusters_per_round >= 1 && global.clusters_per_round <= 10000,
              "global.clusters_per_round", "must be in [1, 10000]");
  check_field(std::isfinite(global.distance_lambda) && global.distance_lambda >= 0.0,
              "global.distance_lambda", "must be >= 0");
  check_field(global.compare_every >= 0 && global.compare_every <= 100000, "global.compare_every",
              "must be in [0, 100000]");
  check_field(global.max_failures >= 1 && global.max_failures <= 100, "global.max_failures",
              "must be in [1, 100]");
  check_field(start_position.allFinite() && (start_position.array() >= bounds_min.array()).all() &&
                  (start_position.array() <= bounds_max.array()).all(),
              "start", "position must lie inside the bounds");
  check_field(std::isfinite(start_yaw_deg), "start", "yaw_deg must be finite");
  check_field(iterations >= 0 && iterations <= 1000000, "iterations", "must be in [0, 1000000]");
}

PlannerConfig PlannerConfig::from_config(const ConfigReader& root, int num_classes,
                                         const Defaults& defaults) {
  PlannerConfig c;
  c.bounds_min = defaults.bounds_min;
  c.bounds_max = defaults.bounds_max;
  c.start_position = defaults.start_position;
  c.start_yaw_deg = defaults.start_yaw_deg;
  ConfigReader r = root.child("planner");
  std::string gain = std::string(to_string(c.gain));
  std::string yaw = std::string(to_string(c.yaw_mode));
  r.get("gain", gain)
      .get("class_weights", c.class_weights)
      .get("extension_range", c.extension_range)
      .get("initial_nodes", c.initial_nodes)
      .get("max_nodes", c.max_nodes)
      .get("sample_radius", c.sample_radius)
      .get("gain_range", c.gain_range)
      .get("degressive_lambda", c.degressive_lambda)
      .get("gain_threshold", c.gain_threshold)
      .get("unknown_is_obstacle", c.unknown_is_obstacle)
      .get("safety_margin", c.safety_margin)
      .get("yaw_mode", yaw)
      .get("yaw_sectors", c.yaw_sectors)
      .get("initial_turn_deg", c.initial_turn_deg)
      .get("backoff_distance", c.backoff_distance)
      .get("max_stuck", c.max_stuck)
      .get("surface_radius", c.surface_radius)
      .get("iterations", c.iterations);
  if (r.has("start")) {
    ConfigReader st = r.child("start");
    st.get("position", c.start_position).get("yaw_deg", c.start_yaw_deg);
    st.finish();
  }
  if (r.has("global")) {
    ConfigReader g = r.child("global");
    g.get("enabled", c.global.enabled)
        .get("cluster_size", c.global.cluster_size)
        .get("standoffs", c.global.standoffs)
        .get("azimuths", c.global.azimuths)
        .get("height_offsets", c.global.height_offsets)
        .get("clusters_per_round", c.global.clusters_per_round)
        .get("distance_lambda", c.global.distance_lambda)
        .get("max_failures", c.global.max_failures)
        .get("compare_every", c.global.compare_every);
    g.finish();
  }
  if (r.has("bounds")) {
    ConfigReader b = r.child("bounds");
    b.require("min", c.bounds_min).require("max", c.bounds_max);
    b.finish();
  }
  if (gain == "bircher") {
    c.gain = GainKind::kBircher;
  } else if (gain == "occupancy") {
    c.gain = GainKind::kOccupancy;
  } else if (gain == "semantic") {
    c.gain = GainKind::kSemantic;
  } else if (gain == "semantic_frontier") {
    c.gain = GainKind::kSemanticFrontier;
  } else {
    r.fail("gain", "must be bircher, occupancy, semantic or semantic_frontier, got '" + gain + "'");
  }
  if (yaw == "random") {
    c.yaw_mode = YawMode::kRandom;
  } else if (yaw == "best_sector") {
    c.yaw_mode = YawMode::kBestSector;
  } else if (yaw == "best_next") {
    c.yaw_mode = YawMode::kBestNext;
  } else {
    r.fail("yaw_mode", "must be random, best_sector or best_next, got '" + yaw + "'");
  }
  if (!r.has("class_weights") && num_classes > 0) {
    // Without weights in the file every class counts the same (the struct's default is
    // the shipyard's vessel bias, which only fits its five classes).
    c.class_weights.assign(static_cast<std::size_t>(num_classes), 1.0 / num_classes);
  }
  if (static_cast<int>(c.class_weights.size()) != num_classes) {
    r.fail("class_weights", "needs one weight per class: " + std::to_string(num_classes) +
                                " expected, " + std::to_string(c.class_weights.size()) + " given");
  }
  r.finish();
  r.validate(c);
  return c;
}

}  // namespace semex
