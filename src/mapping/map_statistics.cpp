#include "semex/mapping/map_statistics.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "semex/core/errors.hpp"
#include "semex/mapping/voxel_box.hpp"

namespace semex {

namespace {

// OctoMap's fixed tree depth: a node at depth d spans 2^(16-d) keys per axis.

// Recursive walk over the leaves that intersect the box. A class, not a lambda, so the
// per-walk constants are named once instead of passed down every call.
class LeafWalker {
 public:
  LeafWalker(const SemanticOcTree& tree, const VoxelBox& box, double threshold, MapStatistics& out)
      : tree_(tree), box_(box), threshold_(threshold), k_(tree.num_classes()), out_(out) {}

  // Returns the number of voxels in the box that have a node.
  std::uint64_t walk(const SemanticOcTreeNode* node, const std::array<int, 3>& block_min,
                     int size) {
    const std::uint64_t n = box_.overlap(block_min, size);
    if (n == 0) return 0;
    if (!tree_.nodeHasChildren(node)) {
      add_leaf(*node, n);
      return n;
    }
    const int half = size / 2;
    std::uint64_t known = 0;
    for (unsigned i = 0; i < 8; ++i) {
      if (!tree_.nodeChildExists(node, i)) continue;  // a missing child is unknown space
      // OctoMap's child index: bit 0 = x, bit 1 = y, bit 2 = z (computeChildIdx).
      const std::array<int, 3> child_min{block_min[0] + ((i & 1u) ? half : 0),
                                         block_min[1] + ((i & 2u) ? half : 0),
                                         block_min[2] + ((i & 4u) ? half : 0)};
      known += walk(tree_.getNodeChild(node, i), child_min, half);
    }
    return known;
  }

 private:
  void add_leaf(const SemanticOcTreeNode& node, std::uint64_t n) {
    const double p = node.getOccupancy();
    const auto w = static_cast<double>(n);
    out_.occupancy_entropy += w * occupancy_entropy(p);
    out_.semantic_entropy += w * semantic_entropy(node, k_);
    if (p > threshold_) {
      out_.occupied += n;
      out_.occupied_per_class[static_cast<std::size_t>(node.most_likely(k_))] += n;
    } else {
      out_.free += n;
    }
  }

  const SemanticOcTree& tree_;
  const VoxelBox& box_;
  double threshold_;
  int k_;
  MapStatistics& out_;
};

}  // namespace

double occupancy_entropy(double p) {
  double h = 0.0;
  if (p > 0.0) h -= p * std::log(p);
  if (p < 1.0) h -= (1.0 - p) * std::log1p(-p);
  return h;
}

double semantic_entropy(const SemanticOcTreeNode& node, int num_classes) {
  if (!node.observed()) return std::log(static_cast<double>(num_classes));
  const ClassArray p = node.probabilities(num_classes);
  double h = 0.0;
  for (int k = 0; k < num_classes; ++k) {
    if (p[k] > 0.0f) h -= static_cast<double>(p[k]) * std::log(static_cast<double>(p[k]));
  }
  return h;
}

MapStatistics compute_map_statistics(const SemanticOcTree& tree, const Aabb& bounds,
                                     double occupied_threshold) {
  if (!(occupied_threshold >= 0.0 && occupied_threshold <= 1.0)) {
    throw Error("metrics: occupied threshold must be in [0, 1], got " +
                std::to_string(occupied_threshold));
  }
  const int k = tree.num_classes();
  MapStatistics s;
  s.resolution = tree.getResolution();
  s.num_classes = k;
  s.occupied_threshold = occupied_threshold;
  s.occupied_per_class.assign(static_cast<std::size_t>(k), 0);

  const VoxelBox box = voxel_box_in_bounds(bounds, s.resolution);
  s.voxels_in_bounds = box.count();
  std::uint64_t known = 0;
  if (tree.getRoot() != nullptr && !box.empty()) {
    LeafWalker walker(tree, box, occupied_threshold, s);
    known = walker.walk(tree.getRoot(), {0, 0, 0}, 1 << kTreeDepth);
  }
  s.unknown = s.voxels_in_bounds - known;
  const auto unknown = static_cast<double>(s.unknown);
  s.occupancy_entropy += unknown * std::log(2.0);
  s.semantic_entropy += unknown * std::log(static_cast<double>(k));
  return s;
}

nlohmann::json MapStatistics::to_json() const {
  return nlohmann::json{{"resolution", resolution},
                        {"num_classes", num_classes},
                        {"occupied_threshold", occupied_threshold},
                        {"occupancy_entropy", occupancy_entropy},
                        {"semantic_entropy", semantic_entropy},
                        {"voxels_in_bounds", voxels_in_bounds},
                        {"unknown", unknown},
                        {"free", free},
                        {"occupied", occupied},
                        {"occupied_per_class", occupied_per_class}};
}

}  // namespace semex
