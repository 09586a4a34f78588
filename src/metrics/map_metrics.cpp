#include "semex/metrics/map_metrics.hpp"

#include <nlohmann/json.hpp>
#include <utility>

namespace semex {

MapMetrics compute_map_metrics(const SemanticOcTree& tree, const Aabb& bounds,
                               const GroundTruthSurface& gt, double occupied_threshold) {
  // Coverage first: it validates the ground truth (resolution, class ids) before the walk.
  SurfaceCoverage surface = compute_surface_coverage(tree, gt, occupied_threshold);
  return MapMetrics{compute_map_statistics(tree, bounds, occupied_threshold), std::move(surface),
                    std::nullopt};
}

MapMetrics compute_map_metrics(const SemanticOcTree& tree, const Aabb& bounds,
                               const GroundTruthSurface& gt, const GroundTruthSurface& observable,
                               double occupied_threshold) {
  MapMetrics m = compute_map_metrics(tree, bounds, gt, occupied_threshold);
  m.observable = compute_surface_coverage(tree, observable, occupied_threshold);
  return m;
}

nlohmann::json MapMetrics::to_json() const {
  nlohmann::json j = statistics.to_json();
  j.update(surface.to_json());  // shared keys (num_classes, occupied_threshold) are equal
  if (observable) {
    const nlohmann::json o = observable->to_json();
    j["observable_voxels"] = o["surface_voxels"];
    j["observable_voxels_per_class"] = o["surface_voxels_per_class"];
    j["covered_observable"] = o["covered"];
    j["covered_observable_per_class"] = o["covered_per_class"];
    j["coverage_observable_total"] = o["coverage"];
    j["coverage_observable_per_class"] = o["coverage_per_class"];
  }
  return j;
}

}  // namespace semex
