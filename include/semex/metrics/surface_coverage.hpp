#pragma once
// How much of the ground-truth surface the map holds, and with which class: per class, the
// fraction of surface voxels mapped occupied (coverage) and, among those, the fraction whose
// most likely class is the true one (class accuracy), with the confusion counts.

#include <cstdint>
#include <limits>
#include <nlohmann/json_fwd.hpp>
#include <vector>

#include "semex/mapping/map_statistics.hpp"
#include "semex/mapping/semantic_octree.hpp"
#include "semex/sim/ground_truth.hpp"

namespace semex {

struct SurfaceCoverage {
  int num_classes = 0;
  double occupied_threshold = kDefaultOccupiedThreshold;

  // Counts, per ground-truth class (size K) and in total.
  std::vector<std::uint64_t> surface_voxels_per_class;  // GT surface voxels
  std::vector<std::uint64_t> covered_per_class;         // ... whose map voxel is occupied
  std::vector<std::uint64_t> correct_per_class;         // ... and has the GT class
  std::uint64_t surface_voxels = 0;
  std::uint64_t covered = 0;
  std::uint64_t correct = 0;

  // Ratios. NaN where the denominator is 0: coverage of a class with no GT voxel, accuracy
  // of a class none of whose GT voxels is mapped occupied (and the overall values of an
  // empty GT / nothing covered). NaN, not 0, because "nothing to measure" must not read as
  // "measured and failed"; to_json writes it as null.
  std::vector<double> coverage_per_class;                            // covered_k / surface_voxels_k
  double coverage = std::numeric_limits<double>::quiet_NaN();        // covered / surface_voxels
  std::vector<double> class_accuracy_per_class;                      // correct_k / covered_k
  double class_accuracy = std::numeric_limits<double>::quiet_NaN();  // correct / covered

  // confusion[gt][map]: covered GT voxels of class gt whose map voxel's most likely class
  // is map. K x K; row sums are covered_per_class, the diagonal correct_per_class.
  std::vector<std::vector<std::uint64_t>> confusion;

  // Keys: num_classes, occupied_threshold, surface_voxels, surface_voxels_per_class,
  // covered, covered_per_class, correct, correct_per_class, coverage, coverage_per_class,
  // class_accuracy, class_accuracy_per_class, confusion (array of K rows). NaN -> null.
  // (The header only declares nlohmann::json; include <nlohmann/json.hpp> to use it.)
  [[nodiscard]] nlohmann::json to_json() const;
};

// Looks up every GT surface voxel in the map at its key (index + 32768 per axis): the
// deepest node holding it, so a pruned parent counts for all its voxels. A voxel is covered
// when that node's probability is > occupied_threshold; no node, or an index outside the
// OctoMap key range, is not covered. Cost: O(GT voxels x tree depth).
// Throws semex::Error when gt.resolution differs from the tree's by more than 1e-9 (the
// indices would name other voxels), when a GT class id is outside [0, K), or unless
// occupied_threshold is in [0, 1].
[[nodiscard]] SurfaceCoverage compute_surface_coverage(
    const SemanticOcTree& tree, const GroundTruthSurface& gt,
    double occupied_threshold = kDefaultOccupiedThreshold);

}  // namespace semex
