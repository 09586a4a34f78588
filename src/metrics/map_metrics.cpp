#include "semex/metrics/map_metrics.hpp"

#include <nlohmann/json.hpp>
#include <utility>

namespace semex {

MapMetrics compute_map_metrics(const SemanticOcTree& tree, const Aabb& bounds,
                               const GroundTruthSurface& gt, double occupied_threshold) {
  // Coverage first: it validates the ground truth (resolution, class ids) before the walk.
  SurfaceCoverage surface = compute_surface_coverage(tree, gt, occupied_threshold);
  return MapMetrics{compute_map_statistics(tree, bounds, occupied_threshold), std::move(surface)};
}

nlohmann::json MapMetrics::to_json() const {
  nlohmann::json j = statistics.to_json();
  j.update(surface.to_json());  // shared keys (num_classes, occupied_threshold) are equal
  return j;
}

}  // namespace semex
