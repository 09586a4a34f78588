#pragma once
// One report of a map's quality: the whole-map statistics in the workspace and the
// ground-truth surface coverage and class accuracy, with one flat JSON object for the
// run reports.

#include <nlohmann/json_fwd.hpp>
#include <optional>

#include "semex/mapping/map_statistics.hpp"
#include "semex/mapping/semantic_octree.hpp"
#include "semex/metrics/surface_coverage.hpp"
#include "semex/sim/bvh.hpp"
#include "semex/sim/ground_truth.hpp"

namespace semex {

struct MapMetrics {
  MapStatistics statistics;
  SurfaceCoverage surface;
  // The same coverage against the observable ground truth (the voxels some allowed pose
  // sees, sim/observable_surface.hpp), when one is given.
  std::optional<SurfaceCoverage> observable;

  // One flat object: the keys of MapStatistics::to_json and SurfaceCoverage::to_json
  // (num_classes and occupied_threshold, shared, appear once). Flat so a run report or a
  // plot script reads "coverage" or "occupancy_entropy" without knowing the grouping.
  // With the observable coverage also: observable_voxels, observable_voxels_per_class,
  // covered_observable, covered_observable_per_class, coverage_observable_total and
  // coverage_observable_per_class (NaN -> null, as the raw ones).
  // (The header only declares nlohmann::json; include <nlohmann/json.hpp> to use it.)
  [[nodiscard]] nlohmann::json to_json() const;
};

// compute_map_statistics(tree, bounds, t) and compute_surface_coverage(tree, gt, t).
// Throws semex::Error as those do.
[[nodiscard]] MapMetrics compute_map_metrics(const SemanticOcTree& tree, const Aabb& bounds,
                                             const GroundTruthSurface& gt,
                                             double occupied_threshold = kDefaultOccupiedThreshold);
// As above, with the coverage against `observable` (a subset of gt) too.
[[nodiscard]] MapMetrics compute_map_metrics(const SemanticOcTree& tree, const Aabb& bounds,
                                             const GroundTruthSurface& gt,
                                             const GroundTruthSurface& observable,
                                             double occupied_threshold = kDefaultOccupiedThreshold);

}  // namespace semex
