#include "semex/metrics/surface_coverage.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "semex/core/errors.hpp"
#include "semex/core/json_number.hpp"
#include "semex/mapping/voxel_box.hpp"
#include "surface_metrics_detail.hpp"

namespace semex {

namespace {

constexpr double kResolutionTolerance = 1e-9;

nlohmann::json numbers_or_null(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v) a.push_back(number_or_null<nlohmann::json>(x));
  return a;
}

}  // namespace

namespace detail {

double ratio(std::uint64_t num, std::uint64_t den) {
  if (den == 0) return std::numeric_limits<double>::quiet_NaN();
  return static_cast<double>(num) / static_cast<double>(den);
}

bool surface_voxel_key(const Eigen::Vector3i& index, octomap::OcTreeKey& key) {
  for (int a = 0; a < 3; ++a) {
    const int k = index[a] + kKeyOffset;
    if (k < 0 || k > 2 * kKeyOffset - 1) return false;
    key[a] = static_cast<octomap::key_type>(k);
  }
  return true;
}

void check_surface_inputs(const SemanticOcTree& tree, const GroundTruthSurface& gt,
                          double threshold) {
  if (!(threshold >= 0.0 && threshold <= 1.0)) {
    std::ostringstream m;
    m << "metrics: occupied threshold must be in [0, 1], got " << threshold;
    throw Error(m.str());
  }
  if (!(std::fabs(gt.resolution - tree.getResolution()) <= kResolutionTolerance)) {
    std::ostringstream m;
    m.precision(17);
    m << "metrics: ground-truth resolution " << gt.resolution
      << " m differs from the map resolution " << tree.getResolution()
      << " m; compute the ground truth at the map's resolution";
    throw Error(m.str());
  }
  const int k = tree.num_classes();
  const auto bad = std::find_if(gt.voxels.begin(), gt.voxels.end(), [k](const SurfaceVoxel& v) {
    return v.class_id < 0 || v.class_id >= k;
  });
  if (bad != gt.voxels.end()) {
    std::ostringstream m;
    m << "metrics: ground-truth voxel (" << bad->index.x() << ", " << bad->index.y() << ", "
      << bad->index.z() << ") has class " << bad->class_id << ", outside [0, " << k
      << ") of the map";
    throw Error(m.str());
  }
}

}  // namespace detail

SurfaceCoverage compute_surface_coverage(const SemanticOcTree& tree, const GroundTruthSurface& gt,
                                         double occupied_threshold) {
  detail::check_surface_inputs(tree, gt, occupied_threshold);
  const int k = tree.num_classes();
  const auto uk = static_cast<std::size_t>(k);
  SurfaceCoverage c;
  c.num_classes = k;
  c.occupied_threshold = occupied_threshold;
  c.surface_voxels_per_class.assign(uk, 0);
  c.covered_per_class.assign(uk, 0);
  c.correct_per_class.assign(uk, 0);
  c.confusion.assign(uk, std::vector<std::uint64_t>(uk, 0));

  for (const SurfaceVoxel& v : gt.voxels) {
    const auto truth = static_cast<std::size_t>(v.class_id);
    ++c.surface_voxels_per_class[truth];
    octomap::OcTreeKey key;
    if (!detail::surface_voxel_key(v.index, key)) continue;
    const SemanticOcTreeNode* node = tree.search(key);
    if (node == nullptr || !(node->getOccupancy() > occupied_threshold)) continue;
    const auto mapped = static_cast<std::size_t>(node->most_likely(k));
    ++c.covered_per_class[truth];
    ++c.confusion[truth][mapped];
    if (mapped == truth) ++c.correct_per_class[truth];
  }

  c.coverage_per_class.resize(uk);
  c.class_accuracy_per_class.resize(uk);
  for (std::size_t i = 0; i < uk; ++i) {
    c.surface_voxels += c.surface_voxels_per_class[i];
    c.covered += c.covered_per_class[i];
    c.correct += c.correct_per_class[i];
    c.coverage_per_class[i] = detail::ratio(c.covered_per_class[i], c.surface_voxels_per_class[i]);
    c.class_accuracy_per_class[i] = detail::ratio(c.correct_per_class[i], c.covered_per_class[i]);
  }
  c.coverage = detail::ratio(c.covered, c.surface_voxels);
  c.class_accuracy = detail::ratio(c.correct, c.covered);
  return c;
}

nlohmann::json SurfaceCoverage::to_json() const {
  return nlohmann::json{{"num_classes", num_classes},
                        {"occupied_threshold", occupied_threshold},
                        {"surface_voxels", surface_voxels},
                        {"surface_voxels_per_class", surface_voxels_per_class},
                        {"covered", covered},
                        {"covered_per_class", covered_per_class},
                        {"correct", correct},
                        {"correct_per_class", correct_per_class},
                        {"coverage", number_or_null<nlohmann::json>(coverage)},
                        {"coverage_per_class", numbers_or_null(coverage_per_class)},
                        {"class_accuracy", number_or_null<nlohmann::json>(class_accuracy)},
                        {"class_accuracy_per_class", numbers_or_null(class_accuracy_per_class)},
                        {"confusion", confusion}};
}

}  // namespace semex
