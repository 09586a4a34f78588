#include "semex/mapping/map_queries.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "semex/mapping/voxel_key.hpp"

namespace semex {
namespace {

// OctoMap's key space: 16-bit keys (kTreeDepth, voxel_key.hpp), the map's centre at key 32768.
constexpr int kKeyCentre = 32768;
constexpr int kKeyCount = 65536;

ClassArray uniform(int num_classes) {
  ClassArray p{};
  std::fill_n(p.begin(), num_classes, 1.0f / static_cast<float>(num_classes));
  return p;
}

// The key of a coordinate as OctoMap's coordToKey computes it (same expression, so the
// same rounding at voxel borders), but unclamped, so a caller can tell "outside the map"
// apart and clamp boxes itself.
double scaled_key(const SemanticOcTree& tree, double coordinate) {
  return std::floor((1.0 / tree.getResolution()) * coordinate) + kKeyCentre;
}

std::optional<octomap::OcTreeKey> checked_key(const SemanticOcTree& tree,
                                              const octomap::point3d& p) {
  if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z())) {
    return std::nullopt;  // OctoMap would cast a NaN to int: undefined behaviour
  }
  octomap::OcTreeKey key;
  if (!tree.coordToKeyChecked(p, key)) return std::nullopt;
  return key;
}

}  // namespace

VoxelState node_state(const SemanticOcTree& tree, const SemanticOcTreeNode* node) {
  if (node == nullptr) return VoxelState::kUnknown;
  return tree.isNodeOccupied(node) ? VoxelState::kOccupied : VoxelState::kFree;
}

VoxelState voxel_state(const SemanticOcTree& tree, const octomap::OcTreeKey& key) {
  return node_state(tree, tree.search(key));
}

VoxelState voxel_state(const SemanticOcTree& tree, const octomap::point3d& point) {
  const auto key = checked_key(tree, point);
  return key ? voxel_state(tree, *key) : VoxelState::kUnknown;
}

ClassArray class_distribution(const SemanticOcTree& tree, const octomap::OcTreeKey& key) {
  const SemanticOcTreeNode* node = tree.search(key);
  // probabilities() is uniform for a never-observed node already.
  return node != nullptr ? node->probabilities(tree.num_classes()) : uniform(tree.num_classes());
}

ClassArray class_distribution(const SemanticOcTree& tree, const octomap::point3d& point) {
  const auto key = checked_key(tree, point);
  return key ? class_distribution(tree, *key) : uniform(tree.num_classes());
}

int most_likely_class(const SemanticOcTree& tree, const octomap::OcTreeKey& key) {
  const SemanticOcTreeNode* node = tree.search(key);
  return node != nullptr ? node->most_likely(tree.num_classes()) : 0;
}

int most_likely_class(const SemanticOcTree& tree, const octomap::point3d& point) {
  const auto key = checked_key(tree, point);
  return key ? most_likely_class(tree, *key) : 0;
}

std::optional<RayHit> cast_ray(const SemanticOcTree& tree, const octomap::point3d& origin,
                               const octomap::point3d& direction, const RayCastOptions& options) {
  if (!(options.max_range >= 0.0)) return std::nullopt;  // negative or NaN
  const std::array<double, 3> d_raw{direction.x(), direction.y(), direction.z()};
  const double norm = std::sqrt(d_raw[0] * d_raw[0] + d_raw[1] * d_raw[1] + d_raw[2] * d_raw[2]);
  if (!std::isfinite(norm) || norm == 0.0) return std::nullopt;
  const auto start = checked_key(tree, origin);
  if (!start) return std::nullopt;

  const double res = tree.getResolution();
  const std::array<double, 3> o{origin.x(), origin.y(), origin.z()};
  std::array<int, 3> key{(*start)[0], (*start)[1], (*start)[2]};
  std::array<int, 3> step{};
  std::array<double, 3> t_max{};    // ray distance at which it crosses the next border
  std::array<double, 3> t_delta{};  // ray distance between two borders on that axis
  for (int i = 0; i < 3; ++i) {
    const double d = d_raw[i] / norm;  // unit direction: t is in metres
    if (d > 0.0) {
      step[i] = 1;
    } else if (d < 0.0) {
      step[i] = -1;
    }
    if (step[i] == 0) {
      t_max[i] = t_delta[i] = std::numeric_limits<double>::infinity();
      continue;
    }
    const double centre = (key[i] - kKeyCentre + 0.5) * res;
    const double border = centre + step[i] * 0.5 * res;
    // max(0, ...): float round-off in the origin's key can put the border a hair behind it.
    t_max[i] = std::max(0.0, (border - o[i]) / d);
    t_delta[i] = res / std::fabs(d);
  }

  bool crossed_unknown = false;
  double t_entry = 0.0;
  for (;;) {
    const octomap::OcTreeKey k(static_cast<octomap::key_type>(key[0]),
                               static_cast<octomap::key_type>(key[1]),
                               static_cast<octomap::key_type>(key[2]));
    const VoxelState state = voxel_state(tree, k);
    if (state == VoxelState::kOccupied ||
        (state == VoxelState::kUnknown && options.stop_at_unknown)) {
      return RayHit{k, tree.keyToCoord(k), t_entry, state, crossed_unknown};
    }
    crossed_unknown = crossed_unknown || state == VoxelState::kUnknown;

    const int axis =
        t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    t_entry = t_max[axis];
    if (t_entry > options.max_range) return std::nullopt;
    key[axis] += step[axis];
    if (key[axis] < 0 || key[axis] >= kKeyCount) return std::nullopt;  // left the map
    t_max[axis] += t_delta[axis];
  }
}

std::optional<KeyBox> key_box(const SemanticOcTree& tree, const octomap::point3d& min,
                              const octomap::point3d& max) {
  KeyBox box;
  for (int i = 0; i < 3; ++i) {
    // !(a <= b) also rejects NaN.
    if (!(min(i) <= max(i))) return std::nullopt;
    const double lo = scaled_key(tree, min(i));
    const double hi = scaled_key(tree, max(i));
    if (hi < 0.0 || lo > kKeyCount - 1) return std::nullopt;  // entirely outside the map
    box.min[i] = static_cast<octomap::key_type>(std::max(lo, 0.0));
    box.max[i] = static_cast<octomap::key_type>(std::min(hi, double{kKeyCount - 1}));
  }
  return box;
}

KeyBox leaf_key_range(const octomap::OcTreeKey& key, unsigned depth) {
  // A depth-d node (d < 16) covers 2^(16-d) keys, its iterator key being the upper of the
  // two middle ones (OctoMap's computeChildKey); a depth-16 node is its own key.
  const int half = depth >= static_cast<unsigned>(kTreeDepth) ? 0 : (kKeyCentre >> depth);
  KeyBox r;
  for (int i = 0; i < 3; ++i) {
    r.min[i] = static_cast<octomap::key_type>(key[i] - half);
    r.max[i] = static_cast<octomap::key_type>(half == 0 ? key[i] : key[i] + half - 1);
  }
  return r;
}

bool key_boxes_overlap(const KeyBox& a, const KeyBox& b) {
  for (int i = 0; i < 3; ++i) {
    if (a.max[i] < b.min[i] || b.max[i] < a.min[i]) return false;
  }
  return true;
}

std::vector<VoxelInfo> voxels_in_box(const SemanticOcTree& tree, const octomap::point3d& min,
                                     const octomap::point3d& max) {
  std::vector<VoxelInfo> out;
  const auto box = key_box(tree, min, max);
  if (!box) return out;
  const int num_classes = tree.num_classes();
  for (auto it = tree.begin_leafs_bbx(box->min, box->max), end = tree.end_leafs_bbx(); it != end;
       ++it) {
    const unsigned depth = it.getDepth();
    // A lone root leaf skips the iterator's overlap test altogether, and the test itself
    // admits a pruned leaf ending one key below the box: check exactly.
    if (!key_boxes_overlap(leaf_key_range(it.getKey(), depth), *box)) continue;
    const SemanticOcTreeNode& node = *it;
    out.push_back({it.getKey(), it.getCoordinate(), it.getSize(), depth, node_state(tree, &node),
                   node.most_likely(num_classes), static_cast<float>(node.getOccupancy())});
  }
  return out;
}

}  // namespace semex
